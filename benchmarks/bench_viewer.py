"""Benchmark: what one update of ``shadekit view`` costs for a 200 k-triangle mesh at 800 x 600.

The viewer rasterizes once; a change of the light or of the material re-shades the
existing fragments (:func:`shadekit.shade_fragments`). Timed here, one process, for
each model, round-robin (one call of each contender per round), median of the rounds:

- ``reshade``: ``shade_fragments`` after the light moved (what the viewer does);
- ``render``: ``render(scene, model)`` again (rasterize + shade), what it would cost without
  the fragments;
- ``update``: the viewer's whole update (:meth:`shadekit.viewer.ViewerModel.update`: the
  re-shade, VTK's built-in picture of the same scene drawn and read back, the difference
  map and its numbers), and its PNG encoding for the browser;
- ``page``: what the app does on a change (``ctrl.refresh``: the update, the three PNGs,
  the course's shaders re-installed on the interactive view), and that view's next
  render (what the remote view sends the browser).

Run: ``python benchmarks/bench_viewer.py [--repeat 5] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time

import pyvista as pv

import shadekit as sk
from shadekit.viewer import ViewerModel, ViewerState, build_app, png_data_url

SIZE = (800, 600)
MODELS = ("flat", "gouraud", "phong")


def mesh_of_200k() -> pv.PolyData:
    """A torus of 200 000 triangles (400 x 250 quads): curved everywhere, not a sphere (see ARCHITECTURE.md)."""
    torus = pv.ParametricTorus(ringradius=1.0, crosssectionradius=0.4, u_res=400, v_res=250, w_res=1)
    return torus.triangulate().clean()


def median_seconds(calls, repeat: int) -> list[float]:
    """Each call's median over ``repeat`` rounds, the calls interleaved; one warm-up round first."""
    for call in calls:
        call()
    times = [[] for _ in calls]
    for _ in range(repeat):
        for index, call in enumerate(calls):
            start = time.perf_counter()
            call()
            times[index].append(time.perf_counter() - start)
    return [statistics.median(t) for t in times]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", help="write the results here")
    args = parser.parse_args()
    mesh = mesh_of_200k()
    viewer = ViewerModel(mesh, size=SIZE)
    triangles = sum(len(s.prepared.triangles) for s in viewer.base.surfaces)
    covered = int(viewer.fragments.coverage.sum())
    print(f"{triangles:,} triangles, {SIZE[0]} x {SIZE[1]}, {covered:,} covered pixels; "
          f"{os.cpu_count()} CPUs, {platform.processor() or platform.machine()}, median of {args.repeat}")
    rows = []
    for model in MODELS:
        states = [ViewerState(model=model, azimuth=a) for a in (20.0, 50.0)]
        scenes = [viewer.scene(s) for s in states]
        turn = {"i": 0}

        def next_index() -> int:
            turn["i"] ^= 1
            return turn["i"]

        reshade, full, update, encode = median_seconds([
            lambda: sk.shade_fragments(scenes[next_index()], viewer.fragments, model),
            lambda: sk.render(scenes[next_index()], model),
            lambda: viewer.update(states[next_index()]),
            lambda: png_data_url(viewer.update(states[next_index()]).shadekit),
        ], args.repeat)
        last = viewer.update(states[0])
        rows.append({"model": model, "reshade_ms": 1e3 * reshade, "render_ms": 1e3 * full,
                     "update_ms": 1e3 * update, "update_and_png_ms": 1e3 * encode,
                     "vtk_ms": 1e3 * last.seconds["vtk"], "difference_ms": 1e3 * last.seconds["difference"]})
        row = rows[-1]
        print(f"{model:8s} re-shade {row['reshade_ms']:7.1f} ms | render again {row['render_ms']:7.1f} ms "
              f"(x{full / reshade:.1f}) | viewer update {row['update_ms']:7.1f} ms (VTK {row['vtk_ms']:.1f}, "
              f"difference {row['difference_ms']:.1f}) | + PNG {row['update_and_png_ms']:7.1f} ms")
    server = build_app(viewer, name="bench")
    interactive = viewer.plotters[0]
    for model in MODELS:
        turn = {"i": 0}

        def move() -> None:
            turn["i"] ^= 1
            server.state.model = model
            server.state.light_azimuth = (20.0, 50.0)[turn["i"]]
            server.controller.refresh()

        def move_and_draw() -> None:
            move()
            interactive.render_window.Render()

        page, page_and_view = median_seconds([move, move_and_draw], args.repeat)
        row = next(r for r in rows if r["model"] == model)
        row.update(page_ms=1e3 * page, page_and_view_ms=1e3 * page_and_view)
        print(f"{model:8s} page update {row['page_ms']:7.1f} ms | + the course-shader view rendered "
              f"{row['page_and_view_ms']:7.1f} ms")
    viewer.close()
    if args.json:
        with open(args.json, "w") as out:
            json.dump({"triangles": triangles, "size": SIZE, "covered": covered, "repeat": args.repeat,
                       "rows": rows}, out, indent=2)


if __name__ == "__main__":
    main()
