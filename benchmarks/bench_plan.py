"""What the planner's skips save: timings that used to be assertions in the test suite.

1. ``illuminate`` with the planned terms against every term (ks = 0, attenuation
   (1, 0, 0): the highlight and the attenuation are multiplied through for nothing);
2. ``render`` of an opaque scene (one z-buffer pass) against ``render_transparent``
   forced on it (the fragment-list pass, same pixels).

The tests check that the skipped work is not done and that the pictures agree; how
much time that saves depends on the machine, so it is measured here: interleaved
runs, the median of each, and the ratio.

Run:  python benchmarks/bench_plan.py [--repeat 9]
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time

import numpy as np
import pyvista as pv

from shadekit.lighting import illuminate
from shadekit.plan import plan
from shadekit.scene import Camera, Material, PointLight, Scene, Surface
from shadekit.scenes import default_scene
from shadekit.pipeline import render
from shadekit.transparency.composite import render_transparent


def interleaved(contenders: dict, repeat: int) -> dict:
    """Median seconds of each callable, runs interleaved (fair to each on a shared machine)."""
    for function in contenders.values():
        function()  # warm-up (compilation, caches)
    times = {name: [] for name in contenders}
    for _ in range(repeat):
        for name, function in contenders.items():
            start = time.perf_counter()
            function()
            times[name].append(time.perf_counter() - start)
    return {name: statistics.median(values) for name, values in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=9)
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"python {platform.python_version()}")

    mesh = pv.ParametricEllipsoid(1.5, 1.0, 0.7, u_res=400, v_res=300).triangulate()
    material = Material(ks=0.0)
    lights = [PointLight((2, 1, 2))]
    scene = Scene([Surface(mesh, material)], lights, Camera((0, -5, 2)))
    prepared = scene.surfaces[0].prepared
    points, normals = prepared.points, prepared.vertex_normals
    V = np.asarray(scene.camera.position) - points
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    planned = plan(scene).surfaces[0].terms
    every = {"ambient", "diffuse", "specular", "attenuation"}
    timings = interleaved({
        "every term": lambda: illuminate(points, normals, V, lights, material, scene.ambient, terms=every),
        "planned terms": lambda: illuminate(points, normals, V, lights, material, scene.ambient, terms=planned),
    }, args.repeat)
    print(f"illuminate, {len(points)} vertices: every term {timings['every term'] * 1e3:.1f} ms, planned "
          f"{sorted(planned)} {timings['planned terms'] * 1e3:.1f} ms, ratio "
          f"{timings['every term'] / timings['planned terms']:.2f}")

    opaque = default_scene((120, 90))
    timings = interleaved({"render": lambda: render(opaque, "phong"),
                           "render_transparent": lambda: render_transparent(opaque, "phong")}, args.repeat)
    print(f"opaque default scene 120x90, phong: render {timings['render'] * 1e3:.1f} ms, forced compositing "
          f"{timings['render_transparent'] * 1e3:.1f} ms, ratio "
          f"{timings['render_transparent'] / timings['render']:.2f}")


if __name__ == "__main__":
    main()
