"""Adjacency, silhouettes with multiplicities, closed oriented shadow volumes."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from hypothesis import given, settings
from hypothesis import strategies as st

from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.shadows.rays import build_bvh, crossing_sum
from shadekit.shadows.scenes import caster_over_plane
from shadekit.shadows.volumes import (FAR_CAP, NEAR_CAP, SIDE, ShadowVolumeWarning, face_adjacency, light_facing,
                                      shadow_volume, shadow_volumes, silhouette_edges)

from conftest import NON_MANIFOLD_MESHES, OPEN_MESHES, Y_UP, mesh_path


def net_edge_flow(volume):
    """Per undirected edge, the weighted sum of its directed uses: 0 everywhere for a closed oriented volume.

    Vertices are identified by position, as the watertight test sees them.
    """
    _, first, inverse = np.unique(volume.points, axis=0, return_index=True, return_inverse=True)
    t = first[inverse.ravel()][volume.triangles]
    start = t.ravel()
    end = np.roll(t, -1, axis=1).ravel()
    weight = np.repeat(volume.weight, 3)
    low, high = np.minimum(start, end), np.maximum(start, end)
    sign = np.where(start < end, 1, -1)
    key = low * (len(volume.points) + 1) + high
    unique, inverse = np.unique(key, return_inverse=True)
    flow = np.zeros(len(unique), np.int64)
    np.add.at(flow, inverse, sign * weight)
    return flow


def test_adjacency_counts_boundary_manifold_and_non_manifold_edges():
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.0]])
    fan = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])  # three faces on edge 0-1
    summary = face_adjacency(points, fan).summary()
    assert summary["non_manifold"] == 1 and summary["boundary"] == 6
    cube = pv.Cube().triangulate()  # split corners: identified by position
    assert face_adjacency(cube.points, cube.regular_faces).summary() == {
        "edges": 18, "boundary": 0, "manifold": 18, "non_manifold": 0, "inconsistent_winding": 0}


def test_silhouette_of_a_sphere_is_a_closed_loop_of_multiplicity_two():
    sphere = pv.Sphere(theta_resolution=20, phi_resolution=14)
    for light in (DirectionalLight((0.3, -0.2, 1.0)), PointLight((2.0, 1.0, 3.0))):
        edges, multiplicity = silhouette_edges(sphere.points, sphere.regular_faces, light)
        assert (multiplicity == 2).all()
        # Oriented loop: every vertex is entered as often as it is left.
        assert (np.bincount(edges[:, 0], minlength=sphere.n_points)
                == np.bincount(edges[:, 1], minlength=sphere.n_points)).all()


def test_open_plane_casts_from_its_boundary_with_multiplicity_one_lit_or_not():
    plane = pv.Plane(i_resolution=3, j_resolution=3).triangulate()
    for to_light in ((0, 0.2, 1.0), (0, 0.2, -1.0)):
        edges, multiplicity = silhouette_edges(plane.points, plane.regular_faces, DirectionalLight(to_light))
        assert len(edges) == 12 and (multiplicity == 1).all()


def test_light_facing_is_zero_for_edge_on_faces():
    facing = light_facing(np.eye(3), [[0, 1, 2]], PointLight((0.5, 0.5, 0.0)))  # the light in its plane
    assert facing.tolist() == [0]


@pytest.mark.parametrize("light", ["directional", "point"])
def test_volume_is_closed_and_oriented(light):
    scene = caster_over_plane(light=light, size=(32, 24))
    volume = shadow_volume(scene, scene.lights[0])
    assert (net_edge_flow(volume) == 0).all()
    assert set(np.unique(volume.kind).tolist()) == {NEAR_CAP, SIDE, FAR_CAP}
    assert volume.reliable and (volume.weight > 0).all()


def test_open_and_non_manifold_casters_give_closed_volumes():
    for name in dict.fromkeys(OPEN_MESHES + NON_MANIFOLD_MESHES):
        scene = caster_over_plane(pv.read(mesh_path(name)), light="point", y_up=Y_UP[name], size=(32, 24))
        volume = shadow_volume(scene, scene.lights[0])
        assert (net_edge_flow(volume) == 0).all()


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), point=st.booleans())
def test_winding_number_of_the_volume_counts_crossings_to_the_light(seed, point):
    """Inside the region the volume's winding number is the number of surfaces between a point and the light."""
    rng = np.random.default_rng(seed)
    sphere = pv.Sphere(radius=1.0, theta_resolution=10, phi_resolution=8)
    sphere.points = np.asarray(sphere.points) * rng.uniform(0.5, 1.3, size=(sphere.n_points, 1)) + [0, 0, 2.0]
    light = PointLight((rng.uniform(-1, 1), rng.uniform(-1, 1), 5.0)) if point else \
        DirectionalLight((rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 1.0))
    scene = Scene([Surface(sphere, Material())], [light], Camera((0, -8.0, 3.0)))
    # The volume is exact inside its region: make the region hold the probes.
    volume = shadow_volume(scene, light, region=[[-2, -2, -1], [2, 2, 3.5]])
    probes = rng.uniform([-2, -2, -1], [2, 2, 3.5], size=(200, 3))
    directions = rng.normal(size=(200, 3))
    winding = -crossing_sum(volume.bvh, probes, directions, volume.weight)
    scene_bvh = build_bvh(sphere.points, sphere.regular_faces)
    if point:
        to_light = np.asarray(light.position) - probes
        t_max = 1.0
    else:
        to_light = np.tile(light.to_light, (200, 1))
        t_max = np.inf
    from shadekit.shadows.rays import count_hits

    assert (winding == count_hits(scene_bvh, probes, to_light, t_max=t_max)).all()


