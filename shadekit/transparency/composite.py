"""Ordered compositing of every fragment of a pixel: the course's linear and Kay transparency.

A pixel whose visible surface is transparent gets ``I = (1 - kt1) I1 + kt1 I2``: its
own colour ``I1`` (the full local model: ambient + diffuse + specular) weighted by
``1 - kt1`` and what lies behind it, ``I2``, weighted by ``kt1``; ``I2`` is the same
rule applied to the next fragment, down to an opaque fragment (kt = 0, where the
recursion stops) or the background. Evaluated back to front this is a loop from the
background over the pixel's fragments, farthest first, each one blended over the
running colour: exactly OpenGL's ``a C_src + (1 - a) C_dst`` with ``a = 1 - kt``,
what VTK's depth peeling converges to (ARCHITECTURE.md, "Translucency (measured)").

Every fragment counts, front and back faces (back faces lit with the flipped
normal, VTK's two-sided rule), so a closed transparent sphere shows its far side
through its near side. Fragments come from :func:`shadekit.raster.rasterize_layers`
as per-pixel lists stored flat; only the fragments that exist are shaded
(:func:`shadekit.shading.fragment.shade_fragment_list`: per-face and per-vertex terms
once per surface, Phong's per fragment) and each pixel's list is composited by a
numba kernel, so the cost grows with the number of fragments, not with the deepest
pixel's count times the frame.

Two orders:

- ``"depth"``: each pixel's own fragments sorted by their depth. Correct for any
  geometry, interpenetrating surfaces included.
- ``"painter"``: the course's painter's algorithm: whole triangles sorted by the depth
  of their centres (``(centroid - eye) · view direction``, what
  ``vtkDepthSortPolyData`` computes), then drawn farthest first, each over the frame
  buffer. Right while triangles do not overlap in depth; wrong where they
  interpenetrate or where a large triangle's centre lies behind a small one it is in
  front of (the pixels where the two orders differ show it).

Colours are composited unclamped (a highlight above 1 stays above 1); VTK clamps each
fragment to [0, 1] before blending, so keep comparison scenes unsaturated.
"""

from __future__ import annotations

import numpy as np

from shadekit._jit import kernel
from shadekit._threads import run_chunks
from shadekit._validate import as_choice
from shadekit.raster import LayeredFragments, list_barycentric, rasterize, rasterize_layers
from shadekit.scene import Scene
from shadekit.shading.fragment import MODELS, Frame, _surface_groups, shade_fragment_list, surface_models
from shadekit.transparency.kay import material_transmission, view_normal_z

__all__ = ["ORDERS", "composite_frame", "composite_layers", "fragment_transmission", "painter_keys", "render_transparent"]

#: Compositing orders :func:`render_transparent` knows.
ORDERS = ("depth", "painter")


def composite_layers(colors, transmission, count, background) -> tuple[np.ndarray, np.ndarray]:
    """Composite per-pixel fragment lists back to front with ``I = (1 - kt) I1 + kt I2``.

    Parameters
    ----------
    colors : array_like, shape (L, H, W, C)
        Each fragment's own colour (linear, any number C of channels), layer 0 the
        front of the pixel's list, layer ``count - 1`` its back.
    transmission : array_like, shape (L, H, W)
        kt of each fragment, in [0, 1] (0 opaque, 1 invisible).
    count : array_like of int, shape (H, W)
        Fragments per pixel; layers at and beyond it are ignored.
    background : array_like, shape (C,) or (H, W, C)
        What lies behind everything (``I2`` of the farthest fragment).

    Returns
    -------
    rgb : numpy.ndarray, shape (H, W, C)
        The composited colour.
    transmittance : numpy.ndarray, shape (H, W)
        Product of the fragments' kt: the weight the background got.

    Examples
    --------
    Two layers, a red one with kt = 0.5 over a green one with kt = 0.25, on blue:

    >>> colors = np.array([[[[1.0, 0, 0]]], [[[0, 1.0, 0]]]])  # (2, 1, 1, 3)
    >>> rgb, share = composite_layers(colors, [[[0.5]], [[0.25]]], [[2]], (0, 0, 1.0))
    >>> rgb[0, 0].tolist(), share.tolist()
    ([0.5, 0.375, 0.125], [[0.125]])
    """
    colors = np.asarray(colors, dtype=np.float64)
    if colors.ndim != 4:
        raise ValueError(f"colors must have shape (L, H, W, C), got {colors.shape}")
    n_layers, height, width, channels = colors.shape
    transmission = np.asarray(transmission, dtype=np.float64)
    if transmission.shape != colors.shape[:3]:
        raise ValueError(f"transmission must have shape {colors.shape[:3]} (L, H, W), got {transmission.shape}")
    if np.any((transmission < 0) | (transmission > 1)):
        raise ValueError("transmission must be in [0, 1] (0 opaque, 1 fully transparent)")
    count = np.asarray(count)
    if count.shape != (height, width) or not np.issubdtype(count.dtype, np.integer):
        raise ValueError(f"count must be an integer array of shape {(height, width)}, got {count.dtype} {count.shape}")
    if np.any((count < 0) | (count > n_layers)):
        raise ValueError(f"count must be in [0, {n_layers}] (the number of layers)")
    background = np.asarray(background, dtype=np.float64)
    if background.shape not in ((channels,), (height, width, channels)):
        raise ValueError(f"background must have shape ({channels},) or {(height, width, channels)}, "
                         f"got {background.shape}")
    rgb = np.broadcast_to(background, (height, width, channels)).copy()
    transmittance = np.ones((height, width))
    for layer in range(n_layers - 1, -1, -1):  # the recursion unrolled: farthest fragment first
        present = layer < count
        kt = transmission[layer][present]
        rgb[present] = (1.0 - kt)[:, None] * colors[layer][present] + kt[:, None] * rgb[present]
        transmittance[present] *= kt
    return rgb, transmittance


