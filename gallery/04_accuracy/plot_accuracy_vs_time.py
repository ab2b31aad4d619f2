"""
Accuracy against time: flat, Gouraud and Phong on an ellipsoid
==============================================================

How much accuracy does each shading model buy for its time? shadekit tessellates an
ellipsoid (semi-axes 1.5, 1.0, 0.7; not a sphere, on which Phong shading would be
exact) at several levels, with the exact analytic normal at every vertex, renders it
flat, Gouraud and Phong, and compares every pixel with an exact reference: the
pixel's ray intersected with the analytic ellipsoid in float64 and the local model
evaluated there with the analytic normal.

This is a reduced sweep (five levels, a 320 x 240 image, five timed repeats after an
untimed first call) so that the script runs in seconds; ``shadekit bench accuracy
--out DIR`` runs the full one (see ``docs/accuracy.md``).

**How to read the figures.** The error maps: the exact picture, then each model's
picture over its error (largest channel, linear RGB, log colour scale; cyan marks the
silhouette pixels covered by only one of the two pictures, left out of the numbers).
The sweep: on the left, RMS error against the median time of the repeats, one curve
per model, each point labelled with its triangle count and a horizontal bar from the
fastest to the slowest repeat (on a shared machine times are noisy: read them within
the bars); lower and further left is better. In the middle, the share of visibly
wrong pixels; on the right, the error against the triangle count beside the slopes of
first- and second-order convergence.
"""

# %%
# Run a reduced sweep
# -------------------
# ``run_accuracy_sweep`` writes ``accuracy.csv``, ``accuracy.json`` and
# ``accuracy_vs_time.png`` into the output folder and returns the runs.
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyvista  # noqa: E402

from shadekit.bench.accuracy import accuracy_scene, reference_render, run_accuracy_sweep  # noqa: E402
from shadekit.pipeline import render  # noqa: E402

pyvista.OFF_SCREEN = True
out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)

# Timed repeats per level and model, after one untimed first call.
REPEATS = int(os.environ.get("SHADEKIT_GALLERY_REPEATS", "5"))  # SHADEKIT_GALLERY_REPEATS: fewer for the test suite's smoke run (its times are not read)
sweep = run_accuracy_sweep(out_dir, levels=(6, 12, 24, 48, 96), size=(320, 240), repeats=REPEATS, progress=False)
print(sweep.table())

# %%
# Where the error is, at a coarse level
# -------------------------------------
# At 528 triangles flat shading shows its facets everywhere, Gouraud smears the
# highlight over the facets around it (and loses its peak), Phong keeps the
# highlight and errs a little along the facet edges: its interpolated unit normals
# are not the ellipsoid's. The error (largest channel, linear RGB, on a log scale)
# is shown over the pixels both pictures cover; cyan marks silhouette pixels covered
# by only one of them, which the statistics leave out (drawn 2 pixels wide to show).
from matplotlib.colors import LogNorm  # noqa: E402

size = (320, 240)
scene = accuracy_scene(12, size=size)
reference = reference_render(scene)
frames = {model: render(scene, model) for model in ("flat", "gouraud", "phong")}
names = {"flat": "flat", "gouraud": "Gouraud", "phong": "Phong"}


def display(rgb):
    """Linear RGB -> sRGB-encoded for the screen (display only; the errors are linear)."""
    rgb = np.clip(rgb, 0, 1)
    return np.where(rgb <= 0.0031308, 12.92 * rgb, 1.055 * rgb ** (1 / 2.4) - 0.055)


figure, axes = plt.subplots(2, 4, figsize=(13, 5.6), layout="constrained")
axes[0, 0].imshow(display(reference.rgb))
axes[0, 0].set_title("exact reference (ray cast)")
axes[1, 0].axis("off")
axes[1, 0].text(0.0, 0.5, f"{len(scene.surfaces[0].prepared.triangles)} triangles, {size[0]}x{size[1]} px\n\n"
                "below: |render - reference|,\nlargest channel, linear RGB\n\n"
                "cyan: silhouette pixels\ncovered by one picture only", va="center", fontsize=10)
norm = LogNorm(vmin=1e-4, vmax=0.3)
magma = plt.get_cmap("magma").with_extremes(bad="black")
for column, (model, frame) in enumerate(frames.items(), start=1):
    both = frame.coverage & reference.coverage
    error = np.ma.masked_where(~both, np.maximum(np.abs(frame.rgb - reference.rgb).max(axis=-1), 1e-6))
    silhouette = np.zeros(size[::-1] + (4,))
    only_one = frame.coverage ^ reference.coverage
    only_one = only_one | np.roll(only_one, 1, axis=0) | np.roll(only_one, 1, axis=1)  # 2 px wide: visible
    silhouette[only_one & ~both] = (0.0, 0.9, 1.0, 1.0)
    run = next(r for r in sweep.runs if r.model == model and r.n_lat == 12)
    axes[0, column].imshow(display(frame.rgb))
    axes[0, column].set_title(names[model])
    shown = axes[1, column].imshow(error, cmap=magma, norm=norm)
    axes[1, column].imshow(silhouette, interpolation="nearest")
    axes[1, column].set_title(f"RMS {255 * run.rms:.2f} grey levels, {100 * run.delta_e_over_1:.1f} % with ΔE>1",
                              fontsize=9)
for axis in axes.ravel():
    axis.set_xticks([])
    axis.set_yticks([])
figure.colorbar(shown, ax=axes[1, 1:], shrink=0.8, label="error (linear RGB; 1/255 = 0.0039)")
figure.savefig(out_dir / "accuracy_error_maps.png", dpi=80)

# %%
# Error against time
# ------------------
# The figure ``run_accuracy_sweep`` wrote: RMS error against the median render time
# (log-log), the share of visibly different pixels (CIEDE2000 ΔE > 1), and the RMS
# error against the triangle count with first- and second-order slopes.
print(f"wrote {sweep.figure_path}, {sweep.csv_path}, {sweep.json_path}")
