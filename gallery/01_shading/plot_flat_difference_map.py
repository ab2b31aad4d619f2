"""
Where the course's flat shading and VTK's differ
================================================

The course evaluates flat shading once per face, with L and V at the face centroid.
VTK's flat setting keeps the face normal but takes L and V at every fragment. With
a directional light and no highlight the two coincide (shadekit matches VTK within
one grey level); with a point light and a highlight they do not. This map measures
by how much: on a coarse ellipsoid (large faces: L and V vary across each) and on
a fine mesh (small faces: almost no difference): the Stanford bunny when the shared
meshes are there, else pyvista's bundled ant (the script says which).

**How to read this figure.** One row per case: shadekit's flat picture, VTK's, and
the per-pixel difference between them (largest channel, grey levels of 255, silhouette
pixels left out and shown white). Every row's map uses the same colour bar, so the
rows compare directly: the first row is black (the models coincide under a
directional light without a highlight), the second bright inside every large face
(L and V taken at the centroid against per fragment), the third nearly black again
(small faces: the centroid is close to every fragment).
"""

# %%
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyvista as pv  # noqa: E402

import shadekit  # noqa: E402
from shadekit.compare import difference_stats, interior_mask  # noqa: E402
from shadekit.meshes import find_mesh  # noqa: E402
from shadekit.vtkref import render_fields, vtk_coverage, vtk_render  # noqa: E402

pv.OFF_SCREEN = True
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# The shared bunny (found beside the checkout or the working directory), else pyvista's ant.
fine_name, fine_mesh = find_mesh("stanford-bunny", substitute="ant", start=globals().get("__file__"))
fine_name = {"stanford-bunny": "bunny"}.get(fine_name, fine_name)
ellipsoid = pv.ParametricEllipsoid(1.5, 1.0, 0.7, u_res=24, v_res=14)

# %%
# The same mesh lit two ways (where the models coincide, and where they differ),
# then a fine mesh.
cases = {
    "ellipsoid, directional light, no highlight": shadekit.mesh_scene(ellipsoid, size=(320, 320), specular=False,
                                                                      point_light=False),
    "ellipsoid, point light with a highlight": shadekit.mesh_scene(ellipsoid, size=(320, 320)),
}
cases[f"{fine_name}, point light with a highlight"] = shadekit.mesh_scene(fine_mesh, size=(320, 320))

# %%
# Render and measure every case first, so that all rows share one colour scale.
results = []
for title, scene in cases.items():
    ours = render_fields(scene, shadekit.shade(scene, "flat"), shadekit.fields.FLAT_RGB)
    theirs = vtk_render(scene, "flat")
    interior = interior_mask(vtk_coverage(scene))
    stats = difference_stats(ours, theirs, interior)
    difference = np.abs(ours.astype(int) - theirs.astype(int)).max(axis=-1).astype(float)
    difference[~interior] = np.nan
    results.append((title, ours, theirs, difference, stats))
    print(title, stats)
top = max(4.0, max(np.nanmax(r[3]) for r in results))

# %%
fig, axes = plt.subplots(len(cases), 3, figsize=(11, 3.5 * len(cases)), layout="constrained")
for row, (title, ours, theirs, difference, stats) in zip(axes, results):
    row[0].imshow(ours)
    row[0].set_title(f"shadekit flat\n({title})", fontsize=9)
    row[1].imshow(theirs)
    row[1].set_title("VTK flat", fontsize=9)
    magma = plt.get_cmap("magma").with_extremes(bad="white")  # white: silhouette / background, not compared
    image = row[2].imshow(difference, cmap=magma, vmin=0, vmax=top)
    row[2].set_title(f"|shadekit - VTK|: max {stats['max']}, mean {stats['mean']},\n"
                     f"{100 * stats['within_1']:.2f} % within 1 level", fontsize=9)
for axis in axes.ravel():
    axis.set_axis_off()
fig.colorbar(image, ax=axes[:, 2], shrink=0.6, label="|difference|, grey levels of 255 (largest channel)")
fig.suptitle("Flat shading: the course's centroid rule against VTK's per-fragment L and V (one colour scale)")
fig.savefig(out / "flat_difference_map.png", dpi=90)
plt.close(fig)
