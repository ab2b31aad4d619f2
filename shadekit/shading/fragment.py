"""Flat, Gouraud and Phong shading at every pixel: rasterize once, then shade with array code.

The three models read the same :class:`~shadekit.raster.Fragments` and differ only in
where the local model is evaluated (PyTorch3D's layout):

- ``"flat"``: once per face, at its centroid with its face normal (exactly the
  values of ``shade(scene, "flat")``), copied to the face's pixels;
- ``"gouraud"``: once per vertex with the vertex normal (exactly
  ``shade(scene, "gouraud")``), colours interpolated with the fragment's
  barycentrics. This is the course's Gouraud, which VTK cannot draw (VTK's
  "Gouraud" lights every fragment, like its Phong);
- ``"phong"``: normals interpolated with the perspective-correct barycentrics,
  renormalised, and the full model evaluated at every fragment with L and V from the
  fragment's world position (reconstructed from the same barycentrics). This is
  what VTK draws for both its "Gouraud" and "Phong".

Back faces (clockwise on screen, OpenGL's ``!gl_FrontFacing``) are lit with the
normal flipped, VTK's two-sided rule: without it the inside of an open mesh and the
underside of a plane would be black, and VTK's pixels could not be matched. Flat
shading gets this from ``shade()`` itself (a face seen from behind at its centroid
is lit with its normal flipped: for a planar face the same decision). Gouraud
evaluates the vertices a second time with negated normals, for the surfaces that
show back faces, and back-facing triangles interpolate those colours.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyvista as pv

from shadekit import fields
from shadekit._threads import run_chunks
from shadekit._validate import as_choice, read_only_view
from shadekit.raster import Fragments, LayeredFragments
from shadekit.raster.geometry import scene_geometry
from shadekit.raster.scanline import scanline_interpolate
from shadekit.scene import Scene
from shadekit.shading import kernels
from shadekit.terms import scene_terms

__all__ = ["Frame", "fragment_positions", "list_positions", "scanline_gouraud", "shade_arrays", "shade_fragments",
           "shade_fragment_list", "shade_mixed", "surface_models", "MODELS"]

#: Cell-data names of a transparent frame's extra fields (kt of the visible fragment,
#: the background's share, fragments per pixel). To move to :mod:`shadekit.fields`.
KT_FIELD, TRANSMITTANCE_FIELD, LAYER_COUNT_FIELD = fields.KT, fields.TRANSMITTANCE, fields.LAYER_COUNT

#: Shading models :func:`render` knows.
MODELS = ("flat", "gouraud", "phong")


@dataclass(frozen=True, eq=False)
class Frame:
    """A rendered picture and what produced it.

    Attributes
    ----------
    model : {"flat", "gouraud", "phong", "auto"}
        ``"auto"``: each surface shaded with the model the accuracy budget chose
        (``surface_models``).
    rgb : (H, W, 3) float64
        Linear RGB, unclamped (a highlight may exceed 1); the scene's background
        where uncovered. Row 0 at the top.
    ambient, diffuse, specular : (H, W, 3) float64
        The terms of the local model (``rgb = ambient + diffuse + specular`` where
        covered), 0 where uncovered.
    fragments : Fragments
        The z-buffer the picture was shaded from (for a transparent scene: the
        nearest layer of ``layers``).
    kt : (H, W) float64 or None
        Transparent scenes only: the transmission of the visible (front) fragment,
        1 where no surface covers the pixel. None for opaque scenes.
    transmittance : (H, W) float64 or None
        Transparent scenes only: the product of every fragment's kt, the share of the
        background that shows through (``rgb = composited terms + transmittance * background``).
    layer_count : (H, W) int64 or None
        Transparent scenes only: fragments composited at each pixel.
    layers : LayeredFragments or None
        Transparent scenes only: every fragment of every pixel, front to back.
    order : {"depth", "painter"} or None
        Transparent scenes only: per-pixel depth order, or the painter's triangle order.
    shadow_mask : (H, W) bool or None
        Scenes whose plan runs shadows only: the visible point gets less than all of
        at least one light (blocked, or dimmed by a transparent surface in the way).
    shadow_count : (n_lights, H, W) int64 or None
        The counting algorithm's count per light (``Scene.shadows`` picks z-pass,
        z-fail or ray casting) plus the transparent surfaces crossed; 0 where uncovered.
    light_visibility : (n_lights, H, W) float64 or None
        The share of each light the visible fragment receives (the visibility pass:
        0 blocked, the product of kt through transparent surfaces, 1 lit).
    surface_models : tuple of str or None
        The model each surface was shaded with (``render(scene, "auto")`` records the
        budget's choices; a fixed model repeats it).
    traced : (H, W) bool or None
        Scenes whose plan runs refraction: pixels whose light behind a refracting
        surface was ray-traced (only those pixels were).
    """

    model: str
    rgb: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    fragments: Fragments
    kt: np.ndarray | None = None
    transmittance: np.ndarray | None = None
    layer_count: np.ndarray | None = None
    layers: LayeredFragments | None = None
    order: str | None = None
    shadow_mask: np.ndarray | None = None
    shadow_count: np.ndarray | None = None
    light_visibility: np.ndarray | None = None
    surface_models: tuple[str, ...] | None = None
    traced: np.ndarray | None = None

    @property
    def transparent(self) -> bool:
        """True when the picture was composited from every fragment (the scene transmits light)."""
        return self.layers is not None

    @property
    def coverage(self) -> np.ndarray:
        """(H, W) bool, pixels some surface covers."""
        return self.fragments.coverage

    @property
    def depth(self) -> np.ndarray:
        """(H, W) float64, NDC z of the visible fragment, +inf where uncovered."""
        return self.fragments.depth

    @property
    def face_id(self) -> np.ndarray:
        """(H, W) int64, the visible face of its surface, -1 where uncovered."""
        return self.fragments.face_id

    @property
    def surface_id(self) -> np.ndarray:
        """(H, W) int64, index into ``scene.surfaces``, -1 where uncovered."""
        return self.fragments.surface_id

    def to_uint8(self) -> np.ndarray:
        """(H, W, 3) uint8: ``rgb * 255`` rounded to nearest and saturated, as OpenGL writes it.

        Examples
        --------
        >>> from shadekit import render
        >>> from shadekit.scenes import default_scene
        >>> render(default_scene((40, 30)), "flat").to_uint8().dtype
        dtype('uint8')
        """
        return np.clip(np.rint(self.rgb * 255.0), 0, 255).astype(np.uint8)

    def to_image(self) -> pv.ImageData:
        """The frame as a ``pv.ImageData`` that shows the pixels exactly.

        One cell per pixel (``dimensions = (W + 1, H + 1, 1)``, spacing 1, origin 0,
        so pixel centres are at half-integers and image row 0 is the top row, y = H - 1/2).
        Cell data: the model's colour (``flat_rgb``, ``gouraud_rgb`` or ``phong_rgb``,
        float64, active scalars), ``ambient``, ``diffuse``, ``specular``, and
        ``coverage``, ``depth``, ``face_id``, ``surface_id`` (of the visible fragment);
        for a transparent scene also ``kt``, ``transmittance`` and ``layer_count``. Show it with
        ``rgb=True, lighting=False`` and a parallel camera with ``parallel_scale = H / 2``
        (ARCHITECTURE.md); the float colours display clipped to [0, 1].

        Examples
        --------
        >>> from shadekit import render
        >>> from shadekit.scenes import default_scene
        >>> image = render(default_scene((40, 30)), "phong").to_image()
        >>> image.dimensions, image.cell_data["phong_rgb"].shape
        ((41, 31, 1), (1200, 3))
        """
        height, width = self.rgb.shape[:2]
        image = pv.ImageData(dimensions=(width + 1, height + 1, 1))

        def cells(array):
            array = np.flipud(array)
            return array.reshape(height * width, *array.shape[2:])

        colour_field = fields.MODEL_FIELDS.get(self.model, fields.AUTO_RGB)
        image.cell_data[colour_field] = cells(self.rgb)
        image.cell_data[fields.AMBIENT] = cells(self.ambient)
        image.cell_data[fields.DIFFUSE] = cells(self.diffuse)
        image.cell_data[fields.SPECULAR] = cells(self.specular)
        image.cell_data["coverage"] = cells(self.coverage.astype(np.uint8))
        image.cell_data["depth"] = cells(self.depth)
        image.cell_data["face_id"] = cells(self.face_id)
        image.cell_data["surface_id"] = cells(self.surface_id)
        if self.shadow_mask is not None:
            image.cell_data[fields.SHADOW_MASK] = cells(self.shadow_mask.astype(np.uint8))
            image.cell_data[fields.SHADOW_COUNT] = cells(np.moveaxis(self.shadow_count, 0, -1))
        if self.transparent:
            image.cell_data[KT_FIELD] = cells(self.kt)
            image.cell_data[TRANSMITTANCE_FIELD] = cells(self.transmittance)
            image.cell_data[LAYER_COUNT_FIELD] = cells(self.layer_count)
        if self.light_visibility is not None:
            image.cell_data[fields.LIGHT_VISIBILITY] = cells(np.moveaxis(self.light_visibility, 0, -1))
        if self.traced is not None:
            image.cell_data[fields.TRACED] = cells(self.traced.astype(np.uint8))
        image.cell_data.active_scalars_name = colour_field
        return image


def _surface_groups(surface_id: np.ndarray, n_surfaces: int):
    """``(index, rows)`` for each surface with fragments: the rows of ``surface_id`` equal to it, ascending."""
    if n_surfaces <= 8:  # a few comparison passes beat a sort
        for index in range(n_surfaces):
            rows = np.flatnonzero(surface_id == index)
            if rows.size:
                yield index, rows
        return
    # A stable sort groups them in one pass (radix sort for keys of 16 bits or fewer).
    key = surface_id.astype(np.int16 if n_surfaces <= np.iinfo(np.int16).max else np.int64)
    order = np.argsort(key, kind="stable")
    bounds = np.searchsorted(key[order], np.arange(n_surfaces + 1))
    for index in range(n_surfaces):
        if bounds[index + 1] > bounds[index]:
            yield index, order[bounds[index]:bounds[index + 1]]


def _viewer(camera) -> tuple[np.ndarray, bool]:
    """As view_vectors (and shade()): V = normalize(eye - P), or constant for a parallel camera."""
    if camera.parallel:
        return read_only_view(-np.asarray(camera.direction, float), np.float64), False
    return read_only_view(camera.position, np.float64), True


_NO_WEIGHTS = read_only_view(np.zeros((0, 0)), np.float64)
#: Fragments or samples below which a kernel runs in one call rather than in parallel chunks.
GRAIN = 20_000
_NO_BARYCENTRIC = read_only_view(np.zeros((0, 3)), np.float64)


def shade_arrays(scene: Scene, model: str, surface_id, face_id, front_facing, barycentric, weights=None,
                 visibility=None, *, plan=None) -> tuple[np.ndarray, ...]:
    """The shade pass on flat arrays of fragments: one compiled pass, whatever the model.

    Flat lights the faces these fragments show, Gouraud the vertices of those faces
    (a second time with negated normals only for the vertices of faces that show
    their back), Phong each fragment (:mod:`shadekit.shading.kernels`).

    Parameters
    ----------
    scene : Scene
    model : {"flat", "gouraud", "phong"}
    surface_id, face_id : array_like of int, shape (n,)
        Each fragment's surface and face in it; -1 where there is none (background).
    front_facing : array_like of bool, shape (n,)
    barycentric : array_like, shape (n, 3)
        Perspective-correct weights (world positions are where the fragment is); flat
        reads none, and takes shape (0, 3) as well.
    weights : array_like, shape (n, 3), optional
        Weights to interpolate colours / normals with instead of ``barycentric``.
    visibility : array_like, shape (n_lights, n), optional
        The share of each light that reaches each fragment (0 shadowed, 1 lit); all 1 if None.
    plan : Plan, optional, keyword-only
        ``shadekit.plan(scene)``: the terms each surface runs.

    Returns
    -------
    rgb, ambient, diffuse, specular : numpy.ndarray, shape (n, 3)
        ``rgb`` is the scene's background where there is no fragment.

    Examples
    --------
    >>> from shadekit.raster import rasterize
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> f = rasterize(scene)
    >>> rgb, *_ = shade_arrays(scene, "flat", f.surface_id.ravel(), f.face_id.ravel(), f.front_facing.ravel(),
    ...                        f.barycentric.reshape(-1, 3))
    >>> rgb.shape
    (1200, 3)
    """
    as_choice(model, "model", MODELS)
    surface_terms = scene_terms(scene) if plan is None else plan.surfaces
    geometry = scene_geometry(scene.surfaces)
    code = kernels.MODEL_CODES[model]
    surface_id, face_id = read_only_view(surface_id, np.int64), read_only_view(face_id, np.int64)
    front_facing = read_only_view(front_facing, np.bool_)
    position_weights = read_only_view(barycentric, np.float64)
    weights = position_weights if weights is None else read_only_view(weights, np.float64)
    n = len(surface_id)
    expected = {(n, 3), (0, 3)} if code == kernels.FLAT else {(n, 3)}
    if face_id.shape != (n,) or front_facing.shape != (n,) or position_weights.shape not in expected \
            or weights.shape not in expected:
        raise ValueError("surface_id, face_id, front_facing must have shape (n,) and the barycentrics (n, 3), got "
                         f"{surface_id.shape}, {face_id.shape}, {front_facing.shape}, {position_weights.shape}, "
                         f"{weights.shape}")
    if n and surface_id.max() >= len(scene.surfaces):
        raise ValueError(f"surface_id must index scene.surfaces (0 .. {len(scene.surfaces) - 1}) or be -1")
    n_lights = len(scene.lights)
    if visibility is None:
        visibility = _NO_WEIGHTS
    else:
        visibility = read_only_view(visibility, np.float64)
        if visibility.shape != (n_lights, n):
            raise ValueError(f"visibility must have shape (n_lights, n) = ({n_lights}, {n}), got {visibility.shape}")
    lights = tuple(read_only_view(a, a.dtype) for a in kernels.pack_lights(scene.lights))
    materials = tuple(read_only_view(a, a.dtype) for a in kernels.pack_materials(
        [surface.material for surface in scene.surfaces], scene.ambient, [p.terms for p in surface_terms]))
    view, from_eye = _viewer(scene.camera)
    triangles = read_only_view(geometry.triangles, np.int64)
    points, vertex_normals = read_only_view(geometry.points, np.float64), read_only_view(geometry.vertex_normals, np.float64)
    face_offsets = read_only_view(geometry.face_offsets, np.int64)
    if code == kernels.PHONG:
        front_weights = back_weights = _NO_WEIGHTS
    else:
        if code == kernels.FLAT:
            samples = (read_only_view(geometry.face_centroids, np.float64), read_only_view(geometry.face_normals, np.float64),
                       face_offsets)
        else:
            samples = (points, vertex_normals, read_only_view(geometry.point_offsets, np.int64))
        n_samples = len(samples[0])
        need_front = np.zeros(n_samples, np.uint8)
        need_back = np.zeros(n_samples if code == kernels.GOURAUD else 0, np.uint8)
        run_chunks(kernels.mark_samples, n, code, surface_id, face_id, front_facing, face_offsets, triangles,
                   need_front, need_back, grain=GRAIN)
        kind, vector, _, coefficients, clamp = lights
        _, _, _, shininess, blinn, flags = materials
        front_weights = np.empty((len(need_front), 2 * n_lights))
        back_weights = np.empty((len(need_back), 2 * n_lights))
        run_chunks(kernels.light_samples, n_samples, read_only_view(need_front, np.uint8), read_only_view(need_back, np.uint8),
                   *samples, code == kernels.FLAT, view, from_eye, kind, vector, coefficients, clamp, shininess, blinn,
                   flags, front_weights, back_weights, grain=GRAIN)
        front_weights, back_weights = read_only_view(front_weights, np.float64), read_only_view(back_weights, np.float64)
    outputs = tuple(np.empty((n, 3)) for _ in range(4))  # rgb, ambient, diffuse, specular
    run_chunks(kernels.shade_samples, n, code, surface_id, face_id, front_facing, position_weights, weights,
               visibility, face_offsets, triangles, points, vertex_normals, front_weights, back_weights, view,
               from_eye, *lights, *materials, read_only_view(scene.background, np.float64), *outputs, grain=GRAIN)
    return outputs


def surface_models(scene: Scene, model) -> tuple[str, ...]:
    """One model per surface: ``model`` repeated, or a per-surface sequence checked.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> surface_models(default_scene((40, 30)), "flat")
    ('flat', 'flat')
    """
    if isinstance(model, str):
        as_choice(model, "model", MODELS)
        return (model,) * len(scene.surfaces)
    models = tuple(model)
    if len(models) != len(scene.surfaces):
        raise ValueError(f"model must be one of {MODELS} or one per surface ({len(scene.surfaces)}), got {models!r}")
    for one in models:
        as_choice(one, "model", MODELS)
    return models


def shade_mixed(scene: Scene, models, surface_id, face_id, front_facing, barycentric, weights=None, visibility=None,
                *, plan=None) -> tuple[np.ndarray, ...]:
    """:func:`shade_arrays` with a model per surface: each group of fragments by its surface's model.

    Parameters
    ----------
    scene : Scene
    models : str or sequence of str
        One model for all, or one per surface (``plan.models``).
    surface_id, face_id, front_facing, barycentric, weights, visibility, plan
        As :func:`shade_arrays` (``barycentric`` of shape (n, 3) whenever a surface interpolates).

    Returns
    -------
    rgb, ambient, diffuse, specular : numpy.ndarray, shape (n, 3)

    Examples
    --------
    >>> from shadekit.raster import rasterize
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> f = rasterize(scene)
    >>> rgb, *_ = shade_mixed(scene, ("phong", "flat"), f.surface_id.ravel(), f.face_id.ravel(),
    ...                       f.front_facing.ravel(), f.barycentric.reshape(-1, 3))
    >>> rgb.shape
    (1200, 3)
    """
    models = surface_models(scene, models)
    if len(set(models)) == 1:
        model = models[0]
        position_weights = _NO_BARYCENTRIC if model == "flat" else barycentric
        return shade_arrays(scene, model, surface_id, face_id, front_facing, position_weights,
                            None if model == "flat" else weights, visibility, plan=plan)
    surface_id = np.asarray(surface_id)
    n = len(surface_id)
    outputs = tuple(np.empty((n, 3)) for _ in range(4))
    outputs[0][:] = scene.background
    for model in dict.fromkeys(models):
        mine = np.flatnonzero(np.isin(surface_id, [i for i, m in enumerate(models) if m == model]))
        if mine.size == 0:
            continue
        position_weights = _NO_BARYCENTRIC if model == "flat" else np.asarray(barycentric)[mine]
        group_weights = None if weights is None or model == "flat" else np.asarray(weights)[mine]
        group_visibility = None if visibility is None else np.asarray(visibility)[:, mine]
        parts = shade_arrays(scene, model, surface_id[mine], np.asarray(face_id)[mine], np.asarray(front_facing)[mine],
                             position_weights, group_weights, group_visibility, plan=plan)
        for output, part in zip(outputs, parts):
            output[mine] = part
    for output in outputs[1:]:
        output[surface_id < 0] = 0.0
    return outputs


def list_positions(scene: Scene, surface_id, face_id, barycentric) -> np.ndarray:
    """World positions of fragments given one per row, from their perspective-correct barycentrics.

    Parameters
    ----------
    scene : Scene
    surface_id, face_id : array_like of int, shape (n,)
        Each fragment's surface (>= 0) and face in it.
    barycentric : array_like, shape (n, 3)

    Returns
    -------
    numpy.ndarray, shape (n, 3)

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> list_positions(scene, [0], [0], [[1.0, 0.0, 0.0]]).shape
    (1, 3)
    """
    geometry = scene_geometry(scene.surfaces)
    surface_id, face_id = np.asarray(surface_id, np.int64), np.asarray(face_id, np.int64)
    corners = geometry.triangles[geometry.face_offsets[surface_id] + face_id]
    return np.einsum("ij,ijk->ik", np.asarray(barycentric, np.float64), geometry.points[corners])


def fragment_positions(scene: Scene, fragments: Fragments) -> np.ndarray:
    """World position of each pixel's visible fragment, from its perspective-correct barycentrics.

    Parameters
    ----------
    scene : Scene
    fragments : Fragments
        Perspective-correct (``rasterize(scene)``).

    Returns
    -------
    numpy.ndarray, shape (H, W, 3)
        World coordinates, NaN where uncovered.

    Examples
    --------
    >>> from shadekit.raster import rasterize
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> positions = fragment_positions(scene, rasterize(scene))
    >>> bool(np.isnan(positions[0, 0]).all()), bool(np.isfinite(positions[29, 20]).all())
    (True, True)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(fragments, Fragments):
        raise TypeError(f"fragments must be Fragments (from rasterize), got {type(fragments).__name__}")
    if not fragments.perspective_correct:
        raise ValueError("fragments must be perspective-correct: positions are where the fragment is")
    height, width = fragments.face_id.shape
    positions = np.full((height, width, 3), np.nan)
    covered = fragments.coverage
    positions[covered] = list_positions(scene, fragments.surface_id[covered], fragments.face_id[covered],
                                        fragments.barycentric[covered])
    return positions


