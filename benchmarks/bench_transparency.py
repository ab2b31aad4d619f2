"""Benchmark: what transparency costs, and what each VTK mode buys, in one process.

Times (medians) on the glass vase over a checkered floor (Kay's and the linear model),
the 6-plane stack and the glass sphere:

- ``render(scene)`` for the opaque version of the scene (the z-buffer pass only: what
  the planner runs when no material transmits light) against the same scene with
  transparency (the fragment-list pass, one shading pass per layer, compositing);
- the painter's order (``render_transparent(order="painter")``);
- the ray-traced reference, straight through and refracted (BVH build included);
- VTK's depth peeling, default OIT and ``vtkDepthSortPolyData`` (pipeline, render and
  screenshot), with their agreement with shadekit's depth-ordered compositing
  (largest and mean grey-level difference over covered pixels).

Run: ``python benchmarks/bench_transparency.py [--size 400] [--repeat 5]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import statistics
import time

import numpy as np

from shadekit.scene import Scene
from shadekit.pipeline import render
from shadekit.transparency import render_transparent
from shadekit.transparency.refraction import trace_refraction
from shadekit.transparency.scenes import glass_sphere, glass_vase, layered_planes
from shadekit.transparency.vtk_translucent import vtk_translucent


def median_time(function, repeat: int) -> tuple[float, object]:
    result = function()  # warm-up: compilation, caches, GL context
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def opaque(scene: Scene) -> Scene:
    surfaces = [dataclasses.replace(s, material=dataclasses.replace(s.material, kt=0.0, kt_min=None, kt_max=None,
                                                                    kay_exponent=None)) for s in scene.surfaces]
    return Scene(surfaces, scene.lights, scene.camera, ambient=scene.ambient, size=scene.size,
                 background=scene.background)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=400)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    size = (args.size, args.size)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, {platform.system()}; "
          f"{size[0]} x {size[1]} pixels, median of {args.repeat}")
    scenes = {"vase (Kay)": glass_vase(size=size), "vase (linear)": glass_vase(size=size, kay=False),
              "6 planes": layered_planes(6, size=size), "glass sphere": glass_sphere(size=size)}
    for name, scene in scenes.items():
        base, _ = median_time(lambda: render(opaque(scene)), args.repeat)
        composite, frame = median_time(lambda: render(scene), args.repeat)
        painter, _ = median_time(lambda: render_transparent(scene, order="painter"), args.repeat)
        straight, _ = median_time(lambda: trace_refraction(scene, refraction=False), args.repeat)
        bent, _ = median_time(lambda: trace_refraction(scene), args.repeat)
        ours = frame.to_uint8().astype(int)
        covered = frame.layer_count > 0
        print(f"\n{name}: up to {int(frame.layer_count.max())} layers, "
              f"{frame.layer_count[covered].mean():.2f} on average over covered pixels")
        print(f"  opaque z-buffer render     {base * 1e3:8.1f} ms")
        print(f"  depth-ordered compositing  {composite * 1e3:8.1f} ms  ({composite / base:.1f} x opaque)")
        print(f"  painter's order            {painter * 1e3:8.1f} ms  ({painter / base:.1f} x opaque)")
        print(f"  ray traced, straight       {straight * 1e3:8.1f} ms  ({straight / base:.1f} x opaque)")
        print(f"  ray traced, refracted      {bent * 1e3:8.1f} ms  ({bent / base:.1f} x opaque)")
        for mode in ("peeling", "oit", "sorted"):
            seconds, theirs = median_time(lambda: vtk_translucent(scene, mode), args.repeat)
            difference = np.abs(ours - theirs.astype(int)).max(axis=-1)[covered]
            print(f"  VTK {mode:<8s}               {seconds * 1e3:8.1f} ms  vs shadekit: max {difference.max():3d}, "
                  f"mean {difference.mean():.2f} levels, {np.mean(difference <= 2):.2%} within 2")


if __name__ == "__main__":
    main()
