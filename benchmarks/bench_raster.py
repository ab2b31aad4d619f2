"""Benchmark: what each shading model costs, beside VTK on the same machine, in one process.

Times at 1024 x 1024 for spheres of about 20 k, 200 k and 1 M triangles (given normals,
one attenuated point light with a highlight), in two footprints: the object covering
about a quarter of the frame (``quarter``) and filling it (``filled``, the case a user
meets when the object is framed):

- ``render(scene, model)`` for flat, Gouraud and Phong (rasterize + the shade pass), and
  the two stages apart;
- VTK re-rendering resident geometry (actors built and drawn once, then ``Render()``
  and the pixels read back, timed), and VTK's whole ``vtk_render`` (pipeline built,
  rendered, screenshot), as shadekit's reference does;
- relighting: the light moved, ``shade_fragments`` on the existing fragments against
  VTK re-rendering after moving its light;
- preparation: ``Scene(...)`` of the same meshes without normals against
  ``vtkPolyDataNormals`` with consistency and splitting;
- the first render in a fresh process with an empty numba cache, and with a warm one;
- with ``--big``: 10 M triangles, Scene + first Phong render, and the peak resident
  memory, in a fresh process.

Run: ``python benchmarks/bench_raster.py [--repeat 5] [--quick] [--big] [--json FILE] [--markdown FILE]``.
Prints medians and ratios (the machine is shared and noisy: quote the ratios). The
contenders of each scene are timed round-robin, one call of each per round.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numba
import numpy as np
import pyvista as pv
import vtk
from vtkmodules.util.numpy_support import vtk_to_numpy

from shadekit import Camera, Material, PointLight, Scene, Surface, rasterize, render, shade_fragments
from shadekit.vtkref import scene_plotter, surface_actor, vtk_light, vtk_render

SIZE = (1024, 1024)
#: (theta, phi) resolutions of pv.Sphere giving about 20 k, 200 k and 1 M triangles.
SPHERES = {"20k": (101, 101), "200k": (317, 317), "1M": (708, 708)}
#: Camera distance over the sphere's radius: the silhouette covers about a quarter of
#: the 1024^2 frame, or overfills it (every pixel covered).
FOOTPRINTS = {"quarter": 1.8, "filled": 0.68}
MODELS = ("flat", "gouraud", "phong")

FIRST_CALL = """
import time, sys
t0 = time.perf_counter()
import shadekit
from shadekit.scenes import default_scene
t1 = time.perf_counter()
scene = default_scene((64, 48))
shadekit.render(scene, "phong")
t2 = time.perf_counter()
shadekit.render(scene, "flat"); shadekit.render(scene, "gouraud")
t3 = time.perf_counter()
print(f"{t1 - t0:.3f} {t2 - t1:.3f} {t3 - t2:.3f}")
"""

BIG = """
import resource, time, sys
import pyvista as pv
import shadekit
sys.path.insert(0, {here!r})
from bench_raster import sphere_scene
mesh = pv.Sphere(theta_resolution=2237, phi_resolution=2237)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
start = time.perf_counter()
scene = sphere_scene(mesh, "filled")
prepared = time.perf_counter()
frame = shadekit.render(scene, "phong")
done = time.perf_counter()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(f"{{scene.surfaces[0].prepared.triangles.shape[0]}} {{prepared - start:.2f}} {{done - prepared:.2f}} "
      f"{{before:.0f}} {{peak:.0f}} {{mesh.points.nbytes + mesh.faces.nbytes}}")
