"""The rasterizer covers the same pixels with the same faces as VTK (Mesa llvmpipe)."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
import vtk

from shadekit.raster import rasterize
from shadekit.scene import Camera, Material, Scene, Surface
from shadekit.scenes import default_scene, mesh_scene
from shadekit.vtkref import screenshot, scene_plotter

from conftest import DETAILED_MESHES, mesh_path


def vtk_face_ids(scene: Scene) -> np.ndarray:
    """(H, W) scene-wide face index VTK drew at each pixel (-1 = background): faces coloured by id, unlit."""
    plotter = scene_plotter(scene)
    plotter.renderer.SetBackground(0.0, 0.0, 0.0)
    first = 0
    for surface in scene.surfaces:
        prepared = surface.prepared
        ids = np.arange(first, first + len(prepared.triangles)) + 1
        first += len(prepared.triangles)
        shown = pv.PolyData(prepared.points, faces=np.hstack([np.full((len(ids), 1), 3), prepared.triangles]).ravel())
        shown.cell_data["id_rgb"] = np.stack([ids & 255, (ids >> 8) & 255, (ids >> 16) & 255], axis=1).astype(np.uint8)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(shown)
        mapper.SetColorModeToDirectScalars()
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectColorArray("id_rgb")
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().LightingOff()
        plotter.renderer.AddActor(actor)
    image = screenshot(plotter, scene).astype(np.int64)
    return image[..., 0] + (image[..., 1] << 8) + (image[..., 2] << 16) - 1


def scene_face_ids(fragments) -> np.ndarray:
    offsets = fragments.screen.face_offsets
    return np.where(fragments.coverage, fragments.face_id + offsets[np.maximum(fragments.surface_id, 0)], -1)


def _tie_scene() -> Scene:
    """Every vertex on a pixel centre (1 world unit = 1 pixel): many edges run through centres."""
    rng = np.random.default_rng(1)
    grid = np.arange(-30.5, 31, 6.0)
    xx, yy = np.meshgrid(grid, grid)
    points = np.c_[xx.ravel(), yy.ravel(), np.zeros(xx.size)]
    points[:, :2] += rng.integers(-2, 3, size=(len(points), 2))
    mesh = pv.PolyData(points).delaunay_2d()
    return Scene([Surface(mesh, Material())], [], Camera((0, 0, 10), parallel_scale=32, clipping_range=(1, 20)),
                 size=(64, 64))


@pytest.mark.parametrize("name", ["default", "ties", *DETAILED_MESHES])
def test_same_pixels_same_faces_as_vtk(name):
    if name == "default":
        scene = default_scene((300, 200))
    elif name == "ties":
        scene = _tie_scene()
    else:
        scene = mesh_scene(pv.read(mesh_path(name)), size=(300, 300))
    fragments = rasterize(scene)
    ours, theirs = scene_face_ids(fragments), vtk_face_ids(scene)
    covered = theirs >= 0
    # Measured: 0 differing pixels in all three scenes, silhouettes included. Allow a
    # few for float32 rounding in the GPU's vertex transform on other machines.
    assert (fragments.coverage != covered).sum() <= max(2, covered.sum() // 5000)
    assert ((ours != theirs) & covered & fragments.coverage).sum() <= max(2, covered.sum() // 5000)
    if name == "ties":
        assert np.array_equal(ours, theirs)  # the fill rule on exact ties
