"""
Shadow volumes over the scene
=============================

The course's figure, computed: a light and the silhouette edges of a caster (seen
from the light) define shadow polygons, extruded away from the light; a point is in
shadow where a view ray has entered more of them than it has left. The polygons are
drawn translucent over the scene as VTK lights it: orange where a polygon faces the
viewer (crossing it adds its multiplicity), blue where it faces away (crossing it
subtracts), the silhouette in red, the point light as a small yellow ball. For the
picture the polygons stop a little past the floor; the volumes shadekit counts with
reach past the whole scene.

shadekit counts every edge with its multiplicity (Aldridge and Woods 2004), so the
bunny, whose base has holes, needs no special case: its open boundary is a
silhouette of multiplicity 1, an edge between a lit and an unlit face one of 2.
Printed below each picture: how z-pass counting agrees with ray-cast ground truth.

**How to read this figure.** The title says how many silhouette edges the caster
has seen from the light (the yellow ball, labelled). The key in the lower left names
the colours: follow a view ray from the eye to a floor point; each orange sheet it
passes adds one, each blue sheet subtracts one; where the count is above zero when it
reaches the floor, the floor is in shadow. The sheets start at the red silhouette and
run away from the light, so the shadow on the floor lies between their ends.
"""

# %%
import os
import time
from pathlib import Path

import pyvista as pv

from shadekit.meshes import find_mesh
from shadekit.scene import Scene
from shadekit.shadows.figures import shadow_volume_figure
from shadekit.shadows.masks import pixel_shadows, visible_surface
from shadekit.shadows.scenes import caster_over_plane

pv.OFF_SCREEN = True
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# %%
# The scenes: a sphere, and the bunny (from the shared meshes, else pyvista's bundled
# ant, which has holes too), over a plane, lit by a point light.
view = {"size": (640, 480), "camera_position": (7.0, -9.5, 4.0), "light": "point",
        "light_position": (-2.4, -1.2, 4.8)}
scenes = {"sphere": caster_over_plane(gap=1.0, **view)}
caster_name, caster = find_mesh("stanford-bunny", substitute="ant", start=globals().get("__file__"))
caster_name = {"stanford-bunny": "bunny"}.get(caster_name, caster_name)
scenes[caster_name] = caster_over_plane(caster, y_up=True, gap=0.0, **{**view, "camera_position": (3.6, -5.0, 2.6)})

# %%
# Draw: the scene lit by VTK (one scene light, as ``vtk_render`` sets it up), the
# caster's shadow polygons split by facing, its silhouette, the light
# (:func:`shadekit.shadows.figures.shadow_volume_figure`).
for name, scene in scenes.items():
    plotter = shadow_volume_figure(scene, name=name, outlines=name == "sphere")
    path = out / f"shadow_volumes_{name}.png"
    plotter.screenshot(path)
    plotter.close()
    print(f"{name} -> {path.name}")

# %%
# The same scenes counted per pixel (z-pass, the viewer-in-volume count included),
# against shadow rays from every visible point (320 x 240 pixels).
for name, scene in scenes.items():
    small = Scene(scene.surfaces, scene.lights, scene.camera, size=(320, 240))
    seen = visible_surface(small)
    timings = {}
    for method in ("zpass", "raycast"):
        start = time.perf_counter()
        timings[method] = (pixel_shadows(small, seen.positions, seen.coverage, method=method),
                           time.perf_counter() - start)
    zpass, truth = timings["zpass"][0], timings["raycast"][0]
    wrong = (zpass.mask != truth.mask).sum() / seen.coverage.sum()
    print(f"{name}: {100 * truth.mask.sum() / seen.coverage.sum():.1f} % of covered pixels in shadow; z-pass "
          f"misclassifies {100 * wrong:.3f} %; z-pass {timings['zpass'][1]:.3f} s, ray casting "
          f"{timings['raycast'][1]:.3f} s")
