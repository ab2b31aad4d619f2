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
cheapest of them. Right: the time of ``"auto"`` (planning included) and of always-Phong
at each level, medians of the repeats.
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
runs = run_budget_study(ellipsoid_levels=(12, 24, 48, 96, 192), torus_levels=(), size=(320, 240),
                        tolerance=tolerance, repeats=3)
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
width = 0.38
positions = range(len(runs))
time_axes.bar([p - width / 2 for p in positions], [1000 * r.times_s["auto"] for r in runs], width,
              label='"auto" (planning included)', color="#8172b2")
time_axes.bar([p + width / 2 for p in positions], [1000 * r.times_s["phong"] for r in runs], width,
              label="always Phong", color="#c44e52")
time_axes.set_xticks(list(positions), [f"{r.triangles:,}\n{r.chosen}" for r in runs], fontsize=8)
time_axes.set(ylabel="median time (ms)", title="time: auto against always-Phong (320 x 240)")
time_axes.legend(fontsize=9, loc="upper left")
figure.tight_layout()
figure.savefig(out_dir / "accuracy_budget.png", dpi=90)
plt.close(figure)
