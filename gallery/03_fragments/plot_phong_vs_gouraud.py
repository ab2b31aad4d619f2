"""
Phong versus Gouraud, per fragment
==================================

shadekit rasterizes the scene itself and shades every pixel three ways: flat (one
colour per face), the course's true Gouraud (colours computed at the vertices and
interpolated) and Phong (normals interpolated, the model evaluated at every
fragment). VTK's OpenGL backend only does the last one, for both its "Gouraud" and
"Phong" settings, so shadekit's Phong is compared with VTK's Phong pixel for pixel.

The plane's highlight falls inside one large facet: Gouraud loses it, Phong keeps it.

**How to read this figure.** Top row: shadekit's flat, Gouraud and Phong pictures of
the same fragments. Bottom row: VTK's Phong, then shadekit's Phong minus VTK's (signed
grey levels: white means equal, and almost every pixel is), then how much brighter
Phong is than Gouraud: the bright spot on the plane is the highlight Gouraud cannot
show, because no vertex of that large facet sees it.
"""

# %%
# Render the built-in scene four ways
# -----------------------------------
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyvista  # noqa: E402

from shadekit.scenes import default_scene  # noqa: E402
from shadekit.pipeline import render  # noqa: E402
from shadekit.vtkref import vtk_render  # noqa: E402

pyvista.OFF_SCREEN = True
out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)

scene = default_scene((400, 300))
frames = {model: render(scene, model) for model in ("flat", "gouraud", "phong")}
vtk_phong = vtk_render(scene, "phong")

# %%
# Where do shadekit's Phong and VTK's differ?
# -------------------------------------------
# Silhouette pixels (where float32 rounding on the GPU decides coverage) are left out
# of the statistics; everywhere else the difference is at most one grey level.
ours = frames["phong"].to_uint8()
difference = ours.astype(int) - vtk_phong.astype(int)
covered = frames["phong"].coverage
interior = covered.copy()
for axis, shift in ((0, 1), (0, -1), (1, 1), (1, -1)):
    interior &= np.roll(frames["phong"].surface_id, shift, axis=axis) == frames["phong"].surface_id
largest = np.abs(difference).max(axis=-1)
within_1 = float(np.mean(largest[interior] <= 1))
print(f"shadekit Phong vs VTK Phong: {within_1:.4%} of {interior.sum()} interior pixels within 1 grey level, "
      f"max {largest[interior].max()}")
gouraud_loss = frames["phong"].rgb - frames["gouraud"].rgb

# %%
# The figure
# ----------
# Every panel the same size, in a fixed grid; the two maps' colour bars sit in the
# gutters beside them, so they take no width from the pictures (the rows line up).
fig = plt.figure(figsize=(13, 7.6))
left, bottom, width, height = (0.01, 0.335, 0.66), (0.52, 0.045), 0.28, 0.385
axes = np.array([[fig.add_axes((x, y, width, height)) for x in left] for y in bottom])
panels = [
    (frames["flat"].to_uint8(), "shadekit flat (per face, Mach bands)"),
    (frames["gouraud"].to_uint8(), "shadekit Gouraud (colours interpolated)"),
    (ours, "shadekit Phong (normals interpolated)"),
    (vtk_phong, 'VTK "Phong" (= VTK "Gouraud": per fragment)'),
]
for ax, (image, title) in zip(axes.ravel()[:4], panels):
    ax.imshow(image)
    ax.set_title(title, fontsize=10)
ax = axes[1, 1]
shown = ax.imshow(np.where(covered, largest * np.sign(difference.sum(axis=-1)), np.nan), cmap="RdBu_r", vmin=-2, vmax=2)
ax.set_title(f"shadekit Phong − VTK Phong (grey levels)\n{within_1:.3%} of interior pixels within 1", fontsize=10)
fig.colorbar(shown, cax=fig.add_axes((left[1] + width + 0.004, bottom[1] + 0.05, 0.008, height - 0.1)),
             label="signed grey levels").ax.tick_params(labelsize=8)
ax = axes[1, 2]
loss = np.where(covered, 255 * gouraud_loss.max(axis=-1), np.nan)
shown = ax.imshow(loss, cmap="magma", vmin=0)
ax.set_title("Phong − Gouraud (grey levels): the highlight\nGouraud loses inside the plane's facet", fontsize=10)
fig.colorbar(shown, cax=fig.add_axes((left[2] + width + 0.004, bottom[1] + 0.05, 0.008, height - 0.1)),
             label="grey levels").ax.tick_params(labelsize=8)
for ax in axes[1, 1:]:
    ax.set_facecolor("black")  # uncovered pixels
for ax in axes.ravel():
    ax.set_xticks([])
    ax.set_yticks([])
path = out_dir / "phong_vs_gouraud.png"
fig.savefig(path, dpi=100)
print(f"wrote {path}")
