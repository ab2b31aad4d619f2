"""shadekit against VTK's own pixels, where the models coincide and where they differ."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import pyvista as pv

from shadekit import fields
from shadekit.compare import coincident_flat_scene, difference_stats, flat_agreement, interior_mask
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.scenes import default_scene, mesh_scene
from shadekit.shading import shade
from shadekit.vtkref import VTKFidelityWarning, render_fields, vtk_coverage, vtk_render


def test_flat_agrees_with_vtk_flat_on_the_default_scene():
    stats = flat_agreement(coincident_flat_scene(default_scene((240, 180))))
    print("default scene, flat vs VTK flat:", stats)
    assert stats["pixels"] > 10000
    assert stats["within_1"] >= 0.999 and stats["max"] <= 1


def test_flat_agrees_with_vtk_flat_on_the_bunny(detailed):
    stats = flat_agreement(coincident_flat_scene(mesh_scene(detailed, size=(240, 240))))
    print("real mesh, flat vs VTK flat:", stats)
    assert stats["pixels"] > 10000
    assert stats["within_1"] >= 0.999 and stats["max"] <= 1


def test_flat_differs_from_vtk_with_a_point_light_and_highlight():
    """Measured, not hidden: VTK takes L and V per fragment, the course's flat at the centroid.

    The difference is predicted here, not bounded loosely: VTK's flat is the local model at
    each fragment with the face normal (flipped on back faces), which we evaluate with
    ``illuminate``; VTK's pixels must match that prediction within 1 grey level (its float32
    arithmetic and rounding, as where the two flat models coincide), and so the statistics of
    ours against VTK's must be those of ours against the prediction, within 1 level
    (triangle inequality, pixel by pixel). Measured: max 56, mean 5.18 either way.
    """
    from shadekit.lighting import illuminate
    from shadekit.shading.fragment import fragment_positions
    from shadekit.pipeline import render

    scene = default_scene((240, 180))
    stats = flat_agreement(scene)
    print("default scene with point light and highlight, flat vs VTK flat:", stats)
    flat = render(scene, "flat")
    fragments = flat.fragments
    positions = fragment_positions(scene, fragments)
    predicted = np.broadcast_to(scene.background, flat.rgb.shape).copy()
    eye = np.asarray(scene.camera.position)
    for index, surface in enumerate(scene.surfaces):
        mask = fragments.surface_id == index
        normals = surface.prepared.face_normals[fragments.face_id[mask]]
        normals = normals * np.where(fragments.front_facing[mask], 1.0, -1.0)[:, None]
        V = eye - positions[mask]
        V /= np.linalg.norm(V, axis=-1, keepdims=True)
        predicted[mask] = illuminate(positions[mask], normals, V, scene.lights, surface.material, scene.ambient).rgb
    predicted = np.clip(np.rint(predicted * 255), 0, 255).astype(np.uint8)
    interior = interior_mask(vtk_coverage(scene))
    assert difference_stats(predicted, vtk_render(scene, "flat"), interior)["max"] <= 1
    expected = difference_stats(flat.to_uint8(), predicted, interior)
    assert expected["max"] > 40  # the two models really differ here (a highlight and a near light)
    assert abs(stats["max"] - expected["max"]) <= 1
    assert abs(stats["mean"] - expected["mean"]) <= 1


def test_gouraud_matches_vtk_where_vertex_and_fragment_lighting_coincide():
    """Directional light, no highlight, flat facets: the lit colour is constant per face, so
    interpolating vertex colours equals lighting per fragment when vertex normals are face normals."""
    cube = pv.Cube().triangulate().clean()
    cube.point_data.clear()
    scene = Scene([Surface(cube, Material(color=(0.8, 0.6, 0.4), ka=0.1, kd=0.8), feature_angle=10)],
                  [DirectionalLight((0.3, 0.5, 1))], Camera((2.5, -3.0, 2.0)), size=(160, 120))
    ours = render_fields(scene, shade(scene, "gouraud"), fields.GOURAUD_RGB)
    stats = difference_stats(ours, vtk_render(scene, "gouraud"), interior_mask(vtk_coverage(scene)))
    assert stats["within_1"] >= 0.999


def test_vtk_gouraud_and_phong_are_the_same_pixels():
    scene = default_scene((160, 120))
    assert np.array_equal(vtk_render(scene, "gouraud"), vtk_render(scene, "phong"))


def test_vtk_render_shape_and_orientation():
    # a bright sphere in the upper half of the image: row 0 is the top
    sphere = pv.Sphere(center=(0, 0.6, 0), radius=0.3)
    scene = Scene([Surface(sphere, Material(ka=1.0, kd=0.0))], [], Camera((0, 0, 4)), size=(50, 40))
    image = vtk_render(scene, "flat")
    assert image.shape == (40, 50, 3) and image.dtype == np.uint8
    rows = np.nonzero(image.max(axis=(1, 2)))[0]
    assert rows.max() < 20


def test_vtk_fidelity_warnings_say_what_was_drawn():
    base = default_scene((40, 30))
    blinn = Scene([Surface(s.mesh, Material(ks=0.5, specular="blinn", shininess=500), name=s.name)
                   for s in base.surfaces], [PointLight((0, 0, 1.2), attenuation=(0.1, 0, 1), clamp=True)],
                  base.camera, size=base.size)
    with pytest.warns(VTKFidelityWarning) as record:
        vtk_render(blinn, "phong")
    messages = " ".join(str(w.message) for w in record)
    assert "Blinn" in messages and "128" in messages and "unclamped" in messages
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        vtk_render(base, "flat")  # a scene VTK can express warns nothing


def test_coefficients_above_one_reach_vtk_through_the_colour():
    """VTK clamps SetDiffuse to [0, 1]; kd = 1.8 must still be drawn as kd = 1.8."""
    quad = pv.Plane(i_size=2, j_size=2, i_resolution=4, j_resolution=4)
    scene = Scene([Surface(quad, Material(color=(0.5, 0.4, 0.3), ka=0.05, kd=1.8))],
                  [DirectionalLight((0.3, 0.2, 1), intensity=0.4)], Camera((0, 0, 4)), size=(80, 60))
    assert flat_agreement(scene)["max"] <= 1


def test_clamp_warning_sees_a_light_close_to_the_middle_of_a_face():
    quad = pv.Plane(i_size=4, j_size=4, i_resolution=1, j_resolution=1)
    scene = Scene([Surface(quad, Material())], [PointLight((0, 0, 0.4), attenuation=(0, 0, 1), clamp=True)],
                  Camera((0, -3, 3)), size=(40, 30))
    with pytest.warns(VTKFidelityWarning, match="unclamped"):
        vtk_render(scene, "phong")


def test_parallel_camera_with_highlight_warns():
    scene = Scene([Surface(pv.Sphere(), Material(ks=0.5))], [DirectionalLight((0, 0, 1))],
                  Camera((0, 0, 3), parallel_scale=1.0), size=(40, 30))
    with pytest.warns(VTKFidelityWarning, match="parallel"):
        vtk_render(scene, "phong")
