"""The course's counting algorithm done the graphics-hardware way: shadow polygons
rasterized onto the scene's depth buffer, counted per pixel like a stencil buffer.

For every pixel, each fragment of a shadow polygon nearer than the visible point P
counts +w if the polygon faces the viewer and -w if not (z-pass, back-face culling
decides the sign), starting from the number of volumes containing the eye; z-fail
counts the fragments behind P with the opposite signs. ``w`` is the polygon's
multiplicity (Aldridge and Woods). Unlike the ray-cast counting of
:func:`shadekit.shadows.pixel_shadows`, the polygons go through the rasterizer's
clipping: whatever the near plane cuts off is not counted, which is z-pass's classic
failure when the near plane slices a volume (the initial count assumes the whole
near rectangle lies inside or outside each volume). The far plane is pushed out past
the volumes so z-fail's far caps are drawn (the "infinite far plane" of practice).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyvista as pv

from shadekit.geometry.camera import clipping_range as fit_clipping_range
from shadekit.raster import rasterize, rasterize_layers
from shadekit.scene import Camera, Material, Scene, Surface
from shadekit.shadows.masks import _winding_number
from shadekit.shadows.rays import build_bvh
from shadekit.shadows.volumes import shadow_volume

__all__ = ["StencilShadows", "stencil_shadows", "STENCIL_METHODS"]

#: Counting directions.
STENCIL_METHODS = ("zpass", "zfail")


@dataclass(frozen=True)
class StencilShadows:
    """Per-pixel stencil counts and masks, one layer per light.

    Attributes
    ----------
    method : {"zpass", "zfail"}
    count : (n_lights, H, W) int64
        The stencil value per pixel (0 where uncovered).
    mask : (n_lights, H, W) bool
        ``count > 0`` where covered.
    viewer_count : (n_lights,) int64
        Volumes containing the eye (z-pass's initial value; 0 for z-fail).
    clipping_range : (near, far)
        The range both passes were rasterized with (the scene's near plane, a far plane
        beyond every volume).
    """

    method: str
    count: np.ndarray
    mask: np.ndarray
    viewer_count: np.ndarray
    clipping_range: tuple[float, float]

    @property
    def any_light(self) -> np.ndarray:
        """(H, W) bool: shadowed from at least one light."""
        return self.mask.any(axis=0)


def _with_range(scene: Scene, surfaces, clipping) -> Scene:
    camera = scene.camera
    ranged = Camera(camera.position, camera.focal_point, camera.view_up, camera.view_angle,
                    camera.parallel_scale, clipping)
    return Scene(surfaces, [], ranged, size=scene.size)


def stencil_shadows(scene: Scene, *, method: str = "zpass") -> StencilShadows:
    """Count shadow-polygon fragments per pixel against the scene's depth buffer.

    Parameters
    ----------
    scene : Scene
        Its lights cast the volumes (:func:`shadekit.shadows.shadow_volume`).
    method : {"zpass", "zfail"}, keyword-only
        Count the polygons between the eye and P (with the eye's initial count), or
        those behind P (no initial count; needs the volumes' far caps, which are drawn).

    Returns
    -------
    StencilShadows

    Examples
    --------
    >>> from shadekit.shadows import caster_over_plane
    >>> result = stencil_shadows(caster_over_plane(size=(48, 36)))
    >>> result.mask.shape, bool(result.any_light.any())
    ((1, 36, 48), True)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if method not in STENCIL_METHODS:
        raise ValueError(f"method must be one of {STENCIL_METHODS}, got {method!r}")
    volumes = [shadow_volume(scene, light) for light in scene.lights]
    near, far = scene.clipping_range()
    view = scene.camera.view_matrix()
    for volume in volumes:
        far = max(far, fit_clipping_range(view, volume.points)[1])
    clipping = (near, far)
    depth = rasterize(_with_range(scene, scene.surfaces, clipping)).depth  # NDC z, +inf uncovered
    covered = np.isfinite(depth)
    width, height = scene.size
    counts = np.zeros((len(volumes), height, width), np.int64)
    viewer = np.zeros(len(volumes), np.int64)
    for index, volume in enumerate(volumes):
        faces = np.hstack([np.full((len(volume.triangles), 1), 3), volume.triangles]).ravel()
        polygons = Surface(pv.PolyData(volume.points, faces=faces), Material(), name="shadow volume")
        weight = volume.weight[polygons.prepared.source_cell]  # degenerate pieces were dropped
        layers = rasterize_layers(_with_range(scene, [polygons], clipping))
        # One stencil update per fragment of a shadow polygon, straight from the flat lists.
        pixel = layers.pixel
        behind_point = layers.fragment_depth >= depth.ravel()[pixel]
        facing = np.where(layers.fragment_front_facing, 1, -1) * weight[layers.fragment_face_id]
        if method == "zpass":
            # Strictly in front of P: a cap lying on P's own face does not count.
            update = np.where(behind_point, 0, facing)
        else:
            update = np.where(behind_point, -facing, 0)
        counts[index] += np.bincount(pixel, weights=update, minlength=width * height).astype(np.int64).reshape(
            height, width)
        if method == "zpass":
            viewer[index] = _winding_number(build_bvh(volume.points, volume.triangles), volume.weight,
                                            scene.camera.position, scene)
            counts[index] += viewer[index]
        counts[index][~covered] = 0
    return StencilShadows(method, counts, (counts > 0) & covered, viewer, clipping)
