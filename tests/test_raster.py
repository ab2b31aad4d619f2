"""The rasterizer on hand-made scenes: coverage, fill rule, barycentrics, clipping, hard cases."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.geometry.camera import world_to_screen
from shadekit.raster import Fragments, project, rasterize
from shadekit.scene import Camera, Material, Scene, Surface
from shadekit.scenes import default_scene


def _pixel_scene(mesh, size=(64, 48), **camera):
    """A parallel camera with one world unit per pixel, looking down -z at the origin."""
    camera = {"position": (0, 0, 10), "parallel_scale": size[1] / 2, "clipping_range": (1, 20)} | camera
    return Scene([Surface(mesh, Material())], [], Camera(**camera), size=size)


def _world_of_fragments(scene, fragments):
    """World positions of the covered pixels, from the fragments' barycentrics."""
    covered = fragments.coverage
    points = np.zeros(covered.shape + (3,))
    for index, surface in enumerate(scene.surfaces):
        mask = fragments.surface_id == index
        corners = surface.prepared.points[surface.prepared.triangles[fragments.face_id[mask]]]
        points[mask] = np.einsum("pk,pkc->pc", fragments.barycentric[mask], corners)
    return points


def _pixel_centres(shape):
    rows, cols = np.indices(shape)
    return cols + 0.5, rows + 0.5


def test_square_covers_exactly_the_pixel_centres_inside_it():
    # Square [-10.25, 9.75] x [-5.5, 6.5] world = pixels; centres on the top/bottom edges are ties.
    square = pv.Plane(center=(-0.25, 0.5, 0), i_size=20, j_size=12, i_resolution=5, j_resolution=3)
    fragments = rasterize(_pixel_scene(square))
    x, y_top = _pixel_centres(fragments.coverage.shape)
    x_world, y_world = x - 32, 24 - y_top
    inside = (x_world > -10.25) & (x_world < 9.75) & (y_world > -5.5) & (y_world < 6.5)
    ties = (np.abs(y_world - 6.5) < 1e-9) | (np.abs(y_world + 5.5) < 1e-9)
    assert np.array_equal(fragments.coverage & ~ties, inside & ~ties)
    # OpenGL as llvmpipe: bottom edges own their centres, top edges do not.
    assert fragments.coverage[np.abs(y_world + 5.5) < 1e-9].any()
    assert not fragments.coverage[np.abs(y_world - 6.5) < 1e-9].any()


def test_shared_edges_are_watertight_on_pixel_centres():
    """Edges through pixel centres: every centre inside the union is covered by exactly one triangle."""
    rng = np.random.default_rng(3)
    grid = np.arange(-20.5, 21, 5.0)
    xx, yy = np.meshgrid(grid, grid)
    points = np.c_[xx.ravel(), yy.ravel(), np.zeros(xx.size)]
    points[:, :2] += rng.integers(-2, 3, size=(len(points), 2))
    mesh = pv.PolyData(points).delaunay_2d()
    scene = _pixel_scene(mesh, size=(64, 64))
    fragments = rasterize(scene)
    # Count how many triangles contain each centre under the fill rule by rasterizing them one by one.
    counts = np.zeros(fragments.coverage.shape, int)
    for t in range(mesh.n_cells):
        single = pv.PolyData(mesh.points, faces=np.r_[3, mesh.regular_faces[t]])
        counts += rasterize(_pixel_scene(single, size=(64, 64))).coverage
    assert counts.max() == 1
    assert np.array_equal(counts == 1, fragments.coverage)


def test_fragments_are_frozen_and_consistent():
    fragments = rasterize(default_scene((80, 60)))
    assert isinstance(fragments, Fragments)
    with pytest.raises(ValueError, match="read-only"):
        fragments.face_id[0, 0] = 3
    covered = fragments.coverage
    assert np.array_equal(covered, fragments.face_id >= 0)
    assert np.array_equal(covered, fragments.surface_id >= 0)
    assert (fragments.barycentric[covered] >= 0).all()
    np.testing.assert_allclose(fragments.barycentric[covered].sum(axis=-1), 1, atol=1e-12)
    assert np.isinf(fragments.depth[~covered]).all()
    assert (np.abs(fragments.depth[covered]) <= 1).all()
    assert not fragments.front_facing[~covered].any()


@pytest.mark.parametrize("perspective_correct", [True, False])
def test_barycentrics_put_each_fragment_at_its_pixel_centre(perspective_correct):
    """Perspective-correct weights reconstruct the world point seen through the pixel centre."""
    scene = default_scene((120, 90))
    fragments = rasterize(scene, perspective_correct=perspective_correct)
    world = _world_of_fragments(scene, fragments)[fragments.coverage]
    camera = scene.camera
    screen = world_to_screen(world, camera.view_matrix(), camera.projection_matrix(scene.aspect, scene.clipping_range()),
                             scene.size)
    x, y_top = _pixel_centres(fragments.coverage.shape)
    error = np.hypot(screen[:, 0] - x[fragments.coverage], screen[:, 1] - y_top[fragments.coverage])
    if perspective_correct:
        assert error.max() < 0.01  # the 1/256-pixel vertex snapping
        np.testing.assert_allclose(screen[:, 2], fragments.depth[fragments.coverage], atol=1e-4)
    else:
        assert error.max() > 0.05  # screen-linear weights are not where the surface is


