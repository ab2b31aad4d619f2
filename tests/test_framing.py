"""mesh_scene (and so ``shadekit compare MESH``) frames any mesh: centred, filling the panel.

Measured on VTK's rendered pixels, not on the camera's arithmetic.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from pyvista import examples

from conftest import MESH_NAMES, shared_mesh
from shadekit.scenes import FILL, fit_camera, mesh_scene
from shadekit.vtkref import vtk_coverage

MESHES = {
    "rod along x": lambda: pv.Cylinder(direction=(1, 0, 0), radius=0.1, height=10, resolution=24),
    "rod along z (toward the eye)": lambda: pv.Cylinder(direction=(0, 0, 1), radius=0.1, height=10, resolution=24),
    "disc seen edge-on": lambda: pv.Disc(normal=(0, 1, 0), c_res=24).triangulate(),
    "tiny sphere far from the origin": lambda: pv.Sphere(center=(1e4, -3e3, 2e3), radius=0.01),
}


def framing(coverage: np.ndarray) -> tuple[float, float, float]:
    """(fill in the larger dimension, centre offset x, centre offset y), as shares of the panel."""
    rows, cols = np.nonzero(coverage)
    height, width = coverage.shape
    fill = max((cols.max() - cols.min() + 1) / width, (rows.max() - rows.min() + 1) / height)
    return (fill, ((cols.max() + cols.min() + 1) / 2 - width / 2) / width,
            ((rows.max() + rows.min() + 1) / 2 - height / 2) / height)


def check_framed(mesh, size):
    fill, dx, dy = framing(vtk_coverage(mesh_scene(mesh, size=size)))
    print(f"{size}: fill {fill:.3f}, centre offset ({dx:+.3f}, {dy:+.3f})")
    assert fill >= 0.6 and abs(fill - FILL) <= 2 / min(size)  # to a pixel of the target
    assert abs(dx) <= 0.08 and abs(dy) <= 0.08
    assert abs(dx) <= 1.5 / size[0] and abs(dy) <= 1.5 / size[1]  # in fact centred to a pixel


@pytest.mark.parametrize("size", [(200, 200), (240, 120), (120, 240)], ids=lambda s: f"{s[0]}x{s[1]}")
@pytest.mark.parametrize("name", MESHES)
def test_mesh_scene_centres_and_fills(name, size):
    check_framed(MESHES[name](), size)


@pytest.mark.parametrize("size", [(200, 200), (240, 120), (120, 240)], ids=lambda s: f"{s[0]}x{s[1]}")
@pytest.mark.parametrize("name", MESH_NAMES)
def test_mesh_scene_frames_real_meshes(name, size):
    """pyvista's airplane, ant and nut, spot, and the meshes of ../shared when there."""
    check_framed(shared_mesh(name), size)


def test_compare_command_panels_are_framed(tmp_path):
    """``shadekit compare MESH`` goes through mesh_scene: its panels are framed the same way."""
    import json

    from shadekit.cli import main

    path = tmp_path / "ant.vtk"
    examples.load_ant().save(path)
    assert main(["compare", str(path), "--out", str(tmp_path / "c.png"), "--size", "120", "90"]) == 0
    camera = json.loads((tmp_path / "c.json").read_text())["scene"]["camera"]
    expected = mesh_scene(pv.read(path), size=(120, 90)).camera
    np.testing.assert_allclose(camera["position"], expected.position)
    fill, dx, dy = framing(vtk_coverage(mesh_scene(pv.read(path), size=(120, 90))))
    assert fill >= 0.6 and abs(dx) <= 0.08 and abs(dy) <= 0.08


def test_fit_camera_rejects_bad_input():
    with pytest.raises(ValueError, match="points"):
        fit_camera(np.zeros((0, 3)))
    with pytest.raises(ValueError, match="fill"):
        fit_camera(np.ones((2, 3)), fill=1.5)
    with pytest.raises(ValueError, match="non-finite"):
        fit_camera([[0, 0, np.nan]])
