"""Ray casting: watertight hits through vertices and edges, offsets, queries, errors."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from hypothesis import given, settings
from hypothesis import strategies as st

from shadekit.scene import DirectionalLight, PointLight
from shadekit.shadows.rays import (BVH, any_hit, build_bvh, closest_hit, count_hits, crossing_sum, ray_offset,
                                   scene_bvh, shadow_rays)
from shadekit.shadows.volumes import face_adjacency

from conftest import SCANNED_MESHES, mesh_path


def mesh_arrays(mesh):
    mesh = mesh.triangulate().clean()
    return np.asarray(mesh.points, float), mesh.regular_faces.astype(np.int64)


def edges_of(triangles):
    e = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    return np.unique(np.sort(e, axis=1), axis=0)


CLOSED = {
    "sphere": pv.Sphere(radius=1.0, theta_resolution=30, phi_resolution=20),
    "icosphere": pv.Icosphere(radius=1.0, nsub=3),
    "cube": pv.Cube(),  # coordinates +-0.5: every midpoint is exact, every tie is exercised
    "cube subdivided": pv.Cube().triangulate().subdivide(2),
}


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_rays_from_the_centre_through_every_vertex_and_edge_midpoint_cross_once(name):
    points, triangles = mesh_arrays(CLOSED[name])
    points = points - (points.max(axis=0) + points.min(axis=0)) / 2
    bvh = build_bvh(points, triangles)
    for target in (points, points[edges_of(triangles)].mean(axis=1)):
        counts = count_hits(bvh, np.zeros_like(target), target, t_max=np.inf)
        assert np.bincount(counts).tolist() == [0, len(target)]
        # The whole line through the centre crosses twice; closest hit from outside finds the entry at t = 1.
        assert (count_hits(bvh, 4 * target, -target) == 2).all()
        hits = closest_hit(bvh, 4 * target, -target)
        assert hits.hit.all() and np.allclose(hits.t, 3.0, atol=1e-12)


def test_axis_rays_through_grid_vertices_hit_exactly_one_triangle():
    plane = pv.Plane(i_size=4, j_size=4, i_resolution=4, j_resolution=4).triangulate()
    points, triangles = np.asarray(plane.points, float), plane.regular_faces
    bvh = build_bvh(points, triangles)
    xy = np.array([[x, y] for x in np.arange(-2, 2.5, 0.5) for y in np.arange(-2, 2.5, 0.5)])
    origins = np.column_stack([xy, np.ones(len(xy))])
    counts = count_hits(bvh, origins, np.tile([0, 0, -1.0], (len(xy), 1)))
    inside = (np.abs(xy) < 2).all(axis=1)
    # Interior vertices and edge midpoints: once. On the border an exact tie may fall outside: 0 or 1.
    assert (counts[inside] == 1).all()
    assert set(counts[~inside].tolist()) <= {0, 1}


@pytest.mark.parametrize("name", SCANNED_MESHES)
def test_bunny_rays_through_vertices_and_edges_cross_once(name):
    bunny = pv.read(mesh_path(name)).clean()
    bunny = bunny.compute_normals(split_vertices=False, auto_orient_normals=False)
    points, triangles = np.asarray(bunny.points, float), bunny.regular_faces.astype(np.int64)
    normals = np.asarray(bunny.point_data["Normals"], float)
    bvh = build_bvh(points, triangles)
    adjacency = face_adjacency(points, triangles)
    boundary = np.zeros(len(points), bool)
    boundary[adjacency.edges[adjacency.face_count == 1].ravel()] = True
    step = 1e-3 * bvh.scale
    target = points[~boundary]
    start = target + step * normals[~boundary]
    counts = count_hits(bvh, start, target - start, t_min=0.0, t_max=2.0)
    # A scanned mesh folds over in a few places (one vertex here): 3 crossings there, still odd.
    assert np.mean(counts == 1) > 0.9999 and (counts % 2 == 1).all(), np.bincount(counts)
    edges = adjacency.edges[adjacency.face_count == 2]
    middle = points[edges].mean(axis=1)
    normal = normals[edges].sum(axis=1)
    start = middle + step * normal / np.linalg.norm(normal, axis=1, keepdims=True)
    counts = count_hits(bvh, start, middle - start, t_min=0.0, t_max=2.0)
    # Where the two faces fold onto one side of the edge 0 or 2 crossings are right.
    assert np.mean(counts == 1) > 0.9999, np.bincount(counts)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), exact=st.booleans())
def test_star_shaped_mesh_is_crossed_once_by_every_ray_from_its_centre(seed, exact):
    rng = np.random.default_rng(seed)
    sphere = pv.Sphere(radius=1.0, theta_resolution=12, phi_resolution=9)
    points = np.asarray(sphere.points, float) * rng.uniform(0.3, 1.5, size=(sphere.n_points, 1))
    bvh = build_bvh(points, sphere.regular_faces)
    if exact:
        direction = points[rng.integers(0, len(points), 64)]  # exactly through vertices
    else:
        direction = rng.normal(size=(64, 3))
    assert (count_hits(bvh, np.zeros((64, 3)), direction) == 1).all()


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_parity_of_a_closed_mesh_does_not_depend_on_the_direction(seed):
    rng = np.random.default_rng(seed)
    sphere = pv.Sphere(radius=1.0, theta_resolution=10, phi_resolution=8)
    points = np.asarray(sphere.points, float) * rng.uniform(0.4, 1.4, size=(sphere.n_points, 1))
    bvh = build_bvh(points, sphere.regular_faces)
    probe = rng.uniform(-1.2, 1.2, size=(1, 3))
    directions = np.concatenate([rng.normal(size=(16, 3)), points[:16] - probe])  # some exactly through vertices
    parity = count_hits(bvh, np.repeat(probe, 32, axis=0), directions) % 2
    assert len(set(parity.tolist())) == 1
    # Minus the signed crossings is the winding number: 1 inside, 0 outside, the parity.
    winding = -crossing_sum(bvh, np.repeat(probe, 32, axis=0), directions, np.ones(bvh.n_triangles, int))
    assert (winding == parity).all()


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_closest_hit_agrees_with_brute_force(seed):
    rng = np.random.default_rng(seed)
    m = 60
    triangles = np.arange(3 * m).reshape(m, 3)
    points = rng.uniform(-1, 1, size=(3 * m, 3))
    bvh = build_bvh(points, triangles)
    origins = rng.uniform(-2, 2, size=(50, 3))
    directions = rng.normal(size=(50, 3))
    hits = closest_hit(bvh, origins, directions)
    # Brute force with Moeller-Trumbore over every triangle.
    a, b, c = (points[triangles[:, k]] for k in range(3))
    e1, e2 = b - a, c - a
    for i in range(50):
        p = np.cross(directions[i], e2)
        det = np.einsum("ij,ij->i", e1, p)
        s = origins[i] - a
        u = np.einsum("ij,ij->i", s, p) / det
        q = np.cross(s, e1)
        v = (q @ directions[i]) / det
        t = np.einsum("ij,ij->i", e2, q) / det
        ok = (u > 1e-9) & (v > 1e-9) & (u + v < 1 - 1e-9) & (t > 1e-9)
        if ok.any():
            best = np.argmin(np.where(ok, t, np.inf))
            assert hits.hit[i] and np.isclose(hits.t[i], t[best], rtol=1e-9)
            assert hits.triangle[i] == best
            w = hits.barycentric[i]
            assert np.allclose(w @ np.stack([a[best], b[best], c[best]]), origins[i] + t[best] * directions[i])
    assert (any_hit(bvh, origins, directions) == hits.hit).all()


def test_shadow_rays_leaving_a_face_never_hit_that_face():
    rng = np.random.default_rng(3)
    sphere = pv.Sphere(radius=1.0, theta_resolution=24, phi_resolution=16)
    points, triangles = mesh_arrays(sphere)
    # Far from the origin, where float64 rounding is large: the offset must scale with |p|.
    for shift in (0.0, 1e6):
        bvh = build_bvh(points + shift, triangles)
        face = rng.integers(0, len(triangles), 4000)
        weights = rng.dirichlet(np.ones(3), size=len(face))
        on_face = np.einsum("ij,ijk->ik", weights, bvh.points[triangles[face]])
        light = DirectionalLight(tuple(rng.normal(size=3)))
        origins, directions, t_max = shadow_rays(on_face, bvh.face_normals[face], light, bvh.scale)
        hits = closest_hit(bvh, origins, directions, t_max=t_max)
        assert not (hits.triangle == face).any()
        # Faces turned to the light are lit (a convex surface); faces turned away are shadowed by the far side.
        lit = bvh.face_normals[face] @ np.asarray(light.to_light) > 1e-6
        unlit = bvh.face_normals[face] @ np.asarray(light.to_light) < -1e-6
        assert not hits.hit[lit].any() and hits.hit[unlit].all()


def test_shadow_rays_stop_before_a_point_light_on_a_surface():
    plane = pv.Plane(i_resolution=2, j_resolution=2).triangulate()
    bvh = build_bvh(plane.points, plane.regular_faces)
    light = PointLight((0.0, 0.0, 0.0))  # on the plane
    origins, directions, t_max = shadow_rays([[0.25, 0.25, 0.0], [0.0, 0.0, 1.0]], [[0, 0, 1.0]] * 2, light,
                                             bvh.scale)
    assert not any_hit(bvh, origins, directions, t_max=t_max).any()
    assert (t_max < 1).all()


def test_offset_grows_with_scale_and_magnitude():
    small, far = ray_offset([[0, 0, 0], [1e6, 0, 0]], 2.0)
    assert small == pytest.approx(2e-9) and far > 100 * small


def test_scene_bvh_locates_surfaces():
    from shadekit.scenes import default_scene

    scene = default_scene((40, 30))
    bvh = scene_bvh(scene)
    surface, face = bvh.locate(np.array([0, 143, 144, 161, -1]))
    assert surface.tolist() == [0, 0, 1, 1, -1] and face.tolist() == [0, 143, 0, 17, -1]
    assert isinstance(bvh, BVH) and bvh.depth() >= 2


def test_degenerate_input_builds_and_misses():
    points = np.zeros((3, 3))
    bvh = build_bvh(points, [[0, 1, 2]] * 40)  # coincident centroids: median fallback
    assert not any_hit(bvh, [[0, 0, 1.0]], [[0, 0, -1.0]]).any()


@pytest.mark.parametrize("call, message", [
    (lambda b: closest_hit(b, [[0, 0]], [[0, 0]]), "origins must have shape"),
    (lambda b: closest_hit(b, [[0, 0, 0]], [[0, 0, 0]]), "directions must be non-zero"),
    (lambda b: closest_hit(b, [[0, 0, np.nan]], [[0, 0, 1]]), "origins must be finite"),
    (lambda b: closest_hit(b, [[0, 0, 0]], [[0, 0, 1]], t_min=np.nan), "t_min must not be NaN"),
    (lambda b: crossing_sum(b, [[0, 0, 0]], [[0, 0, 1]], [1.5] * 12), "weights must be integers"),
    (lambda b: build_bvh(np.zeros((3, 3)), [[0, 1, 5]]), "triangles index vertices"),
    (lambda b: build_bvh(np.zeros((3, 3)), np.zeros((0, 3), int)), "m >= 1"),
    (lambda b: ray_offset([[0, 0, 0]], 0.0), "scale must be"),
])
def test_errors_name_the_argument(call, message):
    cube = pv.Cube().triangulate()
    bvh = build_bvh(cube.points, cube.regular_faces)
    with pytest.raises(ValueError, match=message):
        call(bvh)


def test_type_errors():
    with pytest.raises(TypeError, match="bvh must be a BVH"):
        closest_hit("bvh", [[0, 0, 0]], [[0, 0, 1]])
    with pytest.raises(TypeError, match="triangles must hold integer"):
        build_bvh(np.zeros((3, 3)), [[0.0, 1.0, 2.0]])
    with pytest.raises(TypeError, match="light must be"):
        shadow_rays([[0, 0, 0]], [[0, 0, 1]], "sun", 1.0)
