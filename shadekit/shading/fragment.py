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
from shadekit._validate import as_choice
from shadekit.lighting import Illumination, illuminate, view_vectors
from shadekit.plan import plan as make_plan
from shadekit.raster import Fragments, LayeredFragments, rasterize
from shadekit.raster import illumination as compiled
from shadekit.raster.scanline import scanline_interpolate
from shadekit.scene import Scene
from shadekit.shading.surface import sample_points, toward_viewer

__all__ = ["Frame", "fragment_positions", "render", "shade_fragments", "shade_fragment_list", "MODELS"]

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
    model : {"flat", "gouraud", "phong"}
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
        Scenes whose plan runs shadows only: the visible point is shadowed from at
        least one light (that light's diffuse and specular terms were dropped there).
    shadow_count : (n_lights, H, W) int64 or None
        The counting algorithm's count per light (``Scene.shadows`` picks z-pass,
        z-fail or ray casting); 0 where uncovered.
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

        image.cell_data[fields.MODEL_FIELDS[self.model]] = cells(self.rgb)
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
        image.cell_data.active_scalars_name = fields.MODEL_FIELDS[self.model]
        return image


def _sample_terms(scene: Scene, index: int, model: str, terms, *, flipped: bool = False) -> Illumination:
    """shade()'s per-face or per-vertex terms, by the same calls; optionally with negated normals.

    Flat: faces seen from behind already have their normal flipped (``toward_viewer``,
    shade()'s two-sided rule, which at a face centroid decides what ``gl_FrontFacing``
    decides per fragment), so one evaluation serves both sides. Gouraud: vertices
    have no facing, so back-facing triangles use a second evaluation (``flipped``).
    """
    surface = scene.surfaces[index]
    points, normals = sample_points(surface, model)
    V = view_vectors(points, scene.camera)
    if model == "flat":
        normals = toward_viewer(normals, V)
    return illuminate(points, -normals if flipped else normals, V, scene.lights, surface.material,
                      scene.ambient, terms=terms)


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


