"""The ``shadekit`` command.

``shadekit compare [MESH] --out FILE.png [--json FILE.json] [--size W H]`` draws VTK's
flat / "Gouraud" / Phong beside shadekit's flat / Gouraud and writes the measured
differences, the scene and the plan as JSON (next to the PNG unless ``--json`` says
where). ``shadekit hexcone --out FILE.png`` draws the HSV hexcone and the HLS double
hexcone. ``shadekit bench accuracy [--out DIR]`` sweeps tessellation levels x
{flat, Gouraud, Phong} against an exact ray-cast ellipsoid and writes CSV, JSON and
the error-against-time figure; ``shadekit bench transparency [--out DIR]`` does the same for
ordered and painter's compositing and the refraction tracer.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

__all__ = ["main"]


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="shadekit", description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    compare = commands.add_parser("compare", help="VTK's shading beside shadekit's, with measured differences")
    compare.add_argument("mesh", nargs="?", help="a mesh file pyvista can read; the built-in scene if omitted")
    compare.add_argument("--out", default="compare.png", help="figure path (PNG)")
    compare.add_argument("--json", dest="json_path", help="JSON path (default: the figure's path with .json)")
    compare.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), help="panel size in pixels")
    compare.add_argument("--weld", action="store_true", help="merge coincident points (texture seams)")
    compare.add_argument("--feature-angle", type=float, help="split vertices on creases sharper than this (degrees)")
    bench = commands.add_parser("bench", help="accuracy against time")
    bench_commands = bench.add_subparsers(dest="bench_command", required=True)
    accuracy = bench_commands.add_parser(
        "accuracy", help="flat / Gouraud / Phong error against an exact ray-cast ellipsoid, and their time")
    accuracy.add_argument("--out", default="accuracy", help="folder for accuracy.csv, accuracy.json and the figure")
    accuracy.add_argument("--levels", nargs="+", type=int,
                          help="tessellation levels: latitude bands n_lat of the ellipsoid (2 n_lat segments around)")
    accuracy.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), help="image size in pixels")
    accuracy.add_argument("--repeats", type=int, help="timed calls per run (median reported)")
    accuracy.add_argument("--no-progress", action="store_true", help="no progress bar")
    transparency = bench_commands.add_parser(
        "transparency", help="ordered / painter's compositing and refraction: error against exact references, time")
    transparency.add_argument("--out", default="transparency", help="folder for the CSV, JSON and figure")
    transparency.add_argument("--levels", nargs="+", type=int, help="sphere tessellation levels")
    transparency.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), help="image size in pixels")
    transparency.add_argument("--repeats", type=int, help="timed calls per run (median reported)")
    transparency.add_argument("--no-progress", action="store_true", help="no progress bar")
    hexcone = commands.add_parser("hexcone", help="the HSV hexcone and the HLS double hexcone, side by side")
    hexcone.add_argument("--out", default="hexcone.png", help="figure path (PNG)")
    return parser


def _hexcone(args) -> int:
    from shadekit.colors.plots import plot_hexcones

    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    plot_hexcones(out)
    print(f"wrote {out}")
    return 0


def _bench(args) -> int:
    if args.bench_command == "transparency":
        from shadekit.bench.transparency import run_transparency_sweep as run_sweep
    else:
        from shadekit.bench.accuracy import run_accuracy_sweep as run_sweep

    options = {name: value for name, value in (("levels", tuple(args.levels) if args.levels else None),
                                               ("size", tuple(args.size) if args.size else None),
                                               ("repeats", args.repeats)) if value is not None}
    sweep = run_sweep(Path(args.out), progress=not args.no_progress, **options)
    print(sweep.table())
    print(f"wrote {sweep.csv_path}, {sweep.json_path} and {sweep.figure_path}")
    return 0


def _compare(args) -> int:
    import pyvista as pv

    from shadekit.compare import compare
    from shadekit.scenes import default_scene, mesh_scene

    size = tuple(args.size) if args.size else None
    if args.mesh:
        path = Path(args.mesh)
        if not path.is_file():
            raise SystemExit(f"shadekit compare: mesh file {str(path)!r} does not exist")
        mesh = pv.read(path)
        scene = mesh_scene(mesh, size=size or (400, 400), weld=args.weld, feature_angle=args.feature_angle)
    else:
        scene = default_scene(size or (400, 300))
    result = compare(scene)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    plotter = result.figure()
    plotter.screenshot(str(out))
    plotter.close()
    json_path = Path(args.json_path) if args.json_path else out.with_suffix(".json")
    json_path.parent.mkdir(parents=True, exist_ok=True)
    json_path.write_text(json.dumps(result.as_dict(), indent=2))
    for name, stats in result.differences.items():
        print(f"{name}: max {stats['max']}, mean {stats['mean']}, within 1 level {stats['within_1']}")
    print(f"wrote {out} and {json_path}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``shadekit`` command.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``shadekit``; ``sys.argv[1:]`` if omitted.

    Returns
    -------
    int
        The exit status (bad input exits with a one-line message instead).

    Examples
    --------
    >>> main(["compare", "no-such-mesh.obj"])
    Traceback (most recent call last):
    ...
    SystemExit: shadekit compare: mesh file 'no-such-mesh.obj' does not exist
    """
    args = _parser().parse_args(argv)
    try:
        if args.command == "compare":
            return _compare(args)
        if args.command == "hexcone":
            return _hexcone(args)
        if args.command == "bench":
            return _bench(args)
    except (ValueError, TypeError, OSError) as error:  # bad input: one line, not a traceback
        raise SystemExit(f"shadekit {args.command}: {error}") from None
    return 2  # pragma: no cover - argparse rejects unknown commands


if __name__ == "__main__":
    sys.exit(main())
