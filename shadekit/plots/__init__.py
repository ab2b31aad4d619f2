"""Figures: numpy images shown exactly in pyvista, panels side by side."""

from shadekit.plots.images import add_image, difference_heatmap, image_panels, signed_difference

__all__ = ["add_image", "difference_heatmap", "image_panels", "signed_difference"]
