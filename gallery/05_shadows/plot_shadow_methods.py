"""
Shadow volumes, ray casting and VTK's shadow maps
=================================================

The same scenes shadowed three ways:

- **shadow volumes (z-pass)**, the course's algorithm as shadekit runs it: silhouette
  edges seen from the light, shadow polygons extruded from them, and a count of the
  polygons each view ray crosses, started at the number of volumes that contain the
  eye, on the rasterizer's visible points;
- **ray casting**, the ground truth: camera rays find the visible points, one shadow
  ray per pixel and light decides;
- **VTK's shadow maps** (``Plotter.enable_shadows()``: exponential shadow mapping, a
  1024 x 1024 depth map per light; a point light must become a spot light with a cone
  below 90 degrees to cast any shadow). VTK's shadowed pixels are read off its
  pictures: those that lost more than half of the light's diffuse + specular.

For each scene: the three pictures, and where z-pass and VTK disagree with the ground
truth (red: a shadow where there is none; blue: light where there should be
shadow). The table gives the share of covered pixels each method misclassifies
(counted where the light has something to remove: at least 12 grey levels) and each
method's time for the whole picture and for its shadow stage alone (median of three
runs after an untimed first run, which compiles numba's kernels). The scenes: a sphere
and the Stanford bunny over a plane under a directional and a point light, then the
hard cases: the viewer inside a shadow volume, a point light inside the view, light
grazing the floor at 3 degrees, a sphere touching the floor, and a cube resting on the
floor (coplanar faces) under two lights.

**How to read each figure.** Top row: the picture each method makes, with its share of
wrongly classified pixels and its time in the title. Bottom row: the scene without
shadows, then each method's mask against the ground truth (dark grey rightly in
shadow, light grey rightly lit, red a false shadow, blue a missed one). When the caster
fills little of the frame (the bunny) every panel shows the same enlarged crop; a point
light inside the view is ringed in yellow; the hard cases carry a line saying what is
seen, and with two lights each light's own shadow is labelled.
"""

# %%
import json
import os
from pathlib import Path

import pyvista as pv

from shadekit.meshes import find_mesh
from shadekit.shadows.comparison import compare_shadows, format_table, shadow_scenes, shadow_table

pv.OFF_SCREEN = True
REPEATS = int(os.environ.get("SHADEKIT_GALLERY_REPEATS", "3"))  # SHADEKIT_GALLERY_REPEATS: fewer for the test suite's smoke run (its times are not read)
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# %%
# The scenes, 160 x 120 pixels (the figures draw each pixel as 2 x 2). The bunny comes
# from the shared meshes; without them pyvista's bundled ant (open shells too) stands in.
caster_name, caster = find_mesh("stanford-bunny", substitute="ant", start=globals().get("__file__"))
caster_name = {"stanford-bunny": "bunny"}.get(caster_name, caster_name)
scenes = {name.replace("bunny", caster_name): scene
          for name, scene in shadow_scenes((160, 120), bunny=caster).items()}

# %%
# Compare. VTK's fidelity warnings (here: no spot cone below 90 degrees holds the
# scene when the light is among the surfaces) are kept in each comparison's notes.
comparisons = []
for name, scene in scenes.items():
    comparison = compare_shadows(scene, name=name, repeats=REPEATS)
    comparisons.append(comparison)
    for note in comparison.notes:
        print(f"{name}: {note}")

# %%
# The table, printed and written as JSON next to the pictures.
rows = shadow_table(comparisons)
print(format_table(rows))
(out / "shadow_methods.json").write_text(json.dumps(
    {"rows": rows, "scenes": [c.as_dict() for c in comparisons],
     "definitions": {"misclassified_percent": "covered pixels (in all three methods) whose mask differs from the "
                                              "ray-cast ground truth for some light whose unshadowed diffuse + "
                                              "specular there is at least 12 grey levels (summed over RGB)",
                     "misclassified_covered_percent": "the same over every covered pixel (not defined for VTK)",
                     "image_seconds": "the whole shadowed picture, median of 3 runs after an untimed first run",
                     "shadow_seconds": "the shadow stage alone (VTK: shadowed minus unshadowed render)"}},
    indent=2))

# %%
# The figures: one per scene.
for comparison in comparisons:
    slug = comparison.name.replace(",", "").replace(" ", "_")
    plotter = comparison.figure()
    plotter.screenshot(out / f"shadow_methods_{slug}.png")
    plotter.close()
print(f"{len(comparisons)} figures and shadow_methods.json in {out}")