def test_shadow_volumes_multiblock_for_the_figure():
    scene = caster_over_plane(light="point", size=(32, 24))
    blocks = shadow_volumes(scene)
    mesh = blocks["light 0"]
    assert set(mesh.cell_data.keys()) >= {"multiplicity", "kind", "surface", "Normals", "front_facing"}
    assert (mesh["kind"] == SIDE).all() and mesh.n_cells > 0
    capped = shadow_volumes(scene, caps=True, far_distance=10.0)["light 0"]
    assert set(np.unique(capped["kind"]).tolist()) == {NEAR_CAP, SIDE, FAR_CAP}
    distance = np.linalg.norm(capped.points - np.asarray(scene.lights[0].position), axis=1)
    assert distance.max() == pytest.approx(10.0)


def test_forced_short_far_distance_is_flagged_and_too_short_raises():
    scene = caster_over_plane(light="point", size=(32, 24))
    with pytest.warns(ShadowVolumeWarning, match="truncated"):
        volume = shadow_volume(scene, scene.lights[0], far_distance=9.0)
    assert not volume.reliable
    with pytest.raises(ValueError, match="far_distance must exceed"):
        shadow_volume(scene, scene.lights[0], far_distance=8.0)


def test_light_almost_on_a_large_face_is_flagged():
    plane = pv.Plane(i_size=4, j_size=4, i_resolution=1, j_resolution=1)
    sphere = pv.Sphere(radius=0.3, center=(0, 0, 1.0))
    scene = Scene([Surface(sphere, Material()), Surface(plane, Material())], [PointLight((0.1, 0.1, 1e-9))],
                  Camera((0, -5.0, 3.0)))
    with pytest.warns(ShadowVolumeWarning, match="almost on them"):
        volume = shadow_volume(scene, scene.lights[0])
    assert not volume.reliable


def test_errors():
    scene = caster_over_plane(size=(32, 24))
    with pytest.raises(TypeError, match="light must be"):
        shadow_volume(scene, "sun")
    with pytest.raises(TypeError, match="scene must be"):
        shadow_volumes("scene")
