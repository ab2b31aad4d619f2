"""Rays per second and robustness: shadekit's BVH against VTK's locators (and embreex if importable).

Two experiments on a fine sphere and, when ../shared/meshes exists, the Stanford bunny:

1. speed: random rays from a sphere around the mesh toward random points of its
   bounding box; closest hit, any hit and all hits. shadekit runs every ray in one
   vectorised call (numba, parallel); VTK is called once per ray from Python (it
   has no batch query), which is how pyvista's ``ray_trace`` uses it too, so its
   figure includes that overhead. Medians of ``--repeat`` runs, and ratios.
2. robustness: rays aimed exactly at every vertex and every edge midpoint. On the
   sphere they start at the centre (the line through 0 and 2v contains v exactly),
   so each must cross the surface exactly once; on the bunny (not star-shaped) a
   short segment along the vertex normal through the vertex (or across the edge)
   must cross once where the surface is a graph over that normal. Counted: misses
   (0 crossings), exactly 1, and double counts (2 or more).

Run: ``python benchmarks/bench_rays.py [--rays 200000] [--vtk-rays 3000] [--repeat 3]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import numpy as np
import pyvista as pv
import vtk

from shadekit.shadows.rays import any_hit, build_bvh, closest_hit, count_hits

MESHES = Path(__file__).resolve().parents[1].parent / "shared" / "meshes"


def median_time(function, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return float(np.median(times))


def random_rays(points, n, seed=0):
    rng = np.random.default_rng(seed)
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, radius = (lo + hi) / 2, np.linalg.norm(hi - lo)
    start = rng.normal(size=(n, 3))
    start = centre + radius * start / np.linalg.norm(start, axis=1, keepdims=True)
    target = lo + rng.random((n, 3)) * (hi - lo)
    return start, target - start


def vtk_polydata(points, triangles):
    return pv.PolyData(points, faces=np.hstack([np.full((len(triangles), 1), 3), triangles]).ravel())


class VTKCasters:
    """VTK's locators, built once, queried one ray at a time."""

    def __init__(self, mesh):
        self.obb = vtk.vtkOBBTree()
        self.obb.SetDataSet(mesh)
        self.obb.BuildLocator()
        self.cell = vtk.vtkCellLocator()
        self.cell.SetDataSet(mesh)
        self.cell.BuildLocator()
        self.static = vtk.vtkStaticCellLocator()
        self.static.SetDataSet(mesh)
        self.static.BuildLocator()

    @staticmethod
    def closest(locator, p1, p2):
        t, x, pc = vtk.reference(0.0), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        sub, cell = vtk.reference(0), vtk.reference(0)
        hits = 0
        for a, b in zip(p1, p2):
            hits += locator.IntersectWithLine(a, b, 0.0, t, x, pc, sub, cell)
        return hits

    @staticmethod
    def all_hits(locator, p1, p2, tol=None):
        points, cells = vtk.vtkPoints(), vtk.vtkIdList()
        counts = np.zeros(len(p1), np.int64)
        for i, (a, b) in enumerate(zip(p1, p2)):
            if tol is None:
                locator.IntersectWithLine(a, b, points, cells)
            else:
                locator.IntersectWithLine(a, b, tol, points, cells)
            counts[i] = cells.GetNumberOfIds()
        return counts


def speed(name, points, triangles, n_rays, n_vtk, repeat):
    bvh = build_bvh(points, triangles)
    build = median_time(lambda: build_bvh(points, triangles), repeat)
    origins, directions = random_rays(points, n_rays)
    closest_hit(bvh, origins[:10], directions[:10])  # compile or load the cache outside the timing
    any_hit(bvh, origins[:10], directions[:10])
    count_hits(bvh, origins[:10], directions[:10])
    ours = {
        "closest": n_rays / median_time(lambda: closest_hit(bvh, origins, directions), repeat),
        "any": n_rays / median_time(lambda: any_hit(bvh, origins, directions), repeat),
        "all": n_rays / median_time(lambda: count_hits(bvh, origins, directions), repeat),
    }
    mesh = vtk_polydata(points, triangles)
    casters = VTKCasters(mesh)
    p1, p2 = origins[:n_vtk], origins[:n_vtk] + directions[:n_vtk] * 3.0
    theirs = {
        "vtkCellLocator closest": n_vtk / median_time(lambda: casters.closest(casters.cell, p1, p2), repeat),
        "vtkStaticCellLocator closest": n_vtk / median_time(lambda: casters.closest(casters.static, p1, p2), repeat),
        "vtkOBBTree all": n_vtk / median_time(lambda: casters.all_hits(casters.obb, p1, p2), repeat),
        "vtkStaticCellLocator all": n_vtk / median_time(lambda: casters.all_hits(casters.static, p1, p2, 0.0),
                                                        repeat),
    }
    print(f"\n{name}: {len(triangles)} triangles, BVH {bvh.n_nodes} nodes, depth {bvh.depth()}, "
          f"build {build * 1e3:.1f} ms")
    print(f"  shadekit  closest {ours['closest']:12,.0f} rays/s   any {ours['any']:12,.0f}   all {ours['all']:12,.0f}")
    for label, rate in theirs.items():
        mine = ours["closest"] if "closest" in label else ours["all"]
        print(f"  {label:30} {rate:12,.0f} rays/s   shadekit is {mine / rate:7.1f}x faster")
    try:
        import embreex.mesh_construction  # noqa: F401
        import embreex.rtcore_scene
        import embreex.mesh_construction as construction

        scene = embreex.rtcore_scene.EmbreeScene()
        construction.TriangleMesh(scene=scene, vertices=points[triangles].astype(np.float32))
        o32, d32 = origins.astype(np.float32), directions.astype(np.float32)
        rate = n_rays / median_time(lambda: scene.run(o32, d32), repeat)
        print(f"  {'embreex closest (float32)':30} {rate:12,.0f} rays/s   shadekit is {ours['closest'] / rate:7.2f}x")
    except ImportError:
        print("  embreex not importable: skipped")


