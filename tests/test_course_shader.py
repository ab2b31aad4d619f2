"""The course's models inside VTK's renderer (issue 12): shader replacements against shadekit's pixels.

Agreement is measured on interior pixels (:func:`shadekit.course_shader.interior_pixels`:
the 3 x 3 neighbourhood covered in both renders by one surface); each test asserts the
share within 1 grey level and the largest difference measured here (VTK 9.7, Mesa
llvmpipe), with a small margin.
"""

import numpy as np
import pytest
import pyvista as pv
import vtk

import shadekit as sk
from shadekit.course_shader import agreement, course_mesh, course_shading, interior_pixels
from shadekit.vtkref import scene_plotter, screenshot, vtk_coverage, vtk_render

SIZE = (200, 160)
LIGHT = sk.PointLight((1.5, 1.0, 2.5), attenuation=(1.0, 0.05, 0.0))


def coarse_sphere_scene(**material) -> sk.Scene:
    """A 12 x 8 sphere under a point light with a highlight (the facets show: Gouraud's loss is plain)."""
    options = dict(color=(0.85, 0.45, 0.3), ka=0.1, kd=0.6, ks=0.3, shininess=30) | material
    surface = sk.Surface(pv.Sphere(theta_resolution=12, phi_resolution=8), sk.Material(**options))
    return sk.Scene([surface], [LIGHT], sk.Camera((0, 0, 3.5)), size=SIZE)


def airplane_scene(**material) -> sk.Scene:
    """pyvista's airplane (2452 triangles, coordinates in the thousands) framed, a point light near the eye."""
    framed = sk.mesh_scene(pv.examples.load_airplane(), size=(320, 240))
    options = dict(color=(0.8, 0.7, 0.6), ka=0.1, kd=0.5, ks=0.35, shininess=40) | material
    light = sk.PointLight(tuple(np.array(framed.camera.position) * 0.7 + (300.0, 200.0, 0.0)),
                          attenuation=(0.5, 0.0005, 0.0))
    return sk.Scene([sk.Surface(framed.surfaces[0].mesh, sk.Material(**options))], [light], framed.camera, size=(320, 240))


def measured(scene: sk.Scene, model: str) -> dict:
    frame = sk.render(scene, model)
    where = interior_pixels(frame.coverage & vtk_coverage(scene), frame.surface_id)
    return agreement(vtk_render(scene, model, shader="course"), frame.to_uint8(), where) | {
        "highlight": float(frame.specular.max())}


@pytest.mark.parametrize("scene_factory", [coarse_sphere_scene, airplane_scene], ids=["coarse-sphere", "airplane"])
@pytest.mark.parametrize("model", ["flat", "gouraud"])
def test_flat_and_gouraud_equal_shadekits_pixels(scene_factory, model):
    result = measured(scene_factory(), model)
    assert result["highlight"] > 0.05  # the point light does leave a highlight (Gouraud's is the dimmer)
    assert result["pixels"] > 4000, result
    assert result["within_1"] >= 0.999, result
    assert result["max"] <= 1, result


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_blinn_several_coloured_lights_and_the_clamp(model):
    """Two surfaces, Blinn on the floor, two coloured point lights, one where min(fat, 1) matters."""
    base = sk.default_scene(SIZE)
    sphere, plane = base.surfaces
    plane = sk.Surface(plane.mesh, sk.Material(color=(0.55, 0.6, 0.7), ka=0.1, kd=0.5, ks=0.4, shininess=200,
                                               specular="blinn"), name="plane")
    lights = [sk.PointLight((1.5, 1.0, 2.5), color=(1.0, 0.5, 0.5), attenuation=(0.0, 0.0, 0.3)),
              sk.PointLight((-1.5, 1.0, 0.5), color=(0.2, 0.6, 0.3), attenuation=(0.2, 0.1, 0.1)),
              sk.DirectionalLight((0.3, -1.0, 1.0), color=(0.2, 0.2, 0.35))]
    result = measured(sk.Scene([sphere, plane], lights, base.camera, size=SIZE), model)
    assert result["within_1"] >= 0.999, result
    assert result["max"] <= 1, result


