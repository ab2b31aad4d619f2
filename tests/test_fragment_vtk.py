"""render(scene, "phong") against VTK's own Phong pixels."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.scene import Camera, Material, PointLight, Scene, Surface
from shadekit.scenes import default_scene, mesh_scene
from shadekit.pipeline import render
from shadekit.vtkref import vtk_render

from conftest import DETAILED_MESHES, interior, mesh_path


def sphere_over_plane(size=(240, 180)) -> Scene:
    """The default scene: a coarse sphere over a coarse plane, one attenuated point light, a highlight."""
    return default_scene(size)


def agreement(scene: Scene) -> dict:
    """Share of interior pixels within 1 grey level (interior: covered, 4-neighbours on the same surface)."""
    frame = render(scene, "phong")
    ours, theirs = frame.to_uint8(), vtk_render(scene, "phong")
    surface = frame.surface_id
    same = np.ones_like(frame.coverage)
    same[1:] &= surface[1:] == surface[:-1]
    same[:-1] &= surface[:-1] == surface[1:]
    same[:, 1:] &= surface[:, 1:] == surface[:, :-1]
    same[:, :-1] &= surface[:, :-1] == surface[:, 1:]
    vtk_covered = np.any(theirs != np.rint(np.multiply(scene.background, 255)).astype(np.uint8), axis=-1)
    mask = interior(frame.coverage & vtk_covered) & same
    difference = np.abs(ours.astype(int) - theirs.astype(int)).max(axis=-1)[mask]
    return {"pixels": int(mask.sum()), "within_1": float(np.mean(difference <= 1)), "max": int(difference.max()),
            "highlight": float(frame.specular[frame.coverage].max()), "peak": float(frame.rgb[frame.coverage].max())}


def test_phong_matches_vtk_on_sphere_over_plane():
    result = agreement(sphere_over_plane())
    assert result["pixels"] > 10000
    assert result["highlight"] > 0.1 and result["peak"] < 1  # a highlight, unsaturated
    assert result["within_1"] >= 0.999, result  # measured: 1.0, max 1


@pytest.mark.parametrize("name", DETAILED_MESHES)
def test_phong_matches_vtk_on_the_bunny(name):
    scene = mesh_scene(pv.read(mesh_path(name)), size=(240, 240))
    assert scene.lights[0].attenuates  # a point light with attenuation, as the issue asks
    result = agreement(scene)
    assert result["pixels"] > 5000
    assert result["highlight"] > 0.05 and result["peak"] < 1
    assert result["within_1"] >= 0.999, result  # measured (framed to 80 %): spot and bunny 1.0, max 1


def test_back_faces_are_lit_like_vtk():
    """The underside of a plane seen from below: VTK flips the normal, so do we."""
    plane = pv.Plane(i_size=4, j_size=4, i_resolution=4, j_resolution=4)
    scene = Scene([Surface(plane, Material(ka=0.1, kd=0.6, ks=0.3, shininess=20))],
                  [PointLight((0.5, 0.3, -2.0), attenuation=(1, 0.1, 0), clamp=False)],
                  Camera((0.3, -0.5, -4.0), view_up=(0, 1, 0)), size=(120, 90))
    frame = render(scene, "phong")
    assert not frame.fragments.front_facing[frame.coverage].any()
    result = agreement(scene)
    assert result["within_1"] >= 0.999, result
    assert frame.diffuse[frame.coverage].min() > 0  # lit, not black