def histogram(counts):
    counts = np.asarray(counts)
    return (f"{int(np.sum(counts == 0)):6d} misses, {int(np.sum(counts == 1)):6d} once, "
            f"{int(np.sum(counts >= 2)):6d} double+")


def unique_edges(triangles):
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    return np.unique(np.sort(edges, axis=1), axis=0)


def robustness(name, points, triangles, *, star_centre=None, normals=None):
    bvh = build_bvh(points, triangles)
    casters = VTKCasters(vtk_polydata(points, triangles))
    edges = unique_edges(triangles)
    targets = {"vertices": points, "edge midpoints": points[edges].mean(axis=1)}
    if star_centre is None:
        # Boundary vertices and edges (the bunny's holes) may rightly be missed: drop them.
        from shadekit.shadows.volumes import face_adjacency

        adjacency = face_adjacency(points, triangles)
        open_edges = adjacency.edges[adjacency.face_count == 1]
        on_boundary = np.zeros(len(points), bool)
        on_boundary[open_edges.ravel()] = True
        keep_edges = ~on_boundary[edges].all(axis=1)
        targets = {"vertices": points[~on_boundary], "edge midpoints": points[edges[keep_edges]].mean(axis=1)}
        vertex_normals, edge_normals = normals[~on_boundary], normals[edges[keep_edges]].sum(axis=1)
        print(f"\n{name}: rays through {len(targets['vertices'])} vertices and {len(targets['edge midpoints'])} edge "
              f"midpoints off the boundary ({int(on_boundary.sum())} boundary vertices left out), along the normal")
    else:
        print(f"\n{name}: rays aimed exactly at {len(points)} vertices and {len(edges)} edge midpoints")
        rng = np.random.default_rng(1)
        direction = rng.normal(size=(20_000, 3))
        generic = star_centre + 2.0 * direction / np.linalg.norm(direction, axis=1, keepdims=True)
        p1 = np.broadcast_to(star_centre, generic.shape)
        print(f"  {'random rays':15} shadekit watertight          "
              f"{histogram(count_hits(bvh, p1, generic - p1, t_min=0.0, t_max=1.0))}")
        print(f"  {'':15} vtkOBBTree (all hits)        {histogram(casters.all_hits(casters.obb, p1, generic))}")
        print(f"  {'':15} vtkStaticCellLocator (all)   "
              f"{histogram(casters.all_hits(casters.static, p1, generic, 0.0))}")
    for label, target in targets.items():
        if star_centre is not None:
            p1 = np.broadcast_to(star_centre, target.shape)
            p2 = star_centre + 2.0 * (target - star_centre)
        else:
            normal = vertex_normals if label == "vertices" else edge_normals
            normal = normal / np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
            step = 1e-3 * float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))
            # target - p1 is exact where Sterbenz's lemma applies, so the line meets the target.
            p1 = target + step * normal
            p2 = p1 + 2.0 * (target - p1)
        ours = count_hits(bvh, p1, p2 - p1, t_min=0.0, t_max=1.0)
        print(f"  {label:15} shadekit watertight          {histogram(ours)}")
        print(f"  {'':15} vtkOBBTree (all hits)        {histogram(casters.all_hits(casters.obb, p1, p2))}")
        print(f"  {'':15} vtkStaticCellLocator (all)   {histogram(casters.all_hits(casters.static, p1, p2, 0.0))}")
        print(f"  {'':15} vtkCellLocator (all, tol 0)  {histogram(casters.all_hits(casters.cell, p1, p2, 0.0))}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rays", type=int, default=200_000)
    parser.add_argument("--vtk-rays", type=int, default=3_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, python "
          f"{platform.python_version()}, VTK {vtk.vtkVersion.GetVTKVersion()}")
    sphere = pv.Sphere(radius=1.0, theta_resolution=120, phi_resolution=80)
    meshes = [("sphere 120x80", np.asarray(sphere.points, float), sphere.regular_faces.astype(np.int64))]
    bunny = MESHES / "stanford-bunny.obj"
    if bunny.is_file():
        b = pv.read(bunny).clean().compute_normals(split_vertices=False, auto_orient_normals=False)
        meshes.append(("bunny", np.asarray(b.points, float), b.regular_faces.astype(np.int64),
                       np.asarray(b.point_data["Normals"], float)))
    else:
        print(f"(bunny not found in {MESHES}: sphere only)")
    for entry in meshes:
        speed(entry[0], entry[1], entry[2], args.rays, args.vtk_rays, args.repeat)
    robustness("sphere 120x80", meshes[0][1], meshes[0][2], star_centre=np.zeros(3))
    if len(meshes) > 1:
        robustness("bunny", meshes[1][1], meshes[1][2], normals=meshes[1][3])


if __name__ == "__main__":
    main()