"""


def median_time(function, repeat: int) -> float:
    """Median wall time of ``repeat`` calls after one warm-up call."""
    return median_times({"only": function}, repeat)["only"]


def median_times(functions: dict, repeat: int) -> dict:
    """Median wall time of each function, timed round-robin (one call of each per round, after
    one warm-up call each), so that a load arriving mid-way weighs on every contender alike."""
    for function in functions.values():
        function()
    times = {name: [] for name in functions}
    for _ in range(repeat):
        for name, function in functions.items():
            start = time.perf_counter()
            function()
            times[name].append(time.perf_counter() - start)
    return {name: statistics.median(values) for name, values in times.items()}


def sphere_scene(mesh: pv.PolyData, footprint: str, *, light_position=(1.0, 1.2, 2.0)) -> Scene:
    """The benchmark scene: a unit-diameter sphere seen head on, one attenuated point light, a highlight."""
    distance = FOOTPRINTS[footprint] * 0.5 / np.sin(np.radians(15))
    camera = Camera(position=(0.0, 0.0, distance), focal_point=(0, 0, 0), view_up=(0, 1, 0), view_angle=30)
    material = Material(color=(0.9, 0.75, 0.55), ka=0.1, kd=0.65, ks=0.3, shininess=25)
    light = PointLight(position=light_position, attenuation=(0.5, 0.2, 0.0), clamp=False)
    return Scene([Surface(mesh, material)], [light], camera, size=SIZE)


class ResidentVTK:
    """VTK with the scene's actors built and drawn once: ``frame()`` re-renders and reads the pixels back."""

    def __init__(self, scene: Scene, interpolation: str = "phong"):
        self.plotter = scene_plotter(scene)
        for surface in scene.surfaces:
            self.plotter.renderer.AddActor(surface_actor(surface, scene.ambient, interpolation))
        self.lights = [vtk_light(light) for light in scene.lights]
        for light in self.lights:
            self.plotter.renderer.AddLight(light)
        self.window = self.plotter.render_window
        self.width, self.height = scene.size
        self.pixels = vtk.vtkUnsignedCharArray()
        self.frame()

    def frame(self) -> np.ndarray:
        self.window.Render()
        self.window.GetPixelData(0, 0, self.width - 1, self.height - 1, 0, self.pixels, 0)
        return vtk_to_numpy(self.pixels)

    def close(self) -> None:
        self.plotter.close()


