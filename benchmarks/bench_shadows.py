"""Per-pixel shadow masks: the course's counting (z-pass, z-fail) against ray-cast ground truth.

For each scene the visible point of every pixel is found by closest-hit ray casting
(the rasterizer's positions, exactly), then shadowed three ways: z-pass with the
viewer-in-volume count, z-fail with far caps, and shadow rays (ground truth). Prints,
per scene and light: covered pixels, the share of covered pixels whose mask (and
whose count) differs from the ground truth, the pixels that differ away from a
shadow boundary (where no pixel may differ), and the median time of each stage.

Run: ``python benchmarks/bench_shadows.py [--size 320x240] [--repeat 3]``.
The shared meshes (bunny, teapot, suzanne) are used when ../shared/meshes exists.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
import warnings
from pathlib import Path

import numpy as np
import pyvista as pv

from shadekit.scene import Camera, DirectionalLight, PointLight, Scene
from shadekit.shadows.masks import pixel_shadows, visible_surface
from shadekit.shadows.rays import scene_bvh
from shadekit.shadows.scenes import caster_over_plane
from shadekit.shadows.volumes import ShadowVolumeWarning, shadow_volume

MESHES = Path(__file__).resolve().parents[1].parent / "shared" / "meshes"


def boundary(mask: np.ndarray, coverage: np.ndarray) -> np.ndarray:
    """Pixels next to a change of the ground-truth mask or of coverage (4-neighbours)."""
    edge = np.zeros_like(mask)
    for axis in (0, 1):
        for shift in (1, -1):
            other = np.roll(mask, shift, axis=axis)
            cover = np.roll(coverage, shift, axis=axis)
            edge |= (other != mask) | ~cover
    return edge


def scenes(size):
    found = {}
    for light in ("directional", "point"):
        found[f"sphere/{light}"] = caster_over_plane(light=light, size=size)
    found["sphere touching/directional"] = caster_over_plane(light="directional", gap=0.0, size=size)
    found["cube on plane (coplanar)/point"] = caster_over_plane(pv.Cube().triangulate(), light="point", gap=0.0,
                                                                size=size)
    found["sphere touching/grazing 3 deg"] = caster_over_plane(light="directional", to_light=(1.0, 0.2, 0.055),
                                                               gap=0.0, size=size)
    found["sphere/light in plane"] = caster_over_plane(light="directional", to_light=(1.0, 0.3, 0.0), size=size)
    base = caster_over_plane(light="directional", size=size)
    # The eye under the sphere, inside its shadow, looking across the floor.
    found["viewer in volume/directional"] = Scene(
        base.surfaces, [DirectionalLight((0.0, 0.0, 1.0))],
        Camera(position=(0.0, 0.0, 0.25), focal_point=(4.0, 0.5, 0.0), view_up=(0, 0, 1), view_angle=70),
        size=size)
    # A point light in the frame, between the sphere and the eye's focal point.
    found["light in view/point"] = Scene(
        base.surfaces, [PointLight((1.6, 0.6, 1.2))],
        Camera(position=(3.5, -5.0, 3.0), focal_point=(0.5, 0.0, 0.8), view_up=(0, 0, 1), view_angle=45),
        size=size)
    if MESHES.is_dir():
        bunny = pv.read(MESHES / "stanford-bunny.obj")
        teapot = pv.read(MESHES / "teapot.obj")
        suzanne = pv.read(MESHES / "suzanne.obj")
        for light in ("directional", "point"):
            found[f"bunny/{light}"] = caster_over_plane(bunny, light=light, y_up=True, gap=0.0, size=size)
            found[f"teapot (open)/{light}"] = caster_over_plane(teapot, light=light, y_up=True, gap=0.2, size=size)
        found["suzanne (non-manifold)/point"] = caster_over_plane(suzanne, light="point", y_up=True, size=size)
    return found


def measure(scene, repeat):
    bvh = scene_bvh(scene)
    seen = visible_surface(scene, bvh=bvh)
    times = {"visible": [], "raycast": [], "zpass": [], "zfail": [], "volume": []}
    results = {}
    for _ in range(repeat):
        t0 = time.perf_counter()
        seen = visible_surface(scene, bvh=bvh)
        times["visible"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ShadowVolumeWarning)
            volumes = [shadow_volume(scene, light) for light in scene.lights]
            for volume in volumes:
                volume.bvh  # noqa: B018 - time the BVH build with the volume
        times["volume"].append(time.perf_counter() - t0)
        for method in ("raycast", "zpass", "zfail"):
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", ShadowVolumeWarning)
                results[method] = pixel_shadows(scene, seen.positions, seen.coverage, method=method, bvh=bvh,
                                                volumes=None if method == "raycast" else volumes)
            times[method].append(time.perf_counter() - t0)
    coverage = seen.coverage
    truth = results["raycast"]
    rows = []
    for light in range(len(scene.lights)):
        true_mask = truth.mask[light]
        edge = boundary(true_mask, coverage)
        row = {"covered": int(coverage.sum()), "shadowed": float(true_mask[coverage].mean()),
               "eye count": int(results["zpass"].viewer_count[light])}
        for method in ("zpass", "zfail"):
            wrong = (results[method].mask[light] != true_mask) & coverage
            row[f"{method} mask wrong %"] = 100 * wrong.sum() / coverage.sum()
            row[f"{method} count wrong %"] = 100 * ((results[method].count[light] != truth.count[light])
                                                    & coverage).sum() / coverage.sum()
            row[f"{method} wrong off-boundary"] = int((wrong & ~edge).sum())
        row["notes"] = "; ".join(results["zpass"].notes) or "-"
        rows.append(row)
    medians = {k: float(np.median(v)) for k, v in times.items()}
    return rows, medians, bvh.n_triangles


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="320x240")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    size = tuple(int(x) for x in args.size.split("x"))
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, python "
          f"{platform.python_version()}; image {size[0]}x{size[1]}; medians of {args.repeat}")
    header = (f"{'scene':34} {'tris':>6} {'covered':>7} {'shadow':>6} {'eye':>3} {'zpass %':>8} {'zfail %':>8} "
              f"{'cnt zp %':>8} {'off-bd':>6} | {'visible':>7} {'volume':>7} {'raycast':>7} {'zpass':>7} "
              f"{'zfail':>7} s")
    print(header)
    for name, scene in scenes(size).items():
        rows, t, n_tris = measure(scene, args.repeat)
        for row in rows:
            print(f"{name:34} {n_tris:6d} {row['covered']:7d} {row['shadowed']:6.3f} {row['eye count']:3d} "
                  f"{row['zpass mask wrong %']:8.4f} {row['zfail mask wrong %']:8.4f} {row['zpass count wrong %']:8.4f} "
                  f"{row['zpass wrong off-boundary'] + row['zfail wrong off-boundary']:6d} | {t['visible']:7.3f} "
                  f"{t['volume']:7.3f} {t['raycast']:7.3f} {t['zpass']:7.3f} {t['zfail']:7.3f}"
                  + ("" if row["notes"] == "-" else f"\n    note: {row['notes']}"))


if __name__ == "__main__":
    main()
