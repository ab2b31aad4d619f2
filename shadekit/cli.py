"""The ``shadekit`` command.

``shadekit compare [MESH] --out FILE.png [--json FILE.json] [--size W H]`` draws VTK's
flat / "Gouraud" / Phong beside shadekit's flat / Gouraud and writes the measured
differences, the scene and the plan as JSON (next to the PNG unless ``--json`` says
where). ``shadekit hexcone --out FILE.png`` draws the HSV hexcone and the HLS double
hexcone. ``shadekit bench accuracy [--out DIR]`` sweeps tessellation levels x
{flat, Gouraud, Phong} against an exact ray-cast ellipsoid and writes CSV, JSON and
the error-against-time figure; ``shadekit bench transparency [--out DIR]`` does the same for
ordered and painter's compositing and the refraction tracer; both take ``--workers N`` (a
local Dask cluster) or ``--scheduler ADDRESS`` (an existing one). ``shadekit render MESH
--model phong --out FILE.png`` renders one picture; ``--orbit N --out DIR`` renders N frames
of a light orbiting the mesh, in parallel with ``--workers`` or ``--scheduler``, and an
animated GIF. ``shadekit view [MESH] [--port N] [--host 127.0.0.1]`` serves a browser view
(trame) of VTK's shading beside shadekit's, with the light and the material under control.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``shadekit <command>: error: ...``, exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _finite_float(text: str) -> float:
    """A float argument that refuses NaN and inf."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def _positive_int(text: str) -> int:
    """An integer argument >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text!r}")
    return value


def _writable_parent(path: Path, what: str) -> None:
    """Refuse ``path`` if its nearest existing ancestor is not a folder this process can write into."""
    ancestor = path.absolute().parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ValueError(f"{what} {str(path)!r} cannot be created: {str(ancestor)!r} is a file, not a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise ValueError(f"{what} {str(path)!r} cannot be written: no write permission in {str(ancestor)!r}")


def check_file_target(path, what: str) -> Path:
    """``path`` as a Path if a file can be written there, else a ValueError naming ``what``.

    Parameters
    ----------
    path : str or path-like
        Where a file will be written.
    what : str
        The argument's name for the message (``"--out"``).

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> check_file_target(".", "--out")
    Traceback (most recent call last):
    ...
    ValueError: --out '.' is a folder; give a file path
    """
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{what} {str(path)!r} is a folder; give a file path")
    if path.exists() and not os.access(path, os.W_OK):
        raise ValueError(f"{what} {str(path)!r} cannot be written: no write permission")
    _writable_parent(path, what)
    return path


def check_folder_target(path, what: str) -> Path:
    """``path`` as a Path if it is, or can become, a writable folder, else a ValueError naming ``what``.

    Parameters
    ----------
    path : str or path-like
        A folder results will be written into.
    what : str
        The argument's name for the message (``"--out"``).

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise ValueError(f"{what} {str(path)!r} is a file; give a folder")
        if not os.access(path, os.W_OK | os.X_OK):
            raise ValueError(f"{what} {str(path)!r} cannot be written: no write permission")
        return path
    _writable_parent(path, what)
    return path


def _obj_diagnosis(path: Path) -> str:
    """The first OBJ face index that names no vertex (0, or past the vertices), or ''."""
    vertices = 0
    try:
        lines = path.read_text(errors="replace").splitlines()
    except OSError:
        return ""
    faces = 0
    for number, line in enumerate(lines, 1):
        fields = line.split()
        if not fields:
            continue
        if fields[0] == "v":
            vertices += 1
        elif fields[0] == "f":
            for field in fields[1:]:
                try:
                    index = int(field.split("/")[0])
                except ValueError:
                    return f"line {number}: face {faces} has a non-integer index {field!r}"
                if index == 0 or index < -vertices:
                    return (f"line {number}: face {faces} names vertex {index}, but "
                            f"{vertices} vertices precede it (OBJ indices start at 1; -1 is the last)")
            faces += 1
    return ""


