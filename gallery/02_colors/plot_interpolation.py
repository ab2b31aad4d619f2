"""
Interpolating colours in different models
=========================================

Blending two colours gives different results in different colour models.
The course's example: red and green halfway in RGB give (0.5, 0.5, 0), a
dark yellow, HSV (60, 1, 0.5); halfway in HSV they give HSV (60, 1, 1), the
full yellow (1, 1, 0).  RGB, CMY and YIQ are affine images of one another,
so they give the same blend; HSV and HLS go round the hue circle (on the
shorter arc), and a grey endpoint (no hue) borrows the other's hue.

**How to read this figure.** One column per pair of colours, one strip per model,
from t = 0 (left) to t = 1 (right); the black line marks t = 0.5 and its RGB value is
printed beside it. The RGB, CMY and YIQ strips are identical; the HSV and HLS strips
keep the colours saturated and pass through other hues on the way.
"""

# %%
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from shadekit.colors import interpolate, rgb_to_hsv
from shadekit.colors.plots import plot_interpolation_strips

out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# %%
red, green = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
for space in ("rgb", "cmy", "yiq", "hsv", "hls"):
    mid = interpolate(red, green, 0.5, space=space)
    print(f"{space}: RGB {mid.round(3)}  HSV {rgb_to_hsv(mid).round(3)}")

# %%
plot_interpolation_strips(out / "interpolation_strips.png")
print("wrote", out / "interpolation_strips.png")
