"""
VTK's shading beside shadekit's
===============================

The built-in scene (a coarse sphere over a coarse plane, one point light) drawn by
VTK's flat, "Gouraud" and Phong settings, and by shadekit's own flat and Gouraud
fields shown with VTK's lighting off. Two things to see:

- flat shading shows the facets, and the eye exaggerates each step (Mach bands);
- shadekit's true Gouraud loses the highlight on the plane (it falls inside a large
  facet, far from any vertex), while VTK's "Gouraud" keeps it: VTK lights every
  fragment, so its "Gouraud" is pixel-for-pixel its Phong.

**How to read this figure.** Top row: VTK's three settings; middle row: shadekit's
three models of the same scene; bottom row: shadekit minus VTK per pixel, red where
shadekit is brighter, blue where it is darker, black where they agree, on the colour
bar below (signed grey levels of 255; full colour at 16 levels and beyond). The flat
map shows the course's centroid rule against VTK's per-fragment lighting; the Gouraud
map's blue spot on the plane is the highlight true Gouraud loses; the Phong map is
black (every interior pixel within one grey level), which the panel says.
"""

# %%
import json
import os
from pathlib import Path

import pyvista as pv

import shadekit

pv.OFF_SCREEN = True
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)

# %%
# Build the scene and print what the planner decided for it.
scene = shadekit.default_scene(size=(400, 300))
print(shadekit.plan(scene))

# %%
# Render every panel and measure shadekit against VTK (interior pixels, grey levels).
result = shadekit.compare(scene)
for name, stats in result.differences.items():
    print(f"{name}: {stats}")

# %%
# The figure, and the numbers beside it.
plotter = result.figure()
plotter.screenshot(out / "compare_default.png")
plotter.close()
(out / "compare_default.json").write_text(json.dumps(result.as_dict(), indent=2))
