"""
The HSV hexcone and the HLS double hexcone
==========================================

Smith's HSV model is a hexagonal cone: black at the apex (V = 0), the
brightest colours on the hexagonal base (V = 1) with white in its centre,
the greys on the axis (S = 0) and the pure hues on the rim (S = 1), hue H
the angle round the axis (0 red, 120 green, 240 blue; complements 180
degrees apart).  The HLS double hexcone puts black and white at the two
apexes and the pure hues and their complements on the widest hexagon, at
L = 0.5 and S = 1.

The solids are drawn translucent so the inside shows: the grey axis, rings
at fixed V (or L), the complementary pairs as chords through the axis, and
two paths between the same orange and blue: the straight RGB interpolation
(white), which cuts through the inside near the greys, and the HSV / HLS
interpolation (black), which turns round the axis on the shorter arc.
The second figure cuts the solids at fixed V and L.

**How to read these figures.** In the solids, follow the labelled corners round the
rim for hue (0 red to 300 magenta), the grey axis from black to white for V or L, the
labelled rings for levels, and the grey chords for complements (each passes through
the axis to the opposite hue). The white tube is the RGB path from orange to blue,
which passes near the grey axis (a dull middle); the black tube is the HSV or HLS path,
which stays on the outside and goes round by the shorter arc. In the slices, each
hexagon is one level: grey in the centre, full saturation on its rim.
"""

# %%
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import pyvista

from shadekit.colors import interpolate, rgb_to_hsv
from shadekit.colors.plots import plot_hexcone_slices, plot_hexcones

pyvista.OFF_SCREEN = True
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# %%
# The two midpoints differ: the RGB midpoint is a desaturated grey-pink,
# the HSV one keeps full saturation and brightness and lands in magenta.
orange, blue = (1.0, 0.55, 0.1), (0.1, 0.35, 0.9)
for space in ("rgb", "hsv"):
    mid = interpolate(orange, blue, 0.5, space=space)
    print(space, "midpoint RGB", mid.round(3), "HSV", rgb_to_hsv(mid).round(3))

# %%
# The two solids.
plot_hexcones(out / "hexcones.png", path_colours=(orange, blue))

# %%
# Slices at fixed V (hexcone) and fixed L (double hexcone).
plot_hexcone_slices(out / "hexcone_slices.png")
print("wrote", out / "hexcones.png", "and", out / "hexcone_slices.png")
