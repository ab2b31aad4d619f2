"""The engine (issue 9): each model lights only what it shows, relighting reuses fragments,
the thread pool and the allocator tuning change no pixel, preparation's integer keys."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
import pyvista as pv

import shadekit
from shadekit import PointLight, Scene, rasterize, render, shade_fragments
from shadekit._memory import keep_freed_memory
from shadekit.geometry.prepare import boundary_edge_count, position_groups
from shadekit.raster.geometry import scene_geometry
from shadekit.scenes import default_scene
from shadekit.shading import kernels


@pytest.fixture(scope="module")
def scene():
    return default_scene((120, 90))


def _moved(scene):
    return Scene(scene.surfaces, [PointLight((1.5, -1.0, 2.0), attenuation=(1, 0.1, 0), clamp=False)], scene.camera,
                 ambient=scene.ambient, size=scene.size, background=scene.background)


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_relighting_existing_fragments_equals_rendering_again(scene, model):
    moved = _moved(scene)
    fragments = rasterize(scene)
    relit = shade_fragments(moved, fragments, model)
    fresh = render(moved, model)
    np.testing.assert_array_equal(relit.rgb, fresh.rgb)
    assert np.abs(relit.rgb - shade_fragments(scene, fragments, model).rgb).max() > 0.05  # the light did move


def test_relighting_refuses_fragments_of_other_surfaces(scene):
    other = default_scene((120, 90))  # new Surface objects, same counts: accepted (the same geometry)
    shade_fragments(other, rasterize(scene), "phong")
    sphere = Scene([shadekit.Surface(pv.Sphere())], scene.lights, scene.camera, size=scene.size)
    with pytest.raises(ValueError, match="other surfaces"):
        shade_fragments(sphere, rasterize(scene), "phong")
    with pytest.raises(ValueError, match="size"):
        shade_fragments(default_scene((60, 45)), rasterize(scene), "phong")


def _lit_samples(monkeypatch, scene, model):
    """Render, and return the need arrays light_samples was given (what the model lit)."""
    seen = {}
    original = kernels.light_samples

    def spy(start, stop, need_front, need_back, *args):
        seen["front"], seen["back"] = np.asarray(need_front), np.asarray(need_back)
        return original(start, stop, need_front, need_back, *args)

    monkeypatch.setattr(kernels, "light_samples", spy)
    monkeypatch.setenv("SHADEKIT_THREADS", "1")  # one call sees the whole range
    frame = render(scene, model)
    return frame, seen


def test_flat_lights_exactly_the_faces_that_own_a_pixel(monkeypatch, scene):
    frame, seen = _lit_samples(monkeypatch, scene, "flat")
    geometry = scene_geometry(scene.surfaces)
    covered = frame.coverage
    visible = np.unique(geometry.face_offsets[frame.surface_id[covered]] + frame.face_id[covered])
    assert np.array_equal(np.flatnonzero(seen["front"]), visible)
    assert len(visible) < geometry.n_faces  # the far side of the sphere is not lit


def test_gouraud_lights_the_vertices_of_visible_faces_back_copies_only_where_backs_show(monkeypatch):
    plane = pv.Plane(i_size=4, j_size=4, i_resolution=4, j_resolution=4)
    sphere = pv.Sphere(center=(0, 0, 1), radius=0.6)
    scene = Scene([shadekit.Surface(sphere), shadekit.Surface(plane)], [PointLight((0.5, 0.3, 3.0))],
                  shadekit.Camera((0.3, -5.0, 3.0), focal_point=(0, 0, 0.5)), size=(80, 60))
    frame, seen = _lit_samples(monkeypatch, scene, "gouraud")
    geometry = scene_geometry(scene.surfaces)
    covered = frame.coverage
    faces = geometry.face_offsets[frame.surface_id[covered]] + frame.face_id[covered]
    front = frame.fragments.front_facing[covered]
    assert np.array_equal(np.flatnonzero(seen["front"]), np.unique(geometry.triangles[faces[front]]))
    assert np.array_equal(np.flatnonzero(seen["back"]), np.unique(geometry.triangles[faces[~front]]))
    assert seen["front"].sum() < geometry.n_points


def test_flat_render_resolves_barycentrics_only_when_read(scene):
    frame = render(scene, "flat")
    assert frame.fragments.resolved_barycentric is None
    np.testing.assert_array_equal(frame.fragments.barycentric, rasterize(scene).barycentric)


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_one_thread_or_many_give_the_same_pixels(monkeypatch, model):
    scene = default_scene((160, 120))
    monkeypatch.setenv("SHADEKIT_THREADS", "1")
    single = render(scene, model)
    monkeypatch.setenv("SHADEKIT_THREADS", "3")
    many = render(scene, model)
    np.testing.assert_array_equal(single.rgb, many.rgb)
    np.testing.assert_array_equal(single.fragments.face_id, many.fragments.face_id)


def test_bad_thread_count_is_refused(monkeypatch, scene):
    monkeypatch.setenv("SHADEKIT_THREADS", "two")
    with pytest.raises(ValueError, match="SHADEKIT_THREADS"):
        render(scene, "phong")


def test_allocator_tuning_can_be_turned_off(monkeypatch):
    monkeypatch.setenv("SHADEKIT_MALLOC_TUNING", "0")
    assert keep_freed_memory() is False


def test_position_groups_by_hand():
    group, first = position_groups(np.array([[0.5, 1, 2], [0, 0, 0], [0.5, 1, 2], [-0.0, 0, 0], [3, 3, 3]]))
    assert group.tolist() == [0, 1, 0, 1, 2] and first.tolist() == [0, 1, 4]


def _boundary_by_brute_force(points, triangles) -> int:
    """Edges met once, positions compared as exact tuples: a dictionary, nothing shared with the code."""
    key = [tuple(p + 0.0) for p in points]
    edges = Counter()
    for a, b, c in triangles:
        for u, v in ((a, b), (b, c), (c, a)):
            edges[frozenset((key[u], key[v]))] += 1
    return sum(1 for count in edges.values() if count == 1)


@pytest.mark.parametrize("mesh", [pv.examples.load_airplane(), pv.examples.load_ant(),
                                  pv.Plane(i_resolution=3, j_resolution=2), pv.Cylinder(resolution=12)],
                         ids=["airplane", "ant", "plane", "cylinder"])
def test_boundary_edges_equal_a_brute_force_count(mesh):
    triangulated = mesh.triangulate()
    points = np.asarray(triangulated.points, float)
    triangles = triangulated.regular_faces
    assert boundary_edge_count(points, triangles) == _boundary_by_brute_force(points, triangles)


def test_boundary_edges_of_a_seam_split_by_index_are_found_closed_by_position():
    """Two copies of a seam's points: open by index (the fast path does not apply), closed by position."""
    sphere = pv.Sphere(theta_resolution=8, phi_resolution=6)
    points, triangles = np.asarray(sphere.points, float), sphere.regular_faces.copy()
    copies = np.arange(len(points), 2 * len(points))
    split = triangles.copy()
    split[::2] = copies[triangles[::2]]  # every other face uses the duplicated points
    doubled = np.vstack([points, points])
    assert boundary_edge_count(doubled, split) == 0
    assert _boundary_by_brute_force(doubled, split) == 0


@pytest.mark.filterwarnings("ignore:This process .* is multi-threaded:DeprecationWarning")  # Python >= 3.12
def test_a_forked_child_renders_with_its_own_threads():
    """The thread pool is per process: a child forked after a render must not wait on its parent's threads."""
    import multiprocessing

    scene = default_scene((160, 120))
    expected = render(scene, "phong").rgb  # the parent's pool exists now
    context = multiprocessing.get_context("fork")
    with context.Pool(1) as pool:
        result = pool.apply_async(_render_default_phong)
        np.testing.assert_array_equal(result.get(timeout=120), expected)


def _render_default_phong():
    return render(default_scene((160, 120)), "phong").rgb
