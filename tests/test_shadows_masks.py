"""Per-vertex masks, per-pixel counting (z-pass, z-fail) against ray-cast ground truth, the planner's test."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit import fields
from shadekit.geometry.camera import world_to_screen
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.shadows.masks import (can_cast_shadows, is_convex, pixel_shadows, vertex_shadow_mask,
                                    visible_surface, with_vertex_shadow_mask)
from shadekit.shadows.scenes import caster_over_plane

from conftest import NON_MANIFOLD_MESHES, OPEN_MESHES, SCANNED_MESHES, Y_UP, mesh_path

SIZE = (96, 72)


def boundary(mask, coverage):
    edge = np.zeros_like(mask)
    for axis in (0, 1):
        for shift in (1, -1):
            edge |= (np.roll(mask, shift, axis=axis) != mask) | ~np.roll(coverage, shift, axis=axis)
    return edge


def check_agreement(scene, *, positions=None, coverage=None):
    """z-pass and z-fail against ray casting: >= 99.9 % of covered pixels, differences only on boundaries."""
    if positions is None:
        seen = visible_surface(scene)
        positions, coverage = seen.positions, seen.coverage
    truth = pixel_shadows(scene, positions, coverage, method="raycast")
    results = {}
    for method in ("zpass", "zfail"):
        result = pixel_shadows(scene, positions, coverage, method=method)
        for light in range(len(scene.lights)):
            wrong = (result.mask[light] != truth.mask[light]) & coverage
            assert wrong.sum() <= 0.001 * coverage.sum(), (method, light, int(wrong.sum()))
            assert not (wrong & ~boundary(truth.mask[light], coverage)).any(), method
        results[method] = result
    return truth, results


def shared_scene(name, light, **kwargs):
    return caster_over_plane(pv.read(mesh_path(name)), light=light, y_up=Y_UP[name], size=SIZE, **kwargs)


@pytest.mark.parametrize("light", ["directional", "point"])
def test_sphere_over_plane_counts_match_ray_casting_exactly(light):
    scene = caster_over_plane(light=light, size=SIZE)
    truth, results = check_agreement(scene)
    assert truth.mask[0].any() and (~truth.mask[0] & (truth.count[0] == 0)).any()
    for result in results.values():
        covered = np.isfinite(visible_surface(scene).positions[..., 0])
        assert (result.count[0][covered] == truth.count[0][covered]).all()


@pytest.mark.parametrize("name", SCANNED_MESHES)
@pytest.mark.parametrize("light", ["directional", "point"])
def test_bunny_over_plane(light, name):
    truth, _ = check_agreement(shared_scene(name, light, gap=0.0))
    assert truth.mask[0].any()


@pytest.mark.parametrize("name", OPEN_MESHES)
@pytest.mark.parametrize("light", ["directional", "point"])
def test_open_teapot(light, name):
    truth, _ = check_agreement(shared_scene(name, light, gap=0.2))
    assert truth.mask[0].any()


@pytest.mark.parametrize("name", NON_MANIFOLD_MESHES)
def test_non_manifold_suzanne(name):
    check_agreement(shared_scene(name, "point"))


def test_viewer_inside_a_shadow_volume():
    base = caster_over_plane(size=SIZE)
    scene = Scene(base.surfaces, [DirectionalLight((0.0, 0.0, 1.0))],
                  Camera(position=(0.0, 0.0, 0.25), focal_point=(4.0, 0.5, 0.0), view_up=(0, 0, 1), view_angle=70),
                  size=SIZE)
    _, results = check_agreement(scene)
    assert results["zpass"].viewer_count[0] == 2  # under the sphere: its two crossings


def test_point_light_inside_the_view():
    base = caster_over_plane(size=SIZE)
    light = PointLight((1.6, 0.6, 1.2))
    scene = Scene(base.surfaces, [light],
                  Camera(position=(3.5, -5.0, 3.0), focal_point=(0.5, 0.0, 0.8), view_up=(0, 0, 1), view_angle=45),
                  size=SIZE)
    x, y, z, w = world_to_screen(light.position, scene.camera.view_matrix(),
                                 scene.camera.projection_matrix(scene.aspect, scene.clipping_range()), SIZE)
    assert 0 < x < SIZE[0] and 0 < y < SIZE[1] and abs(z) < 1
    truth, _ = check_agreement(scene)
    assert truth.mask[0].any()


@pytest.mark.parametrize("to_light", [(1.0, 0.2, 0.055), (1.0, 0.3, 0.0)], ids=["grazing 3 deg", "in the plane"])
def test_grazing_light_with_the_caster_touching_the_floor(to_light):
    check_agreement(caster_over_plane(light="directional", to_light=to_light, gap=0.0, size=SIZE))


def test_cube_resting_on_the_floor_coplanar_faces_and_two_lights():
    scene = caster_over_plane(pv.Cube().triangulate(), light="point", gap=0.0, size=SIZE)
    scene = Scene(scene.surfaces, [scene.lights[0], DirectionalLight((-0.5, 0.2, 1.0))], scene.camera, size=SIZE)
    truth, results = check_agreement(scene)
    assert results["zpass"].count.shape == (2,) + SIZE[::-1]
    assert truth.mask[0].any() and truth.mask[1].any() and (truth.mask[0] != truth.mask[1]).any()


def test_overlapping_coplanar_sheets_cast_a_double_count():
    base = caster_over_plane(size=SIZE)
    sheet = pv.Plane(center=(0, 0, 1.2), i_size=1.5, j_size=1.5, i_resolution=2, j_resolution=2)
    twin = pv.Plane(center=(0.3, 0, 1.2), i_size=1.5, j_size=1.5, i_resolution=3, j_resolution=1)
    scene = Scene([Surface(sheet, Material()), Surface(twin, Material()), base.surfaces[1]],
                  [DirectionalLight((0.2, 0.1, 1.0))], base.camera, size=SIZE)
    truth, results = check_agreement(scene)
    assert truth.count.max() == 2 and (results["zpass"].count == truth.count).all()


def test_parallel_camera():
    base = caster_over_plane(light="point", size=SIZE)
    camera = Camera(position=(0.0, -6.5, 4.2), focal_point=(0.0, 0.0, 0.6), view_up=(0, 0, 1), parallel_scale=3.0)
    scene = Scene(base.surfaces, base.lights, camera, size=SIZE)
    _, results = check_agreement(scene)
    assert results["zpass"].viewer_count.tolist() == [-1]


def test_rasterizer_positions_give_the_same_shadows():
    """Positions rebuilt from the rasterizer's barycentrics (not from ray casting) work as well."""
    try:
        from shadekit.raster import rasterize
    except ImportError as error:  # pragma: no cover - the rasterizer is another module
        pytest.skip(f"shadekit.raster not importable: {error}")
    scene = caster_over_plane(light="point", size=SIZE)
    fragments = rasterize(scene)
    positions = np.full(SIZE[::-1] + (3,), np.nan)
    for index, surface in enumerate(scene.surfaces):
        rows, cols = np.nonzero(fragments.surface_id == index)
        corners = surface.prepared.points[surface.prepared.triangles[fragments.face_id[rows, cols]]]
        positions[rows, cols] = np.einsum("ij,ijk->ik", fragments.barycentric[rows, cols], corners)
    check_agreement(scene, positions=positions, coverage=np.asarray(fragments.coverage))