def read_mesh(path) -> "pyvista.DataSet":
    """Read a mesh file with pyvista, or raise a ValueError naming the file (never an empty mesh).

    Parameters
    ----------
    path : str or path-like
        Any format pyvista reads.

    Returns
    -------
    pyvista.DataSet
        With at least one point and one cell.
    """
    import logging
    import warnings

    import pyvista as pv
    from vtkmodules.vtkCommonCore import vtkObject

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"mesh file {str(path)!r} does not exist" if not path.exists()
                         else f"mesh file {str(path)!r} is not a file")
    shown = vtkObject.GetGlobalWarningDisplay()
    vtkObject.GlobalWarningDisplayOff()  # the reader's multi-line VTK errors: summarised below instead
    logging.disable(logging.ERROR)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mesh = pv.read(path)
    except Exception as error:  # noqa: BLE001 - any reader failure is a bad file
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise ValueError(f"mesh file {str(path)!r} cannot be read: {first}") from None
    finally:
        vtkObject.SetGlobalWarningDisplay(shown)
        logging.disable(logging.NOTSET)
    if not isinstance(mesh, pv.DataSet):
        raise ValueError(f"mesh file {str(path)!r} holds a {type(mesh).__name__}, not a single mesh")
    if mesh.n_points == 0 or mesh.n_cells == 0:
        why = _obj_diagnosis(path) if path.suffix.lower() == ".obj" else ""
        raise ValueError(f"mesh file {str(path)!r}: the reader returned {mesh.n_points} points and "
                         f"{mesh.n_cells} cells" + (f" ({why})" if why else " (an empty or malformed file)"))
    return mesh


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="shadekit", description=__doc__.splitlines()[0])
    parser.add_argument("--debug", action="store_true", help="show the traceback of a failure")
    commands = parser.add_subparsers(dest="command", required=True)
    debug = _Parser(add_help=False)
    debug.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="show the traceback of a failure")
    compare = commands.add_parser("compare", parents=[debug],
                                  help="VTK's shading beside shadekit's, with measured differences")
    compare.add_argument("mesh", nargs="?", help="a mesh file pyvista can read; the built-in scene if omitted")
    compare.add_argument("--out", default="compare.png", help="figure path (PNG)")
    compare.add_argument("--json", dest="json_path", help="JSON path (default: the figure's path with .json)")
    compare.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), help="panel size in pixels")
    compare.add_argument("--weld", action="store_true", help="merge coincident points (texture seams)")
    compare.add_argument("--feature-angle", type=_finite_float, help="split vertices on creases sharper than this (degrees)")
    bench = commands.add_parser("bench", parents=[debug], help="accuracy against time")
    bench_commands = bench.add_subparsers(dest="bench_command", required=True)
    accuracy = bench_commands.add_parser(
        "accuracy", parents=[debug], help="flat / Gouraud / Phong error against an exact ray-cast ellipsoid, and their time")
    accuracy.add_argument("--out", default="accuracy", help="folder for accuracy.csv, accuracy.json and the figure")
    accuracy.add_argument("--levels", nargs="+", type=_positive_int,
                          help="tessellation levels: latitude bands n_lat of the ellipsoid (2 n_lat segments around)")
    accuracy.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), help="image size in pixels")
    accuracy.add_argument("--repeats", type=_positive_int, help="timed calls per run (median reported)")
    accuracy.add_argument("--no-progress", action="store_true", help="no progress bar")
    _add_engine(accuracy)
    transparency = bench_commands.add_parser(
        "transparency", parents=[debug], help="ordered / painter's compositing and refraction: error against exact references, time")
    transparency.add_argument("--out", default="transparency", help="folder for the CSV, JSON and figure")
    transparency.add_argument("--levels", nargs="+", type=_positive_int, help="sphere tessellation levels")
    transparency.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), help="image size in pixels")
    transparency.add_argument("--repeats", type=_positive_int, help="timed calls per run (median reported)")
    transparency.add_argument("--no-progress", action="store_true", help="no progress bar")
    _add_engine(transparency)
    render = commands.add_parser("render", parents=[debug],
                                 help="one picture of a mesh, or N frames of a light orbiting it (and a GIF)")
    render.add_argument("mesh", help="a mesh file pyvista can read")
    render.add_argument("--model", default="phong", choices=("flat", "gouraud", "phong", "auto"),
                        help="shading model; auto: the cheapest expected within 1 grey level RMS (shadekit.plan)")
    render.add_argument("--out", required=True,
                        help="PNG path; with --orbit, a folder for frame_000.png ... and orbit.gif")
    render.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), help="image size in pixels (400 400)")
    render.add_argument("--orbit", type=_positive_int, metavar="N",
                        help="render N frames of the light orbiting the mesh about the view-up axis")
    render.add_argument("--weld", action="store_true", help="merge coincident points (texture seams)")
    render.add_argument("--no-progress", action="store_true", help="no progress bar")
    _add_engine(render)
    hexcone = commands.add_parser("hexcone", parents=[debug], help="the HSV hexcone and the HLS double hexcone, side by side")
    hexcone.add_argument("--out", default="hexcone.png", help="figure path (PNG)")
    view = commands.add_parser("view", parents=[debug],
                               help="a browser view: VTK's shading beside shadekit's, the light moves (trame)")
    view.add_argument("mesh", nargs="?", help="a mesh file pyvista can read; the built-in scene if omitted")
    view.add_argument("--port", type=int, default=8080, help="TCP port (0: a free one)")
    view.add_argument("--host", default="127.0.0.1", help="interface to bind (loopback unless told otherwise)")
    view.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), help="picture size in pixels (400 300)")
    return parser


