"""Property tests (issue 13): random small meshes and scenes either give finite fields and
pixels or are refused with a ValueError or TypeError at the boundary; nothing else escapes.

Seeded (``derandomize=True``: the same examples every run), small frames (at most 32 x 24)
and modest example counts, so the whole file stays well under a minute.
"""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from shadekit.geometry.prepare import prepare_mesh
from shadekit.scene import Camera, DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.scenes import mesh_scene
from shadekit.shading import shade
from shadekit.shading.fragment import MODELS
from shadekit.pipeline import render

SETTINGS = settings(derandomize=True, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
REFUSED = (ValueError, TypeError)

ordinary = st.floats(-2.0, 2.0, allow_nan=False, allow_infinity=False)
extreme = st.sampled_from([np.nan, np.inf, -np.inf, 1e30, -1e30, 1e-30, -1e-30, 0.0, 1e154, 1e-300, 1e50])
finite_extreme = st.sampled_from([1e30, -1e30, 1e-30, 0.0, 1e-300, 1e15, 1e60])


@st.composite
def meshes(draw, extremes=extreme, bad_indices=True):
    """A PolyData of 4-7 points and 1-7 triangles or quads, with hazards drawn in: NaN/inf/huge/tiny
    coordinates, a scale of 1e30 or 1e-30, every point equal, coincident points, degenerate and
    repeated faces, out-of-range or negative indices."""
    n = draw(st.integers(4, 7))
    points = np.array([[draw(ordinary) for _ in range(3)] for _ in range(n)], dtype=float)
    hazard = draw(st.sampled_from(["none", "none", "extreme", "scale", "all_equal", "coincident"]))
    if hazard == "extreme":
        for _ in range(draw(st.integers(1, 3))):
            points[draw(st.integers(0, n - 1)), draw(st.integers(0, 2))] = draw(extremes)
    elif hazard == "scale":
        points *= draw(st.sampled_from([1e30, 1e-30, 1e8, 1e-8]))
    elif hazard == "all_equal":
        points[:] = points[0]
    elif hazard == "coincident":
        points[1] = points[0]
    faces = [3, 0, 1, 2, 3, 0, 2, 3, 3, 0, 3, 1, 3, 1, 3, 2]  # a tetrahedron: closed when nothing else is added
    for _ in range(draw(st.integers(0, 3))):
        size = draw(st.sampled_from([3, 3, 4]))
        faces += [size] + [draw(st.integers(0, n - 1)) for _ in range(size)]  # may repeat a corner: degenerate
    if bad_indices and draw(st.integers(0, 5)) == 0:
        faces[draw(st.sampled_from([1, 2, 3, 6]))] = draw(st.sampled_from([-2, -1, n, n + 3]))
    return pv.PolyData(points, faces=np.array(faces))


def _at_boundary(error: BaseException) -> None:
    """A refusal must be raised by shadekit's own checks, not by numpy or VTK deep inside."""
    frames = []
    tb = error.__traceback__
    while tb is not None:
        frames.append(tb.tb_frame.f_code.co_filename)
        tb = tb.tb_next
    assert "/shadekit/" in frames[-1].replace("\\", "/"), f"{type(error).__name__} from {frames[-1]}: {error}"


def _finite_arrays(data):
    for name in data.keys():
        values = np.asarray(data[name])
        if values.dtype.kind == "f":
            assert np.isfinite(values).all(), name


@settings(SETTINGS, max_examples=150)
@given(mesh=meshes())
def test_preparation_is_finite_or_refused(mesh):
    try:
        prepared = prepare_mesh(mesh, normals="area")
    except REFUSED as error:
        _at_boundary(error)
        event(f"refused: {str(error)[:40]}")
        return
    event("prepared")
    for array in (prepared.points, prepared.face_normals, prepared.face_areas, prepared.vertex_normals):
        assert np.isfinite(array).all()
    assert prepared.triangles.min() >= 0 and prepared.triangles.max() < len(prepared.points)
    assert (prepared.face_areas > 0).all()


@st.composite
def scenes(draw):
    mesh = draw(meshes(extremes=finite_extreme, bad_indices=False))
    kt = draw(st.sampled_from([0.0, 0.0, 0.5]))
    material = Material(color=(0.8, 0.6, 0.4), ka=0.1, kd=0.7, ks=draw(st.sampled_from([0.0, 0.4])),
                        shininess=draw(st.sampled_from([0.0, 1.0, 30.0])),
                        specular=draw(st.sampled_from(["phong", "blinn"])), kt=kt)
    surface = Surface(mesh, material, normals=draw(st.sampled_from(["mean", "area", "angle"])),
                      weld=draw(st.booleans()))
    points = surface.prepared.points
    size = (draw(st.integers(1, 32)), draw(st.integers(1, 24)))
    vertex = tuple(points[draw(st.integers(0, len(points) - 1))])
    centre = tuple(points.mean(axis=0))
    light_kind = draw(st.sampled_from(["directional", "point", "on_vertex", "none"]))
    lights = {"directional": [DirectionalLight((0.3, 0.5, 1.0))],
              "point": [PointLight((2.0, 3.0, 4.0), attenuation=(1.0, 0.1, 0.01))],
              "on_vertex": [PointLight(vertex, attenuation=(0.0, 1.0, 0.0), clamp=draw(st.booleans()))],
              "none": []}[light_kind]
    shadows = draw(st.sampled_from([False, False, True, "zfail", "raycast"]))
    camera_kind = draw(st.sampled_from(["fitted", "fitted", "fixed", "fixed", "eye_at_focus", "up_along_view", "parallel"]))
    if camera_kind == "fitted":
        scene = mesh_scene(mesh, size=size, weld=surface.weld)
        return Scene([surface], lights or list(scene.lights), scene.camera, size=size, shadows=shadows)
    camera = {"fixed": lambda: Camera((0.5, 0.4, 5.0), focal_point=centre),
              "eye_at_focus": lambda: Camera(centre, focal_point=centre),
              "up_along_view": lambda: Camera((0.0, 0.0, 5.0), view_up=(0.0, 0.0, 1.0)),
              "parallel": lambda: Camera((0.0, 0.0, 5.0), parallel_scale=2.0)}[camera_kind]()
    return Scene([surface], lights, camera, size=size, shadows=shadows)


def _scene_or_none(data):
    try:
        return data.draw(scenes())
    except REFUSED as error:  # refused while building the scene: the boundary did its job
        _at_boundary(error)
        event(f"scene refused: {str(error)[:40]}")
        return None


@settings(SETTINGS, max_examples=300)
@given(data=st.data(), model=st.sampled_from(MODELS))
def test_rendering_is_finite_or_refused(data, model):
    scene = _scene_or_none(data)
    if scene is None:
        return
    try:
        frame = render(scene, model)  # numpy's overflow and 0/0 warnings are errors in this suite
    except REFUSED as error:
        _at_boundary(error)
        event(f"render refused: {str(error)[:40]}")
        return
    event(f"rendered, shadows={scene.shadows}, kt={scene.surfaces[0].material.kt}")
    width, height = scene.size
    for array in (frame.rgb, frame.ambient, frame.diffuse, frame.specular):
        assert array.shape == (height, width, 3)
        assert np.isfinite(array).all()
    assert frame.to_uint8().shape == (height, width, 3)


@settings(SETTINGS, max_examples=100)
@given(data=st.data(), model=st.sampled_from(["flat", "gouraud"]))
def test_surface_fields_are_finite_or_refused(data, model):
    scene = _scene_or_none(data)
    if scene is None:
        return
    try:
        shaded = shade(scene, model)
    except REFUSED as error:
        _at_boundary(error)
        event(f"shade refused: {str(error)[:40]}")
        return
    event("shaded")
    blocks = [shaded] if isinstance(shaded, pv.PolyData) else [shaded[k] for k in shaded.keys()]
    for block in blocks:
        _finite_arrays(block.point_data)
        _finite_arrays(block.cell_data)


@pytest.mark.parametrize("camera", [dict(position=(0, 0, 0)), dict(position=(0, 0, 3), view_up=(0, 0, 2))])
def test_degenerate_cameras_are_refused_with_a_value_error(camera):
    with pytest.raises(ValueError, match=r"position must differ from focal_point|view_up"):
        Camera(**camera)