def test_phong_on_the_airplane():
    result = measured(airplane_scene(specular="blinn", shininess=300), "phong")
    assert result["within_1"] >= 0.999, result
    assert result["max"] <= 1, result


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_parallel_camera_blinn_n1000_on_a_torus(model):
    """Viewer at infinity (V constant, not VTK's eye - P), Blinn with n = 1000, a directional and a blue point light."""
    torus = pv.ParametricTorus(ringradius=1.0, crosssectionradius=0.4, u_res=30, v_res=20).triangulate()
    surface = sk.Surface(torus, sk.Material(color=(0.7, 0.6, 0.5), ks=0.5, shininess=1000, specular="blinn"))
    lights = [sk.DirectionalLight((0.3, 0.5, 1.0)), sk.PointLight((-2.0, 1.0, 2.0), color=(0.4, 0.4, 1.0))]
    scene = sk.Scene([surface], lights, sk.Camera((0.5, 1.0, 4.0), parallel_scale=1.6), size=SIZE)
    result = measured(scene, model)
    assert result["highlight"] > 0.3
    assert result["within_1"] >= 0.999, result
    assert result["max"] <= 1, result


def test_what_the_course_shader_does_not_draw_is_said():
    scene = coarse_sphere_scene()
    with pytest.warns(sk.VTKFidelityWarning, match="no shadows"):
        vtk_render(sk.Scene(scene.surfaces, scene.lights, scene.camera, size=(40, 30), shadows=True), "flat",
                   shader="course")


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_kay_transparency(model):
    """kt from |Nz| per fragment, composited by VTK's depth peeling (alpha held in 8 bits: up to 2 levels)."""
    surface = sk.Surface(pv.Sphere(theta_resolution=24, phi_resolution=16),
                         sk.Material(color=(0.85, 0.45, 0.3), ka=0.1, kd=0.5, ks=0.2, shininess=30, kt_min=0.2,
                                     kt_max=0.8))
    scene = sk.Scene([surface], [LIGHT], sk.Camera((0, 0, 3.5)), size=SIZE, background=(0.2, 0.3, 0.4))
    result = measured(scene, model)
    assert result["max"] <= 2, result
    assert result["within_1"] >= (0.998 if model == "flat" else 0.97), result


def test_vtks_own_gouraud_is_not_the_courses():
    scene = coarse_sphere_scene()
    course, builtin = vtk_render(scene, "gouraud", shader="course"), vtk_render(scene, "gouraud")
    assert np.abs(course.astype(int) - builtin).max() > 20  # the true Gouraud loses the highlight VTK keeps


def test_plain_actor_follows_the_camera_of_an_interactive_window():
    """Shaded for a scene whose camera is elsewhere, drawn from the scene's camera: V comes from the renderer."""
    scene = coarse_sphere_scene()
    elsewhere = sk.Scene(scene.surfaces, scene.lights, sk.Camera((3, 0, 9)), size=SIZE)
    plotter = scene_plotter(scene)
    mesh = scene.surfaces[0].mesh
    actor = mesh.shadekit.course_shading(plotter.add_mesh(mesh), elsewhere, "phong", plotter=plotter)
    assert isinstance(actor.GetMapper(), vtk.vtkOpenGLPolyDataMapper)
    frame = sk.render(scene, "phong")
    result = agreement(screenshot(plotter, scene), frame.to_uint8(), interior_pixels(frame.coverage, frame.surface_id))
    assert result["max"] <= 1, result


def test_errors_name_the_argument():
    scene = coarse_sphere_scene()
    with pytest.raises(ValueError, match="shader"):
        vtk_render(scene, "flat", shader="glsl")
    actor = vtk.vtkActor()
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(pv.Sphere())
    actor.SetMapper(mapper)
    with pytest.raises(ValueError, match="sk_normal"):
        course_shading(actor, scene, "gouraud")
    with pytest.raises(ValueError, match="surface"):
        course_shading(actor, scene, "gouraud", surface=3)
    with pytest.raises(TypeError, match="actor"):
        course_shading(mapper, scene)
    with pytest.raises(ValueError, match="model"):
        course_mesh(scene.surfaces[0], "toon")