def _add_engine(parser) -> None:
    engine = parser.add_mutually_exclusive_group()
    engine.add_argument("--workers", type=_positive_int, metavar="N",
                        help="run on a local Dask cluster of N single-threaded worker processes")
    engine.add_argument("--scheduler", metavar="ADDRESS", help="run on the Dask cluster at ADDRESS (tcp://host:8786)")


def _render(args) -> int:
    size = tuple(args.size) if args.size else (400, 400)
    out = check_folder_target(args.out, "--out") if args.orbit else check_file_target(args.out, "--out")
    from shadekit.limits import check_frame

    if args.orbit:  # the memory budget on the size alone, before the mesh is read: each orbit frame is held whole
        check_frame(*size, what="frame")
    # A single picture is rendered in tiles as small as the budget needs (shadekit.tiles): any size.
    from shadekit.render_batch import render_orbit, render_picture

    mesh = read_mesh(args.mesh)
    try:
        if not args.orbit:
            render_picture(mesh, out, model=args.model, size=size, weld=args.weld)
            print(f"wrote {out}")
            return 0
        paths, gif = render_orbit(mesh, out, args.orbit, model=args.model, size=size, weld=args.weld,
                                  workers=args.workers, scheduler=args.scheduler, progress=not args.no_progress)
    except ValueError as error:
        raise ValueError(f"mesh file {args.mesh!r}: {error}") from None
    print(f"wrote {len(paths)} frames and {gif}")
    return 0


def _hexcone(args) -> int:
    out = check_file_target(args.out, "--out")
    from shadekit.colors.plots import plot_hexcones

    out.parent.mkdir(parents=True, exist_ok=True)
    plot_hexcones(out)
    print(f"wrote {out}")
    return 0


def _bench(args) -> int:
    out = check_folder_target(args.out, "--out")
    if args.bench_command == "transparency":
        from shadekit.bench.transparency import run_transparency_sweep as run_sweep
    else:
        from shadekit.bench.accuracy import run_accuracy_sweep as run_sweep

    options = {name: value for name, value in (("levels", tuple(args.levels) if args.levels else None),
                                               ("size", tuple(args.size) if args.size else None),
                                               ("repeats", args.repeats), ("workers", args.workers),
                                               ("scheduler", args.scheduler)) if value is not None}
    sweep = run_sweep(out, progress=not args.no_progress, **options)
    print(sweep.table())
    print(f"wrote {sweep.csv_path}, {sweep.json_path} and {sweep.figure_path}")
    return 0


