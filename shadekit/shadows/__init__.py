"""Shadows: ray casting (ground truth, per-vertex masks), silhouettes and shadow
volumes, and the course's counting algorithm per pixel.

- :mod:`~shadekit.shadows.rays`: a BVH over triangles, a watertight ray/triangle
  test, closest-hit, any-hit, all-hit and signed-crossing queries, shadow rays with
  a scaled start offset;
- :mod:`~shadekit.shadows.volumes`: face adjacency, silhouette edges with
  multiplicities, closed shadow volumes, ``shadow_volumes(scene)`` for figures;
- :mod:`~shadekit.shadows.masks`: per-vertex masks, per-pixel z-pass / z-fail
  counting and ray-cast ground truth, ``can_cast_shadows`` for the planner;
- :mod:`~shadekit.shadows.visibility`: the visibility pass's opaque counts at any points.

Not imported here, because they sit above the passes (they draw VTK's pictures and
call the renderer): :mod:`shadekit.shadows.vtk_shadows` (VTK's shadow maps) and
:mod:`shadekit.shadows.comparison` (every method side by side); import them by name.
"""

from shadekit.shadows.masks import (PixelShadows, VisibleSurface, can_cast_shadows, is_convex, pixel_shadows,
                                    vertex_shadow_mask, visible_surface, with_vertex_shadow_mask)
from shadekit.shadows.rays import (BVH, RayHits, any_hit, build_bvh, closest_hit, count_hits, crossing_sum,
                                   ray_offset, scene_bvh, shadow_rays)
from shadekit.shadows.scenes import caster_over_plane
from shadekit.shadows.stencil import StencilShadows, stencil_shadows
from shadekit.shadows.volumes import (EdgeAdjacency, ShadowVolume, ShadowVolumeWarning, face_adjacency,
                                      light_facing, shadow_volume, shadow_volumes, silhouette_edges)

__all__ = [
    "BVH", "EdgeAdjacency", "PixelShadows", "RayHits", "ShadowVolume", "ShadowVolumeWarning",
    "StencilShadows", "VisibleSurface", "stencil_shadows",
    "any_hit", "build_bvh", "can_cast_shadows", "caster_over_plane", "closest_hit", "count_hits", "crossing_sum",
    "face_adjacency", "is_convex", "light_facing", "pixel_shadows", "ray_offset", "scene_bvh", "shadow_rays",
    "shadow_volume", "shadow_volumes", "silhouette_edges", "vertex_shadow_mask", "visible_surface",
    "with_vertex_shadow_mask",
]