def test_vertex_masks_of_a_sphere_over_a_plane():
    scene = caster_over_plane(light="directional", to_light=(0.0, 0.0, 1.0), size=SIZE)
    sphere_mask, plane_mask = vertex_shadow_mask(scene)
    sphere = scene.surfaces[0].prepared
    z = sphere.points[:, 2]
    centre = (z.max() + z.min()) / 2
    # Lit above the equator, shadowed (by the sphere itself) below it.
    assert not sphere_mask[z > centre + 0.05].any() and sphere_mask[z < centre - 0.05].all()
    plane = scene.surfaces[1].prepared.points
    under = np.linalg.norm(plane[:, :2], axis=1) < 0.9
    assert plane_mask[under].all() and not plane_mask[~under].any()
    per_light = vertex_shadow_mask(scene, per_light=True)
    assert per_light[0].shape == (1, len(sphere.points))
    blocks = with_vertex_shadow_mask(scene)
    assert (blocks["plane"].point_data[fields.SHADOW_MASK] == plane_mask).all()


def test_vertex_masks_without_lights_are_false():
    base = caster_over_plane(size=SIZE)
    scene = Scene(base.surfaces, [], base.camera, size=SIZE)
    assert not any(mask.any() for mask in vertex_shadow_mask(scene))


def lone(mesh, lights=(DirectionalLight((0.2, 0.3, 1.0)),)):
    return Scene([Surface(mesh, Material())], list(lights), Camera((0, -5.0, 3.0)))


def test_can_cast_shadows():
    assert can_cast_shadows(lone(pv.Sphere())) == (False, "a single closed convex surface cannot shadow itself")
    assert can_cast_shadows(lone(pv.Cube()))[0] is False
    assert can_cast_shadows(lone(pv.Plane()))[1] == "a single planar surface cannot shadow itself"
    assert can_cast_shadows(lone(pv.Sphere(), lights=()))[1] == "the scene has no lights"
    dark = PointLight((0, 0, 3.0), intensity=0.0)
    assert can_cast_shadows(lone(pv.Sphere(), lights=(dark,)))[1] == "every light has zero intensity"
    assert can_cast_shadows(lone(pv.ParametricTorus()))[0] is True
    assert can_cast_shadows(caster_over_plane(size=SIZE))[0] is True
    two_spheres = pv.Sphere(center=(0, 0, 0)) + pv.Sphere(center=(0, 0, 3))
    assert can_cast_shadows(lone(two_spheres))[0] is True  # closed, each convex, together not


def test_is_convex():
    assert is_convex(pv.Icosphere(nsub=2).points, pv.Icosphere(nsub=2).regular_faces)
    bumpy = pv.Sphere()
    bumpy.points = np.asarray(bumpy.points) * (1 + 0.1 * np.sin(7 * np.asarray(bumpy.points)[:, :1]))
    assert not is_convex(bumpy.points, bumpy.regular_faces)


@pytest.mark.parametrize("kwargs, error, message", [
    ({"method": "stencil"}, ValueError, "method must be one of"),
    ({"light": 3}, ValueError, "light must be an index"),
    ({"light": "sun"}, TypeError, "light must be None"),
])
def test_pixel_shadows_errors(kwargs, error, message):
    scene = caster_over_plane(size=(16, 12))
    seen = visible_surface(scene)
    with pytest.raises(error, match=message):
        pixel_shadows(scene, seen.positions, seen.coverage, **kwargs)


def test_pixel_shadows_input_errors():
    scene = caster_over_plane(size=(16, 12))
    seen = visible_surface(scene)
    with pytest.raises(ValueError, match="positions must have shape"):
        pixel_shadows(scene, seen.positions[..., :2], seen.coverage)
    with pytest.raises(TypeError, match="coverage must be a bool"):
        pixel_shadows(scene, seen.positions, seen.coverage.astype(int))
    with pytest.raises(ValueError, match="positions must be finite"):
        pixel_shadows(scene, np.full_like(seen.positions, np.nan), seen.coverage)
    with pytest.raises(TypeError, match="scene must be a Scene"):
        vertex_shadow_mask("scene")
