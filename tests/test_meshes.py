"""Mesh lookup for the gallery and the docs: shared meshes wherever the folder is, else bundled ones, said aloud."""

from __future__ import annotations

import io

import pytest
import pyvista as pv

from shadekit.meshes import find_mesh, shared_mesh_dirs


def test_a_mesh_in_the_named_folder_is_found(tmp_path, monkeypatch):
    folder = tmp_path / "elsewhere"
    folder.mkdir()
    pv.Sphere().save(folder / "ball.vtp")
    monkeypatch.setenv("SHADEKIT_SHARED_MESHES", str(folder))
    name, mesh = find_mesh("ball", stream=io.StringIO())
    assert name == "ball" and mesh.n_cells == pv.Sphere().n_cells
    assert shared_mesh_dirs()[0] == folder


def test_shared_meshes_beside_the_working_directory_are_found(tmp_path, monkeypatch):
    """A gallery script copied anywhere: shared/meshes in the working directory or a parent counts."""
    (tmp_path / "shared" / "meshes").mkdir(parents=True)
    pv.Cube().save(tmp_path / "shared" / "meshes" / "box.vtp")
    (tmp_path / "copy" / "of" / "gallery").mkdir(parents=True)
    monkeypatch.chdir(tmp_path / "copy" / "of" / "gallery")
    monkeypatch.delenv("SHADEKIT_SHARED_MESHES", raising=False)
    assert find_mesh("box", stream=io.StringIO())[0] == "box"


def test_a_missing_mesh_is_named_and_replaced_by_a_bundled_one(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    said = io.StringIO()
    name, mesh = find_mesh("no-such-bunny", substitute="ant", stream=said)
    assert name == "ant" and mesh.n_cells > 100
    assert "'no-such-bunny' not found" in said.getvalue() and "'ant' instead" in said.getvalue()
    said = io.StringIO()
    assert find_mesh("no-such-bunny", stream=said) is None
    assert "left out" in said.getvalue()
    with pytest.raises(ValueError, match="substitute"):
        find_mesh("no-such-bunny", substitute="teapot")
