"""
Where the course's flat shading and VTK's differ
================================================

The course evaluates flat shading once per face, with L and V at the face centroid.
VTK's flat setting keeps the face normal but takes L and V at every fragment. With
a directional light and no highlight the two coincide (shadekit matches VTK within
one grey level); with a point light and a highlight they do not. This map measures
by how much: on a coarse ellipsoid (large faces: L and V vary across each) and on
the bunny (tiny faces: almost no difference) when the shared meshes are present.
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
from shadekit.vtkref import render_fields, vtk_coverage, vtk_render  # noqa: E402

pv.OFF_SCREEN = True
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

bunny = Path(globals().get("__file__", "plot.py")).resolve().parents[2].parent / "shared" / "meshes" / "stanford-bunny.obj"  # sphinx-gallery: no __file__, the cwd is the script's folder
ellipsoid = pv.ParametricEllipsoid(1.5, 1.0, 0.7, u_res=24, v_res=14)

# %%
# The same mesh lit two ways (where the models coincide, and where they differ),
# then a fine mesh.
cases = {
    "ellipsoid, directional light, no highlight": shadekit.mesh_scene(ellipsoid, size=(320, 320), specular=False,
                                                                      point_light=False),
    "ellipsoid, point light with a highlight": shadekit.mesh_scene(ellipsoid, size=(320, 320)),
}
if bunny.is_file():
    cases["bunny, point light with a highlight"] = shadekit.mesh_scene(pv.read(bunny), size=(320, 320))

# %%
fig, axes = plt.subplots(len(cases), 3, figsize=(11, 3.7 * len(cases)))
for row, (title, scene) in zip(axes, cases.items()):
    ours = render_fields(scene, shadekit.shade(scene, "flat"), shadekit.fields.FLAT_RGB)
    theirs = vtk_render(scene, "flat")
    interior = interior_mask(vtk_coverage(scene))
    stats = difference_stats(ours, theirs, interior)
    difference = np.abs(ours.astype(int) - theirs.astype(int)).max(axis=-1).astype(float)
    difference[~interior] = np.nan
    row[0].imshow(ours)
    row[0].set_title(f"shadekit flat\n({title})", fontsize=9)
    row[1].imshow(theirs)
    row[1].set_title("VTK flat", fontsize=9)
    image = row[2].imshow(difference, cmap="magma", vmin=0, vmax=max(4, np.nanmax(difference)))
    row[2].set_title(f"|difference| in grey levels\nmax {stats['max']}, mean {stats['mean']}, "
                     f"{100 * stats['within_1']:.2f} % within 1", fontsize=9)
    fig.colorbar(image, ax=row[2], fraction=0.046)
    print(title, stats)
for axis in axes.ravel():
    axis.set_axis_off()
fig.tight_layout()
fig.savefig(out / "flat_difference_map.png", dpi=90)
plt.close(fig)