def _interpolate(values: np.ndarray, corners: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``sum_k weights[:, k] * values[corners[:, k]]``: (p, 3) from (n, 3), (p, 3) and (p, 3)."""
    return (weights[:, 0, None] * values[corners[:, 0]] + weights[:, 1, None] * values[corners[:, 1]]
            + weights[:, 2, None] * values[corners[:, 2]])


def _phong_terms(scene: Scene, index: int, faces, position_weights, normal_weights, front,
                 terms) -> tuple[np.ndarray, ...]:
    """The model at fragments: world positions, interpolated, renormalised, two-sided normals."""
    surface = scene.surfaces[index]
    prepared = surface.prepared
    positions, normals = compiled.fragment_geometry(faces, position_weights, normal_weights, front,
                                                    prepared.triangles, prepared.points, prepared.vertex_normals)
    camera = scene.camera
    # As view_vectors (and shade()): V = normalize(eye - P), or constant for a parallel camera.
    view = -np.asarray(camera.direction, float) if camera.parallel else np.asarray(camera.position, float)
    return compiled.illuminate_samples(positions, normals, view, not camera.parallel,
                                       *compiled.pack_lights(scene.lights),
                                       *compiled.pack_material(surface.material, scene.ambient, terms))


def render(scene: Scene, model: str = "phong", *, perspective_correct: bool = True,
           scanline: bool = False) -> Frame:
    """Shade every pixel of ``scene`` with the flat, Gouraud or Phong model.

    Parameters
    ----------
    scene : Scene
    model : {"flat", "gouraud", "phong"}
        Where the local model is evaluated: per face, per vertex (colours
        interpolated), or per fragment (normals interpolated); see the module docstring.
    perspective_correct : bool, keyword-only
        Interpolate with OpenGL's perspective-correct barycentrics (default), or
        linearly in screen space as the course's scanline does (Gouraud colours and
        Phong normals; world positions are always perspective-correct).
    scanline : bool, keyword-only
        Gouraud only: interpolate the vertex colours with the course's incremental
        scanline (:mod:`shadekit.raster.scanline`, screen-linear, ``I' = I + C``)
        instead of evaluating barycentrics.

    Returns
    -------
    Frame
        ``frame.rgb`` (H, W, 3) float64 linear RGB, row 0 at the top;
        ``frame.to_uint8()`` is comparable with ``vtk_render(scene, "phong")``.
        When the plan runs transparency (some material has kt > 0), every fragment
        of each pixel is shaded and composited back to front with the course's
        ``I = (1 - kt) I1 + kt I2`` (:func:`shadekit.transparency.render_transparent`,
        depth order), and the frame carries ``kt``, ``transmittance`` and
        ``layer_count``; light goes straight through (refraction is the ray-traced
        :func:`shadekit.transparency.trace_refraction`). An opaque scene runs the
        single z-buffer pass only. When the plan runs shadows (``Scene(shadows=...)``
        and something can be shadowed), each light's diffuse and specular terms are
        dropped where it is shadowed (ambient stays) and the frame carries
        ``shadow_mask`` and ``shadow_count`` (:func:`shadekit.shadows.shaded.render_shadowed`).
        Transparent scenes are composited without shadows.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> frame = render(default_scene((80, 60)), "phong")
    >>> frame.rgb.shape, frame.to_uint8().dtype
    ((60, 80, 3), dtype('uint8'))
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(model, str):
        raise TypeError(f"model must be a str, one of {MODELS}, got {model!r}")
    as_choice(model, "model", MODELS)
    if not isinstance(perspective_correct, bool):
        raise TypeError(f"perspective_correct must be a bool, got {perspective_correct!r}")
    if not isinstance(scanline, bool):
        raise TypeError(f"scanline must be a bool, got {scanline!r}")
    if scanline and model != "gouraud":
        raise ValueError(f"scanline=True interpolates vertex colours and needs model='gouraud', got model={model!r}")
    current_plan = make_plan(scene)  # once: it decides the passes and the terms below
    if current_plan.runs("transparency"):
        if scanline:
            raise ValueError("scanline=True cannot composite transparent surfaces (it interpolates one fragment "
                             "per pixel); use scanline=False for a scene with kt > 0")
        from shadekit.transparency.composite import render_transparent  # transparency builds on this module

        return render_transparent(scene, model, perspective_correct=perspective_correct)
    if current_plan.runs("shadows"):
        if scanline:
            raise ValueError("scanline=True is not combined with shadows; use scanline=False for Scene(shadows=...)")
        from shadekit.shadows.shaded import render_shadowed  # shadows build on this module

        return render_shadowed(scene, model, perspective_correct=perspective_correct)
    fragments = rasterize(scene, perspective_correct=True)
    if scanline:
        return _scanline_gouraud(scene, fragments, plan=current_plan)
    screen_linear = None if perspective_correct else rasterize(scene, perspective_correct=False).barycentric
    return shade_fragments(scene, fragments, model, screen_barycentric=screen_linear, plan=current_plan)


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
    for index, surface in enumerate(scene.surfaces):
        rows, cols = np.nonzero(fragments.surface_id == index)
        corners = surface.prepared.points[surface.prepared.triangles[fragments.face_id[rows, cols]]]
        positions[rows, cols] = np.einsum("ij,ijk->ik", fragments.barycentric[rows, cols], corners)
    return positions


def _scanline_gouraud(scene: Scene, fragments: Fragments, *, plan=None) -> Frame:
    """Gouraud with the course's incremental scanline: the three terms as 9 channels."""
    plan = make_plan(scene) if plan is None else plan
    front, back = [], []
    for index in range(len(scene.surfaces)):
        terms = plan.surfaces[index].terms
        for side, flipped in ((front, False), (back, True)):
            lit = _sample_terms(scene, index, "gouraud", terms, flipped=flipped)
            side.append(np.hstack([lit.ambient, lit.diffuse, lit.specular]))
    walked = scanline_interpolate(fragments, front, back_values=back)
    ambient, diffuse, specular = walked[..., 0:3], walked[..., 3:6], walked[..., 6:9]
    rgb = ambient + diffuse + specular
    rgb[~fragments.coverage] = scene.background
    return Frame(model="gouraud", rgb=rgb, ambient=ambient, diffuse=diffuse, specular=specular, fragments=fragments)


def shade_fragments(scene: Scene, fragments: Fragments, model: str, *, screen_barycentric=None,
                    plan=None) -> Frame:
    """Shade already rasterized ``fragments`` of ``scene`` (see :func:`render`).

    Parameters
    ----------
    scene : Scene
        The scene ``fragments`` were rasterized from.
    fragments : Fragments
        From :func:`shadekit.raster.rasterize`, perspective-correct.
    model : {"flat", "gouraud", "phong"}
    screen_barycentric : (H, W, 3) array or None, keyword-only
        Weights to interpolate colours / normals with instead of ``fragments.barycentric``.
    plan : Plan or None, keyword-only
        ``shadekit.plan(scene)`` if the caller has it already (computed here otherwise).

    Returns
    -------
    Frame

    Examples
    --------
    >>> from shadekit.raster import rasterize
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> shade_fragments(scene, rasterize(scene), "gouraud").model
    'gouraud'
    """
    as_choice(model, "model", MODELS)
    if fragments.size != scene.size:
        raise ValueError(f"fragments must have the scene's size {scene.size}, got {fragments.size}")
    width, height = scene.size
    terms_out = [np.zeros((height * width, 3)) for _ in range(3)]
    weights_image = fragments.barycentric if screen_barycentric is None else np.asarray(screen_barycentric, float)
    plan = make_plan(scene) if plan is None else plan
    for index in range(len(scene.surfaces)):
        pixels, faces = fragments.pixels_of(index)
        if pixels.size == 0:
            continue
        # World positions are always perspective-correct: they are where the fragment is.
        values = _surface_terms(scene, index, model, plan.surfaces[index].terms, faces,
                                fragments.barycentric.reshape(-1, 3)[pixels] if model == "phong" else None,
                                weights_image.reshape(-1, 3)[pixels], fragments.front_facing.ravel()[pixels])
        for out, value in zip(terms_out, values):
            out[pixels] = value
    ambient, diffuse, specular = (term.reshape(height, width, 3) for term in terms_out)
    rgb = ambient + diffuse + specular
    rgb[~fragments.coverage] = scene.background
    return Frame(model=model, rgb=rgb, ambient=ambient, diffuse=diffuse, specular=specular, fragments=fragments)


def _surface_terms(scene: Scene, index: int, model: str, terms, faces, position_weights, weights,
                   front) -> tuple[np.ndarray, ...]:
    """Ambient, diffuse, specular (k, 3) at k fragments of surface ``index``.

    Flat and Gouraud gather shade()'s per-face / per-vertex terms (evaluated once per
    call), Phong evaluates the model at each fragment (``position_weights`` locate it).
    """
    if model == "phong":
        return _phong_terms(scene, index, faces, position_weights, weights, front, terms)
    lit = _sample_terms(scene, index, model, terms)
    sides = [(lit, front | (model == "flat"))]
    if model == "gouraud" and not front.all():
        sides.append((_sample_terms(scene, index, model, terms, flipped=True), ~front))
    values = [np.empty((faces.size, 3)) for _ in range(3)]
    triangles = scene.surfaces[index].prepared.triangles
    for illumination, chosen in sides:
        for out, term in zip(values, (illumination.ambient, illumination.diffuse, illumination.specular)):
            if model == "flat":
                out[chosen] = term[faces[chosen]]
            else:
                out[chosen] = _interpolate(term, triangles[faces[chosen]], weights[chosen])
    return values


def shade_fragment_list(scene: Scene, model: str, surface_id, face_id, barycentric, front_facing, *,
                        screen_barycentric=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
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
    as_choice(model, "model", MODELS)
    surface_id = np.asarray(surface_id, dtype=np.int64)
    face_id = np.asarray(face_id, dtype=np.int64)
    position_weights = np.asarray(barycentric, dtype=np.float64)
    front_facing = np.asarray(front_facing, dtype=bool)
    weights_all = position_weights if screen_barycentric is None else np.asarray(screen_barycentric, np.float64)
    n = len(surface_id)
    if face_id.shape != (n,) or front_facing.shape != (n,) or position_weights.shape != (n, 3) \
            or weights_all.shape != (n, 3):
        raise ValueError("surface_id, face_id, front_facing must have shape (n,) and the barycentrics (n, 3)")
    if n and (surface_id.min() < 0 or surface_id.max() >= len(scene.surfaces)):
        raise ValueError(f"surface_id must index scene.surfaces (0 .. {len(scene.surfaces) - 1})")
    values = tuple(np.zeros((n, 3)) for _ in range(3))
    plan = make_plan(scene)
    for index, chosen in _surface_groups(surface_id, len(scene.surfaces)):
        surface_values = _surface_terms(scene, index, model, plan.surfaces[index].terms, face_id[chosen],
                                        position_weights[chosen] if model == "phong" else None,
                                        weights_all[chosen], front_facing[chosen])
        for out, value in zip(values, surface_values):
            out[chosen] = value
    return values
