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
"""

# %%
import os
import time
from pathlib import Path

import numpy as np
import pyvista as pv

from shadekit.scene import Scene
from shadekit.shadows.masks import pixel_shadows, visible_surface
from shadekit.shadows.scenes import caster_over_plane
from shadekit.shadows.volumes import shadow_volumes, silhouette_edges
from shadekit.vtkref import scene_plotter

pv.OFF_SCREEN = True
out = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out.mkdir(parents=True, exist_ok=True)
bunny_file = Path(globals().get("__file__", "plot.py")).resolve().parents[2].parent / "shared" / "meshes" / "stanford-bunny.obj"  # sphinx-gallery: no __file__, the cwd is the script's folder

# %%
# The scenes: a sphere, and the bunny when the shared meshes are present, over a
# plane, lit by a point light; the camera is pulled back so the volumes fit.
view = {"size": (640, 480), "camera_position": (7.0, -9.5, 4.0), "light": "point",
        "light_position": (-2.4, -1.2, 4.8)}
gaps = {"sphere": 1.0, "bunny": 0.0}
scenes = {"sphere": caster_over_plane(gap=gaps["sphere"], **view)}
if bunny_file.is_file():
    closer = {**view, "camera_position": (3.6, -5.0, 2.6)}
    scenes["bunny"] = caster_over_plane(pv.read(bunny_file), y_up=True, gap=gaps["bunny"], **closer)
else:
    print(f"bunny not found in {bunny_file.parent}: the sphere only")


# %%
# Draw: the scene lit by VTK (one scene light, as ``vtk_render`` sets it up), the
# caster's shadow polygons split by facing, its silhouette, the light.
def vtk_light(light):
    """The scene's point light as a VTK scene light (no attenuation, no spot cone)."""
    return pv.Light(position=light.position, focal_point=(0, 0, 0), color=light.color, intensity=light.intensity,
                    positional=True, cone_angle=180, light_type="scene light")


def silhouette_lines(surface, light):
    edges, multiplicity = silhouette_edges(surface.prepared.points, surface.prepared.triangles, light)
    lines = pv.PolyData(surface.prepared.points.copy(), lines=np.hstack([np.full((len(edges), 1), 2), edges]).ravel())
    lines.cell_data["multiplicity"] = multiplicity
    return lines


def draw(scene, name):
    light = scene.lights[0]
    plotter = scene_plotter(scene)
    plotter.renderer.AddLight(vtk_light(light))
    for surface in scene.surfaces:
        m = surface.material
        plotter.add_mesh(surface.prepared.to_polydata(), color=m.color, ambient=float(m.ka[0]),
                         diffuse=float(m.kd[0]), specular=float(m.ks[0]), specular_power=m.shininess,
                         smooth_shading=surface.name != "plane")
    # The polygons end 1.5 units past where the caster's centre ray meets the floor.
    centre = np.asarray(scene.surfaces[0].mesh.center)
    light_to_centre = centre - np.asarray(light.position)
    to_floor = light.position[2] / -light_to_centre[2] * np.linalg.norm(light_to_centre)
    sides = shadow_volumes(scene, far_distance=to_floor + 1.5, casters=[0])["light 0"]
    for facing, colour in ((0, (0.2, 0.45, 1.0)), (1, (1.0, 0.5, 0.05))):
        part = sides.extract_cells(np.flatnonzero(sides["front_facing"] == facing)).extract_surface(algorithm=None)
        plotter.add_mesh(part, color=colour, opacity=0.3, lighting=False)
        if name == "sphere":  # the quads' outlines show how the volume is built
            plotter.add_mesh(part.extract_feature_edges(boundary_edges=True, feature_edges=False,
                                                        manifold_edges=False, non_manifold_edges=True),
                             color=colour, line_width=1, opacity=0.6, lighting=False)
    plotter.add_mesh(silhouette_lines(scene.surfaces[0], light), color=(0.9, 0.05, 0.05),
                     line_width=3 if name == "sphere" else 1, lighting=False)
    plotter.add_mesh(pv.Sphere(radius=0.12, center=light.position), color=(1.0, 0.95, 0.2), lighting=False)
    path = out / f"shadow_volumes_{name}.png"
    plotter.screenshot(path)
    plotter.close()
    print(f"{name}: {silhouette_lines(scene.surfaces[0], light).n_cells} silhouette edges -> {path.name}")


for name, scene in scenes.items():
    draw(scene, name)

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
