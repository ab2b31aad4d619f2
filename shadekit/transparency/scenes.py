"""Ready-made transparent scenes: layered planes, crossing planes, a glass vase, a glass sphere.

Chosen for comparisons with VTK: colours stay unsaturated (every fragment's
ambient + diffuse + specular below 1), some translucent pixels lie over the background
(VTK's depth peeling needs them), and the default ``kt`` values make ``255 (1 - kt)``
an integer, so VTK's 8-bit alpha represents the opacity exactly (``kt = 0.5`` would be
stored as 128 / 255 and cost up to a grey level by itself).
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface

__all__ = ["PALETTE", "layered_planes", "crossing_planes", "checker_floor", "glass_vase", "glass_sphere",
           "glass_over_strips", "STRIP_COLORS", "EXACT_KT"]

#: Distinct unsaturated colours for layers.
PALETTE = ((0.9, 0.3, 0.2), (0.2, 0.8, 0.3), (0.25, 0.35, 0.95), (0.9, 0.85, 0.2), (0.8, 0.3, 0.85),
           (0.2, 0.85, 0.85))
#: A kt whose opacity 1 - kt = 102 / 255 VTK's 8-bit buffers hold exactly.
EXACT_KT = 153 / 255
#: A background VTK's 8-bit buffer holds exactly.
_BACKGROUND = (26 / 255, 31 / 255, 38 / 255)


def _check_count(n, name, low=1):
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {n!r}")


def layered_planes(n_layers: int = 2, *, size=(120, 90), kt: float = EXACT_KT, spacing: float = 0.25,
                   parallel: bool = False) -> Scene:
    """``n_layers`` coloured transparent rectangles one behind the other, shifted so all overlap in the middle.

    Parameters
    ----------
    n_layers : int
        Number of planes (>= 1); the centre of the picture has all of them.
    size : (W, H)
    kt : float
        Transmission of every plane.
    spacing : float
        Distance between planes along the view axis (world units).
    parallel : bool, keyword-only
        A parallel camera (every plane then lit and seen alike when colours are equal).

    Examples
    --------
    >>> scene = layered_planes(6)
    >>> len(scene.surfaces), scene.surfaces[0].material.kt == EXACT_KT
    (6, True)
    """
    _check_count(n_layers, "n_layers")
    # Shifts shrink with the count so that every plane still covers the centre.
    step = min(0.18, 0.9 / max(n_layers - 1, 1))
    surfaces = []
    for k in range(n_layers):
        centre = (step * (k - (n_layers - 1) / 2), 0.5 * step * (k - (n_layers - 1) / 2), -spacing * k)
        plane = pv.Plane(center=centre, direction=(0.15, 0.1, 1), i_size=2.0, j_size=1.6)
        material = Material(color=PALETTE[k % len(PALETTE)], ka=0.15, kd=0.6, ks=0.2, shininess=20, kt=kt)
        surfaces.append(Surface(plane, material, name=f"plane_{k}"))
    depth = spacing * (n_layers - 1)
    camera = (Camera(position=(0.0, 0.0, 6.0), focal_point=(0.0, 0.0, -depth / 2), parallel_scale=1.4)
              if parallel else Camera(position=(0.4, -0.8, 6.0), focal_point=(0.0, 0.0, -depth / 2), view_angle=35))
    return Scene(surfaces, [DirectionalLight((0.3, 0.4, 1.0))], camera, ambient=(1, 1, 1), size=size,
                 background=_BACKGROUND)


def crossing_planes(*, size=(120, 90), kt: float = EXACT_KT, offset: float = 0.35, resolution: int = 1) -> Scene:
    """Two transparent planes tilted +-35 degrees that cut through each other, as one surface.

    The painter's order (triangle centres) puts one plane entirely behind the other,
    which is wrong on one side of the line where they cross. One surface, so VTK's
    ``vtkDepthSortPolyData`` sorts all its triangles together. Its first half of
    triangles is one plane, the second half the other.

    Examples
    --------
    >>> crossing_planes().surfaces[0].prepared.triangles.shape
    (4, 3)
    """
    _check_count(resolution, "resolution")
    angle = np.radians(35)
    a = pv.Plane(center=(0, 0, 0), direction=(np.sin(angle), 0, np.cos(angle)), i_size=2.4, j_size=1.6,
                 i_resolution=resolution, j_resolution=1)
    b = pv.Plane(center=(offset, 0.1, 0), direction=(-np.sin(angle), 0, np.cos(angle)), i_size=2.4, j_size=1.6,
                 i_resolution=resolution, j_resolution=1)
    material = Material(color=(0.85, 0.5, 0.3), ka=0.15, kd=0.65, ks=0.1, shininess=10, kt=kt)
    camera = Camera(position=(0.2, -0.3, 5.5), focal_point=(0.1, 0.0, 0.0), view_angle=35)
    return Scene([Surface(a.merge(b), material, name="crossing")], [DirectionalLight((0.8, 0.3, 1.0))], camera,
                 ambient=(1, 1, 1), size=size, background=_BACKGROUND)


def checker_floor(*, z: float = 0.0, extent: float = 3.0, squares: int = 8) -> list[Surface]:
    """A patterned floor: two opaque surfaces, the light and the dark squares of a checkerboard.

    Examples
    --------
    >>> [s.name for s in checker_floor()]
    ['floor_light', 'floor_dark']
    """
    _check_count(squares, "squares", 2)
    plane = pv.Plane(center=(0, 0, z), i_size=2 * extent, j_size=2 * extent, i_resolution=squares,
                     j_resolution=squares)
    centres = plane.cell_centers().points
    index = np.floor((centres[:, 0] + extent) / (2 * extent / squares)) + np.floor(
        (centres[:, 1] + extent) / (2 * extent / squares))
    light = plane.extract_cells(np.flatnonzero(index % 2 == 0)).extract_surface(algorithm=None)
    dark = plane.extract_cells(np.flatnonzero(index % 2 == 1)).extract_surface(algorithm=None)
    return [Surface(light, Material(color=(0.85, 0.82, 0.75), ka=0.15, kd=0.6), name="floor_light"),
            Surface(dark, Material(color=(0.25, 0.3, 0.45), ka=0.15, kd=0.6), name="floor_dark")]


def _vase_profile(n: int) -> np.ndarray:
    """Radius over height of a vase: a bulb, a waist and a flared neck (z from 0 to 2)."""
    z = np.linspace(0.0, 2.0, n)
    radius = 0.35 + 0.35 * np.exp(-((z - 0.6) / 0.45) ** 2) + 0.12 * np.exp(-((z - 1.95) / 0.25) ** 2) - 0.1 * z / 2
    return np.stack([radius, np.zeros(n), z], axis=1)


def glass_vase(*, size=(200, 200), kay: bool = True, kt: float = 0.75, kt_min: float = 0.1,
               exponent: float = 2.0, resolution: int = 48) -> Scene:
    """A transparent vase (a surface of revolution, open at the top) over a checkered floor.

    Parameters
    ----------
    kay : bool, keyword-only
        Kay's model (``kt`` from ``kt_min`` at the silhouette to ``kt`` facing the
        viewer) or the linear model with the constant ``kt``.
    resolution : int, keyword-only
        Segments around the axis (and profile points), >= 8.

    Examples
    --------
    >>> scene = glass_vase(size=(64, 64))
    >>> scene.surfaces[0].material.kay, [s.name for s in scene.surfaces]
    (True, ['vase', 'floor_light', 'floor_dark'])
    """
    _check_count(resolution, "resolution", 8)
    profile = pv.PolyData(_vase_profile(resolution), lines=np.r_[resolution, np.arange(resolution)])
    vase = profile.extrude_rotate(resolution=resolution, capping=False).triangulate().clean()
    material = (Material(color=(0.55, 0.75, 0.9), ka=0.1, kd=0.45, ks=0.25, shininess=30, kt_min=kt_min, kt_max=kt,
                         kay_exponent=exponent) if kay else
                Material(color=(0.55, 0.75, 0.9), ka=0.1, kd=0.45, ks=0.25, shininess=30, kt=kt))
    camera = Camera(position=(0.0, -5.2, 2.6), focal_point=(0.0, 0.0, 0.85), view_up=(0, 0, 1), view_angle=35)
    light = PointLight(position=(-2.0, -3.0, 4.0), clamp=False)
    return Scene([Surface(vase, material, name="vase"), *checker_floor(z=0.0, extent=2.5)], [light], camera,
                 ambient=(1, 1, 1), size=size, background=(0.15, 0.16, 0.2))


def glass_sphere(*, size=(200, 200), refractive_index: float = 1.5, kt: float = 0.85, resolution: int = 64) -> Scene:
    """A glass sphere above a checkered floor, seen from above at an angle.

    Examples
    --------
    >>> glass_sphere(size=(64, 64)).surfaces[0].material.refracts
    True
    """
    _check_count(resolution, "resolution", 8)
    sphere = pv.Sphere(radius=0.8, center=(0, 0, 0.9), theta_resolution=resolution, phi_resolution=resolution)
    material = Material(color=(0.9, 0.95, 1.0), ka=0.04, kd=0.15, ks=0.4, shininess=60, kt=kt,
                        refractive_index=refractive_index)
    camera = Camera(position=(0.0, -4.5, 3.2), focal_point=(0.0, 0.0, 0.6), view_up=(0, 0, 1), view_angle=35)
    light = PointLight(position=(-2.0, -3.0, 4.0), clamp=False)
    return Scene([Surface(sphere, material, name="glass"), *checker_floor(z=0.0, extent=2.5)], [light], camera,
                 ambient=(1, 1, 1), size=size, background=(0.15, 0.16, 0.2))


#: The six floor strips of :func:`glass_over_strips`, left to right (distinct at a glance).
STRIP_COLORS = ((0.85, 0.2, 0.2), (0.9, 0.6, 0.15), (0.85, 0.85, 0.2), (0.2, 0.7, 0.3), (0.2, 0.45, 0.9),
                (0.6, 0.3, 0.85))


def glass_over_strips(*, size=(200, 160), refractive_index: float = 1.5, kt: float = 0.9, resolution: int = 64,
                      shadows: bool | str = False) -> Scene:
    """A glass sphere over six coloured floor strips, seen from above at an angle.

    Each strip is one surface, lit only by a directional light from straight above and
    the ambient light, so every pixel of a strip has the same colour and the strip a
    pixel shows through the glass can be read off its colour: with refraction most
    pixels of the sphere show another strip than the one straight behind them.

    Parameters
    ----------
    size : (W, H), keyword-only
    refractive_index : float, keyword-only
        The sphere's (1: no bending).
    kt : float, keyword-only
        The sphere's transmission (1: it shows only what lies behind).
    resolution : int, keyword-only
        Sphere segments (theta and phi), >= 8.
    shadows : bool or str, keyword-only
        ``Scene(shadows=...)``; the sphere then casts a shadow of kt^2.

    Examples
    --------
    >>> scene = glass_over_strips(size=(64, 48))
    >>> [s.name for s in scene.surfaces][:3], scene.surfaces[0].material.refracts
    (['glass', 'strip_0', 'strip_1'], True)
    """
    _check_count(resolution, "resolution", 8)
    sphere = pv.Sphere(radius=0.8, center=(0, 0, 1.0), theta_resolution=resolution, phi_resolution=resolution)
    glass = Material(color=(0.92, 0.95, 1.0), ka=0.05, kd=0.1, ks=0.5, shininess=80, kt=kt,
                     refractive_index=refractive_index)
    strips = []
    for k, color in enumerate(STRIP_COLORS):
        strip = pv.Plane(center=(-2.5 + k, 0.0, 0.0), direction=(0, 0, 1), i_size=1.0, j_size=4.0)
        strips.append(Surface(strip, Material(color=color, ka=0.35, kd=0.65, ks=0.0), name=f"strip_{k}"))
    camera = Camera(position=(0.0, -3.6, 3.4), focal_point=(0.0, 0.0, 0.55), view_up=(0, 0, 1), view_angle=42)
    return Scene([Surface(sphere, glass, name="glass"), *strips], [DirectionalLight((0.0, 0.0, 1.0))], camera,
                 ambient=(1, 1, 1), size=size, background=(0.12, 0.13, 0.16), shadows=shadows)
