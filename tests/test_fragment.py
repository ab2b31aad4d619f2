"""render(): flat and Gouraud reuse shade()'s values, Phong per fragment, Frame outputs, hard cases."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from _raycast import fragment_weights
from shadekit import fields, shade
from shadekit.lighting import illuminate
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.scenes import default_scene
from shadekit.shading.fragment import Frame
from shadekit.pipeline import render


def _assert_weights_are_the_ray_hits(scene, fragments):
    """The barycentrics the expected values below are built from are themselves right: where the
    pixel ray meets the face, within the 1/256-pixel snap bound (tests/_raycast.py)."""
    weights, tolerance, _, _ = fragment_weights(scene, fragments)
    error = np.abs(fragments.barycentric[fragments.coverage] - weights).max(axis=-1)
    assert (error <= tolerance).all(), error.max()


@pytest.fixture(scope="module")
def scene():
    return default_scene((160, 120))


def _per_surface(meshes, name):
    return [meshes[key].cell_data[name] if name in meshes[key].cell_data else meshes[key].point_data[name]
            for key in meshes.keys()]


def test_flat_pixels_are_shades_face_colours(scene):
    frame = render(scene, "flat")
    colours = _per_surface(shade(scene, "flat"), fields.FLAT_RGB)
    covered = frame.coverage
    expected = np.array([colours[s][f] for s, f in zip(frame.surface_id[covered], frame.face_id[covered])])
    # The shade pass evaluates the same formula at the same centroids compiled (one sum per light, another
    # operation order than numpy's illuminate): measured 6e-17 apart, a few ulp of values below 1.
    np.testing.assert_allclose(frame.rgb[covered], expected, rtol=0, atol=1e-14)
    assert np.array_equal(frame.rgb[~covered], np.broadcast_to(scene.background, frame.rgb[~covered].shape))


def test_flat_back_faces_are_shades_flipped_face_colours():
    """A plane seen from below: every pixel is a back face, lit as shade() lights it (normal flipped)."""
    plane = pv.Plane(i_size=4, j_size=4, i_resolution=3, j_resolution=3)
    scene = Scene([Surface(plane, Material(ka=0.1, kd=0.6, ks=0.3))],
                  [PointLight((0.5, 0.3, -2.0), attenuation=(1, 0.1, 0), clamp=False)],
                  Camera((0.3, -0.5, -4.0)), size=(80, 60))
    frame = render(scene, "flat")
    covered = frame.coverage
    assert covered.sum() > 1000 and not frame.fragments.front_facing[covered].any()
    colours = shade(scene, "flat").cell_data[fields.FLAT_RGB]
    np.testing.assert_allclose(frame.rgb[covered], colours[frame.face_id[covered]], rtol=0, atol=1e-14)  # as above
    assert frame.diffuse[covered].min() > 0
    gouraud = render(scene, "gouraud")
    assert gouraud.diffuse[covered].min() > 0  # back-facing triangles use the flipped vertex colours


def test_gouraud_pixels_are_perspective_correct_mixes_of_vertex_colours(scene):
    frame = render(scene, "gouraud")
    colours = _per_surface(shade(scene, "gouraud"), fields.GOURAUD_RGB)
    fragments = frame.fragments
    assert fragments.perspective_correct
    _assert_weights_are_the_ray_hits(scene, fragments)
    covered = frame.coverage
    for index, surface in enumerate(scene.surfaces):
        mask = frame.surface_id == index
        corners = colours[index][surface.prepared.triangles[frame.face_id[mask]]]  # (p, 3, 3)
        expected = np.einsum("pk,pkc->pc", fragments.barycentric[mask], corners)
        np.testing.assert_allclose(frame.rgb[mask], expected, rtol=0, atol=1e-14)
    assert covered.sum() > 5000


def test_gouraud_loses_the_highlight_phong_keeps(scene):
    """The plane's highlight falls inside a big facet: Phong shows it, Gouraud does not."""
    gouraud, phong = render(scene, "gouraud"), render(scene, "phong")
    plane = phong.surface_id == 1
    assert phong.specular[plane].max() > 3 * gouraud.specular[plane].max()


def test_phong_equals_illuminate_at_reconstructed_fragments(scene):
    frame = render(scene, "phong")
    fragments = frame.fragments
    _assert_weights_are_the_ray_hits(scene, fragments)
    for index, surface in enumerate(scene.surfaces):
        mask = frame.surface_id == index
        corners = surface.prepared.triangles[frame.face_id[mask]]
        weights = fragments.barycentric[mask]
        points = np.einsum("pk,pkc->pc", weights, surface.prepared.points[corners])
        normals = np.einsum("pk,pkc->pc", weights, surface.prepared.vertex_normals[corners])
        normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
        normals[~fragments.front_facing[mask]] *= -1
        V = np.asarray(scene.camera.position) - points
        V /= np.linalg.norm(V, axis=-1, keepdims=True)
        expected = illuminate(points, normals, V, scene.lights, surface.material, scene.ambient)
        np.testing.assert_allclose(frame.ambient[mask], expected.ambient, atol=1e-12)
        np.testing.assert_allclose(frame.diffuse[mask], expected.diffuse, atol=1e-12)
        np.testing.assert_allclose(frame.specular[mask], expected.specular, atol=1e-12)
    covered = frame.coverage
    np.testing.assert_array_equal(frame.rgb[covered], (frame.ambient + frame.diffuse + frame.specular)[covered])