def _compare(args) -> int:
    out = check_file_target(args.out, "--out")
    json_path = check_file_target(args.json_path, "--json") if args.json_path else out.with_suffix(".json")
    if not args.json_path:
        check_file_target(json_path, "the JSON path (--out with .json)")
    if args.size:  # the memory budget on the size alone, before a mesh is read or a window opened
        from shadekit.limits import COMPARE_BYTES_PER_PIXEL, check_frame

        check_frame(*args.size, bytes_per_pixel=COMPARE_BYTES_PER_PIXEL, what="comparison")
    from shadekit.compare import compare
    from shadekit.scenes import default_scene, mesh_scene

    size = tuple(args.size) if args.size else None
    if args.mesh:
        mesh = read_mesh(args.mesh)
        try:
            scene = mesh_scene(mesh, size=size or (400, 400), weld=args.weld, feature_angle=args.feature_angle)
        except ValueError as error:
            raise ValueError(f"mesh file {args.mesh!r}: {error}") from None
    else:
        scene = default_scene(size or (400, 300))
    result = compare(scene)
    out.parent.mkdir(parents=True, exist_ok=True)
    plotter = result.figure()
    plotter.screenshot(str(out))
    plotter.close()
    json_path.parent.mkdir(parents=True, exist_ok=True)
    json_path.write_text(json.dumps(result.as_dict(), indent=2))
    for name, stats in result.differences.items():
        print(f"{name}: max {stats['max']}, mean {stats['mean']}, within 1 level {stats['within_1']}")
    print(f"wrote {out} and {json_path}")
    return 0


def _view(args) -> int:
    if not 0 <= args.port <= 65535:
        raise ValueError(f"--port must be in [0, 65535], got {args.port}")
    size = tuple(args.size) if args.size else (400, 300)
    from shadekit.limits import check_frame

    check_frame(*size, what="picture")
    mesh = read_mesh(args.mesh) if args.mesh else None
    try:
        import trame  # noqa: F401
        import trame_vtk  # noqa: F401
        import trame_vuetify  # noqa: F401
    except ImportError as error:
        raise ValueError(f"the viewer needs trame, trame-vtk and trame-vuetify ({error}): "
                         "python -m pip install trame trame-vtk trame-vuetify") from None
    from shadekit.viewer import serve

    try:
        serve(mesh, port=args.port, host=args.host, size=size)
    except KeyboardInterrupt:
        pass
    print("shadekit view: stopped")
    return 0


def _one_line(error: BaseException) -> str:
    text = " ".join(str(error).split())
    return text or type(error).__name__


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``shadekit`` command.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``shadekit``; ``sys.argv[1:]`` if omitted.

    Returns
    -------
    int
        The exit status, 0. A failure exits instead (``SystemExit``) with one line
        ``shadekit <command>: ...`` on stderr and status 1 (2 for a bad argument, from
        argparse), without a traceback unless ``--debug`` is given.

    Examples
    --------
    >>> main(["compare", "no-such-mesh.obj"])
    Traceback (most recent call last):
    ...
    SystemExit: shadekit compare: mesh file 'no-such-mesh.obj' does not exist
    """
    args = _parser().parse_args(argv)
    command = args.command if args.command != "bench" else f"bench {args.bench_command}"
    run = {"compare": _compare, "hexcone": _hexcone, "bench": _bench, "render": _render, "view": _view}[args.command]
    try:
        return run(args)
    except (ValueError, TypeError, OSError) as error:  # bad input: one line, not a traceback
        if args.debug:
            raise
        raise SystemExit(f"shadekit {command}: {_one_line(error)}") from None
    except MemoryError as error:
        if args.debug:
            raise
        raise SystemExit(f"shadekit {command}: out of memory ({_one_line(error)}); "
                         "see SHADEKIT_MEMORY_BUDGET in docs/limits.md") from None
    except KeyboardInterrupt:
        raise SystemExit(f"shadekit {command}: interrupted") from None
    except Exception as error:  # noqa: BLE001 - a bug: still one line, the traceback on --debug
        if args.debug:
            raise
        raise SystemExit(f"shadekit {command}: internal error: {type(error).__name__}: {_one_line(error)} "
                         "(run with --debug for the traceback)") from None


if __name__ == "__main__":
    sys.exit(main())
