"""Can anything in a scene be shadowed? Geometry the planner asks before any shadow pass.

A shadow needs a light and a surface that can come between it and another surface
point. A single planar surface, or a single closed convex one, cannot shadow itself.
"""

from __future__ import annotations

import numpy as np

from shadekit.scene import Scene

__all__ = ["can_cast_shadows", "is_convex"]

def is_convex(points, triangles, *, tolerance: float = 1e-6) -> bool:
    """Whether a closed triangle mesh bounds a convex body (every vertex on the inner side of every face plane).

    Parameters
    ----------
    points : array_like, shape (n, 3)
    triangles : array_like of int, shape (m, 3)
        Wound outward (counter-clockwise seen from outside).
    tolerance : float, keyword-only
        Allowed height above a face plane, relative to the mesh's bounding-box diagonal
        (1e-6: float32 coordinates put coplanar neighbours about 1e-8 above each
        other's planes; a dent shallower than this casts a sub-pixel shadow).

    Returns
    -------
    bool
        Also True for a planar mesh (every vertex in every face plane).

    Examples
    --------
    >>> import pyvista as pv
    >>> s = pv.Sphere()
    >>> is_convex(s.points, s.regular_faces)
    True
    """
    points = np.asarray(points, dtype=float)
    triangles = np.asarray(triangles, dtype=np.int64)
    corners = points[triangles]
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    valid = length[:, 0] > 0
    normal = normal[valid] / length[valid]
    offset = np.einsum("ij,ij->i", normal, corners[valid, 0])
    used = points[np.unique(triangles)]
    limit = tolerance * float(np.linalg.norm(used.max(axis=0) - used.min(axis=0)))
    # Chunks, so a non-convex mesh is rejected after the first bad block (and memory stays bounded).
    step = max(1, 2_000_000 // max(len(used), 1))
    for first in range(0, len(normal), step):
        heights = used @ normal[first:first + step].T - offset[first:first + step]
        if (heights > limit).any():
            return False
    return True


def can_cast_shadows(scene: Scene) -> tuple[bool, str]:
    """Whether any shadow can fall in ``scene``, and why (for the planner).

    A shadow needs a light with some intensity and a surface that can come between
    it and another surface point. One surface alone cannot shadow itself when it is
    planar, or closed and convex: the only points it hides from a light are on its
    own side turned away from the light, where ``N·L <= 0`` already removes the
    diffuse and specular terms (with interpolated normals a sliver near the
    terminator may still be lit by the shading; that is the shading's choice).

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    (bool, str)

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
    >>> lone = Scene([Surface(pv.Sphere(), Material())], [DirectionalLight((0, 0, 1))], Camera((0, 0, 3)))
    >>> can_cast_shadows(lone)
    (False, 'a single closed convex surface cannot shadow itself')
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    lit = [light for light in scene.lights if any(light.radiance)]
    if not scene.lights:
        return False, "the scene has no lights"
    if not lit:
        return False, "every light has zero intensity"
    if len(scene.surfaces) > 1:
        return True, f"{len(scene.surfaces)} surfaces and {len(lit)} light(s): one surface can shadow another"
    prepared = scene.surfaces[0].prepared
    if is_convex(prepared.points, prepared.triangles) and prepared.report.boundary_edges == 0:
        return False, "a single closed convex surface cannot shadow itself"
    if prepared.report.boundary_edges and _planar(prepared.points):
        return False, "a single planar surface cannot shadow itself"
    closed = "closed" if prepared.report.boundary_edges == 0 else "open"
    return True, f"a single {closed} non-convex surface can shadow itself ({len(lit)} light(s))"


def _planar(points) -> bool:
    centred = points - points.mean(axis=0)
    singular = np.linalg.svd(centred, compute_uv=False)
    return bool(singular[-1] <= 1e-9 * max(singular[0], 1e-300))