def test_scanline_gouraud_is_the_screen_linear_gouraud(scene):
    walked = render(scene, "gouraud", scanline=True)
    linear = render(scene, "gouraud", perspective_correct=False)
    covered = walked.coverage
    np.testing.assert_allclose(walked.rgb[covered], linear.rgb[covered], atol=1e-12)
    assert np.abs(linear.rgb - render(scene, "gouraud").rgb)[covered].max() > 1e-3  # perspective matters


def test_to_uint8_rounds_to_nearest_and_saturates(scene):
    frame = render(scene, "flat")
    rgb = np.zeros_like(frame.rgb)
    rgb[0, :4] = [[0.5 / 255, 1.49 / 255, 1.51 / 255], [-0.2, 1.2, 1.0], [0.25, 0.75, 1 / 255], [2, 2, 2]]
    saturated = Frame(frame.model, rgb, frame.ambient, frame.diffuse, frame.specular, frame.fragments).to_uint8()
    assert saturated[0, :4].tolist() == [[0, 1, 2], [0, 255, 255], [64, 191, 1], [255, 255, 255]]


def test_to_image_carries_the_fields_row_0_on_top(scene):
    frame = render(scene, "gouraud")
    image = frame.to_image()
    width, height = scene.size
    assert image.dimensions == (width + 1, height + 1, 1)
    for name in (fields.GOURAUD_RGB, fields.AMBIENT, fields.DIFFUSE, fields.SPECULAR):
        assert image.cell_data[name].shape == (width * height, 3)
    cell = image.find_closest_cell([0.5, height - 0.5, 0])  # top-left pixel centre
    np.testing.assert_array_equal(image.cell_data[fields.GOURAUD_RGB][cell], frame.rgb[0, 0])
    assert image.cell_data.active_scalars_name == fields.GOURAUD_RGB


def test_render_rejects_bad_arguments(scene):
    with pytest.raises(ValueError, match="model"):
        render(scene, "toon")
    with pytest.raises(TypeError, match="model"):
        render(scene, 3)
    with pytest.raises(TypeError, match="scene"):
        render(None)
    with pytest.raises(ValueError, match="scanline"):
        render(scene, "phong", scanline=True)
    with pytest.raises(TypeError, match="perspective_correct"):
        render(scene, perspective_correct="yes")


@pytest.mark.parametrize("shininess", [0.0, 1.0, 10000.0])
@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_shininess_extremes_give_finite_pixels(shininess, model):
    material = Material(ka=0.1, kd=0.5, ks=0.4, shininess=shininess)
    scene = Scene([Surface(pv.Sphere(theta_resolution=16, phi_resolution=12), material)],
                  [PointLight((1, 1, 2), attenuation=(1, 0.1, 0), clamp=False)], Camera((0, 0, 4)), size=(64, 48))
    frame = render(scene, model)
    assert np.isfinite(frame.rgb).all()
    specular = frame.specular[frame.coverage]
    if shininess == 0:  # cos^0 = 1 wherever N·L > 0 (the lum gate), never on unlit points
        lit = frame.diffuse[frame.coverage].sum(axis=-1) > 0
        assert (specular[lit] > 0).all() and (specular[~lit] == 0).all()


def test_point_light_on_the_surface_gives_finite_pixels():
    """A light exactly at a vertex of the plane: L is 0/0 there, guarded; every pixel stays finite."""
    plane = pv.Plane(i_size=2, j_size=2, i_resolution=2, j_resolution=2)
    scene = Scene([Surface(plane, Material(ka=0.1, kd=0.6, ks=0.3))],
                  [PointLight((0, 0, 0), attenuation=(0, 0, 1), clamp=True)], Camera((0, 0.5, 3)), size=(64, 48))
    for model in ("flat", "gouraud", "phong"):
        frame = render(scene, model)
        assert np.isfinite(frame.rgb).all() and frame.coverage.any()


def test_vertex_behind_the_camera_and_camera_inside():
    floor = pv.Plane(direction=(0, 1, 0), i_size=40, j_size=40, i_resolution=2, j_resolution=2)
    inside = pv.Sphere(radius=3, center=(0, 1, 5))
    scene = Scene([Surface(floor), Surface(inside)], [DirectionalLight((0.3, 1, 0.2))],
                  Camera((0, 1, 5), focal_point=(0, 0.5, 0), clipping_range=(0.2, 50)), size=(64, 48))
    frame = render(scene, "phong")
    assert frame.coverage.all()  # the sphere around the eye covers everything
    front = frame.fragments.front_facing
    floor = frame.surface_id == 0  # it cuts through the sphere, seen from above
    assert floor[-1].sum() > 40 and front[floor].all() and not front[~floor].any()
    assert np.isfinite(frame.rgb).all() and frame.diffuse.max() > 0
