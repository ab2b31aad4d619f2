"""The rasterizer's fragments against an independent float64 ray cast (tests/_raycast.py).

Each covered pixel's face, perspective-correct barycentrics and NDC depth are checked
against the camera ray through the pixel centre intersected with the triangles, with
a tolerance derived from the 1/256-pixel vertex snap (see tests/_raycast.py); the
screen-linear barycentrics against the pixel centre's 2D barycentrics in the
projected triangle. Nothing here reads the rasterizer's own numbers to build the
expected values.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from _raycast import fragment_weights, ndc_depth, nearest_hits, pixel_rays, scene_triangles, screen_positions
from shadekit.raster import rasterize, rasterize_layers
from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
from shadekit.scenes import default_scene


def _ellipsoid_scene(parallel: bool) -> Scene:
    mesh = pv.ParametricEllipsoid(1.4, 0.9, 0.6, u_res=14, v_res=9).triangulate().clean()
    plane = pv.Plane(center=(0, 0, -0.8), i_size=4, j_size=3, i_resolution=3, j_resolution=2)
    camera = Camera((1.5, -2.5, 3.0), parallel_scale=1.6 if parallel else None, view_angle=40)
    return Scene([Surface(mesh, Material()), Surface(plane, Material())], [DirectionalLight((0, 0, 1))], camera,
                 size=(72, 54))


def _near_clipped_scene() -> Scene:
    """A floor running under the eye and through the near plane: triangles are clipped, faces keep their ids."""
    floor = pv.Plane(center=(0, 0, 0), i_size=20, j_size=20, i_resolution=4, j_resolution=4)
    camera = Camera((0, -3, 0.6), focal_point=(0, 2, 0), view_up=(0, 0, 1), clipping_range=(1.0, 30.0))
    return Scene([Surface(floor, Material())], [], camera, size=(64, 48))


SCENES = {
    "default": lambda: default_scene((80, 60)),
    "perspective_ellipsoid": lambda: _ellipsoid_scene(False),
    "parallel_ellipsoid": lambda: _ellipsoid_scene(True),
    "near_clipped_floor": _near_clipped_scene,
}


def _corners(scene, fragments):
    covered = fragments.coverage
    corners = np.empty((int(covered.sum()), 3, 3))
    for index, surface in enumerate(scene.surfaces):
        mine = fragments.surface_id[covered] == index
        prepared = surface.prepared
        corners[mine] = prepared.points[prepared.triangles[fragments.face_id[covered][mine]]]
    return corners


@pytest.fixture(scope="module", params=sorted(SCENES))
def case(request):
    scene = SCENES[request.param]()
    return request.param, scene, rasterize(scene)


def test_barycentrics_are_where_the_pixel_ray_meets_the_face(case):
    name, scene, fragments = case
    weights, tolerance, _, t = fragment_weights(scene, fragments)
    error = np.abs(fragments.barycentric[fragments.coverage] - weights).max(axis=-1)
    print(f"{name}: barycentric error max {error.max():.2e}, worst share of its bound {(error / tolerance).max():.2f}")
    assert fragments.coverage.sum() > 500
    assert (t > 0).all()  # the faces are in front of the eye
    assert (error <= tolerance).all(), (name, error.max(), int((error > tolerance).sum()))


def test_depth_is_the_ray_hit_mapped_to_ndc(case):
    name, scene, fragments = case
    _, _, tolerance, t = fragment_weights(scene, fragments)
    _, directions = pixel_rays(scene)
    expected = ndc_depth(scene, t, directions[fragments.coverage])
    error = np.abs(fragments.depth[fragments.coverage] - expected)
    assert (error <= tolerance).all(), (name, error.max())


def test_each_pixel_shows_the_nearest_face_the_ray_meets(case):
    """Away from edges (rays at least 1e-3 inside a triangle, where the snap cannot move them
    out), the face the rasterizer keeps is the first one the pixel ray hits, and a pixel
    no triangle covers with that margin is uncovered unless it lies on an edge."""
    name, scene, fragments = case
    t_in, inside, _ = nearest_hits(scene, margin=-1e-3)  # strictly inside by 1e-3 in every weight
    t_any, anywhere, _ = nearest_hits(scene, margin=1e-3)  # inside or within 1e-3 of an edge
    _, _, surface, face = scene_triangles(scene)
    sure = (inside >= 0) & (anywhere == inside)  # no other face near the ray closer than the clear hit
    assert sure.sum() > 0.8 * fragments.coverage.sum()
    assert np.array_equal(fragments.surface_id[sure], surface[inside[sure]]), name
    assert np.array_equal(fragments.face_id[sure], face[inside[sure]]), name
    assert not fragments.coverage[anywhere < 0].any(), name  # no face within 1e-3: nothing drawn
    in_front = fragments.coverage & (anywhere >= 0)
    assert np.isfinite(t_any[in_front]).all()


def test_screen_linear_barycentrics_are_the_projected_triangles_own(case):
    """perspective_correct=False: weights linear in the window (the course's scanline), the pixel
    centre's 2D barycentrics in the projected source triangle (unclipped faces)."""
    name, scene, fragments = case
    linear = rasterize(scene, perspective_correct=False)
    assert np.array_equal(linear.face_id, fragments.face_id) and np.array_equal(linear.depth, fragments.depth)
    corners = _corners(scene, fragments)
    x, y, distance = screen_positions(scene, corners.reshape(-1, 3))
    x, y = x.reshape(-1, 3), y.reshape(-1, 3)
    rows, cols = np.nonzero(fragments.coverage)
    height = scene.size[1]
    px, py = cols + 0.5, height - (rows + 0.5)
    area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    expected = np.stack([((x[:, (k + 1) % 3] - px) * (y[:, (k + 2) % 3] - py)
                          - (x[:, (k + 2) % 3] - px) * (y[:, (k + 1) % 3] - py)) / area for k in range(3)], axis=-1)
    in_front = (distance.reshape(-1, 3) > 0).all(axis=-1)
    if name == "near_clipped_floor":
        # Faces crossing the near plane are interpolated linearly between their *clipped*
        # corners (GLSL's noperspective), which the unclipped projection does not give.
        near = scene.clipping_range()[0]
        in_front &= (distance.reshape(-1, 3) > near).all(axis=-1)
    assert in_front.sum() > 100
    # Screen-linear weights move by the snap alone: no depth ratio in the bound.
    bound = 2 * 2 * np.sqrt(2) / 512 / (np.abs(area) / np.max(
        [np.hypot(x[:, (k + 1) % 3] - x[:, (k + 2) % 3], y[:, (k + 1) % 3] - y[:, (k + 2) % 3]) for k in range(3)],
        axis=0)) + 1e-12
    error = np.abs(linear.barycentric[linear.coverage] - expected).max(axis=-1)
    assert (error[in_front] <= bound[in_front]).all(), (name, error[in_front].max())
    perspective_gap = np.abs(fragments.barycentric[fragments.coverage] - expected).max(axis=-1)[in_front]
    if scene.camera.parallel_scale is None:  # perspective: the two weightings really differ
        assert (perspective_gap > 10 * bound[in_front]).mean() > 0.2, name
    else:  # parallel: w is 1 everywhere, the two are the same weights
        assert (perspective_gap <= bound[in_front]).all(), name


def test_layer_zero_of_the_fragment_lists_has_the_same_geometry(case):
    name, scene, fragments = case
    layer = rasterize_layers(scene).layer(0)
    weights, tolerance, _, _ = fragment_weights(scene, layer)
    error = np.abs(layer.barycentric[layer.coverage] - weights).max(axis=-1)
    assert (error <= tolerance).all(), name
