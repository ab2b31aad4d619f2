"""
The course's models inside VTK's renderer
=========================================

VTK's OpenGL renderer lights every fragment with its own model: its "Gouraud" is its
Phong, and its flat takes L and V at each fragment. With shader replacements
(``vtk_render(scene, model, shader="course")``, or ``mesh.shadekit.course_shading(actor,
scene)`` on any pyvista actor) VTK draws the course's models instead: flat lit once at
the face centroid, the true Gouraud (the model evaluated per vertex in the vertex
shader, colours interpolated), Phong with the lum gate, the clamped attenuation, several
coloured lights, Blinn, and Kay's transparency. The GLSL is the one formula of
shadekit's kernels, line for line, so VTK's pixels become shadekit's.

**How to read this figure.** One row per scene and model: a coarse sphere (12 x 8
facets) under a point light with a highlight, flat and Gouraud; pyvista's airplane,
Gouraud. Columns: VTK's built-in shading, VTK with the course's shaders, shadekit's
software render, then two signed difference maps in grey levels (red: VTK brighter,
blue: darker). VTK's built-in shading differs from the course's by tens of levels (the
Gouraud rows lose the highlight VTK keeps; flat shows L and V varying inside a facet);
the course shader differs from shadekit by at most one level, the rounding of float32
against float64, on the interior pixels counted in each title.
"""

# %%
# Three renders of each scene
# ---------------------------
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyvista as pv  # noqa: E402

import shadekit as sk  # noqa: E402
from shadekit.course_shader import agreement, interior_pixels  # noqa: E402
from shadekit.vtkref import vtk_coverage, vtk_render  # noqa: E402

pv.OFF_SCREEN = True
out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)
SIZE = (200, 160)

light = sk.PointLight((1.5, 1.0, 2.5), attenuation=(1.0, 0.05, 0.0))
sphere = sk.Surface(pv.Sphere(theta_resolution=12, phi_resolution=8),
                    sk.Material(color=(0.85, 0.45, 0.3), ka=0.1, kd=0.6, ks=0.3, shininess=30))
sphere_scene = sk.Scene([sphere], [light], sk.Camera((0, 0, 3.5)), size=SIZE)
framed = sk.mesh_scene(pv.examples.load_airplane(), size=SIZE)
airplane = sk.Surface(framed.surfaces[0].mesh, sk.Material(color=(0.8, 0.7, 0.6), ka=0.1, kd=0.5, ks=0.35,
                                                           shininess=40))
airplane_light = sk.PointLight(tuple(np.array(framed.camera.position) * 0.7 + (300.0, 200.0, 0.0)),
                               attenuation=(0.5, 0.0005, 0.0))
airplane_scene = sk.Scene([airplane], [airplane_light], framed.camera, size=SIZE)

rows = []
for title, scene, model in (("coarse sphere, flat", sphere_scene, "flat"),
                            ("coarse sphere, Gouraud", sphere_scene, "gouraud"),
                            ("airplane, Gouraud", airplane_scene, "gouraud")):
    frame = sk.render(scene, model)
    ours = frame.to_uint8()
    builtin = vtk_render(scene, model)
    course = vtk_render(scene, model, shader="course")
    where = interior_pixels(frame.coverage & vtk_coverage(scene), frame.surface_id)
    stats = agreement(course, ours, where)
    rows.append((title, builtin, course, ours, where, stats, agreement(builtin, ours, where)))
    print(f"{title}: course shader within 1 level on {100 * stats['within_1']:.2f} % of {stats['pixels']} interior "
          f"pixels, max {stats['max']}; VTK built-in max {rows[-1][-1]['max']}")


def signed(first, second, where):
    """first - second in grey levels, the channel of largest magnitude; NaN off ``where``."""
    difference = first.astype(int) - second.astype(int)
    index = np.abs(difference).argmax(axis=-1)[..., None]
    out = np.take_along_axis(difference, index, axis=-1)[..., 0].astype(float)
    out[~where] = np.nan
    return out


# %%
# The figure
# ----------
figure, axes = plt.subplots(len(rows), 5, figsize=(15, 3.2 * len(rows)), layout="constrained")
cmap = plt.get_cmap("RdBu_r").with_extremes(bad=(0.25, 0.25, 0.25))  # grey: not an interior pixel
for row, (title, builtin, course, ours, where, stats, builtin_stats) in zip(axes, rows):
    for ax, image, label in zip(row[:3], (builtin, course, ours),
                                ("VTK built-in", "VTK + course shader", "shadekit render")):
        ax.imshow(image)
        ax.set_title(f"{title}\n{label}", fontsize=9)
    far = row[3].imshow(signed(builtin, ours, where), cmap=cmap, vmin=-32, vmax=32)
    row[3].set_title(f"VTK built-in - shadekit\nmax {builtin_stats['max']} levels", fontsize=9)
    near = row[4].imshow(signed(course, ours, where), cmap=cmap, vmin=-2, vmax=2)
    row[4].set_title(f"course shader - shadekit: max {stats['max']},\n{100 * stats['within_1']:.2f} % of "
                     f"{stats['pixels']:,} interior px within 1", fontsize=9)
    figure.colorbar(far, ax=row[3], shrink=0.8, label="signed grey levels")
    figure.colorbar(near, ax=row[4], shrink=0.8, label="signed grey levels", ticks=[-2, -1, 0, 1, 2])
    for ax in row:
        ax.set_axis_off()
figure.suptitle("VTK drawing the course's models through shader replacements, against shadekit's pixels")
figure.savefig(out_dir / "course_shader.png", dpi=90)
