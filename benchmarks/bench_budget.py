"""The accuracy budget against every fixed model: errors, times, and the two checks per level.

    python benchmarks/bench_budget.py [--size W H] [--repeats N] [--tolerance T] [--quick]
                                      [--json FILE] [--markdown FILE]

For the ellipsoid of ``shadekit bench accuracy`` and a torus, at every tessellation
level: each fixed model's RMS error against the exact ray-cast picture (8-bit grey
levels) and median render time, ``render(scene, "auto", tolerance=T)``'s choice, its
error and time (planning included), and

- ``meets``: auto is within T wherever some fixed model is;
- ``ratio``: auto's time over the cheapest fixed model within T (target <= 1.25);
- ``saved``: auto's time over always-Phong.

The timed calls of a level go round the four contenders in turn (a burst of load
falls on all alike); quote the ratios, not the milliseconds.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from shadekit.bench.budget import DEFAULT_ELLIPSOID_LEVELS, DEFAULT_TORUS_LEVELS, run_budget_study  # noqa: E402
from shadekit.bench.records import json_safe  # noqa: E402


def table(runs) -> str:
    head = ("| surface | level | triangles | flat | gouraud | phong | auto (chosen) | estimate flat / gouraud "
            "| ms flat / gouraud / phong / auto | meets | ratio to cheapest meeting | auto / phong |")
    lines = [head, "|" + "---|" * 12]
    for run in runs:
        e, t = run.errors, {k: 1000 * v for k, v in run.times_s.items()}
        meets = "yes" if run.auto_meets or not run.meeting else "**no**"
        ratio = "-" if math.isnan(run.cost_ratio) else f"{run.cost_ratio:.2f}"
        lines.append(
            f"| {run.surface} | {run.level} | {run.triangles:,} | {e['flat']:.3f} | {e['gouraud']:.3f} | "
            f"{e['phong']:.3f} | {e['auto']:.3f} ({run.chosen}) | {run.estimates['flat']:.3f} / "
            f"{run.estimates['gouraud']:.3f} | {t['flat']:.1f} / {t['gouraud']:.1f} / {t['phong']:.1f} / "
            f"{t['auto']:.1f} | {meets} | {ratio} | {run.times_s['auto'] / run.times_s['phong']:.2f} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", nargs=2, type=int, default=(640, 480), metavar=("W", "H"))
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--tolerance", type=float, default=1.0)
    parser.add_argument("--quick", action="store_true", help="three levels each, 320 x 240, 3 repeats")
    parser.add_argument("--json", type=Path)
    parser.add_argument("--markdown", type=Path)
    args = parser.parse_args(argv)
    ellipsoid_levels, torus_levels, size, repeats = DEFAULT_ELLIPSOID_LEVELS, DEFAULT_TORUS_LEVELS, args.size, args.repeats
    if args.quick:
        ellipsoid_levels, torus_levels, size, repeats = (24, 48, 96), (16, 32, 64), (320, 240), 3
    runs = run_budget_study(ellipsoid_levels=ellipsoid_levels, torus_levels=torus_levels, size=tuple(size),
                            tolerance=args.tolerance, repeats=repeats, progress=True)
    text = table(runs)
    print(text)
    failures = [r for r in runs if r.meeting and not r.auto_meets]
    slow = [r for r in runs if not math.isnan(r.cost_ratio) and r.cost_ratio > 1.25]
    print(f"\nauto misses the tolerance where a fixed model meets it: {len(failures)}; "
          f"auto costs more than 1.25x the cheapest meeting model: {len(slow)} of {len(runs)} levels")
    if args.json:
        args.json.write_text(json.dumps(json_safe([r.as_dict() for r in runs]), indent=2))
    if args.markdown:
        args.markdown.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
