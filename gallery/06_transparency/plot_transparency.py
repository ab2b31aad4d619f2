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

**How to read these figures.** The first: one row per scene, shadekit's picture, VTK's
depth peeling and VTK's default, then shadekit's difference from each on one colour
bar in grey levels: the peeling column stays black, the default's does not. The
second: the linear and Kay vases, their difference (Kay hides more of the floor where
the vase turns away) and Kay's kt on the vase alone, then a glass sphere without and
with refraction. The third: the crossing planes drawn four ways, and below them which
plane is in front at each pixel: in depth order cyan and orange swap along the line
where the planes cross; the painter's order sorts whole triangles by their centres, so
its swap follows a triangle's edge instead, and one side of the crossing is wrong.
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

from shadekit.colors import srgb_encode  # noqa: E402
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
# Kay's kt is shown on the vase only (elsewhere not drawn), on the scale of its own
# range kt_min .. kt_max, so its drop toward the rim shows; Kay minus linear shows
# what that drop does to the picture.
sphere = glass_sphere(size=SIZE)
bent = trace_refraction(sphere)
straight = trace_refraction(sphere, refraction=False)
print(f"glass sphere: {int(bent.total_internal.sum())} total internal reflections, "
      f"{int(bent.capped.sum())} capped paths, at most {int(bent.hits.max())} hits per path")
kay_frame = render_transparent(vase_kay)
on_vase = (np.asarray(kay_frame.layers.surface_id) == 0).any(axis=0)
material = vase_kay.surfaces[0].material
kt_map = np.where(on_vase, kay_frame.kt, np.nan)
kay_minus_linear = rows[2][1].astype(int) - rows[1][1].astype(int)
signed = np.take_along_axis(kay_minus_linear, np.abs(kay_minus_linear).argmax(axis=-1)[..., None], axis=-1)[..., 0]
print(f"Kay's kt on the vase: {np.nanmin(kt_map):.2f} .. {np.nanmax(kt_map):.2f}, "
      f"median {np.nanmedian(kt_map):.2f}; Kay - linear: {signed.min()} .. {signed.max()} grey levels")
fig = plt.figure(figsize=(15, 7.6), layout="constrained")
grid = fig.add_gridspec(2, 4)
axes = {name: fig.add_subplot(grid[r, c]) for name, (r, c) in
        {"linear": (0, 0), "kay": (0, 1), "difference": (0, 2), "kt": (0, 3), "straight": (1, 2),
         "bent": (1, 3)}.items()}
axes["profile"] = fig.add_subplot(grid[1, :2])
axes["linear"].imshow(rows[1][1])
axes["linear"].set_title(f"vase, linear: kt = {material.kt_max:g} everywhere", fontsize=10)
axes["kay"].imshow(rows[2][1])
axes["kay"].set_title(f"vase, Kay: kt {material.kt_min:g} at the rim .. {material.kt_max:g} facing you",
                      fontsize=10)
limit = max(8, int(np.abs(signed).max()))
shown = axes["difference"].imshow(np.where(on_vase, signed, np.nan), cmap="RdBu_r", vmin=-limit, vmax=limit)
axes["difference"].set_title("Kay - linear (largest channel):\nthe rim hides more of what is behind", fontsize=10)
fig.colorbar(shown, ax=axes["difference"], shrink=0.8, label="signed grey levels")
# kt on the vase alone, cropped to it; the white line is the profile's row.
vase_rows, vase_columns = np.nonzero(on_vase)
r0, r1, c0, c1 = vase_rows.min(), vase_rows.max() + 1, vase_columns.min(), vase_columns.max() + 1
widest = int(np.argmax(on_vase.sum(axis=1)))
viridis = plt.get_cmap("viridis").with_extremes(bad=(0.85, 0.85, 0.85))
shown = axes["kt"].imshow(kt_map[r0:r1, c0:c1], cmap=viridis, vmin=material.kt_min, vmax=material.kt_max,
                          extent=(c0, c1, r1, r0))
axes["kt"].axhline(widest + 0.5, color="white", lw=1)
axes["kt"].set_title("Kay's kt of the visible vase fragment\n(grey: not the vase)", fontsize=10)
fig.colorbar(shown, ax=axes["kt"], shrink=0.8, label="kt (0 opaque .. 1 clear)")
columns_on = np.flatnonzero(on_vase[widest])
axes["profile"].plot(columns_on, kt_map[widest, columns_on], color="tab:green", marker=".", lw=1.2,
                     label="Kay's kt along the white line")
axes["profile"].axhline(material.kt_max, color="tab:blue", ls="--", lw=1.2, label=f"linear kt = {material.kt_max:g}")
axes["profile"].axhline(material.kt_min, color="0.4", ls=":", lw=1, label=f"kt_min = {material.kt_min:g}")
axes["profile"].set(xlabel="pixel column across the vase's widest row", ylabel="kt", ylim=(0, 1),
                    title="kt falls from kt_max where the vase faces you to kt_min at its silhouette")
