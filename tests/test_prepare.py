"""Mesh preparation: triangulation, welding, degenerate faces, normals, creases."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.geometry.normals import face_geometry, normalize, vertex_normals
from shadekit.geometry.prepare import prepare_mesh

from conftest import MESH_NAMES, mesh_path


def tetra_fan():
    """Three faces around vertex 0: two in z = 0 and one in the x = 0 plane (hand-computable)."""
    points = np.array([[0, 0, 0], [2, 0, 0], [0, 1, 0], [-1, 0, 0], [0, 0, -1]], dtype=float)
    triangles = np.array([[0, 1, 2], [0, 2, 3], [0, 1, 4]])
    return points, triangles


def test_face_normals_follow_winding():
    points, triangles = tetra_fan()
    normals, areas, degenerate = face_geometry(points, triangles)
    np.testing.assert_allclose(normals, [[0, 0, 1], [0, 0, 1], [0, 1, 0]])
    np.testing.assert_allclose(areas, [1.0, 0.5, 1.0])
    assert not degenerate.any()


@pytest.mark.parametrize("rule, expected", [
    ("mean", np.array([0, 1, 2]) / np.sqrt(5)),          # (2 z + 1 y) / |.|
    ("area", np.array([0, 1, 1.5]) / np.sqrt(3.25)),     # 1 z + 0.5 z + 1 y
    ("angle", np.array([0, np.pi / 2, np.pi]) / np.hypot(np.pi / 2, np.pi)),  # 90 + 90 deg in z, 90 deg in y
])
def test_vertex_normal_rules_by_hand(rule, expected):
    points, triangles = tetra_fan()
    normals, areas, degenerate = face_geometry(points, triangles)
    result, zero = vertex_normals(points, triangles, normals, areas, ~degenerate, rule)
    np.testing.assert_allclose(result[0], expected, atol=1e-12)
    assert not zero.any()


def test_normalize_has_an_explicit_zero_branch():
    with np.errstate(all="raise"):
        unit, zero = normalize(np.array([[0.0, 0, 0], [1e-320, 0, 0], [0, 3, 4]]))
    assert np.all(np.isfinite(unit))
    assert zero.tolist() == [True, False, False] or zero.tolist() == [True, True, False]


def test_degenerate_faces_are_dropped_and_reported():
    mesh = pv.Sphere(theta_resolution=8, phi_resolution=6).triangulate()
    points = np.vstack([mesh.points, [[5, 5, 5], [5, 5, 5], [6, 6, 6]]])  # duplicate + collinear
    n = mesh.n_points
    faces = np.vstack([mesh.regular_faces, [[n, n + 1, n + 2], [0, 0, 1], [n, n + 1, n + 2]]])
    degenerate = pv.PolyData(points, faces=np.hstack([np.full((len(faces), 1), 3), faces]).ravel())
    prepared = prepare_mesh(degenerate)
    assert prepared.report.degenerate_faces_dropped == 3
    assert len(prepared.triangles) == mesh.n_cells
    assert np.all(np.isfinite(prepared.vertex_normals))
    assert prepared.report.unreferenced_points == 3


def test_polygons_are_triangulated_and_source_cells_kept():
    prepared = prepare_mesh(pv.Plane(i_resolution=2, j_resolution=3))
    assert prepared.report.polygons_triangulated == 6
    assert len(prepared.triangles) == 12
    assert sorted(set(prepared.source_cell.tolist())) == list(range(6))


def test_welding_texture_seams():
    # Two squares sharing an edge but with duplicated points on it, as texture seams do.
    points = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [1, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0]], float)
    mesh = pv.PolyData(points, faces=[4, 0, 1, 2, 3, 4, 4, 5, 6, 7])
    plain, welded = prepare_mesh(mesh), prepare_mesh(mesh, weld=True)
    assert plain.report.points_welded == 0 and welded.report.points_welded == 2
    assert len(welded.points) == 6


def test_feature_angle_keeps_cube_corners_sharp():
    cube = pv.Cube().triangulate().clean()
    cube.point_data.clear()
    prepared = prepare_mesh(cube, feature_angle=30)
    assert prepared.report.crease_vertices_added == 16  # 8 corners x 3 faces -> 24 points
    # every vertex normal is one of the six face normals
    np.testing.assert_allclose(np.abs(prepared.vertex_normals).max(axis=1), 1.0, atol=1e-12)
    smooth = prepare_mesh(cube, normals="angle")  # each face subtends 90 deg at a corner
    np.testing.assert_allclose(np.abs(smooth.vertex_normals), 1 / np.sqrt(3), atol=1e-12)


def test_given_normals_are_used():
    sphere = pv.Sphere()
    flipped = sphere.copy()
    flipped.point_data["Normals"] = -sphere.point_data["Normals"]
    prepared = prepare_mesh(flipped)
    assert prepared.report.normals_source == "given"
    np.testing.assert_allclose(prepared.vertex_normals, -sphere.point_data["Normals"], atol=1e-6)


def test_large_coordinate_offset_keeps_normals():
    sphere = pv.Sphere(theta_resolution=16, phi_resolution=12).triangulate()
    sphere.point_data.clear()
    near = prepare_mesh(sphere)
    far_mesh = sphere.copy()
    far_mesh.points = sphere.points.astype(np.float64) + 1e6
    far = prepare_mesh(far_mesh)
    np.testing.assert_allclose(far.face_normals, near.face_normals, atol=1e-6)


@pytest.mark.parametrize("name", MESH_NAMES)
def test_real_meshes_prepare_with_finite_normals(name):
    mesh = pv.read(mesh_path(name))
    prepared = prepare_mesh(mesh, weld=(name == "spot"), feature_angle=30 if name == "fandisk" else None)
    assert np.all(np.isfinite(prepared.vertex_normals)) and np.all(np.isfinite(prepared.face_normals))
    lengths = np.linalg.norm(prepared.vertex_normals, axis=1)
    referenced = np.zeros(len(prepared.points), bool)
    referenced[prepared.triangles.ravel()] = True
    zero = referenced & (lengths == 0)
    assert zero.sum() == prepared.report.zero_normal_vertices
    np.testing.assert_allclose(lengths[referenced & ~zero], 1.0, atol=1e-9)
    if name == "spot":
        assert prepared.report.points_welded > 10000
    if name == "suzanne":
        assert prepared.report.polygons_triangulated > 0
    if name == "fandisk":
        assert prepared.report.crease_vertices_added > 0


def test_inward_wound_closed_surface_is_turned_outward():
    # VTK's parametric ellipsoid is wound inward, with inward normals
    ellipsoid = pv.ParametricEllipsoid(1.5, 1.0, 0.7, u_res=20, v_res=12)
    given = prepare_mesh(ellipsoid)
    assert given.report.inward_kept and not given.report.orientation_flipped
    expected, zero = normalize(np.asarray(ellipsoid.point_data["Normals"], dtype=float))  # used as given, unit length
    np.testing.assert_allclose(given.vertex_normals, expected, atol=1e-6)
    ellipsoid.point_data.clear()
    prepared = prepare_mesh(ellipsoid)
    assert prepared.report.orientation_flipped and prepared.report.boundary_edges == 0
    outward = np.einsum("ij,ij->i", prepared.face_normals, prepared.face_centroids - prepared.points.mean(axis=0))
    assert np.all(outward > 0)
    referenced = np.linalg.norm(prepared.vertex_normals, axis=1) > 0
    radial = np.einsum("ij,ij->i", prepared.vertex_normals, prepared.points)
    assert np.all(radial[referenced] > 0)


def test_open_surface_keeps_its_winding():
    plane = pv.Plane(direction=(0, 0, -1))
    prepared = prepare_mesh(plane)
    assert not prepared.report.orientation_flipped and prepared.report.boundary_edges > 0
    np.testing.assert_allclose(prepared.face_normals[:, 2], -1)


def test_input_arrays_are_carried_over():
    mesh = pv.Plane(i_resolution=2, j_resolution=1)
    mesh.point_data["temperature"] = np.arange(mesh.n_points, dtype=float)
    mesh.cell_data["region"] = [3, 4]
    out = prepare_mesh(mesh, weld=True).to_polydata()
    assert out.cell_data["region"].tolist() == [3, 3, 4, 4]
    np.testing.assert_array_equal(out.point_data["temperature"], mesh.point_data["temperature"])
