"""Figures: numpy images shown exactly in pyvista, panels side by side."""

from shadekit.plots.images import add_image, difference_heatmap, image_panels

__all__ = ["add_image", "difference_heatmap", "image_panels"]
