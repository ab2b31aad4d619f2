"""Bad input at the boundary (issue 13): broken meshes, non-finite arguments, bad output paths.

Each case checks the one-line message a user gets, and that nothing deeper (IndexError,
a traceback, a file written into a folder) is reached.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.cli import main
from shadekit.geometry.prepare import prepare_mesh
from shadekit.scene import Surface

TRIANGLE = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"


def _obj(tmp_path, text, name="mesh.obj"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _fails(argv, capsys, status=1):
    with pytest.raises(SystemExit) as raised:
        main(argv)
    code = raised.value.code
    if isinstance(code, str):  # main's one-line failure: Python prints it to stderr, status 1
        assert status == 1 and "\n" not in code
        return code
    assert code == status
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    return err.strip()


def test_vtk_keeps_an_out_of_range_obj_face_and_preparation_refuses_it(tmp_path):
    path = _obj(tmp_path, TRIANGLE + "f 1 2 9\nf 1 2 3\n")
    mesh = pv.read(path)
    assert mesh.regular_faces.max() == 8  # what VTK's reader really does: keeps the bad index
    with pytest.raises(ValueError, match=r"face 0 names point 8, but the mesh has 3 points"):
        prepare_mesh(mesh)
    with pytest.raises(ValueError, match=r"surface 'mesh': face 0 names point 8"):
        Surface(mesh, name="mesh")


def test_cli_names_the_file_and_the_face(tmp_path, capsys):
    path = _obj(tmp_path, TRIANGLE + "f 1 2 3\nf 1 2 9\n")
    message = _fails(["compare", str(path), "--out", str(tmp_path / "o.png")], capsys)
    assert message.startswith("shadekit compare: mesh file ") and "mesh.obj" in message
    assert "face 1 names point 8" in message
    assert not (tmp_path / "o.png").exists()


def test_negative_obj_indices_are_resolved_when_valid(tmp_path):
    path = _obj(tmp_path, TRIANGLE + "v 1 1 0\nf -4 -3 -2\nf 2 4 3\n")
    prepared = prepare_mesh(pv.read(path))
    assert prepared.triangles.tolist() == [[0, 1, 2], [1, 3, 2]]


@pytest.mark.parametrize("face, index", [("f -4 -3 -2", -4), ("f 0 1 2", 0)])
def test_obj_indices_naming_no_vertex_are_refused_with_the_line(tmp_path, capsys, face, index):
    path = _obj(tmp_path, TRIANGLE + face + "\n")
    message = _fails(["compare", str(path), "--out", str(tmp_path / "o.png")], capsys)
    assert message.startswith("shadekit compare: mesh file ")
    assert f"line 4: face 0 names vertex {index}, but 3 vertices precede it" in message


def test_polydata_with_bad_indices_strips_and_points():
    with pytest.raises(ValueError, match="face 0 names point 5"):
        prepare_mesh(pv.PolyData(np.eye(3), faces=[4, 0, 1, 2, 5]))
    with pytest.raises(ValueError, match="strip 1 names point -1"):
        prepare_mesh(pv.PolyData(np.eye(3), faces=[3, 0, 1, 2], strips=[3, 0, 1, -1]))
    points = np.eye(3)
    points[1, 0] = np.nan
    with pytest.raises(ValueError, match=r"NaN or inf coordinates \(first: point 1\)"):
        prepare_mesh(pv.PolyData(points, faces=[3, 0, 1, 2]))
    with pytest.raises(ValueError, match="line and .* vertex cells"):
        prepare_mesh(pv.PolyData(np.eye(3), lines=[2, 0, 1]))


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_feature_angle_rejects_non_finite(capsys, value):
    message = _fails(["compare", f"--feature-angle={value}"], capsys, status=2)
    assert message.startswith("shadekit compare: error: argument --feature-angle: must be a finite number")


def test_size_rejects_non_numbers(capsys):
    assert _fails(["compare", "--size", "nan", "3"], capsys, status=2).startswith(
        "shadekit compare: error: argument --size")


@pytest.mark.parametrize("argv", [["hexcone", "--out", "{dir}"], ["compare", "--out", "{dir}"],
                                  ["compare", "--out", "{dir}/x.png", "--json", "{dir}"]])
def test_a_folder_where_a_file_is_expected_is_refused(tmp_path, capsys, argv):
    argv = [a.format(dir=tmp_path) for a in argv]
    message = _fails(argv, capsys)
    assert message.startswith(f"shadekit {argv[0]}: --") and "is a folder; give a file path" in message
    assert list(tmp_path.iterdir()) == []


def test_an_unwritable_place_is_refused_before_any_work(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    message = _fails(["compare", "--out", str(blocker / "x.png")], capsys)
    assert "is a file, not a folder" in message
    message = _fails(["bench", "accuracy", "--out", str(blocker)], capsys)
    assert message.startswith("shadekit bench accuracy: --out") and "is a file; give a folder" in message


def test_debug_shows_the_original_error(tmp_path):
    path = _obj(tmp_path, TRIANGLE + "f 1 2 9\n")
    with pytest.raises(ValueError, match="face 0 names point 8"):
        main(["--debug", "compare", str(path), "--out", str(tmp_path / "o.png")])