def _composite_lists(colors, transmission, offsets):
    """:func:`composite_layers` over flat per-pixel lists, on a zero background.

    colors : (n, C) float64; transmission : (n,) float64; offsets : (P + 1,) int64,
    pixel p's list (front first) is ``offsets[p]:offsets[p + 1]``.
    Returns the composited (P, C) colour and the (P,) product of the kt.
    """
    n_pixels = offsets.shape[0] - 1
    rgb = np.zeros((n_pixels, colors.shape[1]))
    transmittance = np.ones(n_pixels)
    run_chunks(_composite_chunk, n_pixels, np.ascontiguousarray(colors, np.float64),
               np.ascontiguousarray(transmission, np.float64), offsets, rgb, transmittance, grain=20_000)
    return rgb, transmittance


@kernel()
def _composite_chunk(start, stop, colors, transmission, offsets, rgb, transmittance):
    """:func:`_composite_lists` for pixels ``start:stop``."""
    channels = colors.shape[1]
    for p in range(start, stop):
        for f in range(offsets[p + 1] - 1, offsets[p] - 1, -1):  # farthest fragment first
            kt = transmission[f]
            for c in range(channels):
                rgb[p, c] = (1.0 - kt) * colors[f, c] + kt * rgb[p, c]
            transmittance[p] *= kt


def _list_transmission(scene: Scene, surface_id, face_id, model, weights) -> np.ndarray:
    """(n,) kt of fragments given one per row (see :func:`fragment_transmission`); ``model`` one or one per surface."""
    models = surface_models(scene, model)
    transmission = np.zeros(len(surface_id))
    view = scene.camera.view_matrix()
    for index, selected in _surface_groups(surface_id, len(scene.surfaces)):
        surface = scene.surfaces[index]
        material = surface.material
        if not material.kay:
            transmission[selected] = material.kt
            continue
        faces = face_id[selected]
        prepared = surface.prepared
        if models[index] == "flat":
            normals = prepared.face_normals[faces]
        else:
            corners = prepared.triangles[faces]
            normals = np.einsum("pk,pkd->pd", weights[selected], prepared.vertex_normals[corners])
            length = np.linalg.norm(normals, axis=1, keepdims=True)
            normals = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
        transmission[selected] = material_transmission(material, view_normal_z(normals, view))
    return transmission


def _list_painter_keys(scene: Scene, layers: LayeredFragments) -> np.ndarray:
    """(n,) painter's key of every listed fragment (see :func:`painter_keys`)."""
    screen = layers.screen
    points = np.concatenate([s.prepared.points for s in scene.surfaces])
    centroids = points[screen.faces].mean(axis=1)
    eye = np.asarray(scene.camera.position)
    direction = np.subtract(scene.camera.focal_point, eye)
    face_key = (centroids - eye) @ direction
    return face_key[screen.source_face[layers.fragment_primitive_id]]


