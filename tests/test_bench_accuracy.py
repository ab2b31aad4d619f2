"""The accuracy sweep: the exact reference is right, errors behave, outputs are written."""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest
import pyvista as pv

from shadekit.bench import accuracy
from shadekit.bench.accuracy import (
    AccuracySweep,
    Ellipsoid,
    accuracy_scene,
    delta_e_2000,
    ellipsoid_mesh,
    measure_errors,
    pixel_rays,
    reference_render,
    run_accuracy_sweep,
)
from shadekit.compare import interior_mask
from shadekit.geometry.camera import world_to_screen
from shadekit.scene import Camera, Material, PointLight, Scene, Surface
from shadekit.pipeline import render

LEVELS = (6, 12, 24, 48, 96)
SIZE = (160, 120)


@pytest.fixture(scope="module")
def sweep(tmp_path_factory) -> AccuracySweep:
    out = tmp_path_factory.mktemp("accuracy")
    return run_accuracy_sweep(out, levels=LEVELS, size=SIZE, repeats=1, progress=False)


# ---------------------------------------------------------------------------------------------
# The analytic surface and its tessellation
# ---------------------------------------------------------------------------------------------

def test_ellipsoid_mesh_lies_on_the_surface_with_exact_outward_normals():
    ellipsoid = Ellipsoid((1.5, 1.0, 0.7), center=(0.2, -0.1, 0.3))
    mesh = ellipsoid_mesh(10, ellipsoid)
    points = np.asarray(mesh.points)
    assert points.dtype == np.float64
    assert mesh.n_cells == 2 * 20 * 9 and mesh.n_points == 2 + 9 * 20
    local = (points - ellipsoid.center) / ellipsoid.semi_axes
    np.testing.assert_allclose(np.sum(local ** 2, axis=1), 1.0, atol=1e-14)
    normals = mesh.point_data["Normals"]
    gradient = (points - ellipsoid.center) / np.square(ellipsoid.semi_axes)
    np.testing.assert_allclose(np.cross(normals, gradient), 0.0, atol=1e-14)
    assert (np.sum(normals * gradient, axis=1) > 0).all()  # outward
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0, atol=1e-15)
    surface = Surface(mesh, Material())
    prepared = surface.prepared
    assert prepared.report.normals_source == "given" and not prepared.report.orientation_flipped
    assert prepared.report.degenerate_faces_dropped == 0 and prepared.report.boundary_edges == 0
    np.testing.assert_allclose(prepared.vertex_normals, normals, rtol=0, atol=1e-15)  # renormalised
    centroid_normals = ellipsoid.normals(prepared.face_centroids)
    assert (np.sum(prepared.face_normals * centroid_normals, axis=1) > 0.9).all()  # wound outward