def test_depth_test_keeps_the_nearer_surface():
    near = pv.Plane(center=(0, 0, 1), i_size=10, j_size=10)
    far = pv.Plane(center=(3, 0, 0), i_size=10, j_size=10)
    scene = Scene([Surface(far, name="far"), Surface(near, name="near")], [],
                  Camera((0, 0, 10), parallel_scale=8, clipping_range=(1, 20)), size=(40, 40))
    fragments = rasterize(scene)
    both = fragments.coverage & (np.arange(40) > 28)[None, :]
    assert set(np.unique(fragments.surface_id[fragments.coverage])) == {0, 1}
    x, _ = _pixel_centres((40, 40))
    world_x = (x - 20) * 16 / 40
    overlap = fragments.coverage & (np.abs(world_x) < 4.5) & (world_x > -1.5)
    assert (fragments.surface_id[overlap] == 1).all() and both.any()


def test_a_triangle_through_the_near_plane_is_clipped_not_dropped():
    # A floor from behind the camera to far in front; the eye looks slightly down at it.
    floor = pv.Plane(center=(0, 0, 0), direction=(0, 1, 0), i_size=40, j_size=40, i_resolution=1, j_resolution=1)
    camera = Camera(position=(0, 1, 5), focal_point=(0, 0.5, 0), clipping_range=(0.5, 50))
    scene = Scene([Surface(floor)], [], camera, size=(64, 48))
    vertices_behind = (project(scene, floor.points)[:, 3] < 0).sum()
    assert vertices_behind == 2
    fragments = rasterize(scene)
    assert fragments.screen.n_clipped > 0
    # The bottom rows see the floor right in front of the eye; nothing wraps to the top.
    assert fragments.coverage[-1].all()
    world = _world_of_fragments(scene, fragments)[fragments.coverage]
    in_front = (world - camera.position) @ np.array(camera.direction)
    assert in_front.min() >= 0.5 - 1e-9 and in_front.max() <= 50 + 1e-9
    screen = world_to_screen(world, camera.view_matrix(), camera.projection_matrix(scene.aspect, (0.5, 50)), scene.size)
    x, y_top = _pixel_centres(fragments.coverage.shape)
    assert np.hypot(screen[:, 0] - x[fragments.coverage], screen[:, 1] - y_top[fragments.coverage]).max() < 0.01


def test_camera_inside_a_closed_mesh_sees_its_back_faces():
    scene = Scene([Surface(pv.Sphere(radius=5))], [], Camera((0, 0, 1), focal_point=(0, 0, 0),
                                                              clipping_range=(0.1, 20)), size=(48, 48))
    fragments = rasterize(scene)
    assert fragments.coverage.all()
    assert not fragments.front_facing.any()  # outward normals: all seen from inside


def test_degenerate_edge_on_and_sub_pixel_triangles():
    points = np.array([[0, 0, 0], [5, 0, 0], [10, 0, 0],  # zero area (collinear)
                       [0, 5, 0], [0.1, 5, 0], [0, 5.1, 0],  # sub-pixel, misses every centre
                       [-10, -10, -1], [-10, 10, -1], [-10, 0, 1]],  # edge-on: contains the view direction
                      dtype=float)
    mesh = pv.PolyData(points, faces=[3, 0, 1, 2, 3, 3, 4, 5, 3, 6, 7, 8])
    scene = _pixel_scene(mesh, size=(32, 32), parallel_scale=16)
    fragments = rasterize(scene)
    assert not fragments.coverage.any()


def test_far_offset_mesh_rasterizes_like_the_same_mesh_at_the_origin():
    offset = np.array([1e6, -2e6, 1e6])
    sphere = pv.Sphere(theta_resolution=16, phi_resolution=12)
    sphere.points = sphere.points.astype(np.float64)  # float32 points could not hold the offset
    shifted = sphere.copy()
    shifted.points = sphere.points + offset
    cams = [Camera((0, 0, 4)), Camera(tuple(offset + (0, 0, 4)), focal_point=tuple(offset))]
    results = [rasterize(Scene([Surface(m)], [], c, size=(64, 48))) for m, c in zip((sphere, shifted), cams)]
    assert np.array_equal(results[0].coverage, results[1].coverage)
    assert (results[0].face_id != results[1].face_id).sum() <= 2
    np.testing.assert_allclose(results[0].depth[results[0].coverage], results[1].depth[results[1].coverage], atol=1e-6)


def test_rasterize_rejects_bad_arguments():
    with pytest.raises(TypeError, match="scene"):
        rasterize("scene")
    with pytest.raises(TypeError, match="perspective_correct"):
        rasterize(default_scene((8, 6)), perspective_correct=1)