def scanline_gouraud(scene: Scene, fragments: Fragments, *, plan=None, visibility=None) -> Frame:
    """Gouraud with the course's incremental scanline: each vertex's terms walked along the spans.

    ``render(scene, "gouraud", scanline=True)`` runs this on ``rasterize(scene)``'s fragments;
    returns the :class:`Frame`.

    The vertices are lit by the same kernels as every model (only those of faces that
    own a pixel; negated normals only for faces that show their back), then their
    terms are walked along the spans: ambient, diffuse and specular (9 channels), or,
    with ``visibility``, ambient and each light's diffuse and specular (3 + 6 per
    light), so that each light's walked terms can be multiplied by its visibility at
    the pixel: shadows per fragment, as in the barycentric Gouraud.

    Parameters
    ----------
    scene : Scene
    fragments : Fragments
        ``rasterize(scene)``.
    plan : Plan, optional, keyword-only
    visibility : array_like, shape (n_lights, H, W), optional, keyword-only
        The share of each light reaching each pixel (the visibility pass).

    Returns
    -------
    Frame

    Examples
    --------
    >>> from shadekit.raster import rasterize
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> frame = scanline_gouraud(scene, rasterize(scene), visibility=np.zeros((1, 30, 40)))
    >>> float(abs(frame.diffuse).max()), bool(frame.ambient.max() > 0)
    (0.0, True)
    """
    geometry = scene_geometry(scene.surfaces)
    n_points = geometry.n_points
    # Each vertex's terms as the shade pass makes them: shade each vertex as a "fragment" at its own corner.
    corner = np.zeros((n_points, 3))
    vertex_face = np.full(n_points, -1, np.int64)
    vertex_corner = np.zeros(n_points, np.int64)
    for k in range(3):  # any face using the vertex will do: the value at a corner is the vertex's own
        vertex_face[geometry.triangles[:, k]] = np.arange(geometry.n_faces)
        vertex_corner[geometry.triangles[:, k]] = k
    used = vertex_face >= 0
    vertex_face = np.where(used, vertex_face, 0)
    corner[np.arange(n_points), vertex_corner] = 1.0
    surface_of_face = np.searchsorted(geometry.face_offsets, vertex_face, side="right") - 1
    surface_id = np.where(used, surface_of_face, -1)
    face_id = np.where(used, vertex_face - geometry.face_offsets[np.maximum(surface_of_face, 0)], -1)
    n = fragments.face_id.size
    needs = np.zeros(n_points, np.uint8), np.zeros(n_points, np.uint8)
    run_chunks(kernels.mark_samples, n, kernels.GOURAUD, read_only_view(fragments.surface_id.reshape(n), np.int64),
               read_only_view(fragments.face_id.reshape(n), np.int64), read_only_view(fragments.front_facing.reshape(n), np.bool_),
               read_only_view(geometry.face_offsets, np.int64), read_only_view(geometry.triangles, np.int64), *needs, grain=GRAIN)
    n_lights = len(scene.lights)
    if n_lights == 0:
        visibility = None  # no light to share out
    # Without visibility all lights are walked together; with it, one light at a time (one-hot shares).
    shares = [None] if visibility is None else [np.eye(n_lights)[:, [light]] * np.ones((1, n_points))
                                                 for light in range(n_lights)]
    sides = []
    for front, need in zip((True, False), needs):
        seen = used & (need != 0)  # only the vertices of faces that own a pixel, on the side they show
        columns = []
        for share in shares:
            _, ambient, diffuse, specular = shade_arrays(scene, "gouraud", np.where(seen, surface_id, -1),
                                                         np.where(seen, face_id, -1), np.full(n_points, front), corner,
                                                         visibility=share, plan=plan)
            columns += [diffuse, specular]
        values = np.hstack([ambient, *columns])
        sides.append([values[start:stop] for start, stop in zip(geometry.point_offsets[:-1], geometry.point_offsets[1:])])
    walked = scanline_interpolate(fragments, sides[0], back_values=sides[1])
    ambient = walked[..., 0:3]
    if visibility is None:
        diffuse, specular = walked[..., 3:6], walked[..., 6:9]
    else:
        visibility = np.asarray(visibility, dtype=np.float64).reshape(n_lights, *fragments.face_id.shape)
        diffuse, specular = np.zeros_like(ambient), np.zeros_like(ambient)
        for light in range(n_lights):
            base = 3 + 6 * light
            diffuse += visibility[light][..., None] * walked[..., base:base + 3]
            specular += visibility[light][..., None] * walked[..., base + 3:base + 6]
    rgb = ambient + diffuse + specular
    rgb[~fragments.coverage] = scene.background
    return Frame(model="gouraud", rgb=rgb, ambient=ambient, diffuse=diffuse, specular=specular, fragments=fragments,
                 surface_models=("gouraud",) * len(scene.surfaces))