def first_call_times() -> tuple[float, float, float, float]:
    """(import, cold Phong render, cold flat + Gouraud, cached Phong render) seconds, fresh processes."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold = subprocess.run([sys.executable, "-c", FIRST_CALL], env=env, capture_output=True, text=True, check=True)
        warm = subprocess.run([sys.executable, "-c", FIRST_CALL], env=env, capture_output=True, text=True, check=True)
    imported, phong, others = (float(x) for x in cold.stdout.split())
    _, loaded, _ = (float(x) for x in warm.stdout.split())
    return imported, phong, others, loaded


def preparation_times(mesh: pv.PolyData, repeat: int) -> tuple[float, float]:
    """(shadekit Scene(...) building its prepared mesh, vtkPolyDataNormals consistency + splitting) seconds."""
    bare = pv.PolyData(mesh.points.copy(), faces=mesh.faces.copy())  # no normals: both compute them

    def shadekit_prepare():
        sphere_scene(bare, "filled").surfaces[0].prepared  # noqa: B018

    def vtk_prepare():
        normals = vtk.vtkPolyDataNormals()
        normals.SetInputData(bare)
        normals.ConsistencyOn()
        normals.SplittingOn()
        normals.Update()

    return median_time(shadekit_prepare, repeat), median_time(vtk_prepare, repeat)


def big_run() -> dict:
    here = os.path.dirname(os.path.abspath(__file__))
    result = subprocess.run([sys.executable, "-c", BIG.format(here=here)], capture_output=True, text=True, check=True)
    triangles, prepare, first, before, peak, mesh_bytes = result.stdout.split()
    return {"triangles": int(triangles), "scene_s": float(prepare), "first_phong_s": float(first),
            "rss_after_mesh_mb": float(before), "peak_rss_mb": float(peak), "mesh_mb": int(mesh_bytes) / 2**20}


def markdown(results: dict) -> str:
    """The results as the Markdown tables of docs/engine.md."""
    lines = [f"Machine: {results['machine']}; {results['size'][0]} x {results['size'][1]} pixels, median of "
             f"{results['repeat']} (contenders timed round-robin). Seconds; ratios are shadekit over VTK's "
             "re-render of resident geometry.", "",
             "| triangles | footprint | covered px | raster | flat | Gouraud | Phong | VTK re-render | VTK whole | "
             "relight (Phong) | VTK relight | flat / Gouraud | Gouraud / Phong | Phong / VTK | relight / VTK |",
             "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for row in results["rows"]:
        lines.append(
            f"| {row['triangles']:,} | {row['footprint']} | {row['covered']:,} | {row['raster_s']:.3f} | "
            f"{row['render_flat_s']:.3f} | {row['render_gouraud_s']:.3f} | {row['render_phong_s']:.3f} | "
            f"{row['vtk_rerender_s']:.3f} | {row['vtk_whole_s']:.3f} | {row['relight_phong_s']:.3f} | "
            f"{row['vtk_relight_s']:.3f} | {row['render_flat_s'] / row['render_gouraud_s']:.2f} | "
            f"{row['render_gouraud_s'] / row['render_phong_s']:.2f} | "
            f"{row['render_phong_s'] / row['vtk_rerender_s']:.2f} | "
            f"{row['relight_phong_s'] / row['vtk_relight_s']:.2f} |")
    lines.append("")
    if "preparation" in results:
        prep = results["preparation"]
        lines.append(f"- Preparation of {prep['mesh']} triangles without normals (`Scene(...)`): "
                     f"{prep['shadekit_s']:.2f} s; `vtkPolyDataNormals` with consistency and splitting: "
                     f"{prep['vtk_normals_s']:.2f} s (ratio {prep['shadekit_s'] / prep['vtk_normals_s']:.2f}).")
    if "first_call" in results:
        first = results["first_call"]
        lines.append(f"- First Phong render in a fresh process: {first['cold_phong_s']:.1f} s with an empty numba "
                     f"cache (flat and Gouraud then {first['cold_flat_gouraud_s']:.1f} s more), "
                     f"{first['cached_phong_s']:.2f} s from the on-disk cache (import {first['import_s']:.1f} s apart).")
    if "big" in results:
        big = results["big"]
        lines.append(f"- {big['triangles']:,} triangles (a {big['mesh_mb']:.0f} MB mesh): `Scene(...)` "
                     f"{big['scene_s']:.1f} s + first Phong render {big['first_phong_s']:.1f} s = "
                     f"{big['scene_s'] + big['first_phong_s']:.1f} s; peak resident memory {big['peak_rss_mb']:.0f} MB "
                     f"({big['rss_after_mesh_mb']:.0f} MB of it after pyvista built the mesh).")
    return "\n".join(lines) + "\n"


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="only the 20k mesh, 3 repeats, no cold start")
    parser.add_argument("--big", action="store_true", help="also 10 M triangles in a fresh process")
    parser.add_argument("--json", help="write the results here")
    parser.add_argument("--markdown", help="write docs/engine.md's tables here")
    args = parser.parse_args(argv)
    repeat = 3 if args.quick else args.repeat
    results = {"machine": f"{platform.platform()}, {os.cpu_count()} CPUs, numba {numba.__version__} "
                          f"({numba.get_num_threads()} threads), numpy {np.__version__}, VTK {vtk.vtkVersion.GetVTKVersion()}",
               "size": SIZE, "repeat": repeat, "rows": []}
    print(results["machine"])
    if not args.quick:
        imported, phong, others, loaded = first_call_times()
        results["first_call"] = {"import_s": imported, "cold_phong_s": phong, "cold_flat_gouraud_s": others,
                                 "cached_phong_s": loaded}
        print(f"first call, fresh process: import {imported:.2f} s; first Phong render {phong:.2f} s with an empty "
              f"cache (then flat + Gouraud {others:.2f} s more), {loaded:.2f} s from the on-disk cache")
    print(f"\nrender at {SIZE[0]} x {SIZE[1]}, median of {repeat} (s); ratios: shadekit / VTK re-render")
    print(f"{'mesh':>5} {'footprint':>9} {'covered':>9} {'raster':>7} {'flat':>6} {'gouraud':>7} {'phong':>6} "
          f"{'VTK re':>7} {'VTK all':>7} {'relight':>7} {'VTK relit':>9} | {'flat/G':>6} {'G/phong':>7} "
          f"{'phong/VTK':>9} {'relight/VTK':>11}")
    for label, (theta, phi) in SPHERES.items():
        if args.quick and label != "20k":
            continue
        mesh = pv.Sphere(theta_resolution=theta, phi_resolution=phi)
        for footprint in FOOTPRINTS:
            scene = sphere_scene(mesh, footprint)
            moved = sphere_scene(mesh, footprint, light_position=(-1.5, 0.5, 2.0))
            moved = Scene(scene.surfaces, moved.lights, scene.camera, size=SIZE)  # same surfaces: relighting
            fragments = rasterize(scene)
            resident = ResidentVTK(scene)
            positions = [(1.0, 1.2, 2.0), (-1.5, 0.5, 2.0)]

            def vtk_relight():
                positions.reverse()
                resident.lights[0].SetPosition(*positions[0])
                resident.frame()

            contenders = {"raster_s": lambda: rasterize(scene), "vtk_rerender_s": resident.frame,
                          "vtk_relight_s": vtk_relight, "vtk_whole_s": lambda: vtk_render(scene, "phong"),
                          "relight_phong_s": lambda: shade_fragments(moved, fragments, "phong")}
            for model in MODELS:
                contenders[f"shade_{model}_s"] = lambda model=model: shade_fragments(scene, fragments, model)
                contenders[f"render_{model}_s"] = lambda model=model: render(scene, model)
            row = {"mesh": label, "triangles": len(scene.surfaces[0].prepared.triangles), "footprint": footprint,
                   "covered": int(fragments.coverage.sum()), **median_times(contenders, repeat)}
            resident.close()
            results["rows"].append(row)
            print(f"{label:>5} {footprint:>9} {row['covered']:>9,} {row['raster_s']:>7.3f} "
                  f"{row['render_flat_s']:>6.3f} {row['render_gouraud_s']:>7.3f} {row['render_phong_s']:>6.3f} "
                  f"{row['vtk_rerender_s']:>7.3f} {row['vtk_whole_s']:>7.3f} {row['relight_phong_s']:>7.3f} "
                  f"{row['vtk_relight_s']:>9.3f} | {row['render_flat_s'] / row['render_gouraud_s']:>6.2f} "
                  f"{row['render_gouraud_s'] / row['render_phong_s']:>7.2f} "
                  f"{row['render_phong_s'] / row['vtk_rerender_s']:>9.2f} "
                  f"{row['relight_phong_s'] / row['vtk_relight_s']:>11.2f}")
        if label == "1M" or (args.quick and label == "20k"):
            ours, theirs = preparation_times(mesh, max(1, repeat // 2))
            results["preparation"] = {"mesh": label, "shadekit_s": ours, "vtk_normals_s": theirs}
            print(f"\npreparation of {label} triangles without normals: shadekit {ours:.3f} s, vtkPolyDataNormals "
                  f"(consistency, splitting) {theirs:.3f} s: ratio {ours / theirs:.2f}")
    if args.big:
        big = big_run()
        results["big"] = big
        print(f"\n{big['triangles']:,} triangles (mesh {big['mesh_mb']:.0f} MB): Scene {big['scene_s']:.1f} s + first "
              f"Phong render {big['first_phong_s']:.1f} s = {big['scene_s'] + big['first_phong_s']:.1f} s; peak "
              f"resident {big['peak_rss_mb']:.0f} MB ({big['rss_after_mesh_mb']:.0f} MB after building the mesh)")
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(results, handle, indent=1)
    if args.markdown:
        with open(args.markdown, "w") as handle:
            handle.write(markdown(results))


if __name__ == "__main__":
    main()
