"""Scene -> Fragments: project, clip in clip space, snap, rasterize with a z-buffer.

The stages, each a few lines here and a kernel in :mod:`shadekit.raster.kernels`
(the kernels run on index ranges, in parallel threads: :mod:`shadekit._threads`):

1. world -> clip -> window coordinates with VTK's own view and projection matrices
   (float64), snapped to 1/256 pixel, with each vertex's clipping outcode
   (``transform_vertices``);
2. each triangle classified and its bands of rows found (``setup_triangles``);
   triangles entirely outside one clipping plane are dropped, triangles crossing the
   near or far plane (or a distant guard band around the viewport, which only keeps
   the fixed-point arithmetic in range) are clipped into smaller ones, never dropped
   or wrapped through the eye;
3. triangles binned by band in draw order (``bin_bands``), the bands rasterized in
   parallel by the one raster loop (``raster_bands``: depth and triangle per pixel),
   then each pixel resolved once (``resolve``: surface, face, facing, and the
   barycentrics when the shading reads them).

Transparency needs every fragment of a pixel in depth order, not just the nearest:
:func:`rasterize_layers` is the per-pixel list mode: the same raster loop counts the
fragments of each pixel (their prefix sum gives each pixel's slots in one flat
array), writes ``(depth, primitive)`` pairs into the slots and sorts each pixel's
list with the same depth rule, then ``resolve`` runs on every fragment. It returns
:class:`LayeredFragments`: memory grows with the number of fragments, not with the
deepest pixel's count times the frame; the layered (L, H, W) view, and each layer as
an ordinary ``Fragments``, are built on demand.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shadekit._threads import run_chunks
from shadekit.limits import check_scene
import shadekit.raster.kernels as kernels
from shadekit.raster.fragments import NONE as _NONE, Fragments, LayeredFragments, ScreenTriangles
from shadekit.raster.fragments import resolve as _resolve, resolve_barycentric
from shadekit.raster.geometry import scene_geometry
from shadekit.scene import Scene

__all__ = ["rasterize", "rasterize_layers", "rasterize_window", "rasterize_with_weights", "screen_triangles",
           "list_barycentric", "screen_linear_weights",
           "project", "BAND_HEIGHT"]

#: Rows per band of the raster loop (bands run in parallel threads).
BAND_HEIGHT = 16
#: Vertices or triangles below which a kernel runs in one call rather than in chunks.
GRAIN = 20_000
#: The guard band: |x|, |y| up to this many pixels beyond the viewport are kept
#: without clipping (keeps int64 edge functions exact: 2^20 px * 256 squared < 2^63).
GUARD_PIXELS = 2 ** 19
#: An empty index array: 'none' for ``raster_bands``' optional arguments.
_UNUSED = np.zeros(0, np.int64)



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


def _clip_matrix(scene: Scene) -> np.ndarray:
    camera = scene.camera
    return np.ascontiguousarray(camera.projection_matrix(scene.aspect, scene.clipping_range()) @ camera.view_matrix(),
                                dtype=np.float64)


def _screen_triangles(scene: Scene) -> tuple[ScreenTriangles, np.ndarray, np.ndarray]:
    """Project, classify, clip and snap every triangle; bin the drawn ones by band of rows.

    Returns the screen triangles and the bands (``band_start``, ``band_triangles``).
    """
    width, height = scene.size
    geometry = scene_geometry(scene.surfaces)
    points, triangles = geometry.points, geometry.triangles
    planes = _planes(width, height)
    limit = 4.0 * GUARD_PIXELS
    n_bands = (height + BAND_HEIGHT - 1) // BAND_HEIGHT
    n, m = len(points), len(triangles)
    outcode, X, Y = np.empty(n, np.int64), np.empty(n, np.int64), np.empty(n, np.int64)
    z, inv_w = np.empty(n), np.empty(n)
    run_chunks(kernels.transform_vertices, n, points, _clip_matrix(scene), planes, width, height, limit, outcode, X, Y,
               z, inv_w, grain=GRAIN)
    kind, first_band, last_band = np.empty(m, np.int8), np.empty(m, np.int64), np.empty(m, np.int64)
    run_chunks(kernels.setup_triangles, m, X, Y, outcode, triangles, width, height, BAND_HEIGHT, kind, first_band,
               last_band, grain=GRAIN)
    crossing = np.flatnonzero(kind != 0)
    if not crossing.size:  # the common case: nothing to drop or clip; empty arrays say so
        draw, source = triangles, _NONE
        clip_slot = _NONE
        sub_barycentric = np.zeros((0, 3, 3))
    else:
        kept = np.flatnonzero(kind == 0)
        crossing = np.flatnonzero(kind == 2)
        clip = project(scene, points)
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
        draw = np.ascontiguousarray(draw, dtype=np.int64)
        draw.flags.writeable = False  # as the scene's geometry: one compiled setup_triangles
        no_codes = np.zeros(len(X), np.int64)  # every drawn corner is inside now
        kind, first_band, last_band = np.empty(len(draw), np.int8), np.empty(len(draw), np.int64), np.empty(
            len(draw), np.int64)
        run_chunks(kernels.setup_triangles, len(draw), X, Y, no_codes, draw, width, height, BAND_HEIGHT, kind,
                   first_band, last_band, grain=GRAIN)
    band_start, band_triangles = kernels.bin_bands(first_band, last_band, n_bands)
    screen = ScreenTriangles(
        window_x=X, window_y=Y, depth=z, inv_w=inv_w, triangles=draw, source_face_array=source,
        clip_slot_array=clip_slot, clip_barycentric=np.ascontiguousarray(sub_barycentric),
        face_offsets=geometry.face_offsets, point_offsets=geometry.point_offsets, faces=triangles,
        subpixel=kernels.SUBPIXEL,
    )
    return screen, band_start, band_triangles



def rasterize_with_weights(scene: Scene, *, perspective_correct: bool = True, screen_linear: bool = False,
                           weights: bool = True) -> tuple[Fragments, np.ndarray | None]:
    """:func:`rasterize`, and optionally the screen-linear weights of the same fragments (no second pass).

    ``weights=False`` leaves the barycentrics to be resolved on first use of
    ``fragments.barycentric`` (flat shading reads none). Returns ``(fragments, linear)``,
    ``linear`` (H, W, 3) or None.
    """
    check_scene(scene)  # refuse a frame above the memory budget before allocating it (shadekit.limits)
    width, height = scene.size
    screen, band_start, band_triangles = _screen_triangles(scene)
    depth = np.empty(height * width)
    primitive = np.empty(height * width, np.int64)
    run_chunks(kernels.raster_bands, len(band_start) - 1, kernels.NEAREST, screen.window_x, screen.window_y,
               screen.depth, screen.triangles, band_start, band_triangles, width, height, BAND_HEIGHT,
               kernels.FILL_RULE, depth, primitive, _UNUSED, _UNUSED)
    barycentric, linear, front, surface_id, face_id = _resolve(screen, primitive, _NONE, scene.size,
                                                               perspective_correct, screen_linear, weights)
    image = (height, width)
    fragments = Fragments(surface_id=surface_id.reshape(image), face_id=face_id.reshape(image),
                          resolved_barycentric=barycentric.reshape(height, width, 3) if weights else None,
                          depth=depth.reshape(image),
                          coverage=primitive.reshape(image) >= 0, front_facing=front.reshape(image),
                          primitive_id=primitive.reshape(image), perspective_correct=perspective_correct,
                          screen=screen)
    return fragments, (linear.reshape(height, width, 3) if screen_linear else None)


def screen_triangles(scene: Scene) -> ScreenTriangles:
    """The scene's triangles projected, clipped and snapped to the whole frame's window (no frame buffer).

    What :func:`rasterize_window` draws each tile from: its size is the scene's
    (points and triangles), not the frame's.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> screen = screen_triangles(default_scene((40, 30)))
    >>> screen.window_x.dtype, screen.subpixel
    (dtype('int64'), 256)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    return _screen_triangles(scene)[0]


