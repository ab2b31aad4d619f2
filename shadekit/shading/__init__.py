"""Flat, Gouraud and Phong shading: scene -> fields."""

from shadekit.shading.surface import sample_points, shade, shade_surface

__all__ = ["sample_points", "shade", "shade_surface"]
