"""
Refraction in the picture: a glass sphere over six coloured strips
==================================================================

Compositing a transparent surface straight through shows, at every pixel, what lies
on the incident ray behind it. Glass bends the ray (Snell: ``sin i / sin r = n2 / n1``),
so a glass sphere shows other strips than the ones behind it, upside down, and the
sky where the bent rays leave upward. ``render`` traces the transmitted rays in
float64 through every refracting layer, only from the pixels that see the glass
(``frame.traced``), and composites what they reach with ``I = (1 - kt) I1 + kt I2``.

**How to read this figure.** Left: the refractive index set to 1, light straight
through: each strip continues behind the sphere. Middle: n = 1.5, the rays bent: the
ball acts as a lens and the strip order inside it is reversed. Right: the pixels
whose light was traced (white), all on the sphere and nowhere else; the title gives
their count.
"""

# %%
# Straight through and bent
# -------------------------
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import shadekit as sk  # noqa: E402
from shadekit.transparency.scenes import glass_over_strips  # noqa: E402

out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)

size = (360, 270)
straight = sk.render(glass_over_strips(size=size, refractive_index=1.0), "phong")
bent = sk.render(glass_over_strips(size=size, refractive_index=1.5), "phong")
print(sk.plan(glass_over_strips(size=size)))

# %%
# The two pictures and the traced pixels
# --------------------------------------
figure, axes = plt.subplots(1, 3, figsize=(13, 3.9))
axes[0].imshow(straight.to_uint8())
axes[0].set_title("n = 1: composited straight through", fontsize=11)
axes[1].imshow(bent.to_uint8())
axes[1].set_title("n = 1.5: rays traced through the glass (Snell)", fontsize=11)
axes[2].imshow(bent.traced, cmap="gray", vmin=0, vmax=1)
axes[2].set_title(f"traced pixels: {int(bent.traced.sum()):,} of {bent.traced.size:,}", fontsize=11)
for ax in axes:
    ax.set_axis_off()
figure.suptitle("A glass sphere over six strips: what refraction changes", fontsize=13)
figure.tight_layout()
figure.savefig(out_dir / "refraction_strips.png", dpi=90)
plt.close(figure)
