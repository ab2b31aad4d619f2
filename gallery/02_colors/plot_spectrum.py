"""
The visible spectrum, V(lambda) and the chromaticity diagram
============================================================

Spectral colours are computed colorimetrically: the CIE 1931 colour
matching functions give each wavelength's XYZ; the sRGB matrix gives
linear RGB, with a negative channel because every spectral colour lies
outside the sRGB triangle; adding the least white that makes all channels
non-negative brings it into gamut without changing its hue (dominant
wavelength); it is then scaled to a maximum channel of 1 and sRGB-encoded.
The eye's sensitivity, V(lambda), peaks at 555 nm (yellow-green).

On the CIE xy diagram the dominant wavelength of a colour is where the ray
from white through the colour meets the spectral locus, and the excitation
purity the ratio of the two distances; purples, whose ray meets the line
of purples, are reported by their complementary wavelength, negative.

**How to read the spectrum figure.** The top strip is the faithful one (add white):
its triangles mark the seams where the channel that needed the most white changes,
and its pink-crimson end is correct, not a bug: the displayable colours whose
dominant wavelength is above 611 nm (the sRGB red primary's) lie between red and
magenta. The second strip clips instead, as most rainbows on screens do: no pink end,
but every wavelength above 611 nm becomes the same red and hues shift. The third
strip gives each wavelength the brightness of equal-power light, V(lambda), which the
bottom plot draws. **The diagram** is the xy horseshoe with the sRGB triangle; each
marked colour's ray from white shows its dominant wavelength and purity.
"""

# %%
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np

from shadekit.colors import dominant_wavelength, excitation_purity
from shadekit.colors.plots import plot_chromaticity_diagram, plot_spectrum

out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# %%
# The sRGB primaries and secondaries: dominant (or, negative, complementary)
# wavelength and purity.
names = ["red", "green", "blue", "cyan", "magenta", "yellow"]
rgb = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 1, 1], [1, 0, 1], [1, 1, 0]], dtype=float)
for name, wl, p in zip(names, dominant_wavelength(rgb), excitation_purity(rgb)):
    print(f"{name:8s} {wl:8.1f} nm  purity {p:.3f}")

# %%
plot_spectrum(out / "spectrum.png")

# %%
plot_chromaticity_diagram(out / "chromaticity_diagram.png")
print("wrote", out / "spectrum.png", "and", out / "chromaticity_diagram.png")
