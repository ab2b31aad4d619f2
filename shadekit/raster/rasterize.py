"""Scene -> Fragments: project, clip in clip space, snap, rasterize with a z-buffer.

The stages, each a few lines here and a kernel in :mod:`shadekit.raster.kernels`:

1. world -> clip coordinates with VTK's own view and projection matrices (float64);
2. triangles entirely outside one clipping plane are dropped, triangles crossing the
   near or far plane (or a distant guard band around the viewport, which only keeps
   the fixed-point arithmetic in range) are clipped into smaller ones, never dropped
   or wrapped through the eye;
3. perspective divide, viewport transform, snap to 1/256 pixel;
4. rows are binned in bands and the bands rasterized in parallel (depth and triangle
   per pixel only), then the winner's barycentrics are resolved once per pixel.

Transparency needs every fragment of a pixel in depth order, not just the nearest:
:func:`rasterize_layers` is the per-pixel list mode. ``draw_depth`` is the only stage
that keeps one fragment; the list mode runs the same band loop twice
(``count_fragments``: fragments per pixel, whose prefix sum gives each pixel's slots
in one flat array; ``write_fragments``: ``(depth, primitive)`` pairs into each pixel's
next free slot, then each pixel's list sorted by depth) and resolves every fragment
with ``resolve``'s arithmetic (``resolve_fragments``). It returns
:class:`LayeredFragments`: memory grows with the number of fragments, not with the
deepest pixel's count times the frame; the layered (L, H, W) view, and each layer as
an ordinary ``Fragments``, are built on demand.
"""

from __future__ import annotations

import numpy as np

from shadekit.raster import kernels
from shadekit.raster.fragments import Fragments, LayeredFragments, ScreenTriangles
from shadekit.scene import Scene

__all__ = ["rasterize", "rasterize_layers", "list_barycentric", "project", "BAND_HEIGHT"]

#: Rows per parallel work item of the raster loop.
BAND_HEIGHT = 16
#: The guard band: |x|, |y| up to this many pixels beyond the viewport are kept
#: without clipping (keeps int64 edge functions exact: 2^20 px * 256 squared < 2^63).
GUARD_PIXELS = 2 ** 19


def _scene_arrays(scene: Scene) -> tuple[np.ndarray, ...]:
    """Every surface's points and triangles in one index space, and the face and point offsets."""
    points, triangles, face_offsets, point_offsets = [], [], [0], [0]
    for surface in scene.surfaces:
        prepared = surface.prepared
        points.append(prepared.points)
        triangles.append(prepared.triangles + point_offsets[-1])
        point_offsets.append(point_offsets[-1] + len(prepared.points))
        face_offsets.append(face_offsets[-1] + len(prepared.triangles))
    return (np.concatenate(points), np.ascontiguousarray(np.concatenate(triangles), dtype=np.int64),
            np.asarray(face_offsets, dtype=np.int64), np.asarray(point_offsets, dtype=np.int64))


def project(scene: Scene, points) -> np.ndarray:
    """World points to clip coordinates with the scene camera's matrices.

    Parameters
    ----------
    scene : Scene
        Its camera, aspect and clipping range.
    points : array_like, shape (..., 3)
        World positions.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        OpenGL clip coordinates (x, y, z, w); NDC is ``xyz / w``.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> clip = project(scene, scene.camera.focal_point)
    >>> (clip[:2] / clip[3]).round(12).tolist()
    [0.0, 0.0]
    """
    points = np.asarray(points, dtype=np.float64)
    camera = scene.camera
    matrix = camera.projection_matrix(scene.aspect, scene.clipping_range()) @ camera.view_matrix()
    return points @ matrix[:, :3].T + matrix[:, 3]


def _planes(width: int, height: int) -> np.ndarray:
    """Clipping planes ``a x + b y + c z + d w >= 0``: near, far, then the guard band."""
    gx = 2.0 * GUARD_PIXELS / width
    gy = 2.0 * GUARD_PIXELS / height
    return np.array([[0, 0, 1, 1], [0, 0, -1, 1], [-1, 0, 0, gx], [1, 0, 0, gx],
                     [0, -1, 0, gy], [0, 1, 0, gy]], dtype=np.float64)