def test_ellipsoid_rejects_bad_arguments():
    with pytest.raises(ValueError, match="semi_axes"):
        Ellipsoid((1.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="center"):
        Ellipsoid(center=(0, np.nan, 0))
    with pytest.raises(ValueError, match="n_lat"):
        ellipsoid_mesh(1)
    with pytest.raises(TypeError, match="n_lat"):
        ellipsoid_mesh(4.0)
    with pytest.raises(ValueError, match="n_lon"):
        ellipsoid_mesh(4, n_lon=2)


# ---------------------------------------------------------------------------------------------
# The exact reference
# ---------------------------------------------------------------------------------------------

def test_reference_centre_pixel_by_hand():
    """The eye on the z axis, an odd image: the centre pixel's ray hits the pole (0, 0, c).

    There N = V = (0, 0, 1); the light at (0, 3, c + 4) gives L = (0, 0.6, 0.8), d = 5,
    fat = 1 / (1 + 0.04 * 25) = 0.5, N·L = 0.8, R = (0, -0.6, 0.8), R·V = 0.8, and
    with n = 2: I = 0.1 C + 0.5 (0.6 C 0.8 + 0.4 * 0.64) = 0.34 C + 0.128.
    """
    c = 0.7
    material = Material(color=(1.0, 0.5, 0.25), ka=0.1, kd=0.6, ks=0.4, shininess=2)
    light = PointLight((0, 3, c + 4), attenuation=(1, 0, 0.04), clamp=False)
    scene = Scene([Surface(ellipsoid_mesh(4), material)], [light], Camera((0, 0, 5), clipping_range=(1, 10)),
                  ambient=(1, 1, 1), size=(33, 25))
    reference = reference_render(scene, Ellipsoid((1.5, 1.0, c)))
    np.testing.assert_allclose(reference.points[12, 16], [0, 0, c], atol=1e-12)
    np.testing.assert_allclose(reference.normals[12, 16], [0, 0, 1], atol=1e-12)
    expected = 0.34 * np.array([1.0, 0.5, 0.25]) + 0.128
    np.testing.assert_allclose(reference.rgb[12, 16], expected, atol=1e-12)
    assert not reference.coverage[0, 0] and np.array_equal(reference.rgb[0, 0], [0, 0, 0])


def test_reference_hits_lie_on_the_ellipsoid_and_on_the_pixel_rays():
    ellipsoid = Ellipsoid()
    scene = accuracy_scene(8, size=SIZE)
    reference = reference_render(scene, ellipsoid)
    covered = reference.coverage
    assert 0.3 < covered.mean() < 0.6
    points = reference.points[covered]
    local = points / ellipsoid.semi_axes
    np.testing.assert_allclose(np.sum(local ** 2, axis=1), 1.0, atol=1e-12)
    camera = scene.camera
    screen = world_to_screen(points, camera.view_matrix(),
                             camera.projection_matrix(scene.aspect, scene.clipping_range()), scene.size)
    rows, cols = np.nonzero(covered)
    np.testing.assert_allclose(screen[:, 0], cols + 0.5, atol=1e-9)
    np.testing.assert_allclose(screen[:, 1], rows + 0.5, atol=1e-9)
    # The visible hit: nearer to the eye than the other root, and lit from the outside.
    assert (np.sum(reference.normals[covered] * (np.asarray(camera.position) - points), axis=1) > 0).all()
    assert np.isnan(reference.points[~covered]).all()


def test_reference_agrees_with_a_fine_mesh():
    """A 147 k-triangle tessellation rendered with Phong converges onto the analytic reference."""
    scene = accuracy_scene(192, size=SIZE)
    reference = reference_render(scene)
    frame = render(scene, "phong")
    both = frame.coverage & reference.coverage
    mismatch = frame.coverage ^ reference.coverage
    assert not (mismatch & interior_mask(reference.coverage) & interior_mask(frame.coverage)).any()
    assert mismatch.sum() < 0.002 * reference.coverage.sum()  # silhouette pixels only
    fragments = frame.fragments
    prepared = scene.surfaces[0].prepared
    corners = prepared.points[prepared.triangles[fragments.face_id[both]]]
    positions = np.einsum("pk,pkc->pc", fragments.barycentric[both], corners)
    # A chord sags about 2e-4 below the surface at this level; along a grazing ray the hit moves further.
    distance = np.linalg.norm(positions - reference.points[both], axis=-1)
    inner = interior_mask(both)[both]
    assert np.median(distance) < 3e-4 and distance[inner].max() < 3e-3 and distance.max() < 1e-2
    errors = measure_errors(frame.rgb, frame.coverage, reference)
    assert errors["rms"] < 1e-4 and errors["delta_e_over_1"] == 0.0


def test_reference_from_inside_sees_the_inner_side():
    scene = Scene([Surface(ellipsoid_mesh(8), Material())], [PointLight((0.1, 0.2, 0.0))],
                  Camera((0.0, 0.0, 0.1), focal_point=(1, 0, 0.1), view_up=(0, 0, 1), clipping_range=(0.05, 5)),
                  size=(24, 16))
    reference = reference_render(scene)
    assert reference.coverage.all()
    V = np.asarray(scene.camera.position) - reference.points
    assert (np.sum(reference.normals * V, axis=-1) > 0).all() and np.isfinite(reference.rgb).all()


def test_pixel_rays_go_through_the_pixel_centres():
    scene = accuracy_scene(4, size=(9, 7))
    origins, directions = pixel_rays(scene)
    camera = scene.camera
    ends = origins + 3.0 * directions
    screen = world_to_screen(ends, camera.view_matrix(),
                             camera.projection_matrix(scene.aspect, scene.clipping_range()), scene.size)
    rows, cols = np.indices((7, 9))
    np.testing.assert_allclose(screen[..., 0], cols + 0.5, atol=1e-9)
    np.testing.assert_allclose(screen[..., 1], rows + 0.5, atol=1e-9)
    np.testing.assert_allclose(origins, np.broadcast_to(camera.position, origins.shape))


# ---------------------------------------------------------------------------------------------
# Error measures
# ---------------------------------------------------------------------------------------------

def test_delta_e_2000_known_values_and_clipping():
    # White against black: L* 100 against 0, no chroma: ΔE00 = ΔL / S_L with S_L = 1 at L̄ = 50.
    assert delta_e_2000([1.0, 1.0, 1.0], [0.0, 0.0, 0.0]) == pytest.approx(100.0, abs=1e-3)
    assert delta_e_2000([1.7, 1.2, 1.0], [1.0, 1.0, 1.0]) == 0.0  # clipped to [0, 1] first
    assert delta_e_2000([0.2, 0.3, 0.4], [0.2, 0.3, 0.4]) == 0.0
    small = delta_e_2000(np.full((4, 5, 3), 0.5), np.full((4, 5, 3), 0.502))
    assert small.shape == (4, 5) and (small < 1).all() and (small > 0).all()


def test_measure_errors_counts_silhouette_pixels_apart():
    reference = reference_render(accuracy_scene(6, size=(40, 30)))
    rgb = reference.rgb.copy()
    coverage = reference.coverage.copy()
    rows, cols = np.nonzero(reference.coverage)
    coverage[rows[0], cols[0]] = False  # the mesh misses one pixel the surface covers
    coverage[0, 0] = True  # and covers one it does not
    rgb[0, 0] = 5.0  # which must not count in the errors
    rgb[rows[-1], cols[-1]] += [0.1, 0.0, -0.2]
    errors = measure_errors(rgb, coverage, reference)
    assert errors["reference_only"] == 1 and errors["mesh_only"] == 1
    assert errors["pixels_compared"] == reference.coverage.sum() - 1
    assert errors["max"] == pytest.approx(0.2)
    assert errors["rms"] == pytest.approx(np.sqrt((0.01 + 0.04) / (3 * errors["pixels_compared"])))
    assert errors["delta_e_over_1"] == pytest.approx(1 / errors["pixels_compared"])
    with pytest.raises(ValueError, match="rgb"):
        measure_errors(rgb[:-1], coverage, reference)
    with pytest.raises(ValueError, match="coverage"):
        measure_errors(rgb, coverage[:-1], reference)


# ---------------------------------------------------------------------------------------------
# The sweep
# ---------------------------------------------------------------------------------------------

def test_phong_error_decreases_with_tessellation(sweep):
    phong = sweep.of("phong")
    assert [run.n_lat for run in phong] == list(LEVELS)
    rms = [run.rms for run in phong]
    assert all(fine < 0.6 * coarse for coarse, fine in zip(rms, rms[1:])), rms
    shares = [run.delta_e_over_1 for run in phong]
    assert all(fine <= coarse for coarse, fine in zip(shares, shares[1:])), shares
    assert phong[-1].max < phong[0].max


def test_phong_beats_gouraud_beats_flat_at_fine_levels(sweep):
    for level in LEVELS[-3:]:
        rms = {run.model: run.rms for run in sweep.runs if run.n_lat == level}
        assert rms["phong"] < rms["gouraud"] < rms["flat"], (level, rms)
    flat, phong = sweep.of("flat"), sweep.of("phong")
    assert flat[-1].rms > 10 * phong[-1].rms  # first order against second order


def test_runs_record_errors_times_and_silhouettes(sweep):
    assert len(sweep.runs) == 3 * len(LEVELS)
    for run in sweep.runs:
        assert run.triangles == 4 * run.n_lat * (run.n_lat - 1) and run.n_lon == 2 * run.n_lat
        assert run.time_s > 0 and len(run.times_s) == 1 and run.first_call_s > 0
        assert run.mesh_only <= 2 and run.clipped_pixels == 0  # the mesh is inscribed; the scene unsaturated
        assert run.pixels_compared + run.reference_only == sweep.metadata["reference_pixels"]
    silhouettes = [run.reference_only for run in sweep.of("phong")]
    assert silhouettes == sorted(silhouettes, reverse=True)  # the outline converges too
    assert "phong" in sweep.table() and str(sweep.of("flat")[0].triangles) in sweep.table()


def test_outputs_are_written(sweep):
    import matplotlib.pyplot as plt

    with sweep.csv_path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == len(sweep.runs)
    assert {"model", "triangles", "rms", "max", "delta_e_over_1", "time_s", "times_s"} <= set(rows[0])
    assert float(rows[-1]["rms"]) == pytest.approx(sweep.runs[-1].rms)
    document = json.loads(sweep.json_path.read_text())
    assert len(document["runs"]) == len(sweep.runs)
    assert document["surface"]["kind"] == "ellipsoid" and "machine" in document and "definitions" in document
    assert sweep.figure_path.stat().st_size < 200_000
    image = plt.imread(sweep.figure_path)
    assert image.shape[0] > 300 and image.shape[1] > 800 and np.std(image[..., :3]) > 0.05


def test_progress_bar_goes_to_the_stream():
    stream = io.StringIO()
    result = run_accuracy_sweep(None, levels=(3, 4), size=(32, 24), models=("phong",), repeats=1, stream=stream)
    text = stream.getvalue()
    # 1 reference + 2 levels x (1 first call + 1 timed call): one redraw each
    assert text.count("\r") == 5 and text.endswith("\n") and "5/5" in text and "n_lat=4 phong 1/1" in text
    assert result.csv_path is None and result.figure_path is None and len(result.runs) == 2


def test_sweep_rejects_bad_arguments(tmp_path):
    quick = {"size": (16, 12), "repeats": 1, "progress": False}
    with pytest.raises(ValueError, match="levels"):
        run_accuracy_sweep(None, levels=(1,), **quick)
    with pytest.raises(ValueError, match="levels"):
        run_accuracy_sweep(None, levels=(), **quick)
    with pytest.raises(TypeError, match="levels"):
        run_accuracy_sweep(None, levels=6, **quick)
    with pytest.raises(ValueError, match="models"):
        run_accuracy_sweep(None, levels=(3,), models=("toon",), **quick)
    with pytest.raises(ValueError, match="repeats"):
        run_accuracy_sweep(None, levels=(3,), size=(16, 12), repeats=0)
    with pytest.raises(ValueError, match="size"):
        run_accuracy_sweep(None, levels=(3,), size=(0, 12), repeats=1, progress=False)
    with pytest.raises(TypeError, match="progress"):
        run_accuracy_sweep(None, levels=(3,), size=(16, 12), repeats=1, progress="yes")
    a_file = tmp_path / "file.txt"
    a_file.write_text("")
    with pytest.raises(ValueError, match="out_dir"):
        run_accuracy_sweep(a_file, levels=(3,), **quick)
    with pytest.raises(TypeError, match="sweep"):
        accuracy.plot_accuracy("not a sweep")
    with pytest.raises(TypeError, match="scene"):
        reference_render(pv.Sphere())
