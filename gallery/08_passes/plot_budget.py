"""
An accuracy budget picks the model: render(scene, "auto", tolerance=1)
======================================================================

The accuracy study measured what each model buys: flat shading is several grey
levels off the exact picture on a coarse mesh, Gouraud loses the highlight's shape,
Phong is closest. ``shadekit.plan(scene, tolerance=1.0)`` estimates, from the scene
alone and before rasterizing, each model's RMS error per surface (the spread of a
face's vertex colours around its flat colour, the Phong value at its centroid against
the Gouraud value there) and picks the cheapest model expected within the tolerance.

**How to read this figure.** Left: the measured RMS error (8-bit grey levels, log
scale) of flat, Gouraud and Phong against the number of triangles of the analytic
ellipsoid, the dashed line the tolerance, and the model ``"auto"`` chose at each level
as a large ring on its curve: always a model under the line where one exists, the
cheapest of them (Phong where none is). Right: the median time of each fixed model and
of ``"auto"`` (planning included) at each level: auto costs about what the model it
chose costs, plus a millisecond or two of planning. With a compiled engine the three
models cost within about 15 % of each other (the rasterization is shared), so what the
budget buys is a guaranteed accuracy for the least work, not a large saving of time.
"""

# %%
# Every level: errors, times and the choice
# -----------------------------------------
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from shadekit.bench.budget import run_budget_study  # noqa: E402

out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)

tolerance = 1.0
REPEATS = int(os.environ.get("SHADEKIT_GALLERY_REPEATS", "5"))  # SHADEKIT_GALLERY_REPEATS: fewer for the test suite's smoke run (its times are not read)
size = (480, 360)
runs = run_budget_study(ellipsoid_levels=(12, 24, 48, 96, 192), torus_levels=(), size=size,
                        tolerance=tolerance, repeats=REPEATS)
for run in runs:
    print(f"{run.triangles:>8,} triangles: chose {run.chosen:8} error {run.errors['auto']:.3f} "
          f"(estimates flat {run.estimates['flat']:.2f}, gouraud {run.estimates['gouraud']:.2f}); "
          f"time {1000 * run.times_s['auto']:.1f} ms vs always-Phong {1000 * run.times_s['phong']:.1f} ms")

# %%
# The figure
# ----------
figure, (error_axes, time_axes) = plt.subplots(1, 2, figsize=(12, 4.4))
triangles = [run.triangles for run in runs]
styles = {"flat": ("#4c72b0", "s"), "gouraud": ("#55a868", "^"), "phong": ("#c44e52", "o")}
for model, (colour, marker) in styles.items():
    error_axes.loglog(triangles, [run.errors[model] for run in runs], marker=marker, color=colour, label=model)
for run in runs:
    colour = styles[run.chosen][0]
    error_axes.scatter([run.triangles], [run.errors[run.chosen]], s=260, facecolors="none", edgecolors=colour,
                       linewidths=2.2, zorder=5)
error_axes.scatter([], [], s=160, facecolors="none", edgecolors="black", linewidths=2, label='"auto" chose this')
error_axes.axhline(tolerance, color="black", linestyle="--", linewidth=1, label=f"tolerance {tolerance:g}")
error_axes.set(xlabel="triangles (ellipsoid)", ylabel="RMS error (8-bit grey levels)",
               title="measured error of each model; the budget's choice")
error_axes.legend(fontsize=9, loc="lower left")
width = 0.2
positions = range(len(runs))
bars = {"flat": "#4c72b0", "gouraud": "#55a868", "phong": "#c44e52", "auto": "#8172b2"}
for k, (name, colour) in enumerate(bars.items()):
    label = '"auto" (planning included)' if name == "auto" else name
    time_axes.bar([p + (k - 1.5) * width for p in positions], [1000 * r.times_s[name] for r in runs], width,
                  label=label, color=colour, edgecolor="black" if name == "auto" else "none")
time_axes.set_xticks(list(positions), [f"{r.triangles:,}\nchose {r.chosen}" for r in runs], fontsize=8)
time_axes.set(ylabel="median time (ms)", title=f"time of each model and of auto ({size[0]} x {size[1]})")
time_axes.legend(fontsize=9, loc="upper left")
figure.tight_layout()
figure.savefig(out_dir / "accuracy_budget.png", dpi=90)
plt.close(figure)