def shade_fragments(scene: Scene, fragments: Fragments, model: str, *, screen_barycentric=None, visibility=None,
                    plan=None) -> Frame:
    """Shade already rasterized ``fragments`` of ``scene``: relighting without rasterizing again.

    ``rasterize(scene)`` once, then ``shade_fragments`` for every change of lights or
    materials: the fragments depend only on the surfaces, the camera and the size, so
    a scene built from the same ``Surface`` objects, camera and size under other
    lights or materials shades from them directly. This is the way to move a light
    interactively: only the shade pass runs (flat lights the visible faces, Gouraud
    the visible vertices, Phong each covered pixel).

    Parameters
    ----------
    scene : Scene
        The scene ``fragments`` were rasterized from, or one that differs from it only
        in lights, materials, ambient or background.
    fragments : Fragments
        From :func:`shadekit.rasterize`, perspective-correct.
    model : {"flat", "gouraud", "phong"} or sequence of them
        One model for every surface, or one per surface (``plan.models``; the frame's
        ``model`` is then ``"auto"``).
    screen_barycentric : (H, W, 3) array or None, keyword-only
        Weights to interpolate colours / normals with instead of ``fragments.barycentric``.
    visibility : (n_lights, H, W) array or None, keyword-only
        The share of each light reaching each pixel (0 in its shadow, 1 lit); all 1 if None.
    plan : Plan or None, keyword-only
        ``shadekit.plan(scene)`` if the caller has it already (computed here otherwise).

    Returns
    -------
    Frame

    Examples
    --------
    Rasterize once, then move the light and shade again:

    >>> from shadekit import PointLight, Scene, rasterize
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> fragments = rasterize(scene)
    >>> moved = Scene(scene.surfaces, [PointLight((1.5, 1.0, 2.5))], scene.camera, size=scene.size)
    >>> before, after = shade_fragments(scene, fragments, "phong"), shade_fragments(moved, fragments, "phong")
    >>> bool((before.rgb != after.rgb).any())
    True
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(fragments, Fragments):
        raise TypeError(f"fragments must be Fragments (from rasterize), got {type(fragments).__name__}")
    models = surface_models(scene, model)
    if fragments.size != scene.size:
        raise ValueError(f"fragments must have the scene's size {scene.size}, got {fragments.size}")
    if not fragments.perspective_correct:
        raise ValueError("fragments must be perspective-correct (rasterize(scene)); pass screen-linear weights as "
                         "screen_barycentric")
    if fragments.screen.face_offsets[-1] != scene_geometry(scene.surfaces).face_offsets[-1]:
        raise ValueError("fragments were rasterized from other surfaces than scene's (face counts differ)")
    width, height = scene.size
    n = width * height
    weights = None if screen_barycentric is None else np.asarray(screen_barycentric, float).reshape(n, 3)
    if visibility is not None:
        visibility = np.asarray(visibility, float).reshape(len(scene.lights), n)
    # Flat reads no barycentrics: they are resolved (lazily) only when some surface interpolates.
    barycentric = _NO_BARYCENTRIC if set(models) == {"flat"} else fragments.barycentric.reshape(n, 3)
    rgb, ambient, diffuse, specular = shade_mixed(
        scene, models, fragments.surface_id.reshape(n), fragments.face_id.reshape(n),
        fragments.front_facing.reshape(n), barycentric, weights, visibility, plan=plan)
    image = (height, width, 3)
    return Frame(model=model if isinstance(model, str) else "auto", rgb=rgb.reshape(image),
                 ambient=ambient.reshape(image), diffuse=diffuse.reshape(image), specular=specular.reshape(image),
                 fragments=fragments, surface_models=models)


def shade_fragment_list(scene: Scene, model, surface_id, face_id, barycentric, front_facing, *,
                        screen_barycentric=None, visibility=None, plan=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The local model's terms at a flat list of fragments (any pixels, any layers).

    What :func:`shade_fragments` computes at each covered pixel, for fragments given
    one per row: per surface, shade()'s per-face (flat) or per-vertex (Gouraud) terms
    are evaluated once and gathered, Phong's at every fragment. The cost grows with the
    number of fragments and of the surfaces' faces or vertices, not with the frame.

    Parameters
    ----------
    scene : Scene
    model : {"flat", "gouraud", "phong"}
    surface_id, face_id : array_like of int, shape (n,)
        Each fragment's surface (index into ``scene.surfaces``, >= 0) and face in it.
    barycentric : array_like, shape (n, 3)
        Perspective-correct weights (world positions are where the fragment is).
    front_facing : array_like of bool, shape (n,)
    screen_barycentric : array_like, shape (n, 3), optional, keyword-only
        Weights to interpolate colours / normals with instead of ``barycentric``.
    visibility : array_like, shape (n_lights, n), optional, keyword-only
        The share of each light reaching each fragment (all 1 if None).
    plan : Plan, optional, keyword-only
        The terms each surface runs (computed if None).

    Returns
    -------
    ambient, diffuse, specular : numpy.ndarray, shape (n, 3)

    Examples
    --------
    >>> from shadekit.raster import rasterize_layers
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> layers = rasterize_layers(scene)
    >>> ambient, diffuse, specular = shade_fragment_list(
    ...     scene, "phong", layers.fragment_surface_id, layers.fragment_face_id, layers.fragment_barycentric,
    ...     layers.fragment_front_facing)
    >>> ambient.shape == (layers.n_fragments, 3)
    True
    """
    models = surface_models(scene, model)
    surface_id = np.asarray(surface_id)
    if len(surface_id) and surface_id.min() < 0:
        raise ValueError(f"surface_id must index scene.surfaces (0 .. {len(scene.surfaces) - 1})")
    _, ambient, diffuse, specular = shade_mixed(scene, models, surface_id, face_id, front_facing, barycentric,
                                                screen_barycentric, visibility, plan=plan)
    return ambient, diffuse, specular
