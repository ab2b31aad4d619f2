"""
Transparency: linear and Kay compositing, refraction, and which VTK mode is right
==================================================================================

shadekit keeps every fragment of every pixel (front and back faces), sorts them by
depth and composites them back to front with the course's rule
``I = (1 - kt) I1 + kt I2``, from the background. The linear model has one ``kt`` per
material; Kay's model makes ``kt`` fall from ``kt_max`` where the surface faces the
viewer to ``kt_min`` at its silhouette, so a glass vase looks thicker at its rim.
Refraction needs rays: a float64 ray tracer bends them by Snell's law, and a glass
sphere then shows the floor upside down, where the straight-through picture shows
it undistorted.

VTK draws the same scenes three ways. **Depth peeling**
(``enable_depth_peeling(n >= ceil(L/2), 0.0)``) is depth-ordered and agrees with
shadekit within 2 grey levels: it is the right mode. **pyvista's default** (depth
peeling off) runs VTK's order-independent blend, a weighted average that ignores
which layer is in front: wrong by up to 30 levels once the layers differ in colour.
``vtkDepthSortPolyData`` is the painter's algorithm, right only while triangles do
not interpenetrate.
"""

# %%
# Scenes and renders
# ------------------
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyvista  # noqa: E402

from shadekit.pipeline import render  # noqa: E402
from shadekit.transparency import render_transparent  # noqa: E402
from shadekit.transparency.refraction import trace_refraction  # noqa: E402
from shadekit.transparency.scenes import crossing_planes, glass_sphere, glass_vase, layered_planes  # noqa: E402
from shadekit.transparency.vtk_translucent import vtk_translucent  # noqa: E402

pyvista.OFF_SCREEN = True
out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)
SIZE = (160, 160)


def levels(ours, theirs):
    """Largest per-channel difference in grey levels (0-255)."""
    return np.abs(ours.astype(int) - theirs.astype(int)).max(axis=-1)


rows = []
planes = layered_planes(6, size=SIZE)
vase_linear, vase_kay = glass_vase(size=SIZE, kay=False), glass_vase(size=SIZE, kay=True)
for title, scene in (("6 planes, linear kt", planes), ("vase, linear kt", vase_linear), ("vase, Kay's kt", vase_kay)):
    ours = render(scene).to_uint8()
    peeled, oit = vtk_translucent(scene, "peeling"), vtk_translucent(scene, "oit")
    rows.append((title, ours, peeled, oit))
    print(f"{title:20s} vs depth peeling: max {levels(ours, peeled).max():3d} levels; "
          f"vs VTK default (OIT): max {levels(ours, oit).max():3d}")

# %%
# shadekit beside VTK's depth peeling and VTK's default
# -----------------------------------------------------
# The difference maps share one colour scale (grey levels). Depth peeling stays
# within 2 levels everywhere (8-bit intermediates); the default blend does not.
fig, axes = plt.subplots(3, 5, figsize=(16, 10), constrained_layout=True)
for r, (title, ours, peeled, oit) in enumerate(rows):
    for c, (image, label) in enumerate(((ours, f"shadekit: {title}"), (peeled, "VTK depth peeling (right)"),
                                        (oit, "VTK default OIT (not depth-ordered)"))):
        axes[r, c].imshow(image)
        axes[r, c].set_title(label, fontsize=9)
    for c, (theirs, label) in enumerate(((peeled, "shadekit - peeling"), (oit, "shadekit - OIT")), start=3):
        difference = levels(ours, theirs)
        shown = axes[r, c].imshow(difference, cmap="magma", vmin=0, vmax=30)
        axes[r, c].set_title(f"|{label}|: max {difference.max()}, mean {difference.mean():.2f}", fontsize=9)
for ax in axes.ravel():
    ax.set_axis_off()
fig.colorbar(shown, ax=axes[:, 3:], shrink=0.6, label="grey levels")
fig.suptitle("Depth peeling is the VTK mode that is right; pyvista's default OIT ignores depth order")
fig.savefig(out_dir / "transparency_vs_vtk.png", dpi=80)

# %%
# Linear against Kay, and refraction through a glass sphere
# ---------------------------------------------------------
sphere = glass_sphere(size=SIZE)
bent = trace_refraction(sphere)
straight = trace_refraction(sphere, refraction=False)
print(f"glass sphere: {int(bent.total_internal.sum())} total internal reflections, "
      f"{int(bent.capped.sum())} capped paths, at most {int(bent.hits.max())} hits per path")
kt_map = render(vase_kay).kt
fig, axes = plt.subplots(1, 5, figsize=(17, 3.8), constrained_layout=True)
panels = [(rows[1][1], "vase, linear kt = 0.75"), (rows[2][1], "vase, Kay: kt 0.1 (rim) .. 0.75"),
          (None, "Kay's kt of the visible fragment"), (straight.to_uint8(), "glass sphere, straight through"),
          (bent.to_uint8(), "glass sphere, refracted (n = 1.5)")]
for ax, (image, label) in zip(axes, panels):
    if image is None:
        shown = ax.imshow(kt_map, cmap="viridis", vmin=0, vmax=1)
        fig.colorbar(shown, ax=ax, shrink=0.8)
    else:
        ax.imshow(image)
    ax.set_title(label, fontsize=9)
    ax.set_axis_off()
fig.savefig(out_dir / "transparency_kay_and_refraction.png", dpi=80)

# %%
# Where the painter's algorithm fails: interpenetrating planes
# ------------------------------------------------------------
# Sorting whole triangles by their centres puts one plane behind the other
# everywhere; per-pixel depth order (and VTK's depth peeling) swaps them along the
# line where they cross. VTK's vtkDepthSortPolyData makes the painter's mistake too.
crossing = crossing_planes(size=SIZE)
depth_order = render(crossing).to_uint8()
painter = render_transparent(crossing, order="painter").to_uint8()
vtk_sorted, vtk_peeled = vtk_translucent(crossing, "sorted"), vtk_translucent(crossing, "peeling")
for label, ours, theirs in (("painter's vs vtkDepthSortPolyData", painter, vtk_sorted),
                            ("depth order vs depth peeling", depth_order, vtk_peeled),
                            ("painter's vs depth order", painter, depth_order)):
    difference = levels(ours, theirs)
    print(f"crossing planes, {label}: {int(np.sum(difference > 1))} of {difference.size} pixels more than "
          f"1 level apart, max {difference.max()} (silhouette pixels included)")
fig, axes = plt.subplots(1, 5, figsize=(17, 3.8), constrained_layout=True)
for ax, (image, label) in zip(axes, ((depth_order, "shadekit, per-pixel depth order"),
                                     (vtk_peeled, "VTK depth peeling"), (painter, "shadekit, painter's order"),
                                     (vtk_sorted, "VTK vtkDepthSortPolyData"))):
    ax.imshow(image)
    ax.set_title(label, fontsize=9)
difference = levels(painter, depth_order)
shown = axes[4].imshow(difference, cmap="magma", vmin=0, vmax=30)
axes[4].set_title(f"|painter's - depth order|: max {difference.max()}", fontsize=9)
fig.colorbar(shown, ax=axes[4], shrink=0.8, label="grey levels")
for ax in axes:
    ax.set_axis_off()
fig.savefig(out_dir / "transparency_painter_failure.png", dpi=80)
plt.close("all")
