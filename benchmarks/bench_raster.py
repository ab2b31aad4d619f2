"""Benchmark: shadekit's per-fragment Phong against VTK's render + screenshot, in one process.

Times, at 1024 x 1024 and for spheres of about 20 k, 200 k and 1 M triangles:

- ``render(scene, "phong")`` (rasterize + per-fragment lighting), and its two stages;
- ``vtk_render(scene, "phong")``: VTK off-screen (EGL, Mesa llvmpipe here) building
  the pipeline, rendering and reading the screenshot back, as shadekit's reference does;

and the per-vertex illumination of 1 M vertices: the compiled kernel against
``shadekit.lighting.illuminate`` (numpy) and a plain numpy transcription of the formula.
It also measures the numba compile time of a first call (fresh cache directory) and
the load time from the on-disk cache, each in a fresh process.

Run: ``python benchmarks/bench_raster.py [--repeat 5] [--quick]``. Prints medians and ratios.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import numba
import pyvista as pv

from shadekit.lighting import illuminate
from shadekit.raster import rasterize
from shadekit.shading.kernels import illuminate_samples, pack_lights, pack_material
from shadekit.scene import Material, PointLight
from shadekit.scenes import mesh_scene
from shadekit.shading.fragment import render, shade_fragments
from shadekit.vtkref import vtk_render

SIZE = (1024, 1024)
#: (theta, phi) resolutions of pv.Sphere giving about 20 k, 200 k and 1 M triangles.
SPHERES = {"20k": (101, 101), "200k": (317, 317), "1M": (708, 708)}

FIRST_CALL = """
import time, sys
t0 = time.perf_counter()
from shadekit.scenes import default_scene
from shadekit.shading.fragment import render
t1 = time.perf_counter()
render(default_scene((64, 48)), "phong")
render(default_scene((64, 48)), "gouraud", scanline=True)
t2 = time.perf_counter()
print(f"{t1 - t0:.3f} {t2 - t1:.3f}")
"""


def median_time(function, repeat: int) -> float:
    function()  # warm-up: compilation, caches, GL context
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def first_call_times() -> tuple[float, float, float]:
    """(import, cold first render incl. compile, cached first render) seconds, fresh processes."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold = subprocess.run([sys.executable, "-c", FIRST_CALL], env=env, capture_output=True, text=True, check=True)
        warm = subprocess.run([sys.executable, "-c", FIRST_CALL], env=env, capture_output=True, text=True, check=True)
    imported, compiled = (float(x) for x in cold.stdout.split())
    _, loaded = (float(x) for x in warm.stdout.split())
    return imported, compiled, loaded


def numpy_formula(points, normals, eye, light_position, radiance, coefficients, ka_ia, kd, ks, shininess):
    """The local model for one point light in plain numpy, no guards (the textbook transcription)."""
    to_light = light_position - points
    distance = np.linalg.norm(to_light, axis=1)
    L = to_light / distance[:, None]
    V = eye - points
    V /= np.linalg.norm(V, axis=1)[:, None]
    n_dot_l = np.einsum("ij,ij->i", normals, L)
    R = 2 * normals * n_dot_l[:, None] - L
    r_dot_v = np.clip(np.einsum("ij,ij->i", R, V), 0, 1)
    fat = 1 / (coefficients[0] + coefficients[1] * distance + coefficients[2] * distance**2)
    lit = n_dot_l > 0
    diffuse = (fat * np.maximum(n_dot_l, 0))[:, None] * (radiance * kd)
    specular = (fat * np.where(lit, r_dot_v**shininess, 0))[:, None] * (radiance * ks)
    return ka_ia + diffuse + specular


def bench_vertices(repeat: int) -> dict:
    n = 1_000_000
    rng = np.random.default_rng(0)
    points = rng.normal(size=(n, 3))
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    light = PointLight((2.0, 3.0, 4.0), attenuation=(1, 0.05, 0.01), clamp=False)
    material = Material(color=(0.9, 0.6, 0.3), ka=0.1, kd=0.6, ks=0.3, shininess=30)
    eye = np.array([0.0, -6.0, 3.0])
    ambient = (1.0, 1.0, 1.0)
    V = eye - points
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    lights, packed = pack_lights([light]), pack_material(material, ambient, None)
    compiled = median_time(lambda: illuminate_samples(points, normals, eye, True, *lights, *packed), repeat)
    guarded = median_time(lambda: illuminate(points, normals, V, [light], material, ambient), repeat)
    plain = median_time(lambda: numpy_formula(points, normals, eye, np.array(light.position), np.array(light.radiance),
                                              light.attenuation, np.multiply(ambient, material.ka_rgb),
                                              np.array(material.kd_rgb), np.array(material.ks_rgb),
                                              material.shininess), repeat)
    return {"compiled": compiled, "illuminate": guarded, "plain_numpy": plain}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="only the 20k mesh, 3 repeats")
    args = parser.parse_args(argv)
    repeat = 3 if args.quick else args.repeat
    print(f"machine: {platform.platform()}, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, numba {numba.__version__} with {numba.get_num_threads()} threads, "
          f"numpy {np.__version__}, VTK {pv.vtk_version_info}")
    imported, compiled, loaded = first_call_times()
    print(f"first call in a fresh process: import {imported:.2f} s; first render "
          f"{compiled:.2f} s compiling (empty cache), {loaded:.2f} s loading the on-disk cache")
    print(f"\nrender at {SIZE[0]} x {SIZE[1]}, median of {repeat}")
    print(f"{'mesh':>6} {'triangles':>10} {'covered':>8} {'raster s':>9} {'shade s':>8} {'render s':>9} "
          f"{'VTK s':>7} {'VTK/shadekit':>12}")
    for label, (theta, phi) in SPHERES.items():
        if args.quick and label != "20k":
            continue
        sphere = pv.Sphere(theta_resolution=theta, phi_resolution=phi)
        scene = mesh_scene(sphere, size=SIZE)
        n_triangles = len(scene.surfaces[0].prepared.triangles)  # preparation happens here, untimed
        fragments = rasterize(scene)
        t_raster = median_time(lambda: rasterize(scene), repeat)
        t_shade = median_time(lambda: shade_fragments(scene, fragments, "phong"), repeat)
        t_render = median_time(lambda: render(scene, "phong"), repeat)
        t_vtk = median_time(lambda: vtk_render(scene, "phong"), repeat)
        print(f"{label:>6} {n_triangles:>10,} {int(fragments.coverage.sum()):>8,} {t_raster:>9.3f} {t_shade:>8.3f} "
              f"{t_render:>9.3f} {t_vtk:>7.3f} {t_vtk / t_render:>12.2f}")
    vertices = bench_vertices(repeat)
    print(f"\nper-vertex illumination, 1 M vertices, one point light, median of {repeat}")
    print(f"  compiled kernel            {vertices['compiled']:.3f} s")
    print(f"  shadekit.illuminate numpy  {vertices['illuminate']:.3f} s   "
          f"({vertices['illuminate'] / vertices['compiled']:.1f}x the kernel)")
    print(f"  plain numpy formula        {vertices['plain_numpy']:.3f} s   "
          f"({vertices['plain_numpy'] / vertices['compiled']:.1f}x the kernel)")


if __name__ == "__main__":
    main()