def rasterize_window(scene: Scene, screen: ScreenTriangles, window, *, perspective_correct: bool = True,
                     screen_linear: bool = False, weights: bool = True) -> tuple[Fragments, np.ndarray | None]:
    """One tile of the frame: exactly the fragments the whole frame has in ``window``, in a buffer of its size.

    The whole frame's snapped window coordinates (``screen``, from :func:`screen_triangles`)
    are shifted by the tile's integer pixel offset: every edge function of the raster
    loop and the resolve is an exact int64 difference of those coordinates, so each
    pixel's coverage, depth, face and barycentrics are bit-identical to an untiled
    :func:`rasterize_with_weights`, ties between triangles included (the draw order is
    the same).

    Parameters
    ----------
    scene : Scene
    screen : ScreenTriangles
        ``screen_triangles(scene)``.
    window : (col0, row0, width, height)
        The tile's first column and row (row 0 at the top of the frame) and its size,
        inside the frame.
    perspective_correct, screen_linear, weights : bool, keyword-only
        As :func:`rasterize_with_weights`.

    Returns
    -------
    (Fragments, linear)
        The tile's fragments (its own (height, width) arrays) and screen-linear weights or None.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> tile, _ = rasterize_window(scene, screen_triangles(scene), (8, 4, 16, 10))
    >>> whole = rasterize(scene)
    >>> bool((tile.face_id == whole.face_id[4:14, 8:24]).all() and (tile.depth == whole.depth[4:14, 8:24]).all())
    True
    """
    width, height = scene.size
    try:
        col0, row0, tile_width, tile_height = (int(v) for v in window)
    except (TypeError, ValueError):
        raise ValueError(f"window must be (col0, row0, width, height), got {window!r}") from None
    if not (0 <= col0 and 0 <= row0 and tile_width > 0 and tile_height > 0 and col0 + tile_width <= width
            and row0 + tile_height <= height):
        raise ValueError(f"window must lie inside the {width} x {height} frame, got {window!r}")
    check_scene(dataclasses.replace(scene, size=(tile_width, tile_height)), what="tile")
    bottom = height - row0 - tile_height  # the tile's lowest row in the window frame (y up)
    # New writable arrays, as the whole frame's raster pass gets (one compiled specialization).
    X = screen.window_x - kernels.SUBPIXEL * col0
    Y = screen.window_y - kernels.SUBPIXEL * bottom
    m = len(screen.triangles)
    kind, first_band, last_band = np.empty(m, np.int8), np.empty(m, np.int64), np.empty(m, np.int64)
    run_chunks(kernels.setup_triangles, m, X, Y, np.zeros(len(X), np.int64), screen.triangles, tile_width,
               tile_height, BAND_HEIGHT, kind, first_band, last_band, grain=GRAIN)
    band_start, band_triangles = kernels.bin_bands(first_band, last_band,
                                                   (tile_height + BAND_HEIGHT - 1) // BAND_HEIGHT)
    depth = np.empty(tile_height * tile_width)
    primitive = np.empty(tile_height * tile_width, np.int64)
    run_chunks(kernels.raster_bands, len(band_start) - 1, kernels.NEAREST, X, Y, screen.depth, screen.triangles,
               band_start, band_triangles, tile_width, tile_height, BAND_HEIGHT, kernels.FILL_RULE, depth, primitive,
               _UNUSED, _UNUSED)
    tile_screen = dataclasses.replace(screen, window_x=X, window_y=Y)  # frozen from here on
    barycentric, linear, front, surface_id, face_id = _resolve(tile_screen, primitive, _NONE,
                                                               (tile_width, tile_height), perspective_correct,
                                                               screen_linear, weights)
    image = (tile_height, tile_width)
    fragments = Fragments(surface_id=surface_id.reshape(image), face_id=face_id.reshape(image),
                          resolved_barycentric=barycentric.reshape(*image, 3) if weights else None,
                          depth=depth.reshape(image), coverage=primitive.reshape(image) >= 0,
                          front_facing=front.reshape(image), primitive_id=primitive.reshape(image),
                          perspective_correct=perspective_correct, screen=tile_screen)
    return fragments, (linear.reshape(*image, 3) if screen_linear else None)


def screen_linear_weights(fragments: Fragments) -> np.ndarray:
    """The screen-linear barycentrics of ``fragments``' pixels (the course's scanline weights), no re-rasterizing.

    Parameters
    ----------
    fragments : Fragments

    Returns
    -------
    numpy.ndarray, shape (H, W, 3)
        0 where uncovered.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> linear = screen_linear_weights(rasterize(scene))
    >>> bool((linear == rasterize(scene, perspective_correct=False).barycentric).all())
    True
    """
    if not isinstance(fragments, Fragments):
        raise TypeError(f"fragments must be Fragments (from rasterize), got {type(fragments).__name__}")
    if not fragments.perspective_correct:
        return fragments.barycentric
    height, width = fragments.face_id.shape
    barycentric = resolve_barycentric(fragments.screen, fragments.primitive_id, fragments.size,
                                      perspective_correct=False)
    return barycentric.reshape(height, width, 3)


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
    return rasterize_with_weights(scene, perspective_correct=perspective_correct)[0]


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
    check_scene(scene, layers=True)  # the memory budget (shadekit.limits)
    width, height = scene.size
    screen, band_start, band_triangles = _screen_triangles(scene)
    args = (screen.window_x, screen.window_y, screen.depth, screen.triangles, band_start, band_triangles,
            width, height, BAND_HEIGHT, kernels.FILL_RULE)
    count = np.zeros(height * width, np.int64)
    n_bands = len(band_start) - 1
    run_chunks(kernels.raster_bands, n_bands, kernels.COUNT, *args, np.zeros(0), _UNUSED, count, _UNUSED)
    offsets = np.zeros(height * width + 1, np.int64)
    np.cumsum(count, out=offsets[1:])
    depth = np.full(offsets[-1], np.inf)
    primitive = np.full(offsets[-1], -1, np.int64)
    fill = offsets[:-1].copy()  # the next free slot of each pixel's list
    run_chunks(kernels.raster_bands, n_bands, kernels.WRITE, *args, depth, primitive, fill, offsets)
    pixel = np.repeat(np.arange(height * width, dtype=np.int64), count)
    barycentric, _, front, surface_id, face_id = _resolve(screen, primitive, pixel, (width, height),
                                                          perspective_correct, False)
    return LayeredFragments(offsets=offsets, pixel=pixel, fragment_surface_id=surface_id, fragment_face_id=face_id,
                            fragment_barycentric=barycentric, fragment_depth=depth, fragment_front_facing=front,
                            fragment_primitive_id=primitive, count=count.reshape(height, width),
                            perspective_correct=perspective_correct, screen=screen)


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
    return _resolve(layers.screen, layers.fragment_primitive_id, layers.pixel, layers.size, perspective_correct,
                    False)[0]
