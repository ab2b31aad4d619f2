"""The transparency sweep: exact references are right, errors behave, outputs are written."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from shadekit.bench.transparency import (
    METHODS,
    TransparencySweep,
    plot_transparency,
    run_transparency_sweep,
    sphere_references,
)
from shadekit.transparency import render_transparent
from shadekit.transparency.refraction import trace_refraction
from shadekit.transparency.scenes import glass_sphere

LEVELS = (8, 16, 32, 64)
PLANE_LEVELS = (1, 4)
SIZE = (96, 96)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> TransparencySweep:
    out = tmp_path_factory.mktemp("transparency")
    return run_transparency_sweep(out, levels=LEVELS, plane_levels=PLANE_LEVELS, size=SIZE, repeats=1,
                                  progress=False)


def test_references_of_a_sphere_without_refraction_agree():
    """With refractive index 1 the refracted reference is the straight-through one."""
    scene = glass_sphere(size=(48, 48), resolution=16, refractive_index=1.0)
    references = sphere_references(scene)
    covered = references.straight.coverage
    assert covered.sum() > 300 and references.total_internal == 0
    np.testing.assert_allclose(references.refracted.rgb, references.straight.rgb, atol=1e-12)


def test_straight_reference_is_what_a_fine_tessellation_composites():
    scene = glass_sphere(size=(64, 64), resolution=192)
    references = sphere_references(scene)
    frame = render_transparent(scene)
    both = references.straight.coverage & (np.asarray(frame.layers.surface_id) == 0).any(axis=0)
    assert np.abs(frame.rgb - references.straight.rgb)[both].max() < 2 / 255


def test_refracted_reference_is_what_a_fine_tessellation_traces():
    """The BVH tracer on a fine mesh lands on the analytic refraction, except on checker edges."""
    scene = glass_sphere(size=(64, 64), resolution=192)
    references = sphere_references(scene)
    traced = trace_refraction(scene)
    error = np.abs(traced.rgb - references.refracted.rgb).max(axis=-1)[references.refracted.coverage]
    assert np.mean(error < 1 / 255) > 0.97
    # and the refraction matters: straight through is far off
    straight_error = np.abs(references.straight.rgb - references.refracted.rgb).max(axis=-1)[
        references.refracted.coverage]
    assert np.mean(straight_error > 5 / 255) > 0.5


def test_tracer_and_ordered_errors_decrease_with_tessellation(sweep):
    for method in ("traced", "ordered"):
        rms = [run.rms_levels for run in sweep.of(method)]
        assert all(b < a for a, b in zip(rms, rms[1:])), (method, rms)
    traced = sweep.of("traced")
    assert traced[-1].delta_e_over_1 < traced[0].delta_e_over_1


def test_ignoring_refraction_does_not_converge(sweep):
    ignoring = [run.rms_levels for run in sweep.of("ordered_vs_refracted")]
    assert min(ignoring) > 10 * sweep.of("traced")[-1].rms_levels
    assert max(ignoring) - min(ignoring) < 0.1 * min(ignoring)
    # the same frame and time as the ordered run
    for a, b in zip(sweep.of("ordered_vs_refracted"), sweep.of("ordered")):
        assert a.times_s == b.times_s and a.reference == "refracted" and b.reference == "straight"


def test_ordered_beats_painter_on_interpenetrating_planes(sweep):
    for level in PLANE_LEVELS:
        ordered = next(r for r in sweep.of("ordered", "crossing_planes") if r.level == level)
        painter = next(r for r in sweep.of("painter", "crossing_planes") if r.level == level)
        assert ordered.rms_levels < 0.01 and ordered.max_levels < 0.1
        assert painter.rms_levels > 0.5 and painter.max_levels > 10 and painter.delta_e_over_1 > 0.005
        assert ordered.pixels_compared == painter.pixels_compared > 1000


def test_times_are_medians_of_the_repeats_after_a_first_call(sweep):
    for run in sweep.runs:
        assert len(run.times_s) == sweep.repeats == 1
        assert run.time_s == pytest.approx(float(np.median(run.times_s)))
        assert run.first_call_s > 0 and run.time_min_s <= run.time_s


def test_outputs_written_and_read_back(sweep):
    assert sweep.csv_path.exists() and sweep.json_path.exists() and sweep.figure_path.exists()
    with sweep.csv_path.open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == len(sweep.runs) == len(LEVELS) * len(METHODS) + 2 * len(PLANE_LEVELS)
    assert {row["method"] for row in rows} == set(METHODS)
    document = json.loads(sweep.json_path.read_text())
    assert document["scenes"]["glass_sphere"]["reference_total_internal"] == 0
    again = TransparencySweep.read_json(sweep.json_path)
    assert again.runs == sweep.runs
    assert sweep.figure_path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(plot_transparency(again).axes) == 4
    assert "ordered_vs_refracted" in sweep.table()


def test_arguments_are_checked(tmp_path):
    with pytest.raises(TypeError, match="levels must be a sequence of ints"):
        run_transparency_sweep(None, levels=8, progress=False)
    with pytest.raises(ValueError, match=r"levels\[\.\.\.\] must be >= 8, got 4"):
        run_transparency_sweep(None, levels=(4,), progress=False)
    with pytest.raises(ValueError, match="plane_levels must hold at least one level"):
        run_transparency_sweep(None, plane_levels=(), progress=False)
    with pytest.raises(TypeError, match="progress must be a bool"):
        run_transparency_sweep(None, levels=(8,), progress="yes")
    afile = tmp_path / "file"
    afile.write_text("")
    with pytest.raises(ValueError, match="out_dir must be a directory"):
        run_transparency_sweep(afile, levels=(8,), progress=False)
