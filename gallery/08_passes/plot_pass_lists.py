"""
What runs, and why: the plan's pass list for four scenes
========================================================

``shadekit.plan(scene)`` decides, before any work, which passes a picture needs
(rasterize one z-buffer or every layer, per-light visibility, shade, composite,
refraction), and for each surface which terms of the local model run and which
shading model draws it; ``shadekit.render`` runs exactly that list.

**How to read this figure.** One row per scene, its passes left to right in the
order they run; a pass the scene does not call for is a grey, dashed box. An opaque
scene needs two passes; shadows add the visibility pass; a glass caster keeps every
layer of each pixel and composites them; a refracting sphere adds the traced rays.
The printed plans below give each decision's reason in words.
"""

# %%
# Four scenes and their plans
# ---------------------------
import dataclasses
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyBboxPatch  # noqa: E402

import shadekit as sk  # noqa: E402
from shadekit.plan import STEPS  # noqa: E402
from shadekit.shadows.scenes import caster_over_plane  # noqa: E402
from shadekit.transparency.scenes import glass_over_strips  # noqa: E402

out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)

opaque = caster_over_plane(size=(160, 120))
glass = sk.Material(color=(0.6, 0.8, 1.0), ka=0.1, kd=0.5, ks=0.3, shininess=20, kt=0.5)
scenes = {
    "opaque sphere over a plane": opaque,
    "+ shadows (z-pass)": dataclasses.replace(opaque, shadows="zpass"),
    "glass sphere (kt 0.5), shadows": dataclasses.replace(
        opaque, surfaces=(sk.Surface(opaque.surfaces[0].mesh, glass, name="glass"), opaque.surfaces[1]),
        shadows="zpass"),
    "refracting sphere (n = 1.5), shadows": glass_over_strips(size=(160, 120), shadows="zpass"),
}
plans = {name: sk.plan(scene, tolerance=1.0) for name, scene in scenes.items()}
for name, plan in plans.items():
    print(f"== {name}\n{plan}\n")

# %%
# The pass lists as a diagram
# ---------------------------
figure, axes = plt.subplots(figsize=(11, 4.2))
axes.set_xlim(-0.2, len(STEPS) + 0.1)
axes.set_ylim(-0.6, len(scenes) - 0.3)
axes.axis("off")
colours = {"rasterize": "#4c72b0", "rasterize_layers": "#4c72b0", "visibility": "#55a868", "shade": "#c44e52",
           "composite": "#8172b2", "refraction": "#ccb974"}
for row, (name, plan) in enumerate(plans.items()):
    y = len(scenes) - 1 - row
    axes.text(-0.15, y + 0.38, name, fontsize=10, fontweight="bold", va="bottom")
    for column, step in enumerate(STEPS):
        runs = step in plan.step_names
        box = FancyBboxPatch((column + 0.05, y - 0.2), 0.85, 0.5, boxstyle="round,pad=0.02",
                             facecolor=colours[step] if runs else "#eeeeee", edgecolor="black" if runs else "#aaaaaa",
                             linestyle="-" if runs else "--", linewidth=1.2)
        axes.add_patch(box)
        axes.text(column + 0.475, y + 0.05, step.replace("_", "\n"), ha="center", va="center", fontsize=8.5,
                  color="white" if runs else "#999999")
    order = [STEPS.index(s) for s in plan.step_names]
    for a, b in zip(order, order[1:]):
        axes.annotate("", xy=(b + 0.05, y + 0.05), xytext=(a + 0.9, y + 0.05),
                      arrowprops=dict(arrowstyle="->", color="black", lw=1.0))
axes.set_title("The passes render() runs for each scene (grey dashed: not called for)", fontsize=12)
figure.tight_layout()
figure.savefig(out_dir / "pass_lists.png", dpi=100)
plt.close(figure)
