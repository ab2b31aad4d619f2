"""Scene model: validation on construction, with errors that name the argument."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface


def test_material_channels():
    m = Material(color=(1, 0.5, 0.25), ka=(0.1, 0.2, 0.4), kd=0.8, ks=0.5, specular_color=(1, 1, 0.5), shininess=3)
    assert m.ka_rgb == pytest.approx((0.1, 0.1, 0.1))
    assert m.kd_rgb == pytest.approx((0.8, 0.4, 0.2))
    assert m.ks_rgb == pytest.approx((0.5, 0.5, 0.25))


@pytest.mark.parametrize("kwargs, name", [
    ({"ka": -0.1}, "ka"), ({"kd": (0.1, -1, 0)}, "kd"), ({"ks": np.nan}, "ks"), ({"shininess": -1}, "shininess"),
    ({"color": (1, 1)}, "color"), ({"specular": "cook-torrance"}, "specular"), ({"color": "red"}, "color"),
])
def test_material_rejects_bad_values_naming_them(kwargs, name):
    with pytest.raises((ValueError, TypeError), match=name):
        Material(**kwargs)


def test_lights_validate():
    assert DirectionalLight((0, 3, 4)).to_light == pytest.approx((0, 0.6, 0.8))
    with pytest.raises(ValueError, match="to_light"):
        DirectionalLight((0, 0, 0))
    with pytest.raises(ValueError, match="attenuation"):
        PointLight((0, 0, 1), attenuation=(0, 0, 0))
    with pytest.raises(ValueError, match="attenuation"):
        PointLight((0, 0, 1), attenuation=(1, -1, 0))
    with pytest.raises(ValueError, match="position"):
        PointLight((0, np.inf, 1))
    with pytest.raises(ValueError, match="intensity"):
        DirectionalLight((0, 0, 1), intensity=-2)


def test_camera_validates():
    with pytest.raises(ValueError, match="view_up"):
        Camera(position=(0, 0, 5), focal_point=(0, 0, 0), view_up=(0, 0, 2))
    with pytest.raises(ValueError, match="focal_point"):
        Camera(position=(1, 1, 1), focal_point=(1, 1, 1))
    with pytest.raises(ValueError, match="view_angle"):
        Camera(position=(0, 0, 5), view_angle=180)
    with pytest.raises(ValueError, match="parallel_scale"):
        Camera(position=(0, 0, 5), parallel_scale=0)


def test_camera_matches_vtk_matrices():
    import vtk
    camera = Camera(position=(1, -4, 2.5), focal_point=(0.2, 0.1, -0.3), view_up=(0, 0.3, 1), view_angle=40)
    vtk_camera = vtk.vtkCamera()
    vtk_camera.SetPosition(*camera.position)
    vtk_camera.SetFocalPoint(*camera.focal_point)
    vtk_camera.SetViewUp(*camera.view_up)
    vtk_camera.SetViewAngle(camera.view_angle)
    vtk_camera.SetClippingRange(0.5, 20)
    def to_numpy(m): return np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])
    np.testing.assert_allclose(camera.view_matrix(), to_numpy(vtk_camera.GetViewTransformMatrix()), atol=1e-12)
    np.testing.assert_allclose(camera.projection_matrix(1.5, (0.5, 20)),
                               to_numpy(vtk_camera.GetProjectionTransformMatrix(1.5, -1, 1)), atol=1e-12)
    vtk_camera.ParallelProjectionOn()
    vtk_camera.SetParallelScale(2.0)
    parallel = Camera(position=camera.position, focal_point=camera.focal_point, view_up=camera.view_up,
                      parallel_scale=2.0)
    np.testing.assert_allclose(parallel.projection_matrix(1.5, (0.5, 20)),
                               to_numpy(vtk_camera.GetProjectionTransformMatrix(1.5, -1, 1)), atol=1e-12)


def test_surface_rejects_bad_meshes():
    with pytest.raises(ValueError, match="empty"):
        Surface(pv.PolyData(), Material())
    bad = pv.Sphere()
    bad.points[3] = (np.nan, 0, 0)
    with pytest.raises(ValueError, match="NaN"):
        Surface(bad, Material())
    lines = pv.Line()
    with pytest.raises(ValueError, match="cannot be triangulated"):
        Surface(lines, Material())
    with pytest.raises(TypeError, match="mesh"):
        Surface(np.zeros((3, 3)), Material())
    with pytest.raises(ValueError, match="normals"):
        Surface(pv.Sphere(), Material(), normals="median")


def test_surface_does_not_modify_its_mesh():
    mesh = pv.Sphere()
    before = mesh.copy(deep=True)
    Surface(mesh, Material(), weld=True, feature_angle=30).prepared
    assert mesh == before


def test_scene_validates():
    surface = Surface(pv.Sphere(), Material())
    camera = Camera(position=(0, 0, 3))
    with pytest.raises(ValueError, match="size"):
        Scene([surface], [], camera, size=(0, 10))
    with pytest.raises(ValueError, match="surfaces"):
        Scene([], [], camera)
    with pytest.raises(TypeError, match="lights"):
        Scene([surface], ["sun"], camera)
    with pytest.raises(ValueError, match="ambient"):
        Scene([surface], [], camera, ambient=(1, -1, 1))
    scene = Scene([surface], [], camera, size=(40, 30))
    near, far = scene.clipping_range()
    assert 0 < near < 2.5 and 3.5 < far


def test_more_bad_input_names_the_argument():
    surface = Surface(pv.Sphere(), Material())
    camera = Camera(position=(0, 0, 3))
    with pytest.raises(ValueError, match="clipping_range"):
        Camera(position=(0, 0, 3), clipping_range=3)
    with pytest.raises(TypeError, match="lights"):
        Scene([surface], None, camera)
    with pytest.raises(ValueError, match="camera"):
        Scene([surface], [], Camera(position=(0, 0, 3), focal_point=(0, 0, 6)))
    with pytest.raises(ValueError, match="specular"):
        Material(specular=np.array(["phong"]))


def test_tiny_to_light_is_normalised_without_overflow():
    light = DirectionalLight((1e-200, 1e-200, 0))
    assert light.to_light == pytest.approx((np.sqrt(0.5), np.sqrt(0.5), 0))
