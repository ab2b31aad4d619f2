"""Accuracy-against-time experiments: shading models measured against an exact reference.

:func:`run_accuracy_sweep` renders an analytic ellipsoid at several tessellation
levels with flat, Gouraud and Phong shading, compares every picture with an exact
per-pixel reference (each pixel's ray intersected with the ellipsoid in float64, the
local model evaluated there with the analytic normal), times each render and writes
CSV, JSON and a figure. See ``docs/accuracy.md``.
"""

from shadekit.bench.accuracy import (
    DEFAULT_LEVELS,
    DEFAULT_SIZE,
    AccuracyRun,
    AccuracySweep,
    Ellipsoid,
    ReferenceImage,
    accuracy_scene,
    delta_e_2000,
    ellipsoid_mesh,
    measure_errors,
    pixel_rays,
    plot_accuracy,
    reference_render,
    run_accuracy_sweep,
)

__all__ = [
    "DEFAULT_LEVELS", "DEFAULT_SIZE", "AccuracyRun", "AccuracySweep", "Ellipsoid", "ReferenceImage", "accuracy_scene",
    "delta_e_2000", "ellipsoid_mesh", "measure_errors", "pixel_rays", "plot_accuracy", "reference_render",
    "run_accuracy_sweep",
]