def fragment_transmission(scene: Scene, layers: LayeredFragments, model: str = "phong", *,
                          barycentric=None) -> np.ndarray:
    """kt of every fragment: its material's constant, or Kay's from the fragment's normal.

    Kay's ``Nz`` is the view-space z of the normal the model shades with: the face
    normal for ``"flat"``, the interpolated vertex normal (renormalised) otherwise,
    the normal VTK's fragment shader has. A fragment whose interpolated normal
    vanishes gets ``Nz = 0`` (kt_min).

    Parameters
    ----------
    scene : Scene
    layers : LayeredFragments
        From ``rasterize_layers(scene)``.
    model : {"flat", "gouraud", "phong"}
    barycentric : array_like, shape (L, H, W, 3), optional, keyword-only
        Weights to interpolate normals with instead of ``layers.barycentric``.

    Returns
    -------
    numpy.ndarray, shape (L, H, W)
        kt in [0, 1]; 0 in padding layers.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.raster import rasterize_layers
    >>> from shadekit.scene import Camera, Material, Scene, Surface
    >>> glass = Material(kt_min=0.1, kt_max=0.9)
    >>> scene = Scene([Surface(pv.Sphere(theta_resolution=32, phi_resolution=32), glass)], [],
    ...               Camera((0, 0, 4)), size=(48, 48))
    >>> kt = fragment_transmission(scene, rasterize_layers(scene))
    >>> bool(kt[0, 24, 24] > 0.85 and kt[0][kt[0] > 0].min() < 0.5)  # clear centre, dense rim
    True
    """
    as_choice(model, "model", MODELS)
    weights = layers.fragment_barycentric if barycentric is None else layers.from_layers(
        np.asarray(barycentric, dtype=np.float64))
    return layers.to_layers(_list_transmission(scene, layers.fragment_surface_id, layers.fragment_face_id, model,
                                               weights), 0.0)


def painter_keys(scene: Scene, layers: LayeredFragments) -> np.ndarray:
    """Each fragment's painter's sort key: the depth of its whole triangle's centre.

    ``(centroid - eye) · (focal_point - eye)``, vtkDepthSortPolyData's key (its
    "parametric centre" mode; the centroid of the source face, also for triangles
    clipping split). Larger is farther; a parallel camera sorts the same way.

    Parameters
    ----------
    scene : Scene
        Its camera and surfaces.
    layers : LayeredFragments
        Every fragment of every pixel (:func:`shadekit.raster.rasterize_layers`).

    Returns
    -------
    numpy.ndarray, shape (L, H, W)
        +inf in padding layers.

    Examples
    --------
    >>> from shadekit.raster import rasterize_layers
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> keys = painter_keys(scene, rasterize_layers(scene))
    >>> bool(np.isfinite(keys[0]).any())
    True
    """
    return layers.to_layers(_list_painter_keys(scene, layers), np.inf)