def _screen_triangles(scene: Scene) -> ScreenTriangles:
    """Project, classify, clip and snap every triangle of the scene."""
    width, height = scene.size
    points, triangles, face_offsets, point_offsets = _scene_arrays(scene)
    clip = project(scene, points)
    planes = _planes(width, height)
    limit = 4.0 * GUARD_PIXELS
    outcode, X, Y, z, inv_w = kernels.snap_vertices(clip, planes, width, height, limit)
    kind = kernels.classify_triangles(triangles, outcode)
    crossing = np.flatnonzero(kind == 2)
    if not crossing.size and not kind.any():  # the common case: nothing to drop or clip
        draw, source = triangles, np.arange(len(triangles), dtype=np.int64)
        clip_slot = np.full(len(triangles), -1, np.int64)
        sub_barycentric = np.zeros((0, 3, 3))
    else:
        kept = np.flatnonzero(kind == 0)
        new_clip, sub_triangles, sub_source, sub_barycentric = kernels.clip_triangles(
            clip, triangles, crossing, planes, len(points))
        _, new_X, new_Y, new_z, new_inv_w = kernels.snap_vertices(new_clip, planes, width, height, limit)
        X, Y = np.concatenate([X, new_X]), np.concatenate([Y, new_Y])
        z, inv_w = np.concatenate([z, new_z]), np.concatenate([inv_w, new_inv_w])
        draw = np.concatenate([triangles[kept], sub_triangles])
        source = np.concatenate([kept, sub_source])
        clip_slot = np.concatenate([np.full(len(kept), -1, np.int64), np.arange(len(sub_source), dtype=np.int64)])
        if len(sub_source):
            order = np.argsort(source, kind="stable")  # draw in face order, like OpenGL
            draw, source, clip_slot = draw[order], source[order], clip_slot[order]
    return ScreenTriangles(
        window_x=X, window_y=Y, depth=z, inv_w=inv_w,
        triangles=np.ascontiguousarray(draw, dtype=np.int64), source_face=source.astype(np.int64, copy=False),
        clip_slot=clip_slot, clip_barycentric=np.ascontiguousarray(sub_barycentric),
        face_offsets=face_offsets, point_offsets=point_offsets, faces=triangles, subpixel=kernels.SUBPIXEL,
    )


