"""Shadow masks: per vertex by shadow rays, per pixel by the course's counting.

Definitions (one light; "any light" is the union):

- a point ``P`` is in shadow when the open segment from ``P`` to the light (the ray
  toward a directional light) crosses a surface. Surfaces are two-sided occluders.
  ``P`` itself lies on a surface; which side of it is meant decides the answer, so
  every ray starts a scaled offset (:func:`~shadekit.shadows.rays.ray_offset`) off
  the surface:

  * per vertex, along the vertex normal toward the light's side (the side the light
    can reach; a vertex on the dark side of a closed surface is then shadowed by the
    surface itself);
  * per pixel, back along the view ray toward the eye (the side that is seen: where
    the light is behind the seen face, the pixel is in shadow). Depth error lies
    along the view ray too, so this offset beats it at any viewing angle.

- the counting algorithm (course): along the view ray from the viewer ``V`` to the
  offset point ``P'``, add the multiplicity of each shadow-volume polygon crossed,
  ``+m`` where it faces the viewer (the ray enters) and ``-m`` where it faces away,
  starting from the count at the viewer; ``P`` is in shadow where the count is
  positive. The count equals the number of surface crossings between ``P'`` and the
  light (see :mod:`shadekit.shadows.volumes`), so it can be checked exactly against
  ray casting, not only its sign.

  * ``"zpass"``: from the viewer to ``P'``, started at the number of volumes that
    contain the viewer (its winding number, found by counting the closed volume's
    polygons on a ray from the eye to infinity): the viewer-in-volume correction;
  * ``"zfail"``: from ``P'`` away from the viewer to infinity, through the far caps:
    ``count(P') = -(sum of the signed crossings behind P')``; no viewer count needed.

  Both count analytically along the ray (a BVH over the volume's triangles and the
  watertight test), so no near plane clips a shadow polygon.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from shadekit.geometry.camera import pixel_ray_ends
from shadekit.scene import PointLight, Scene
from shadekit.shadows.rays import BVH, any_hit, closest_hit, count_hits, crossing_sum, ray_offset, scene_bvh, \
    shadow_rays
from shadekit.shadows.volumes import ShadowVolume, shadow_volume

__all__ = [
    "VisibleSurface", "PixelShadows", "visible_surface", "vertex_shadow_mask", "with_vertex_shadow_mask",
    "pixel_shadows", "can_cast_shadows", "is_convex", "METHODS", "viewer_side", "rays_to_light",
]

#: Per-pixel methods of :func:`pixel_shadows`.
METHODS = ("zpass", "zfail", "raycast")


def _check_scene(scene):
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")


def _lights(scene: Scene, light) -> list[int]:
    if light is None:
        return list(range(len(scene.lights)))
    if isinstance(light, bool) or not isinstance(light, (int, np.integer)):
        raise TypeError(f"light must be None or the index of a scene light, got {light!r}")
    if not 0 <= light < len(scene.lights):
        raise ValueError(f"light must be an index in [0, {len(scene.lights)}), got {light}")
    return [int(light)]


# --------------------------------------------------------------------------- per vertex


def vertex_shadow_mask(scene: Scene, *, per_light: bool = False, bvh: BVH | None = None) -> list[np.ndarray]:
    """Per-vertex shadow flags by shadow rays, for every surface.

    Each vertex sends one ray per light, started :func:`~shadekit.shadows.rays.ray_offset`
    off the surface along its vertex normal, on the light's side (see the module
    docstring); it is shadowed if the ray meets any triangle of the scene before the
    light.

    Parameters
    ----------
    scene : Scene
    per_light : bool, keyword-only
        False: one flag per vertex, shadowed from at least one light (``fields.SHADOW_MASK``'s
        meaning). True: one row per light.
    bvh : BVH, optional
        :func:`~shadekit.shadows.rays.scene_bvh` of the scene, if already built.

    Returns
    -------
    list of numpy.ndarray
        One per surface, over its ``prepared.points``: shape (n_points,) bool, or
        (n_lights, n_points) with ``per_light``. All False for a scene without lights.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> sphere, plane = vertex_shadow_mask(default_scene((40, 30)))
    >>> sphere.shape, bool(sphere.any()), bool(plane.any())
    ((74,), True, True)
    """
    _check_scene(scene)
    if not isinstance(per_light, bool):
        raise TypeError(f"per_light must be a bool, got {per_light!r}")
    bvh = scene_bvh(scene) if bvh is None else bvh
    points = np.concatenate([s.prepared.points for s in scene.surfaces])
    normals = np.concatenate([s.prepared.vertex_normals for s in scene.surfaces])
    masks = np.zeros((len(scene.lights), len(points)), bool)
    for i, light in enumerate(scene.lights):
        origins, directions, t_max = shadow_rays(points, normals, light, bvh.scale)
        masks[i] = any_hit(bvh, origins, directions, t_min=0.0, t_max=t_max)
    result, start = [], 0
    for surface in scene.surfaces:
        stop = start + len(surface.prepared.points)
        block = masks[:, start:stop]
        result.append(block if per_light else block.any(axis=0))
        start = stop
    return result


def with_vertex_shadow_mask(scene: Scene):
    """Each surface's prepared mesh as a new PolyData with ``point_data["shadow_mask"]``.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    pyvista.MultiBlock
        One block per surface (named after it), the mask from :func:`vertex_shadow_mask`
        (bool, shadowed from at least one light).

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> blocks = with_vertex_shadow_mask(default_scene((40, 30)))
    >>> blocks["sphere"]["shadow_mask"].dtype
    dtype('bool')
    """
    import pyvista as pv

    from shadekit import fields

    _check_scene(scene)
    blocks = pv.MultiBlock()
    for i, (surface, mask) in enumerate(zip(scene.surfaces, vertex_shadow_mask(scene))):
        mesh = surface.prepared.to_polydata()
        mesh.point_data[fields.SHADOW_MASK] = mask
        name = surface.name if surface.name not in blocks.keys() else f"{surface.name}_{i}"
        blocks[name] = mesh
    return blocks


# --------------------------------------------------------------------------- per pixel


@dataclass(frozen=True, eq=False)
class VisibleSurface:
    """What the camera sees through every pixel centre, found by closest-hit ray casting.

    Images are (H, W, ...), row 0 at the top; pixel centres at half-integers (OpenGL).

    Attributes
    ----------
    positions : (H, W, 3) float64
        World position of the visible point, NaN where uncovered.
    coverage : (H, W) bool
    surface_id, face_id : (H, W) int64
        Surface index and face of its ``prepared.triangles``, -1 where uncovered.
    ray_origins : (H, W, 3) float64
        Where each view ray starts: the near-plane point of the pixel.
    ray_directions : (H, W, 3) float64
        Near-plane point to far-plane point.
    seconds : float
        Time of the ray casting.
    """

    positions: np.ndarray
    coverage: np.ndarray
    surface_id: np.ndarray
    face_id: np.ndarray
    ray_origins: np.ndarray
    ray_directions: np.ndarray
    seconds: float


def _view_rays(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    camera = scene.camera
    near, far = pixel_ray_ends(camera.view_matrix(), camera.projection_matrix(scene.aspect, scene.clipping_range()),
                               scene.size)
    return near, far - near


def visible_surface(scene: Scene, *, bvh: BVH | None = None) -> VisibleSurface:
    """Ray-cast the visible surface point at every pixel centre (a rasterizer's output, exactly).

    Rays run from the near to the far clipping plane through each pixel centre of
    the scene's camera (``scene.size``, perspective or parallel).

    Parameters
    ----------
    scene : Scene
    bvh : BVH, optional
        :func:`~shadekit.shadows.rays.scene_bvh` of the scene.

    Returns
    -------
    VisibleSurface

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> seen = visible_surface(default_scene((40, 30)))
    >>> seen.positions.shape, bool(seen.coverage.any())
    ((30, 40, 3), True)
    """
    _check_scene(scene)
    bvh = scene_bvh(scene) if bvh is None else bvh
    start = time.perf_counter()
    origins, directions = _view_rays(scene)
    shape = origins.shape[:2]
    hits = closest_hit(bvh, origins.reshape(-1, 3), directions.reshape(-1, 3), t_min=0.0, t_max=1.0)
    positions = hits.points(origins.reshape(-1, 3), directions.reshape(-1, 3)).reshape(shape + (3,))
    surface, face = bvh.locate(hits.triangle)
    return VisibleSurface(positions, hits.hit.reshape(shape), surface.reshape(shape), face.reshape(shape),
                          origins, directions, time.perf_counter() - start)


@dataclass(frozen=True, eq=False)
class PixelShadows:
    """Per-pixel shadow counts and masks, one layer per light.

    Attributes
    ----------
    method : {"zpass", "zfail", "raycast"}
    count : (n_lights, H, W) int64
        The counting algorithm's count (``"raycast"``: the number of surfaces the
        shadow ray crosses); 0 where uncovered.
    mask : (n_lights, H, W) bool
        ``count > 0`` where covered.
    viewer_count : (n_lights,) int64
        Number of volumes containing the eye (``"zpass"`` with a perspective camera);
        -1 otherwise.
    seconds : dict
        Time per stage: ``"volume"`` (building volumes and their BVHs), ``"count"``
        (the counting rays), ``"total"``.
    notes : tuple of str
        Anything that makes a count untrustworthy (from the volumes).
    """

    method: str
    count: np.ndarray
    mask: np.ndarray
    viewer_count: np.ndarray
    seconds: dict
    notes: tuple[str, ...] = field(default=())

    @property
    def any_light(self) -> np.ndarray:
        """(H, W) bool: shadowed from at least one light (``fields.SHADOW_MASK``'s meaning)."""
        return self.mask.any(axis=0)


def _as_image_points(positions, coverage):
    try:
        positions = np.asarray(positions, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"positions must be an (H, W, 3) float array, got {type(positions).__name__}") from None
    if positions.ndim != 3 or positions.shape[2] != 3:
        raise ValueError(f"positions must have shape (H, W, 3), got {positions.shape}")
    coverage = np.asarray(coverage)
    if coverage.shape != positions.shape[:2]:
        raise ValueError(f"coverage must have shape {positions.shape[:2]}, got {coverage.shape}")
    if coverage.dtype != bool:
        raise TypeError(f"coverage must be a bool array, got dtype {coverage.dtype}")
    if not np.isfinite(positions[coverage]).all():
        raise ValueError("positions must be finite wherever coverage is True")
    return positions, coverage


def pixel_shadows(scene: Scene, positions, coverage, *, method: str = "zpass", light: int | None = None,
                  bvh: BVH | None = None, volumes: list[ShadowVolume] | None = None) -> PixelShadows:
    """Per-pixel shadows of the visible points: the course's counting, or ray-cast ground truth.

    Parameters
    ----------
    scene : Scene
        Gives the lights and the camera (the eye, or for a parallel camera the view direction).
    positions : array_like, shape (H, W, 3)
        World position seen at each pixel (a rasterizer's, or :func:`visible_surface`'s).
    coverage : array_like of bool, shape (H, W)
        Where ``positions`` is meaningful.
    method : {"zpass", "zfail", "raycast"}, keyword-only
        See the module docstring; ``"raycast"`` is the exact ground truth (shadow rays
        from the offset point to the light against the scene's triangles).
    light : int, optional
        Index of one scene light; all lights by default.
    bvh : BVH, optional
        Scene BVH for ``"raycast"``.
    volumes : list of ShadowVolume, optional
        Prebuilt volumes, one per light of ``light``'s selection (to time counting alone).

    Returns
    -------
    PixelShadows

    Warns
    -----
    ShadowVolumeWarning
        Where a volume cannot be trusted everywhere (the notes say why).

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> seen = visible_surface(scene)
    >>> zpass = pixel_shadows(scene, seen.positions, seen.coverage)
    >>> truth = pixel_shadows(scene, seen.positions, seen.coverage, method="raycast")
    >>> bool((zpass.count == truth.count).all()), bool(zpass.any_light.any())
    (True, True)
    """
    _check_scene(scene)
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    positions, coverage = _as_image_points(positions, coverage)
    chosen = _lights(scene, light)
    if volumes is not None and len(volumes) != len(chosen):
        raise ValueError(f"volumes must hold one ShadowVolume per chosen light ({len(chosen)}), got {len(volumes)}")
    start = time.perf_counter()
    height, width = coverage.shape
    points = positions[coverage]
    camera = scene.camera
    seen, unit, scale = viewer_side(scene, points)
    count = np.zeros((len(chosen), height, width), np.int64)
    viewer = np.full(len(chosen), -1, np.int64)
    seconds = {"volume": 0.0, "count": 0.0}
    notes: list[str] = []
    if method == "raycast":
        bvh = scene_bvh(scene) if bvh is None else bvh
        for row, index in enumerate(chosen):
            t0 = time.perf_counter()
            origins, directions, t_max = _rays_to_light(seen, scene.lights[index], scale)
            count[row][coverage] = count_hits(bvh, origins, directions, t_min=0.0, t_max=t_max)
            seconds["count"] += time.perf_counter() - t0
    else:
        extra = None
        if camera.parallel:
            extra = _near_corners(scene)
        for row, index in enumerate(chosen):
            t0 = time.perf_counter()
            volume = volumes[row] if volumes is not None else shadow_volume(scene, scene.lights[index], region=extra)
            if len(points) and not np.all((points.min(axis=0) >= volume.region[0] - 1e-9 * scale)
                          & (points.max(axis=0) <= volume.region[1] + 1e-9 * scale)):
                notes.append(f"light {index}: some positions lie outside the region the volume is exact in")
            notes += [f"light {index}: {note}" for note in volume.notes if not volume.reliable]
            vbvh = volume.bvh
            t1 = time.perf_counter()
            seconds["volume"] += t1 - t0
            if method == "zfail":
                # Count everything behind P' out to infinity: count(P') = -sum.
                sums = crossing_sum(vbvh, seen, unit, volume.weight, t_min=0.0, t_max=np.inf)
                count[row][coverage] = -sums
            elif camera.parallel:
                # Viewer at infinity: each pixel's eye is its near-plane point; its initial
                # count is its winding number, counted toward the viewer to infinity.
                near = _near_points(scene, points, unit)
                inside = -crossing_sum(vbvh, near, -unit, volume.weight, t_min=0.0, t_max=np.inf)
                sums = crossing_sum(vbvh, near, seen - near, volume.weight, t_min=0.0, t_max=1.0)
                count[row][coverage] = inside + sums
            else:
                eye = np.asarray(camera.position, dtype=float)
                viewer[row] = _winding_number(vbvh, volume.weight, eye, scene)
                origins = np.broadcast_to(eye, seen.shape)
                sums = crossing_sum(vbvh, origins, seen - eye, volume.weight, t_min=0.0, t_max=1.0)
                count[row][coverage] = viewer[row] + sums
            seconds["count"] += time.perf_counter() - t1
    mask = (count > 0) & coverage[None]
    seconds["total"] = time.perf_counter() - start
    if notes:
        warnings.warn("; ".join(notes), _volume_warning(), stacklevel=2)
    return PixelShadows(method, count, mask, viewer, seconds, tuple(notes))


def viewer_side(scene: Scene, points) -> tuple[np.ndarray, np.ndarray, float]:
    """Surface points moved off the surface toward the viewer: where shadow rays start.

    The side of a surface that is seen decides whether a point there is lit, and depth
    error lies along the view ray too, so each point moves back along its view ray by
    :func:`~shadekit.shadows.rays.ray_offset` (far below a pixel).

    Parameters
    ----------
    scene : Scene
        Its camera (eye, or view direction for a parallel camera) and size.
    points : array_like, shape (n, 3)
        World positions on the scene's surfaces.

    Returns
    -------
    seen : (n, 3) float64
        The moved points.
    unit : (n, 3) float64
        Unit view directions (eye toward point).
    scale : float
        The scene's size the offset scales with.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> seen, unit, scale = viewer_side(default_scene((40, 30)), [[0.0, 0.0, 0.0]])
    >>> bool(0 < np.linalg.norm(seen) < 1e-6)
    True
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    camera = scene.camera
    if camera.parallel:
        view_direction = np.broadcast_to(np.asarray(camera.direction), points.shape)
    else:
        view_direction = points - np.asarray(camera.position)
    unit = view_direction / np.maximum(np.linalg.norm(view_direction, axis=1, keepdims=True), 1e-300)
    scale = _scene_scale(scene)
    return points - ray_offset(points, scale)[:, None] * unit, unit, scale


def rays_to_light(origins, light, scale: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shadow rays from ``origins`` to ``light``: directions and the ray parameter's end.

    Toward a point light the direction is the segment to the light and ``t_max`` stops
    one offset short of it (a light on a surface does not shadow itself); toward a
    directional light the ray is unbounded.

    Parameters
    ----------
    origins : array_like, shape (n, 3)
        Already off the surface (:func:`viewer_side`).
    light : DirectionalLight or PointLight
    scale : float
        The scene's size.

    Returns
    -------
    origins (n, 3), directions (n, 3), t_max (n,) or inf

    Examples
    --------
    >>> o, d, t = rays_to_light([[0.0, 0, 0]], PointLight((0, 0, 2)), 1.0)
    >>> d.tolist(), bool(0.99 < t[0] < 1)
    ([[0.0, 0.0, 2.0]], True)
    """
    return _rays_to_light(np.asarray(origins, dtype=np.float64), light, scale)


def _volume_warning():
    from shadekit.shadows.volumes import ShadowVolumeWarning

    return ShadowVolumeWarning


def _scene_scale(scene: Scene) -> float:
    corners = np.concatenate([scene.bounds_points(), np.asarray(scene.camera.position, float)[None]])
    return float(np.linalg.norm(corners.max(axis=0) - corners.min(axis=0)))


def _rays_to_light(origins, light, scale):
    if isinstance(light, PointLight):
        position = np.asarray(light.position)
        directions = position - origins
        distance = np.linalg.norm(directions, axis=1)
        delta = ray_offset(position[None], scale)[0]
        t_max = np.where(distance > delta, 1.0 - delta / np.maximum(distance, 1e-300), 0.0)
        directions[distance == 0] = (0.0, 0.0, 1.0)
        return origins, directions, t_max
    return origins, np.broadcast_to(np.asarray(light.to_light), origins.shape).copy(), np.inf


def _winding_number(vbvh: BVH, weight, point, scene: Scene) -> int:
    """Number of volumes containing ``point``: minus the signed crossings to infinity.

    Counted along three rays in unrelated directions; they must agree (a volume
    closed to rounding gives the same count in every direction).
    """
    directions = np.array([[0.5773502691896258, 0.5773502691896258, 0.5773502691896258],
                           [-0.2672612419124244, 0.5345224838248488, -0.8017837257372732],
                           [0.8164965809277261, -0.4082482904638631, -0.4082482904638631]])
    origins = np.broadcast_to(np.asarray(point, float), directions.shape)
    counts = -crossing_sum(vbvh, origins, directions, weight, t_min=0.0, t_max=np.inf)
    if not (counts == counts[0]).all():
        warnings.warn(f"the eye's count differs between directions ({counts.tolist()}): the eye lies on a shadow "
                      "polygon; using the most common value", _volume_warning(), stacklevel=3)
        values, times = np.unique(counts, return_counts=True)
        return int(values[np.argmax(times)])
    return int(counts[0])


def _near_corners(scene: Scene) -> np.ndarray:
    origins, _ = _view_rays(scene)
    return np.array([origins[0, 0], origins[0, -1], origins[-1, 0], origins[-1, -1]])


def _near_points(scene: Scene, points, unit) -> np.ndarray:
    """Each point moved back along the (parallel) view direction onto the near plane."""
    near, _ = scene.clipping_range()
    eye = np.asarray(scene.camera.position, float)
    depth = (points - eye) @ np.asarray(scene.camera.direction)
    return points - (depth - near)[:, None] * unit


# --------------------------------------------------------------------------- planner
# The planner's test lives in the geometry layer (the planner may not import this one).
from shadekit.geometry.occlusion import can_cast_shadows, is_convex  # noqa: E402,F401