def render_transparent(scene: Scene, model: str = "phong", *, order: str = "depth",
                       perspective_correct: bool = True) -> Frame:
    """Shade every fragment of every pixel and composite them back to front.

    What :func:`shadekit.pipeline.render` does when the plan runs transparency;
    callable directly for any scene (an opaque scene gives the z-buffer's picture, at
    the cost of the fragment-list pass).

    Parameters
    ----------
    scene : Scene
    model : {"flat", "gouraud", "phong"}
        The local model of each fragment (see :func:`~shadekit.pipeline.render`).
    order : {"depth", "painter"}, keyword-only
        Per-pixel depth order (correct), or the painter's order of triangle centres
        (the course's variant; see the module docstring).
    perspective_correct : bool, keyword-only
        As in :func:`~shadekit.pipeline.render`.

    Returns
    -------
    Frame
        ``rgb`` (H, W, 3) the composited colour; ``ambient``, ``diffuse``,
        ``specular`` composited with the same weights (the background contributes to
        ``rgb`` only); ``kt`` of the visible fragment (the front of the list in
        depth order, the last one painted in the painter's), ``transmittance``,
        ``layer_count`` and ``layers``. ``fragments`` is the nearest layer.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
    >>> glass = Surface(pv.Sphere(), Material(color=(0.2, 0.4, 0.9), kt=0.6))
    >>> scene = Scene([glass], [DirectionalLight((0, 0, 1))], Camera((0, 0, 3)),
    ...               size=(32, 32), background=(1, 1, 1))
    >>> frame = render_transparent(scene)
    >>> int(frame.layer_count.max()), float(frame.kt[16, 16]), round(float(frame.transmittance[16, 16]), 2)
    (2, 0.6, 0.36)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(model, str):
        raise TypeError(f"model must be a str, one of {MODELS}, got {model!r}")
    as_choice(model, "model", MODELS)
    if not isinstance(order, str):
        raise TypeError(f"order must be a str, one of {ORDERS}, got {order!r}")
    as_choice(order, "order", ORDERS)
    if not isinstance(perspective_correct, bool):
        raise TypeError(f"perspective_correct must be a bool, got {perspective_correct!r}")
    layers = rasterize_layers(scene, perspective_correct=True)
    weights = list_barycentric(layers, perspective_correct=perspective_correct)
    return composite_frame(scene, layers, weights, model, order=order)


def composite_frame(scene: Scene, layers: LayeredFragments, weights, model, *, order: str = "depth", visibility=None,
                    keep=None, behind=None, plan=None) -> Frame:
    """The shade and composite passes on every listed fragment: each shaded, then each pixel's list blended.

    Parameters
    ----------
    scene : Scene
    layers : LayeredFragments
        ``rasterize_layers(scene)`` (depth order, front first).
    weights : array_like, shape (n, 3)
        Per fragment, the weights to interpolate colours / normals with
        (``list_barycentric(layers, perspective_correct=...)``).
    model : {"flat", "gouraud", "phong"} or sequence of them
        One model, or one per surface (``plan.models``).
    order : {"depth", "painter"}, keyword-only
    visibility : array_like, shape (n_lights, n), optional, keyword-only
        The share of each light reaching each fragment (the visibility pass).
    keep : array_like of bool, shape (n,), optional, keyword-only
        Fragments composited (the refraction pass drops those behind a refracting one).
    behind : array_like, shape (H, W, 3), optional, keyword-only
        What lies behind each pixel's last kept fragment (the background by default;
        the traced light behind a refracting surface).
    plan : Plan, optional, keyword-only

    Returns
    -------
    Frame
        As :func:`render_transparent`.

    Examples
    --------
    >>> from shadekit.raster import rasterize_layers
    >>> from shadekit.transparency.scenes import layered_planes
    >>> scene = layered_planes(3)
    >>> layers = rasterize_layers(scene)
    >>> frame = composite_frame(scene, layers, layers.fragment_barycentric, "phong")
    >>> int(frame.layer_count.max())
    3
    """
    width, height = scene.size
    weights = np.asarray(weights, dtype=np.float64)
    offsets, pixel = layers.offsets, layers.pixel
    surface_id, face_id = layers.fragment_surface_id, layers.fragment_face_id
    barycentric, front_facing = layers.fragment_barycentric, layers.fragment_front_facing
    if keep is not None:  # only the kept fragments are shaded
        keep = np.asarray(keep, dtype=bool)
        surface_id, face_id, barycentric, front_facing, weights, pixel = (
            a[keep] for a in (surface_id, face_id, barycentric, front_facing, weights, pixel))
        visibility = None if visibility is None else np.asarray(visibility)[:, keep]
        offsets = np.concatenate([[0], np.cumsum(np.bincount(pixel, minlength=width * height))]).astype(np.int64)
    terms = shade_fragment_list(scene, model, surface_id, face_id, barycentric, front_facing,
                                screen_barycentric=weights, visibility=visibility, plan=plan)
    transmission = _list_transmission(scene, surface_id, face_id, model, weights)
    if order == "painter" and layers.n_layers > 1:
        # Nearest-painted first: sort each pixel's fragments by their triangle's key
        # (ascending = nearest centre first, ties in depth order).
        keys = _list_painter_keys(scene, layers)
        rank = np.lexsort((keys if keep is None else keys[keep], pixel))
        transmission, terms = transmission[rank], tuple(term[rank] for term in terms)
    composited = [_composite_lists(term, transmission, offsets) for term in terms]
    ambient, diffuse, specular = (rgb.reshape(height, width, 3) for rgb, _ in composited)
    transmittance = composited[0][1].reshape(height, width)
    background = np.asarray(scene.background) if behind is None else np.asarray(behind, dtype=np.float64)
    rgb = ambient + diffuse + specular + transmittance[..., None] * background
    covered = np.flatnonzero(np.diff(offsets) > 0)
    front_kt = np.ones(height * width)
    front_kt[covered] = transmission[offsets[covered]]
    models = surface_models(scene, model)
    return Frame(model=model if isinstance(model, str) else "auto", rgb=rgb, ambient=ambient, diffuse=diffuse,
                 specular=specular, fragments=layers.layer(0) if layers.n_layers else rasterize(scene),
                 kt=front_kt.reshape(height, width), transmittance=transmittance,
                 layer_count=np.diff(offsets).reshape(height, width), layers=layers, order=order, surface_models=models)
