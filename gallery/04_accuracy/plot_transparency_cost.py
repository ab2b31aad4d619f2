"""
What transparency costs: ordered compositing, the painter's order and refraction
================================================================================

A glass sphere (refractive index 1.5, kt = 0.85) over a checkered floor is
tessellated at several levels and drawn three ways: ordered (per-pixel depth)
compositing, the painter's order of triangle centres, and the float64 refraction ray
tracer. Each is timed and compared with an exact picture of the *analytic* sphere,
computed per pixel in float64: straight through for the compositing (what it is
meant to compute), refracted by Snell's law for the tracer. The ordered compositing
is also compared with the refracted picture: what ignoring refraction costs. Two
transparent planes that cut through each other show where the painter's order fails
and ordered compositing stays exact.

This is a reduced sweep (160 x 160 pixels, four levels, three timed repeats after an
untimed first call) so that the script runs in seconds;
``shadekit.bench.transparency.run_transparency_sweep(out_dir)`` runs the full one (see
``docs/accuracy.md``).

**How to read the figures.** The error maps: top, each method's picture at 448
triangles; below, its error against the exact picture it should match (largest
channel, grey levels, log colour scale; black: not compared). The sweep: RMS error and
visibly wrong pixels against the median time, one curve per method, every point
labelled with its triangle count and a horizontal bar from the fastest to the slowest
repeat (times on a shared machine are noisy: read them within the bars); the error
against the triangle count beside first- and second-order slopes; and the crossing
planes, where only the painter's order errs. The legend is under the panels.
"""

# %%
# Run a reduced sweep
# -------------------
# ``run_transparency_sweep`` writes ``transparency.csv``, ``transparency.json`` and
# ``transparency_cost.png`` (error against time, log-log, one curve per method) into
# the output folder and returns the runs.
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pyvista  # noqa: E402

from shadekit.bench.transparency import _traced_reference, run_transparency_sweep, sphere_references  # noqa: E402
from shadekit.transparency import render_transparent  # noqa: E402
from shadekit.transparency.refraction import trace_refraction  # noqa: E402
from shadekit.transparency.scenes import crossing_planes, glass_sphere  # noqa: E402

pyvista.OFF_SCREEN = True
out_dir = Path(os.environ.get("SHADEKIT_GALLERY_OUT", "gallery_output"))
out_dir.mkdir(parents=True, exist_ok=True)

size = (160, 160)
# Timed repeats per level and method, after one untimed first call.
REPEATS = int(os.environ.get("SHADEKIT_GALLERY_REPEATS", "3"))  # SHADEKIT_GALLERY_REPEATS: fewer for the test suite's smoke run (its times are not read)
sweep = run_transparency_sweep(out_dir, levels=(8, 16, 32, 64), plane_levels=(1, 4, 16), size=size, repeats=REPEATS,
                               progress=False)
print(sweep.table())

# %%
# Where the errors are
# --------------------
# At 448 triangles (16 segments): the tracer errs where the facets' interpolated
# normals bend rays a little differently from the sphere's, which moves the checker
# edges seen through the glass; compositing without refraction is wrong almost
# everywhere inside the sphere (the floor is seen where it is not); against the
# straight-through picture ordered compositing errs by a fraction of a grey level
# (the inscribed facets), and the painter's order adds rim pixels where it sorts a
# floor triangle in front of the sphere's far side. On the crossing planes the
# painter's order draws one plane entirely in front of the other: wrong on one side
# of the line where they cross. Error: largest channel, 8-bit grey levels, log scale;
# black: not compared (outside the transparent surface, or silhouette pixels covered by
# one picture only).
from matplotlib.colors import LogNorm  # noqa: E402

scene = glass_sphere(size=size, resolution=16)
references = sphere_references(scene)
traced = trace_refraction(scene)
ordered = render_transparent(scene, order="depth")
painter = render_transparent(scene, order="painter")
glass = (np.asarray(ordered.layers.surface_id) == 0).any(axis=0) & references.straight.coverage
planes = crossing_planes(size=size, resolution=1)
planes_exact = _traced_reference(planes)
planes_painter = render_transparent(planes, order="painter")
planes_covered = planes_exact.coverage & (planes_painter.layer_count > 0)


def display(rgb):
    """Linear RGB -> sRGB-encoded for the screen (display only; the errors are linear)."""
    rgb = np.clip(rgb, 0, 1)
    return np.where(rgb <= 0.0031308, 12.92 * rgb, 1.055 * rgb ** (1 / 2.4) - 0.055)


def error_map(rgb, reference, covered):
    """Largest-channel error in grey levels, masked outside ``covered``."""
    error = 255 * np.abs(np.asarray(rgb) - reference).max(axis=-1)
    return np.ma.masked_where(~covered, np.maximum(error, 1e-3))


def rms(rgb, reference, covered):
    return 255 * float(np.sqrt(np.mean((np.asarray(rgb) - reference)[covered] ** 2)))


figure, axes = plt.subplots(2, 5, figsize=(15, 6.4), layout="constrained")
norm = LogNorm(vmin=1e-2, vmax=100)
magma = plt.get_cmap("magma").with_extremes(bad="black")
pictures = [
    (references.refracted.rgb, "exact, refracted (analytic sphere)"),
    (traced.rgb, "ray tracer, 448 triangles"),
    (ordered.rgb, "ordered compositing, 448 triangles"),
    (painter.rgb, "painter's order, 448 triangles"),
    (planes_painter.rgb, "crossing planes, painter's order"),
]
errors = [
    (references.straight.rgb, references.refracted.rgb, glass, "exact straight through vs refracted"),
    (traced.rgb, references.refracted.rgb, glass, "tracer vs refracted exact"),
    (ordered.rgb, references.refracted.rgb, glass, "ordered vs refracted exact"),
    (painter.rgb, references.straight.rgb, glass, "painter's vs straight exact"),
    (planes_painter.rgb, planes_exact.rgb, planes_covered, "painter's vs exact"),
]
for column, (rgb, title) in enumerate(pictures):
    axes[0, column].imshow(display(rgb))
    axes[0, column].set_title(title, fontsize=10)
for column, (rgb, reference, covered, title) in enumerate(errors):
    shown = axes[1, column].imshow(error_map(rgb, reference, covered), cmap=magma, norm=norm)
    axes[1, column].set_title(f"{title}\nRMS {rms(rgb, reference, covered):.2f} grey levels", fontsize=9)
for axis in axes.ravel():
    axis.set_xticks([])
    axis.set_yticks([])
figure.colorbar(shown, ax=axes[1, :], shrink=0.8, label="error, largest channel (8-bit grey levels)")
figure.savefig(out_dir / "transparency_error_maps.png", dpi=72)

# %%
# Error against time
# ------------------
# The figure ``run_transparency_sweep`` wrote: for the glass sphere, RMS error and
# the share of visibly different pixels (CIEDE2000 ΔE > 1) against the median time,
# and the RMS error against the triangle count; for the crossing planes, ordered and
# painter's RMS error against time.
print(f"wrote {sweep.figure_path}, {sweep.csv_path}, {sweep.json_path}")
