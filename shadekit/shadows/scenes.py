"""Shadow test scenes: a caster over (or on) a plane, with one light.

Used by the tests, the benchmarks and the gallery; the comparison of issue 5 draws
the same scenes.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from shadekit._validate import as_choice, as_scalar
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface

__all__ = ["caster_over_plane"]


def caster_over_plane(caster: pv.DataSet | None = None, *, light: str = "directional", size=(160, 120),
                      gap: float = 0.5, y_up: bool = False, to_light=(0.45, -0.35, 1.0),
                      light_position=(1.2, -0.9, 3.2), camera_position=(0.0, -6.5, 4.2),
                      plane_resolution: int = 4, weld: bool = False, name: str = "caster") -> Scene:
    """A caster scaled to radius 1, centred over a 9 x 9 plane at z = 0, one light.

    Parameters
    ----------
    caster : pyvista.DataSet, optional
        The mesh (not modified); a 24 x 16 sphere by default.
    light : {"directional", "point"}, keyword-only
    size : (W, H)
    gap : float
        Height of the caster's lowest point above the plane, world units (0: touching).
    y_up : bool
        The mesh's up axis is +y (the bunny, the teapot): turn it to +z.
    to_light : array_like, shape (3,)
        Direction toward the directional light.
    light_position : array_like, shape (3,)
        Position of the point light.
    camera_position : array_like, shape (3,)
        Eye; it looks at (0, 0, 0.6) with +z up.
    plane_resolution : int
        Quads per side of the plane.
    weld : bool
        Weld the caster's coincident points (see :class:`~shadekit.scene.Surface`).
    name : str
        Name of the caster's surface.

    Returns
    -------
    Scene
        Surfaces ``[caster, "plane"]``.

    Examples
    --------
    >>> scene = caster_over_plane(size=(64, 48))
    >>> [s.name for s in scene.surfaces], round(scene.surfaces[0].mesh.bounds[4], 6)
    (['caster', 'plane'], 0.5)
    """
    as_choice(light, "light", ("directional", "point"))
    gap = as_scalar(gap, "gap", minimum=0.0)
    mesh = pv.Sphere(radius=1.0, theta_resolution=24, phi_resolution=16) if caster is None else caster
    if not isinstance(mesh, pv.DataSet):
        raise TypeError(f"caster must be a pyvista DataSet, got {type(mesh).__name__}")
    mesh = mesh.extract_surface(algorithm=None) if not isinstance(mesh, pv.PolyData) else mesh.copy()
    if y_up:
        mesh = mesh.rotate_x(90, inplace=False)
    points = np.asarray(mesh.points, dtype=float)
    centre = (points.max(axis=0) + points.min(axis=0)) / 2
    radius = float(np.linalg.norm(points - centre, axis=1).max())
    points = (points - centre) / radius
    points[:, 2] += gap - points[:, 2].min()
    mesh.points = points
    plane = pv.Plane(center=(0, 0, 0), direction=(0, 0, 1), i_size=9, j_size=9,
                     i_resolution=plane_resolution, j_resolution=plane_resolution)
    caster_material = Material(color=(0.85, 0.45, 0.3), ka=0.15, kd=0.6, ks=0.2, shininess=30)
    floor = Material(color=(0.6, 0.65, 0.7), ka=0.15, kd=0.6, ks=0.0)
    if light == "directional":
        lamp = DirectionalLight(to_light)
    else:
        lamp = PointLight(position=light_position, attenuation=(1.0, 0.0, 0.0), clamp=False)
    camera = Camera(position=camera_position, focal_point=(0.0, 0.0, 0.6), view_up=(0, 0, 1), view_angle=40)
    return Scene([Surface(mesh, caster_material, weld=weld, name=name), Surface(plane, floor, name="plane")],
                 [lamp], camera, ambient=(1, 1, 1), size=size)