def _surface_faces(screen: ScreenTriangles, face: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scene-wide face ids (-1 = none) -> (surface index, face index in that surface)."""
    covered = face >= 0
    surface_id = np.where(covered, np.searchsorted(screen.face_offsets, face, side="right") - 1, -1)
    face_id = np.where(covered, face - screen.face_offsets[np.maximum(surface_id, 0)], -1)
    return surface_id, face_id


def _check_arguments(scene, perspective_correct) -> None:
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(perspective_correct, bool):
        raise TypeError(f"perspective_correct must be a bool, got {perspective_correct!r}")


def rasterize(scene: Scene, *, perspective_correct: bool = True) -> Fragments:
    """Rasterize every surface of ``scene`` with a z-buffer, as OpenGL (and so VTK) does.

    Projection, viewport, pixel centres (half-integers), the fill rule for pixel
    centres on shared edges, near/far clipping and the ``GL_LEQUAL`` depth test all
    follow OpenGL as Mesa's llvmpipe implements it, so the covered pixels are VTK's
    (up to silhouette pixels, where float32 rounding decides). No face is culled:
    back faces are drawn and flagged in ``front_facing``.

    Parameters
    ----------
    scene : Scene
        Surfaces (their prepared triangles), camera, size.
    perspective_correct : bool, keyword-only
        True: barycentrics interpolate like OpenGL's vertex attributes (linear in
        world space). False: linear in screen space, like the course's scanline
        (where a face was clipped, linear between the clipped corners, like GLSL's
        ``noperspective``).

    Returns
    -------
    Fragments
        Per pixel (H, W), row 0 at the top.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> fragments = rasterize(default_scene((80, 60)))
    >>> fragments.face_id.shape, bool(fragments.coverage.any())
    ((60, 80), True)
    >>> bool(abs(fragments.barycentric[fragments.coverage].sum(axis=-1) - 1).max() < 1e-12)
    True
    """
    _check_arguments(scene, perspective_correct)
    width, height = scene.size
    screen = _screen_triangles(scene)
    X, Y = screen.window_x, screen.window_y
    band_start, band_triangles = kernels.bin_rows(X, Y, screen.triangles, width, height, BAND_HEIGHT)
    depth, primitive = kernels.draw_depth(X, Y, screen.depth, screen.triangles, band_start, band_triangles,
                                          width, height, BAND_HEIGHT, kernels.FILL_RULE)
    barycentric, front, face = kernels.resolve(X, Y, screen.inv_w, screen.triangles, screen.clip_slot,
                                               screen.clip_barycentric, screen.source_face, primitive,
                                               perspective_correct)
    coverage = face >= 0
    surface_id, face_id = _surface_faces(screen, face)
    return Fragments(surface_id=surface_id, face_id=face_id, barycentric=barycentric, depth=depth,
                     coverage=coverage, front_facing=front & coverage, primitive_id=primitive,
                     perspective_correct=perspective_correct, screen=screen)


def rasterize_layers(scene: Scene, *, perspective_correct: bool = True) -> LayeredFragments:
    """Every fragment of every pixel, sorted by depth: the per-pixel list mode of :func:`rasterize`.

    The same projection, clipping, fill rule and resolve as :func:`rasterize`, without
    the depth test: each pixel keeps all the fragments OpenGL would generate there
    (front and back faces), nearest first. Layer 0 equals ``rasterize(scene)``.
    What transparency composites (:mod:`shadekit.transparency`).

    Parameters
    ----------
    scene : Scene
    perspective_correct : bool, keyword-only
        As in :func:`rasterize`.

    Returns
    -------
    LayeredFragments
        Per-pixel lists stored flat (``offsets``, ``fragment_*``), the per-pixel
        ``count``; the (L, H, W) arrays (L the largest count of any pixel) on demand.
        Memory grows with the number of fragments.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, Scene, Surface
    >>> sphere = Scene([Surface(pv.Sphere())], [], Camera((0, 0, 3)), size=(32, 32))
    >>> layers = rasterize_layers(sphere)
    >>> layers.n_layers, int(layers.count.max())  # a closed sphere: front and back
    (2, 2)
    >>> bool((layers.layer(0).face_id == rasterize(sphere).face_id).all())
    True
    """
    _check_arguments(scene, perspective_correct)
    width, height = scene.size
    screen = _screen_triangles(scene)
    X, Y = screen.window_x, screen.window_y
    band_start, band_triangles = kernels.bin_rows(X, Y, screen.triangles, width, height, BAND_HEIGHT)
    count = kernels.count_fragments(X, Y, screen.triangles, band_start, band_triangles, width, height, BAND_HEIGHT,
                                    kernels.FILL_RULE)
    offsets = np.zeros(height * width + 1, np.int64)
    np.cumsum(count.ravel(), out=offsets[1:])
    depth, primitive = kernels.write_fragments(X, Y, screen.depth, screen.triangles, band_start, band_triangles,
                                               width, height, BAND_HEIGHT, kernels.FILL_RULE, offsets)
    pixel = np.repeat(np.arange(height * width, dtype=np.int64), count.ravel())
    barycentric, front, face = _resolve_fragments(screen, primitive, pixel, (width, height), perspective_correct)
    surface_id, face_id = _surface_faces(screen, face)
    return LayeredFragments(offsets=offsets, pixel=pixel, fragment_surface_id=surface_id, fragment_face_id=face_id,
                            fragment_barycentric=barycentric, fragment_depth=depth, fragment_front_facing=front,
                            fragment_primitive_id=primitive, count=count, perspective_correct=perspective_correct,
                            screen=screen)


def _resolve_fragments(screen: ScreenTriangles, primitive, pixel, size, perspective_correct: bool):
    """Barycentrics (in the source face), front-facing flags and source faces of listed fragments."""
    width, height = size
    return kernels.resolve_fragments(screen.window_x, screen.window_y, screen.inv_w, screen.triangles,
                                     screen.clip_slot, screen.clip_barycentric, screen.source_face,
                                     np.asarray(primitive), np.asarray(pixel), width, height, perspective_correct)


def list_barycentric(layers: LayeredFragments, *, perspective_correct: bool) -> np.ndarray:
    """The barycentrics of every listed fragment, perspective-correct or screen-linear.

    What ``rasterize_layers(scene, perspective_correct=...).fragment_barycentric`` gives,
    without rasterizing again: the fragments and their order are the same either way.

    Parameters
    ----------
    layers : LayeredFragments
    perspective_correct : bool, keyword-only

    Returns
    -------
    numpy.ndarray, shape (n, 3)

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> linear = list_barycentric(rasterize_layers(scene), perspective_correct=False)
    >>> bool((linear == rasterize_layers(scene, perspective_correct=False).fragment_barycentric).all())
    True
    """
    if not isinstance(layers, LayeredFragments):
        raise TypeError(f"layers must be LayeredFragments, got {type(layers).__name__}")
    if not isinstance(perspective_correct, bool):
        raise TypeError(f"perspective_correct must be a bool, got {perspective_correct!r}")
    if perspective_correct == layers.perspective_correct:
        return layers.fragment_barycentric
    barycentric, _, _ = _resolve_fragments(layers.screen, layers.fragment_primitive_id, layers.pixel, layers.size,
                                           perspective_correct)
    return barycentric