axes["profile"].legend(loc="center", fontsize=9, ncols=3)
axes["profile"].grid(alpha=0.3)
axes["straight"].imshow(straight.to_uint8())
axes["straight"].set_title("glass sphere, straight through\n(no refraction)", fontsize=10)
axes["bent"].imshow(bent.to_uint8())
axes["bent"].set_title("glass sphere, refracted (n = 1.5):\nthe floor seen upside down", fontsize=10)
for name, ax in axes.items():
    if name != "profile":
        ax.set_axis_off()
fig.suptitle("Kay's transparency thickens the vase at its rim; refraction needs rays")
fig.savefig(out_dir / "transparency_kay_and_refraction.png", dpi=80)

# %%
# Where the painter's algorithm fails: interpenetrating planes
# ------------------------------------------------------------
# Sorting whole triangles by their centres puts one triangle behind the other
# wherever they overlap; per-pixel depth order (and VTK's depth peeling) swaps them along the
# line where they cross. VTK's vtkDepthSortPolyData makes the painter's mistake too.
# Both planes have the same material, so the bottom row colours each pixel by the
# plane that is in front: plane A (cyan) or plane B (orange).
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

layers = render_transparent(crossing).layers
face, depth = np.asarray(layers.face_id), np.asarray(layers.depth)
half = len(crossing.surfaces[0].prepared.triangles) // 2  # faces [0, half) are plane A
triangles = crossing.surfaces[0].prepared.points[crossing.surfaces[0].prepared.triangles]
centres = np.c_[triangles.mean(axis=1), np.ones(len(triangles))] @ crossing.camera.view_matrix().T
centre_distance = -centres[:, 2]  # the painter's key: distance of the triangle's centre along the view
present = face >= 0
front_depth = np.where(present[0], face[0], -1)  # layer 0 is the nearest fragment
key = np.where(present, centre_distance[np.maximum(face, 0)], np.inf)
front_painter = np.where(present.any(axis=0), np.take_along_axis(face, key.argmin(axis=0)[None], axis=0)[0], -1)
plane_colours = {"A": (0.2, 0.75, 1.0), "B": (1.0, 0.55, 0.1)}


def front_plane_image(front):
    image = np.full(front.shape + (3,), 0.12)
    image[(front >= 0) & (front < half)] = plane_colours["A"]
    image[front >= half] = plane_colours["B"]
    image[(present.sum(axis=0) == 1)] *= 0.55  # one plane only: no order to get wrong (darker)
    return image


def display(image):
    """uint8 linear RGB -> sRGB-encoded for the screen (brighter darks; display only)."""
    return srgb_encode(image / 255.0)


fig, axes = plt.subplots(2, 4, figsize=(15, 7.6), constrained_layout=True)
for ax, (image, label) in zip(axes[0], ((depth_order, "shadekit, per-pixel depth order"),
                                        (vtk_peeled, "VTK depth peeling"), (painter, "shadekit, painter's order"),
                                        (vtk_sorted, "VTK vtkDepthSortPolyData"))):
    ax.imshow(display(image))
    ax.set_title(f"{label}\n(sRGB-encoded for display)", fontsize=10)
axes[1, 0].imshow(front_plane_image(front_depth))
axes[1, 0].set_title("front plane, per-pixel depth order:\nA and B swap where they cross", fontsize=10)
axes[1, 1].imshow(front_plane_image(front_painter))
axes[1, 1].set_title("front plane, painter's order: whole triangles\nby their centres, wrong on one side", fontsize=10)
difference = levels(painter, depth_order)
magma = plt.get_cmap("magma").with_extremes(bad=(0.85, 0.85, 0.85))
shown = axes[1, 2].imshow(np.where(present.any(axis=0), difference, np.nan), cmap=magma, vmin=0,
                          vmax=max(4, int(difference.max())))
axes[1, 2].set_title(f"|painter's - depth order|: max {difference.max()}\n(grey: no plane)", fontsize=10)
fig.colorbar(shown, ax=axes[1, 2], shrink=0.8, label="grey levels of 255 (largest channel)")
axes[1, 3].legend(handles=[plt.Rectangle((0, 0), 1, 1, color=plane_colours["A"], label="plane A in front"),
                           plt.Rectangle((0, 0), 1, 1, color=plane_colours["B"], label="plane B in front"),
                           plt.Rectangle((0, 0), 1, 1, color=np.multiply(plane_colours["A"], 0.55),
                                         label="darker: one plane only"),
                           plt.Rectangle((0, 0), 1, 1, color=np.multiply(plane_colours["B"], 0.55),
                                         label="(no order to get wrong)")],
                  loc="center", fontsize=10, frameon=False)
for ax in axes.ravel():
    ax.set_axis_off()
fig.suptitle("The painter's order fails where planes cut through each other: the wrong plane is in front on one side")
fig.savefig(out_dir / "transparency_painter_failure.png", dpi=80)
plt.close("all")
