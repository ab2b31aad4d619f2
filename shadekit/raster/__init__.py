"""Software rasterization: a z-buffer of fragments (face, barycentrics, depth) per pixel.

``rasterize(scene)`` projects and clips the scene's triangles exactly as OpenGL does
(so as VTK draws them) and returns a frozen :class:`Fragments` record; shading models
read it with array code. ``rasterize_layers(scene)`` keeps every fragment of each
pixel, sorted by depth (:class:`LayeredFragments`), for transparency.
:mod:`shadekit.raster.scanline` is the course's incremental
scanline interpolator, an alternative to barycentric evaluation.
"""

from shadekit.raster.fragments import Fragments, LayeredFragments, ScreenTriangles
from shadekit.raster.rasterize import list_barycentric, project, rasterize, rasterize_layers

__all__ = ["Fragments", "LayeredFragments", "ScreenTriangles", "list_barycentric", "project", "rasterize",
           "rasterize_layers"]
