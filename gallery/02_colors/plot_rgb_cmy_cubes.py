"""
The RGB and CMY cubes
=====================

The additive RGB model is a unit cube: black at the origin, the primaries
red, green and blue on the axes, their pairwise sums yellow (red + green),
cyan (green + blue) and magenta (red + blue) on the far corners, white
opposite black, and the greys on the diagonal between them.  The CMY model
of inks on white paper is the same cube read from the white corner:
``[C, M, Y] = [1, 1, 1] - [R, G, B]`` (cyan = white - red, ...).

**How to read this figure.** Each cube is drawn in its own colours, with its corners
named and their coordinates given; the arrows are its axes (R, G, B on the left; C, M,
Y on the right) and the grey line is the grey diagonal from black to white. The two
cubes are the same solid: the corner (1, 0, 0) is red in RGB and cyan in CMY.
"""

# %%
# Set up off-screen rendering and the output folder.
import os
from pathlib import Path

import pyvista

from shadekit.colors import cmy_to_rgb, rgb_to_cmy
from shadekit.colors.plots import plot_rgb_cmy_cubes

pyvista.OFF_SCREEN = True
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# %%
# The complement relations the cube shows: each secondary is white minus a
# primary, and mixing two primaries additively gives a secondary.
print("cyan = white - red:", rgb_to_cmy([1.0, 0.0, 0.0]))  # C=0, M=1, Y=1 -> cyan ink absent
print("cyan ink + yellow ink -> RGB", cmy_to_rgb([1.0, 0.0, 1.0]))  # green

# %%
# Draw both cubes, each coloured by its own colours.
plotter = plot_rgb_cmy_cubes(out / "rgb_cmy_cubes.png")
print("wrote", out / "rgb_cmy_cubes.png")
