"""Light through transparent surfaces: the share of each light a point receives.

The visibility pass of a scene with transparent surfaces. A shadow ray from the point
toward the light crosses some transparent surfaces; each crossing multiplies the
light by that surface's kt (the course's ``I = (1 - kt) I1 + kt I2`` with the light
as ``I2``): a closed glass caster, crossed twice, passes ``kt^2``. Kay's materials
take kt at the crossing with ``|N·L|`` in place of the viewer's ``|Nz|`` (the light
looks through the surface along L): ``kt = kt_min + (kt_max - kt_min)(1 - (1 - |N·L|)^m)``,
N the normal the model shades with there (face normal for flat, the interpolated
vertex normal otherwise). Opaque surfaces are not crossed here: the shadow counting
of :mod:`shadekit.shadows` decides them, and the two factors multiply.

Rays start on the viewer's side of the point (:func:`shadekit.shadows.viewer_side`)
and are cast in float64 against a BVH of the transparent surfaces alone with the
watertight test; after each crossing the next search starts one offset past it, so
a ray through an edge or a vertex shared by several triangles crosses the surface
once.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from shadekit._validate import freeze
from shadekit.scene import Scene
from shadekit.shadows.masks import rays_to_light, viewer_side
from shadekit.shadows.visibility import opaque_shadow_counts
from shadekit.shading.fragment import surface_models
from shadekit.shadows.rays import closest_hit, ray_offset, scene_bvh
from shadekit.transparency.kay import material_transmission

__all__ = ["LightTransmission", "light_transmission", "light_visibility", "MAX_CROSSINGS"]

#: Crossings followed along one shadow ray before the rest is taken as opaque.
MAX_CROSSINGS = 64


@dataclass(frozen=True, eq=False)
class LightTransmission:
    """What the transparent surfaces let through toward each light.

    Attributes
    ----------
    factor : (n_lights, n) float64
        Product of kt over the crossings, in [0, 1] (1: nothing transparent in the way).
    crossings : (n_lights, n) int64
        Transparent surfaces crossed.
    """

    factor: np.ndarray
    crossings: np.ndarray

    def __post_init__(self):
        freeze(self)


def _crossing_kt(scene: Scene, indices, bvh, triangle, barycentric, directions, models) -> np.ndarray:
    """kt at each crossing: the material's, or Kay's from |N·L| with the shading normal."""
    kt = np.empty(len(triangle))
    surface_slot, face = bvh.locate(triangle)
    for slot, index in enumerate(indices):
        mine = np.flatnonzero(surface_slot == slot)
        if mine.size == 0:
            continue
        material = scene.surfaces[index].material
        if not material.kay:
            kt[mine] = material.kt
            continue
        prepared = scene.surfaces[index].prepared
        if models[index] == "flat":
            normals = prepared.face_normals[face[mine]]
        else:
            corners = prepared.triangles[face[mine]]
            normals = np.einsum("pk,pkd->pd", barycentric[mine], prepared.vertex_normals[corners])
            length = np.linalg.norm(normals, axis=1, keepdims=True)
            normals = np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)
        to_light = directions[mine] / np.linalg.norm(directions[mine], axis=1, keepdims=True)
        kt[mine] = material_transmission(material, np.abs(np.sum(normals * to_light, axis=1)))
    return kt


def light_transmission(scene: Scene, points, *, model="phong", max_crossings: int = MAX_CROSSINGS
                       ) -> LightTransmission:
    """The share of each light that the scene's transparent surfaces pass to ``points``.

    Parameters
    ----------
    scene : Scene
        Its transparent surfaces (kt > 0 or Kay's) are crossed; opaque ones are ignored.
    points : array_like, shape (n, 3)
        World positions on the scene's surfaces (visible fragments, of any layer).
    model : {"flat", "gouraud", "phong"} or sequence of them, keyword-only
        Which normal Kay's kt reads at a crossing (face normal for flat): one model, or
        one per surface.
    max_crossings : int, keyword-only
        Crossings followed per ray; a ray with more is taken as blocked after them.

    Returns
    -------
    LightTransmission

    Examples
    --------
    A glass sphere (kt = 0.5) between a point and the light passes a quarter of it:

    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Material, Surface
    >>> glass = Surface(pv.Sphere(center=(0, 0, 1)), Material(kt=0.5))
    >>> scene = Scene([glass], [DirectionalLight((0, 0, 1))], Camera((0, 3, 3)))
    >>> light = light_transmission(scene, [[0, 0, 0], [2, 0, 0]])
    >>> light.factor.tolist(), light.crossings.tolist()
    ([[0.25, 1.0]], [[2, 0]])
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    models = surface_models(scene, model)
    if not isinstance(max_crossings, (int, np.integer)) or isinstance(max_crossings, bool) or max_crossings < 1:
        raise ValueError(f"max_crossings must be an integer >= 1, got {max_crossings!r}")
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points must have shape (n, 3), got {points.shape}")
    n_lights, n = len(scene.lights), len(points)
    factor = np.ones((n_lights, n))
    crossings = np.zeros((n_lights, n), np.int64)
    indices = [i for i, surface in enumerate(scene.surfaces) if surface.material.transparent]
    if not indices or n == 0:
        return LightTransmission(factor, crossings)
    if not np.isfinite(points).all():
        raise ValueError("points must be finite")
    # Surface slot k of this BVH is indices[k]: locate() maps its triangles back through them.
    bvh = scene_bvh(dataclasses.replace(scene, surfaces=[scene.surfaces[i] for i in indices]))
    seen, _, scale = viewer_side(scene, points)
    for row, light in enumerate(scene.lights):
        origins, directions, t_max = rays_to_light(seen, light, scale)
        t_max = np.broadcast_to(t_max, (n,)).copy()
        length = np.linalg.norm(directions, axis=1)
        # One offset in the ray's parameter: the step past a crossing (its twin across an edge lies there too).
        step = ray_offset(origins, scale) / np.maximum(length, 1e-300)
        t_min = np.zeros(n)
        active = np.flatnonzero(t_max > 0)
        for _ in range(max_crossings):
            if active.size == 0:
                break
            hits = closest_hit(bvh, origins[active], directions[active], t_min=t_min[active], t_max=t_max[active])
            found = np.flatnonzero(hits.hit)
            ray = active[found]
            kt = _crossing_kt(scene, indices, bvh, hits.triangle[found], hits.barycentric[found], directions[ray],
                              models)
            factor[row, ray] *= kt
            crossings[row, ray] += 1
            t_min[ray] = hits.t[found] + step[ray]
            active = ray[kt > 0]
        if active.size:  # followed max_crossings crossings: a further one is taken as blocking
            more = closest_hit(bvh, origins[active], directions[active], t_min=t_min[active], t_max=t_max[active]).hit
            factor[row, active[more]] = 0.0
    return LightTransmission(factor, crossings)


def light_visibility(scene: Scene, points, *, method: str, model="phong", coverage=None
                     ) -> tuple[np.ndarray, np.ndarray]:
    """The visibility pass: per light, the share that reaches each point.

    0 where an opaque surface blocks the light (the scene's shadow method,
    :func:`shadekit.shadows.visibility.opaque_shadow_counts`), times kt at each
    transparent surface the light crosses
    (:func:`shadekit.transparency.transmission.light_transmission`).

    Parameters
    ----------
    scene : Scene
    points : array_like, shape (n, 3), or (H, W, 3) with ``coverage``
        World positions of fragments.
    method : str, keyword-only
        ``scene.shadows``' method.
    model : str or sequence of str, keyword-only
        Which normal Kay's kt reads at a crossing (face normal for flat), one model or
        one per surface.
    coverage : array_like of bool, shape (H, W), optional, keyword-only
        The z-buffer's coverage for (H, W, 3) points.

    Returns
    -------
    share : numpy.ndarray, shape (n_lights, n) or (n_lights, H, W)
        In [0, 1].
    count : numpy.ndarray of int64, same shape
        The method's count of opaque crossings plus the transparent surfaces crossed.

    Examples
    --------
    >>> from shadekit.shadows.scenes import caster_over_plane
    >>> scene = caster_over_plane(size=(32, 24))
    >>> share, count = light_visibility(scene, [[0.0, 0.0, 0.0], [4.0, 4.0, 0.0]], method="raycast")
    >>> share.tolist(), count.tolist()
    ([[0.0, 1.0]], [[2, 0]])
    """
    counts = opaque_shadow_counts(scene, points, method=method, coverage=coverage)
    share = (counts == 0).astype(np.float64)
    if any(surface.material.transparent for surface in scene.surfaces):
        flat = np.asarray(points, np.float64)
        flat = flat[coverage] if coverage is not None else flat
        through = light_transmission(scene, flat, model=model)
        if coverage is not None:
            factor = np.zeros(counts.shape)
            crossings = np.zeros(counts.shape, np.int64)
            factor[:, coverage], crossings[:, coverage] = through.factor, through.crossings
        else:
            factor, crossings = through.factor, through.crossings
        share *= factor
        counts = counts + crossings
    return share, counts
