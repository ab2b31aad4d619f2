"""The visibility pass's opaque half: per light, is each point's light blocked by an opaque surface?

Counts by the scene's method (:func:`shadekit.shadows.pixel_shadows`: z-pass or z-fail
shadow volumes counted along the view ray, or exact shadow rays) at any list of
points on the surfaces: the z-buffer's visible points, or every fragment of every
layer of a transparent scene. Only the opaque surfaces cast here; light through
transparent ones is :func:`shadekit.transparency.transmission.light_transmission`'s,
and the render multiplies the two. The stencil methods count shadow polygons on the
depth buffer: they give the z-buffer's visible points only, so other point lists use
their analytic twin (``"stencil-zpass"`` -> ``"zpass"``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shadekit.scene import Scene
from shadekit.shadows.masks import _near_corners, pixel_shadows
from shadekit.shadows.rays import scene_bvh
from shadekit.shadows.stencil import stencil_shadows
from shadekit.shadows.volumes import shadow_volume

__all__ = ["opaque_shadow_counts", "analytic_method"]


def analytic_method(method: str) -> str:
    """The counting method used at a list of points: the stencil methods' analytic twins.

    Parameters
    ----------
    method : str
        A ``Scene.shadows`` method.

    Returns
    -------
    str

    Examples
    --------
    >>> analytic_method("stencil-zfail"), analytic_method("raycast")
    ('zfail', 'raycast')
    """
    return method.removeprefix("stencil-")


def opaque_shadow_counts(scene: Scene, points, *, method: str = "zpass", coverage=None) -> np.ndarray:
    """Per light, the shadow count of each point from the scene's opaque surfaces.

    Parameters
    ----------
    scene : Scene
        Its opaque surfaces cast; its lights and camera are used.
    points : array_like, shape (n, 3) or (H, W, 3)
        World positions on the surfaces. The (H, W, 3) form with ``coverage`` is the
        z-buffer's visible points (the stencil methods need it).
    method : {"zpass", "zfail", "raycast", "stencil-zpass", "stencil-zfail"}, keyword-only
    coverage : array_like of bool, shape (H, W), optional, keyword-only
        Where the (H, W, 3) ``points`` are meaningful.

    Returns
    -------
    numpy.ndarray of int64, shape (n_lights, n) or (n_lights, H, W)
        The count (> 0: blocked); 0 where uncovered.

    Examples
    --------
    >>> from shadekit.shadows.scenes import caster_over_plane
    >>> scene = caster_over_plane(light="directional", size=(32, 24))
    >>> counts = opaque_shadow_counts(scene, [[0.0, 0.0, 0.0], [4.0, 4.0, 0.0]], method="raycast")
    >>> counts.tolist()  # under the sphere (its two sides crossed), and far out on the plane
    [[2, 0]]
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    points = np.asarray(points, dtype=np.float64)
    image = coverage is not None
    if image:
        coverage = np.asarray(coverage, dtype=bool)
        positions = points
    else:
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError(f"points must have shape (n, 3) (or (H, W, 3) with coverage), got {points.shape}")
        positions, coverage = points[None], np.ones((1, len(points)), bool)
    opaque = [i for i, surface in enumerate(scene.surfaces) if not surface.material.transparent]
    counts = np.zeros((len(scene.lights), *coverage.shape), np.int64)
    if not (opaque and scene.lights and coverage.any()):
        return counts if image else counts[:, 0, :]
    counting = analytic_method(method)
    if len(opaque) == len(scene.surfaces):
        if image and method.startswith("stencil-"):
            counts = np.asarray(stencil_shadows(scene, method=counting).count)
        else:
            counts = pixel_shadows(scene, positions, coverage, method=counting).count
    elif counting == "raycast":  # shadow rays against the opaque surfaces alone
        casters = scene_bvh(dataclasses.replace(scene, surfaces=[scene.surfaces[i] for i in opaque]))
        counts = pixel_shadows(scene, positions, coverage, method=counting, bvh=casters).count
    else:  # volumes of the opaque casters alone, exact over the whole scene (receivers included)
        casters = dataclasses.replace(scene, surfaces=[scene.surfaces[i] for i in opaque])
        region = scene.bounds_points()
        if scene.camera.parallel:
            region = np.concatenate([region, _near_corners(scene)])
        volumes = [shadow_volume(casters, light, region=region) for light in scene.lights]
        counts = pixel_shadows(scene, positions, coverage, method=counting, volumes=volumes).count
    return counts if image else counts[:, 0, :]
