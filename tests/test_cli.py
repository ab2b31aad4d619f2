"""The shadekit command and the compare figure (image regression)."""

from __future__ import annotations

import csv
import json

import numpy as np
import pyvista as pv

from shadekit.cli import main
from shadekit.compare import compare
from shadekit.scenes import default_scene


def test_compare_without_a_mesh_writes_figure_and_json(tmp_path, capsys):
    out = tmp_path / "figures" / "compare.png"
    assert main(["compare", "--out", str(out), "--size", "120", "90"]) == 0
    assert out.is_file()
    record = json.loads(out.with_suffix(".json").read_text())
    assert record["scene"]["size"] == [120, 90]
    assert set(record["plan"]["surfaces"]) == {"sphere", "plane"}
    for stats in record["differences"].values():
        assert stats["pixels"] > 1000 and stats["max"] is not None
    assert "within 1 level" in capsys.readouterr().out


def test_compare_with_a_mesh_and_explicit_json(tmp_path):
    mesh_file = tmp_path / "ellipsoid.vtp"
    pv.ParametricEllipsoid(1.5, 1, 0.7, u_res=20, v_res=12).save(mesh_file)
    json_path = tmp_path / "numbers.json"
    assert main(["compare", str(mesh_file), "--out", str(tmp_path / "e.png"), "--json", str(json_path),
                 "--size", "96", "96"]) == 0
    assert json.loads(json_path.read_text())["scene"]["surfaces"][0]["triangles"] > 100


def test_missing_mesh_file_is_a_clear_error(tmp_path):
    import pytest

    with pytest.raises(SystemExit, match="does not exist"):
        main(["compare", str(tmp_path / "nope.obj")])


def test_compare_figure_image_regression(verify_image_cache):
    result = compare(default_scene((160, 120)))
    assert result.differences["VTK Gouraud vs VTK Phong"]["max"] == 0
    plotter = result.figure()
    plotter.show()


def test_vtk_gouraud_keeps_the_plane_highlight_true_gouraud_loses_it():
    """The figure's point, measured on the plane alone: the highlight is in VTK's Gouraud, not in ours."""
    from shadekit.compare import interior_mask
    from shadekit.pipeline import render

    scene = default_scene((200, 150))
    result = compare(scene)
    plane = interior_mask(render(scene, "flat").surface_id == 1)
    ours, vtk_gouraud = result.images["shadekit_gouraud"][plane], result.images["vtk_gouraud"][plane]
    assert int(vtk_gouraud.max()) - int(ours.max()) > 40


def test_bad_size_is_a_one_line_error(tmp_path):
    import pytest

    with pytest.raises(SystemExit, match="size"):
        main(["compare", "--out", str(tmp_path / "x.png"), "--size", "0", "10"])


def test_hexcone_command_writes_the_figure(tmp_path):
    import matplotlib.image

    out = tmp_path / "hexcone.png"
    assert main(["hexcone", "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = matplotlib.image.imread(out)[..., :3]
    assert image.shape[0] > 200 and image.shape[1] > image.shape[0]  # two solids side by side
    # The solids are coloured: hues all around the wheel, not a blank or grey canvas.
    from shadekit.colors import rgb_to_hsv

    hsv = rgb_to_hsv(image.reshape(-1, 3).astype(np.float64))
    saturated = hsv[:, 1] > 0.5
    assert saturated.mean() > 0.05
    hues = np.histogram(hsv[saturated, 0], bins=6, range=(0, 360))[0]
    assert (hues > 0.01 * saturated.sum()).all()  # every sextant of the hexcone shows


def test_bench_accuracy_command_writes_csv_json_and_figure(tmp_path, capsys):
    out = tmp_path / "accuracy"
    assert main(["bench", "accuracy", "--out", str(out), "--levels", "6", "12", "--size", "64", "48",
                 "--repeats", "1", "--no-progress"]) == 0
    assert {p.name for p in out.iterdir()} >= {"accuracy.csv", "accuracy.json", "accuracy_vs_time.png"}
    assert "phong" in capsys.readouterr().out
    record = json.loads((out / "accuracy.json").read_text())
    assert record["scene"]["size"] == [64, 48] and record["repeats"] == 1
    runs = record["runs"]
    assert {(run["model"], run["n_lat"]) for run in runs} == {(m, n) for m in ("flat", "gouraud", "phong")
                                                              for n in (6, 12)}
    for run in runs:
        assert run["n_lon"] == 2 * run["n_lat"]  # --levels counts latitude bands; twice that around
        assert run["triangles"] == 2 * run["n_lon"] * (run["n_lat"] - 1)
        assert run["pixels_compared"] > 500 and 0 < run["rms"] <= run["max"] and run["time_s"] > 0
    with open(out / "accuracy.csv", newline="") as handle:
        assert len(list(csv.DictReader(handle))) == len(runs)
    rms = {(run["model"], run["n_lat"]): run["rms"] for run in runs}
    assert rms[("phong", 12)] < rms[("gouraud", 12)] < rms[("flat", 12)]  # the sweep's point, at 12 bands


def test_bench_transparency_command(tmp_path):
    out = tmp_path / "transparency"
    assert main(["bench", "transparency", "--out", str(out), "--levels", "8", "16", "--size", "64", "64",
                 "--repeats", "1", "--no-progress"]) == 0
    assert {p.name for p in out.iterdir()} >= {"transparency.csv", "transparency.json", "transparency_cost.png"}
    record = json.loads((out / "transparency.json").read_text())
    assert record["size"] == [64, 64] and record["repeats"] == 1
    sphere_runs = [run for run in record["runs"] if run["scene"] == "glass_sphere"]
    assert {run["level"] for run in sphere_runs} == {8, 16}
    assert {run["method"] for run in sphere_runs} >= {"ordered", "painter"}
    for run in record["runs"]:
        assert run["pixels_compared"] > 100 and run["rms_levels"] >= 0 and run["time_s"] > 0
    with open(out / "transparency.csv", newline="") as handle:
        assert len(list(csv.DictReader(handle))) == len(record["runs"])
    assert (out / "transparency_cost.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
