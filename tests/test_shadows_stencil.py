"""Shadow polygons rasterized onto the depth buffer (stencil counting) against shadow rays."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.raster import rasterize
from shadekit.scene import Camera, DirectionalLight, Scene
from shadekit.shading.fragment import fragment_positions
from shadekit.pipeline import render
from shadekit.shadows import caster_over_plane, pixel_shadows
from shadekit.shadows.stencil import stencil_shadows

from conftest import OPEN_MESHES, Y_UP, mesh_path

SIZE = (120, 90)


def truth_and_coverage(scene):
    fragments = rasterize(scene)
    truth = pixel_shadows(scene, fragment_positions(scene, fragments), fragments.coverage, method="raycast")
    return truth, fragments.coverage


def assert_agrees(scene, method):
    truth, covered = truth_and_coverage(scene)
    result = stencil_shadows(scene, method=method)
    for light in range(len(scene.lights)):
        wrong = (result.mask[light] != truth.mask[light]) & covered
        assert wrong.sum() <= 0.001 * covered.sum(), (method, int(wrong.sum()), int(covered.sum()))
    assert truth.any_light.any()
    return result


@pytest.mark.parametrize("method", ["zpass", "zfail"])
@pytest.mark.parametrize("light", ["directional", "point"])
def test_stencil_counts_match_shadow_rays_on_a_sphere(method, light):
    assert_agrees(caster_over_plane(light=light, size=SIZE), method)


@pytest.mark.parametrize("name", OPEN_MESHES)
@pytest.mark.parametrize("method", ["zpass", "zfail"])
def test_stencil_counts_on_the_open_teapot(method, name):
    scene = caster_over_plane(pv.read(mesh_path(name)), light="point", y_up=Y_UP[name], gap=0.2, size=SIZE)
    assert_agrees(scene, method)


def test_viewer_inside_a_volume_needs_the_initial_count():
    base = caster_over_plane(size=SIZE)
    scene = Scene(base.surfaces, [DirectionalLight((0.0, 0.0, 1.0))],
                  Camera(position=(0.0, 0.0, 0.25), focal_point=(4.0, 0.5, 0.0), view_up=(0, 0, 1), view_angle=70),
                  size=SIZE)
    result = assert_agrees(scene, "zpass")
    assert result.viewer_count[0] == 2
    uncorrected = result.count[0] - result.viewer_count[0]
    truth, covered = truth_and_coverage(scene)
    assert np.mean((uncorrected > 0)[covered] != truth.mask[0][covered]) > 0.2  # the classic failure, measured
    assert_agrees(scene, "zfail")  # z-fail needs no initial count


def test_render_with_stencil_shadows():
    scene = caster_over_plane(light="point", size=SIZE)
    stencil = Scene(scene.surfaces, scene.lights, scene.camera, size=scene.size, shadows="stencil-zfail")
    rays = Scene(scene.surfaces, scene.lights, scene.camera, size=scene.size, shadows="raycast")
    a, b = render(stencil, "phong"), render(rays, "phong")
    assert np.mean(a.shadow_mask[a.coverage] == b.shadow_mask[b.coverage]) >= 0.999


def test_bad_method_is_named():
    with pytest.raises(ValueError, match="method"):
        stencil_shadows(caster_over_plane(size=(16, 12)), method="zboth")
