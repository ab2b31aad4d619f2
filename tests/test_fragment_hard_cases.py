"""render() on the numerical hard cases: finite pixels that agree with a float64 evaluation.

ARCHITECTURE.md lists the cases; tests/test_fragment.py checks several of them for
finite pixels only and tests/test_raster.py checks their coverage. Here each one is
rendered and compared with an independent float64 evaluation at the fragments:

- Phong: the fragment's world position and normal rebuilt in numpy from the
  rasterizer's barycentrics (normals renormalised, negated on back faces), then
  :func:`shadekit.lighting.illuminate` (numpy, float64) with ``V = normalize(eye - P)``;
- Gouraud: ``illuminate`` at the vertices (normals negated for back-facing
  triangles), mixed with the barycentrics;
- flat: ``illuminate`` at the face centroids with the face normal turned toward the eye.

Those barycentrics are themselves checked against an independent float64 ray cast
through each pixel centre (tests/_raycast.py, within the bound the 1/256-pixel vertex
snap allows), so the expected values do not rest on the rasterizer's own numbers.

Tolerance: 1e-12 absolute on every term (linear RGB, values of order 1), and
``rtol=1e-9`` where a light on the surface makes values large; 1e-8 absolute for
the mesh at 1e6 from the origin, where one ulp of a coordinate is 1.2e-10.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from _raycast import fragment_weights
from shadekit.lighting import illuminate
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.pipeline import render

ATOL = 1e-12
TERMS = ("ambient", "diffuse", "specular")


def _unit(vectors):
    return vectors / np.linalg.norm(vectors, axis=-1, keepdims=True)


def _expected(scene: Scene, frame, model: str) -> dict:
    """The three terms at every covered pixel, evaluated in numpy float64 (see the module docstring)."""
    fragments = frame.fragments
    height, width = fragments.coverage.shape
    expected = {term: np.zeros((height, width, 3)) for term in TERMS}
    eye = np.asarray(scene.camera.position, dtype=float)
    for index, surface in enumerate(scene.surfaces):
        mask = fragments.surface_id == index
        if not mask.any():
            continue
        prepared = surface.prepared
        corners = prepared.triangles[fragments.face_id[mask]]  # (p, 3)
        weights = fragments.barycentric[mask]
        front = fragments.front_facing[mask]
        sign = np.where(front, 1.0, -1.0)[:, None]
        args = (scene.lights, surface.material, scene.ambient)
        if model == "phong":
            points = np.einsum("pk,pkc->pc", weights, prepared.points[corners])
            normals = sign * _unit(np.einsum("pk,pkc->pc", weights, prepared.vertex_normals[corners]))
            lit = illuminate(points, normals, _unit(eye - points), *args)
            values = {term: getattr(lit, term) for term in TERMS}
        elif model == "gouraud":
            vertices = prepared.points
            V = _unit(eye - vertices)
            sides = [illuminate(vertices, s * prepared.vertex_normals, V, *args) for s in (1.0, -1.0)]
            values = {}
            for term in TERMS:
                mixed = [np.einsum("pk,pkc->pc", weights, getattr(side, term)[corners]) for side in sides]
                values[term] = np.where(front[:, None], mixed[0], mixed[1])
        else:
            centroids = prepared.face_centroids
            V = _unit(eye - centroids)
            facing = np.sum(prepared.face_normals * V, axis=-1)
            normals = np.where((facing < 0)[:, None], -prepared.face_normals, prepared.face_normals)
            lit = illuminate(centroids, normals, V, *args)
            values = {term: getattr(lit, term)[fragments.face_id[mask]] for term in TERMS}
        for term in TERMS:
            expected[term][mask] = values[term]
    return expected


def _assert_agrees(scene, frame, model, *, atol=ATOL, rtol=0.0):
    fragments = frame.fragments
    weights, tolerance, _, _ = fragment_weights(scene, fragments)
    error = np.abs(fragments.barycentric[fragments.coverage] - weights).max(axis=-1)
    assert (error <= tolerance).all(), f"barycentrics off the pixel rays' hits by up to {error.max():.2e}"
    assert np.isfinite(frame.rgb).all()
    for name in TERMS:
        assert np.isfinite(getattr(frame, name)).all()
    expected = _expected(scene, frame, model)
    covered = frame.coverage
    for term in TERMS:
        np.testing.assert_allclose(getattr(frame, term)[covered], expected[term][covered], atol=atol, rtol=rtol,
                                   err_msg=f"{model} {term}")
    np.testing.assert_array_equal(frame.rgb[~covered], np.broadcast_to(scene.background, frame.rgb[~covered].shape))


def _sphere(dtype, **kwargs):
    sphere = pv.Sphere(theta_resolution=24, phi_resolution=16, **kwargs)
    sphere.points = np.asarray(sphere.points, dtype=dtype)
    sphere.point_data["Normals"] = np.asarray(sphere.point_data["Normals"], dtype=dtype)
    return sphere


# ---------------------------------------------------------------------------------------------
# Shininess 0, 1 and 10 000, float32 and float64 inputs
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("shininess", [0.0, 1.0, 10000.0])
@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_shininess_extremes_agree_with_float64(shininess, dtype, model):
    material = Material(color=(0.8, 0.5, 0.3), ka=0.1, kd=0.5, ks=0.4, shininess=shininess)
    # The light near the eye: the mirror direction meets V on the sphere's front, so
    # even n = 10 000 (a highlight under 4 degrees wide) lights some fragments.
    scene = Scene([Surface(_sphere(dtype), material)],
                  [PointLight((0.3, 0.2, 4.0), attenuation=(1, 0.1, 0), clamp=False)],
                  Camera((0, 0, 4), clipping_range=(1, 10)), size=(96, 72))
    frame = render(scene, model)
    _assert_agrees(scene, frame, model)
    if model == "phong" and shininess == 10000:
        specular = frame.specular[frame.coverage].max(axis=-1)
        assert 0 < np.count_nonzero(specular) < 40  # a pinpoint highlight, not underflowed to nothing


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_float32_points_render_as_their_float64_values(model):
    """float32 meshes are upcast exactly: the picture equals that of the same points in float64."""
    material = Material(ka=0.1, kd=0.6, ks=0.3, shininess=50)
    light = PointLight((1, 1.5, 3), attenuation=(1, 0.05, 0.01), clamp=False)
    camera = Camera((0.5, 0.3, 3.5), clipping_range=(1, 10))
    frames = [render(Scene([Surface(_sphere(dtype), material)], [light], camera, size=(64, 48)), model)
              for dtype in (np.float32, np.float64)]
    np.testing.assert_array_equal(frames[0].coverage, frames[1].coverage)
    np.testing.assert_allclose(frames[0].rgb, frames[1].rgb, atol=1e-15, rtol=0)


# ---------------------------------------------------------------------------------------------
# A point light exactly on the surface
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("clamp", [True, False])
@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_point_light_at_a_vertex_of_a_curved_surface(model, clamp):
    """d = 0 at that vertex (L is 0/0, guarded: no light there); near it fat = 1/d^2 is huge but finite."""
    sphere = _sphere(np.float64)
    vertex = int(np.argmax(sphere.points @ np.array([0.3, 0.4, 0.866])))  # a vertex facing the eye
    light = PointLight(tuple(sphere.points[vertex]), attenuation=(0, 0, 1), clamp=clamp)
    scene = Scene([Surface(sphere, Material(ka=0.1, kd=0.6, ks=0.3, shininess=10))], [light],
                  Camera((0.6, 0.8, 3.0), clipping_range=(1, 10)), size=(96, 72))
    frame = render(scene, model)
    _assert_agrees(scene, frame, model, rtol=1e-9)
    if model == "gouraud":  # the vertex at the light gets ambient only, exactly
        lit = illuminate(sphere.points[vertex:vertex + 1], scene.surfaces[0].prepared.vertex_normals[vertex:vertex + 1],
                         [[0, 0, 1]], [light], scene.surfaces[0].material, scene.ambient)
        assert lit.diffuse.max() == 0 and lit.specular.max() == 0


def test_point_light_on_a_pixel_centre_of_a_plane():
    """A light in the plane lights nothing of it (N·L = 0 exactly), even at the fragment on the light."""
    plane = pv.Plane(i_size=16, j_size=12, i_resolution=4, j_resolution=3)
    light = PointLight((0.5, 0.5, 0.0), attenuation=(0, 0, 1), clamp=False)  # a pixel centre below
    scene = Scene([Surface(plane, Material(ka=0.1, kd=0.6, ks=0.3))], [light],
                  Camera((0, 0, 10), parallel_scale=8, clipping_range=(1, 20)), size=(32, 32))
    for model in ("flat", "gouraud", "phong"):
        frame = render(scene, model)
        _assert_agrees(scene, frame, model)
        assert frame.diffuse.max() == 0 and frame.specular.max() == 0


# ---------------------------------------------------------------------------------------------
# A mesh far from the origin
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_mesh_offset_1e6_from_the_origin(model):
    offset = np.array([1e6, -2e6, 1e6])
    material = Material(ka=0.1, kd=0.6, ks=0.4, shininess=40)
    frames, scenes = [], []
    for shift in (np.zeros(3), offset):
        sphere = _sphere(np.float64)
        sphere.points = sphere.points + shift
        scene = Scene([Surface(sphere, material)],
                      [PointLight(tuple(shift + (1, 1.5, 3)), attenuation=(1, 0.05, 0.01), clamp=False)],
                      Camera(tuple(shift + (0.5, 0.3, 3.5)), focal_point=tuple(shift), clipping_range=(1, 10)),
                      size=(96, 72))
        frames.append(render(scene, model))
        scenes.append(scene)
    _assert_agrees(scenes[1], frames[1], model, atol=1e-8)
    same = frames[0].coverage & frames[1].coverage & (frames[0].face_id == frames[1].face_id)
    assert same.sum() > 0.99 * frames[0].coverage.sum()
    np.testing.assert_allclose(frames[1].rgb[same], frames[0].rgb[same], atol=1e-6)


# ---------------------------------------------------------------------------------------------
# The camera inside the mesh, a triangle through the near plane, a vertex behind the eye
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_camera_inside_the_mesh_lights_the_back_faces(model):
    sphere = _sphere(np.float64, radius=3.0)
    scene = Scene([Surface(sphere, Material(ka=0.1, kd=0.6, ks=0.3, shininess=20))],
                  [PointLight((0.5, 0.5, 0.5), attenuation=(1, 0.1, 0), clamp=False)],
                  Camera((0, 0, 0.5), focal_point=(0, 0, -1), clipping_range=(0.1, 10)), size=(64, 48))
    frame = render(scene, model)
    assert frame.coverage.all() and not frame.fragments.front_facing.any()
    _assert_agrees(scene, frame, model)
    assert frame.diffuse.min(axis=-1).min() > 0  # lit from inside, with the flipped normals


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_triangle_through_the_near_plane_and_vertex_behind_the_camera(model):
    floor = pv.Plane(direction=(0, 1, 0), i_size=40, j_size=40, i_resolution=1, j_resolution=1)
    camera = Camera((0, 1, 5), focal_point=(0, 0.5, 0), clipping_range=(0.5, 50))
    scene = Scene([Surface(floor, Material(ka=0.1, kd=0.6, ks=0.4, shininess=30))],
                  [PointLight((0.5, 2, -5), attenuation=(1, 0.05, 0.01), clamp=False)], camera, size=(64, 48))
    eye_depth = (np.asarray(floor.points) - camera.position) @ np.asarray(camera.direction)
    assert (eye_depth < 0).sum() == 2  # two vertices behind the eye
    frame = render(scene, model)
    assert frame.fragments.screen.n_clipped > 0 and frame.coverage[-1].all()
    _assert_agrees(scene, frame, model)
    if model == "phong":
        assert frame.specular.max() > 0.05  # the highlight in front of the eye is there


# ---------------------------------------------------------------------------------------------
# Edge-on, zero-area and sub-pixel triangles beside a normal surface
# ---------------------------------------------------------------------------------------------

CAMERA = Camera((0, 0, 5), clipping_range=(1, 10))
SIZE = (65, 49)  # W odd: the eye's plane x = 0 projects onto the column of pixel centres x = W / 2


def _on_pixel_centre(col: int, row: int, z: float) -> np.ndarray:
    """The world point at height z seen through the centre of pixel (row, col) (perspective CAMERA)."""
    width, height = SIZE
    matrix = CAMERA.projection_matrix(width / height, CAMERA.clipping_range) @ CAMERA.view_matrix()
    ndc = np.array([2 * (col + 0.5) / width - 1, 1 - 2 * (row + 0.5) / height, -1.0, 1.0])
    near = np.linalg.solve(matrix, ndc)
    near = near[:3] / near[3]
    eye = np.asarray(CAMERA.position)
    return eye + (near - eye) * (z - eye[2]) / (near[2] - eye[2])


def _awkward_mesh():
    """A square (two triangles), a zero-area triangle, a triangle edge-on to the eye, two sub-pixel ones.

    One sub-pixel triangle (0.1 pixel across) surrounds a pixel centre, the other holds none.
    """
    centre = _on_pixel_centre(40, 20, 0.4)
    tiny = 0.002  # world units: about 0.1 pixel at this depth
    points = np.array([
        [-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0],  # square at z = 0
        [-0.5, 0.2, 0.5], [0.0, 0.2, 0.5], [0.5, 0.2, 0.5],  # collinear: zero area
        [0.0, -0.8, 0.2], [0.0, 0.8, 0.2], [0.0, 0.0, 1.5],  # in the plane x = 0, which holds the eye
        centre + (-tiny, -tiny, 0), centre + (tiny, -tiny, 0), centre + (0, tiny, 0),  # sub-pixel, on a centre
        [0.3, -0.3, 0.4], [0.301, -0.3, 0.4], [0.3, -0.299, 0.4],  # sub-pixel, between centres
    ])
    faces = [3, 0, 1, 2, 3, 0, 2, 3, 3, 4, 5, 6, 3, 7, 8, 9, 3, 10, 11, 12, 3, 13, 14, 15]
    return pv.PolyData(points, faces=faces)


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_edge_on_zero_area_and_sub_pixel_triangles(model):
    surface = Surface(_awkward_mesh(), Material(ka=0.1, kd=0.6, ks=0.3, shininess=20))
    scene = Scene([surface], [DirectionalLight((0.2, 0.3, 1.0))], CAMERA, size=SIZE)
    assert surface.prepared.report.degenerate_faces_dropped == 1  # the zero-area one, counted
    assert len(surface.prepared.triangles) == 5
    frame = render(scene, model)
    edge_on, on_centre, between = 2, 3, 4  # triangle rows after the zero-area face was dropped
    faces = frame.face_id
    assert not (faces == edge_on).any()  # zero area on screen, though on a column of centres: no fragment
    assert np.flatnonzero(faces.ravel() == on_centre).tolist() == [20 * SIZE[0] + 40]
    assert not (faces == between).any()
    assert (faces[frame.coverage] <= 1).sum() > 1000
    assert np.isfinite(surface.prepared.vertex_normals).all()
    _assert_agrees(scene, frame, model)
