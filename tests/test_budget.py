"""The accuracy budget: its estimates, its choices, and render(scene, "auto") against the exact pictures.

Two analytic surfaces with exact references (the ellipsoid of ``shadekit bench accuracy``
and a torus), at the levels where the cheapest model that meets the tolerance changes.
Times are not asserted here (benchmarks/bench_budget.py measures them).
"""

from __future__ import annotations

import numpy as np
import pytest

from shadekit import plan, render
from shadekit.bench.accuracy import accuracy_scene, measure_errors, reference_render
from shadekit.bench.budget import Torus, budget_level, torus_mesh, torus_scene
from shadekit.shading.budget import INTERPOLATION_COST, estimate_models

SIZE = (200, 150)


@pytest.mark.parametrize("surface, level", [("ellipsoid", 24), ("ellipsoid", 48), ("ellipsoid", 96),
                                            ("ellipsoid", 192), ("torus", 32), ("torus", 64)])
def test_auto_meets_the_tolerance_wherever_a_fixed_model_does(surface, level):
    run = budget_level(surface, level, size=SIZE, tolerance=1.0, repeats=1)
    if run.meeting:
        assert run.auto_meets, run
    # The choice is the cheapest meeting model or one that costs about the same (Phong on a
    # mesh finer than the pixels): never a model that misses while a cheaper one meets.
    assert run.chosen in run.meeting or not run.meeting
    assert run.errors["auto"] == pytest.approx(run.errors[run.chosen], abs=1e-9)


@pytest.mark.parametrize("level", [12, 24, 48, 96])
def test_the_estimates_track_the_measured_errors(level):
    scene = accuracy_scene(level, size=SIZE)
    reference = reference_render(scene)
    estimate = estimate_models(scene, 0).errors
    for model in ("flat", "gouraud"):
        frame = render(scene, model)
        measured = measure_errors(frame.rgb, frame.coverage, reference)["rms"] * 255
        # Unbiased where every face is evaluated; leaning high (two standard errors) where sampled.
        assert 0.75 * measured <= estimate[model] <= 1.6 * measured, (model, estimate[model], measured)


def test_the_torus_reference_is_exact_where_the_mesh_is_fine():
    scene = torus_scene(192, size=(120, 90))
    reference = reference_render(scene, Torus())
    frame = render(scene, "phong")
    errors = measure_errors(frame.rgb, frame.coverage, reference)
    assert errors["rms"] * 255 < 0.05 and errors["pixels_compared"] > 2000
    points = reference.points[reference.coverage]
    np.testing.assert_allclose(Torus().implicit(points), 0.0, atol=1e-9)


def test_torus_mesh_vertices_lie_on_the_surface_and_face_outward():
    mesh = torus_mesh(12)
    np.testing.assert_allclose(Torus().implicit(mesh.points), 0.0, atol=1e-12)
    centres = mesh.cell_centers().points
    normals = mesh.compute_normals(cell_normals=True, point_normals=False, auto_orient_normals=False).cell_data["Normals"]
    tube_centre = centres.copy()
    ring = np.linalg.norm(centres[:, :2], axis=1, keepdims=True)
    tube_centre[:, :2] *= Torus().major / ring
    tube_centre[:, 2] = 0
    assert np.all(np.sum((centres - tube_centre) * normals, axis=1) > 0)


def test_auto_records_the_choice_of_every_surface_and_mixes_models():
    from shadekit.scenes import default_scene

    scene = default_scene((80, 60))
    current = plan(scene, tolerance=3.0)
    frame = render(scene, "auto", tolerance=3.0)
    assert frame.surface_models == current.models and len(set(frame.surface_models)) == 2
    assert frame.model == "auto" and "auto_rgb" in frame.to_image().cell_data
    # Each surface's pixels are exactly those of a render with its own model.
    for index, model in enumerate(current.models):
        mine = frame.surface_id == index
        np.testing.assert_array_equal(frame.rgb[mine], render(scene, model).rgb[mine])


def test_a_stricter_budget_never_chooses_a_cheaper_model():
    scene = accuracy_scene(48, size=SIZE)
    order = ["flat", "gouraud", "phong"]
    chosen = [order.index(plan(scene, tolerance=t).surfaces[0].model) for t in (3.0, 1.0, 0.3, 0.05)]
    assert chosen == sorted(chosen) and chosen[0] < chosen[-1]


def test_the_estimate_sees_only_what_faces_the_camera():
    scene = accuracy_scene(24, size=SIZE)
    estimate = estimate_models(scene, 0)
    total = len(scene.surfaces[0].prepared.triangles)
    assert 0.3 * total < estimate.costs["flat"] < 0.7 * total
    pixels = render(scene, "flat").coverage.sum()
    assert estimate.costs["phong"] == pytest.approx((1 + INTERPOLATION_COST) * pixels, rel=0.02)


def test_the_docs_budget_table_is_what_a_run_gives():
    """docs/passes.md quotes a run of benchmarks/bench_budget.py: its errors and choices are deterministic."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "passes.md").read_text()
    rows = [line.strip("|").split("|") for line in text.splitlines() if line.startswith("| ellipsoid |")
            or line.startswith("| torus |")]
    assert len(rows) >= 10
    checked = 0
    for cells in rows:
        cells = [c.strip() for c in cells]
        surface, level = cells[0], int(cells[1])
        if (surface, level) not in {("ellipsoid", 6), ("ellipsoid", 12)}:  # the torus's reference is the slow one
            continue
        scene = accuracy_scene(level, size=(640, 480)) if surface == "ellipsoid" else torus_scene(level, size=(640, 480))
        reference = reference_render(scene) if surface == "ellipsoid" else reference_render(scene, Torus())
        for column, model in zip((3, 4, 5), ("flat", "gouraud", "phong")):
            frame = render(scene, model)
            measured = measure_errors(frame.rgb, frame.coverage, reference)["rms"] * 255
            assert measured == pytest.approx(float(cells[column]), abs=0.0005 + 1e-9), (surface, level, model)
        assert cells[6].endswith(f"({plan(scene, tolerance=1.0).surfaces[0].model})")
        checked += 1
    assert checked == 2


def test_a_highlight_inside_one_large_face_is_seen():
    """The default scene's floor: 18 large faces, a point light's highlight inside them (Gouraud loses it)."""
    from shadekit.scenes import default_scene

    scene = default_scene((160, 120))
    floor = plan(scene, tolerance=2.0).surfaces[1]
    phong = render(scene, "phong")
    mine = phong.surface_id == 1
    measured = 255 * np.sqrt(np.mean((render(scene, "gouraud").rgb[mine] - phong.rgb[mine]) ** 2))
    assert measured > 10 and floor.estimates["errors"]["gouraud"] > 0.8 * measured
    assert floor.model == "phong"


def test_kay_materials_weight_the_error_by_their_most_opaque_kt():
    import pyvista as pv

    from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface

    def scene(material):
        return Scene([Surface(pv.Sphere(theta_resolution=10, phi_resolution=10), material)],
                     [DirectionalLight((0.3, 0.2, 1.0))], Camera((0, 0, 3)), size=(120, 120))

    opaque = estimate_models(scene(Material(kt=0.0)), 0).errors["flat"]
    inverted = estimate_models(scene(Material(kt_min=0.9, kt_max=0.1)), 0).errors["flat"]
    assert inverted == pytest.approx(0.9 * opaque, rel=1e-9)
