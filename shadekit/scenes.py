"""Ready-made scenes: the built-in comparison scene, and a scene framing any mesh."""

from __future__ import annotations

import numpy as np
import pyvista as pv

from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface

__all__ = ["default_scene", "mesh_scene"]


def default_scene(size: tuple[int, int] = (400, 300)) -> Scene:
    """A coarse sphere over a coarse plane, lit by one point light.

    Chosen so the classic artefacts are plain: the sphere's 12 x 8 facets show flat
    shading's Mach bands; the light's highlight on the plane falls inside a large
    facet, where Gouraud (colours interpolated from the facet's corners) loses it
    and per-fragment lighting keeps it. All values stay below 1 (unsaturated), so
    VTK's pixels are comparable.

    Parameters
    ----------
    size : (W, H)
        Image size in pixels.

    Returns
    -------
    Scene

    Examples
    --------
    >>> scene = default_scene((200, 150))
    >>> [s.name for s in scene.surfaces]
    ['sphere', 'plane']
    """
    sphere = pv.Sphere(radius=1.0, theta_resolution=12, phi_resolution=8)
    plane = pv.Plane(center=(0, 0, -1.0), direction=(0, 0, 1), i_size=7, j_size=7,
                     i_resolution=3, j_resolution=3)
    plastic = Material(color=(0.85, 0.35, 0.25), ka=0.1, kd=0.6, ks=0.3, shininess=30)
    floor = Material(color=(0.55, 0.6, 0.7), ka=0.1, kd=0.5, ks=0.4, shininess=60)
    light = PointLight(position=(-1.5, 1.0, 2.5), attenuation=(1.0, 0.05, 0.0), clamp=False)
    camera = Camera(position=(0.0, -7.0, 3.8), focal_point=(0.0, 0.0, -0.4), view_up=(0, 0, 1), view_angle=35)
    return Scene([Surface(sphere, plastic, name="sphere"), Surface(plane, floor, name="plane")],
                 [light], camera, ambient=(1, 1, 1), size=size)


def mesh_scene(mesh: pv.DataSet, *, size: tuple[int, int] = (400, 400), weld: bool = False,
               feature_angle: float | None = None, specular: bool = True, point_light: bool = True) -> Scene:
    """Frame any mesh: camera on its +z side (slightly above and to the right), one light.

    Parameters
    ----------
    mesh : pyvista.DataSet
    size : (W, H)
    weld, feature_angle : see :class:`Surface`
    specular : bool
        Give the material a highlight (ks = 0.3) or none.
    point_light : bool
        A point light near the camera (attenuation (0.5, 0.5 / d, 0), with d its distance
        to the mesh's centre, so fat = 1 there) or a directional light from the same side.

    Returns
    -------
    Scene
        One surface named "mesh".

    Examples
    --------
    >>> scene = mesh_scene(pv.Sphere(), size=(64, 64))
    >>> scene.camera.view_angle
    30.0
    """
    center = np.array(mesh.center, dtype=float)
    radius = max(mesh.length / 2, 1e-12)
    direction = np.array([0.25, 0.2, 1.0])
    direction /= np.linalg.norm(direction)
    distance = radius / np.sin(np.radians(15)) * 1.05
    camera = Camera(position=tuple(center + distance * direction), focal_point=tuple(center), view_up=(0, 1, 0))
    material = Material(color=(0.9, 0.75, 0.55), ka=0.1, kd=0.65, ks=0.3 if specular else 0.0, shininess=25)
    to_light = np.array([0.6, 0.8, 1.0])
    # Attenuated so that fat = 1 at the mesh's centre and falls off across it.
    light_distance = 1.5 * distance
    light = (PointLight(position=tuple(center + light_distance * to_light / np.linalg.norm(to_light)),
                        attenuation=(0.5, 0.5 / light_distance, 0.0), clamp=False)
             if point_light else DirectionalLight(tuple(to_light)))
    surface = Surface(mesh, material, weld=weld, feature_angle=feature_angle, name="mesh")
    return Scene([surface], [light], camera, size=size)
