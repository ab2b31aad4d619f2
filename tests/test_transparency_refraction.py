"""The ray-traced refraction reference: Snell's law, total internal reflection, offsets, the cap, hard cases."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from hypothesis import given, settings
from hypothesis import strategies as st

from shadekit.plan import plan
from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
from shadekit.pipeline import render
from shadekit.transparency.refraction import primary_rays, reflect, refract, trace_rays, trace_refraction
from shadekit.transparency.scenes import glass_sphere, glass_vase, layered_planes


def sphere_scene(n=1.5, resolution=256, kt=0.9) -> Scene:
    sphere = pv.Sphere(radius=1.0, theta_resolution=resolution, phi_resolution=resolution)
    return Scene([Surface(sphere, Material(kt=kt, refractive_index=n))], [], Camera((0, 0, 5)), size=(8, 8))


@settings(max_examples=80, deadline=None)
@given(st.floats(0, 89.9), st.floats(0.3, 3.0))
def test_snell_sine_ratio(incidence_degrees, eta):
    i = np.radians(incidence_degrees)
    d = np.array([np.sin(i), 0.0, -np.cos(i)])
    t, tir = refract(d, [0, 0, 1.0], eta)
    assert np.isfinite(t).all() and abs(np.linalg.norm(t) - 1) < 1e-12
    if eta * np.sin(i) > 1 + 1e-12:
        assert tir and np.allclose(t, reflect(d, [0, 0, 1.0]))
    elif eta * np.sin(i) < 1 - 1e-12:
        assert not tir and t[2] < 0
        assert t[0] == pytest.approx(eta * np.sin(i), abs=1e-12)  # sin t = (n1 / n2) sin i


def test_total_internal_reflection_at_the_critical_angle():
    critical = np.arcsin(1 / 1.5)
    for angle, expected in ((critical - 1e-6, False), (critical + 1e-6, True)):
        _, tir = refract([np.sin(angle), 0, -np.cos(angle)], [0, 0, 1], 1.5)
        assert bool(tir) is expected


def test_refract_rejects_bad_eta():
    with pytest.raises(ValueError, match="eta"):
        refract([0, 0, -1], [0, 0, 1], 0.0)


def test_planner_runs_refraction_only_for_bending_transparent_materials():
    assert plan(glass_sphere(size=(16, 16))).runs("refraction")
    assert not plan(layered_planes(2)).runs("refraction")
    assert not plan(Scene([Surface(pv.Sphere(), Material(refractive_index=1.5))], [], Camera((0, 0, 3)))).runs(
        "refraction")  # opaque glass does not refract


def test_sphere_deflection_matches_the_analytic_value():
    """Through a sphere at impact parameter b: deviation 2 (i - r), sin i = b, sin r = b / n."""
    b = np.array([0.0, 0.3, 0.6, 0.9, 0.99])
    rays = trace_rays(sphere_scene(), np.stack([b, 0 * b, 0 * b + 5], 1), np.tile([0, 0, -1.0], (len(b), 1)))
    i = np.arcsin(b)
    expected = 2 * (i - np.arcsin(np.sin(i) / 1.5))
    got = np.arccos(np.clip(-rays.direction[:, 2], -1, 1))
    np.testing.assert_allclose(np.degrees(got), np.degrees(expected), atol=0.01)  # measured: 0.002 degrees
    assert (rays.hits == 2).all() and (rays.total_internal == 0).all()


def test_grazing_rays_at_a_refracting_sphere():
    """Near-tangent rays: finite, unit, never trapped; the deviation tends to 2 (90 - critical) degrees."""
    b = 1 - np.array([1e-3, 1e-4, 1e-6, 1e-9])
    rays = trace_rays(sphere_scene(), np.stack([b, 0 * b, 0 * b + 5], 1), np.tile([0, 0, -1.0], (len(b), 1)))
    assert np.isfinite(rays.direction).all() and np.isfinite(rays.rgb).all()
    assert np.allclose(np.linalg.norm(rays.direction, axis=1), 1)
    assert not rays.capped.any()
    hit = rays.hits > 0
    assert hit[:2].all()  # the last ones pass outside the tessellated silhouette (radius < 1 between vertices)
    i = np.arcsin(b[hit])
    expected = np.degrees(2 * (i - np.arcsin(np.sin(i) / 1.5)))
    got = np.degrees(np.arccos(np.clip(-rays.direction[hit, 2], -1, 1)))
    np.testing.assert_allclose(got, expected, atol=0.2)  # measured: 0.03 and 0.09 degrees
    np.testing.assert_array_equal(rays.direction[~hit], [[0, 0, -1.0]] * int((~hit).sum()))
    # A ray exactly tangent to the silhouette passes or grazes without NaN.
    tangent = trace_rays(sphere_scene(resolution=16), [[1.0, 0, 5]], [[0, 0, -1.0]])
    assert np.isfinite(tangent.rgb).all()


def test_ray_starting_on_the_surface():
    """An origin exactly on a triangle (a vertex) does not hit its own surface at t = 0."""
    scene = sphere_scene(resolution=32)
    prepared = scene.surfaces[0].prepared
    corner = prepared.triangles[100]
    start = prepared.points[corner].mean(axis=0)  # on the triangle's plane, inside the sphere's hull
    inward = -prepared.face_normals[100]
    rays = trace_rays(scene, [start], [inward], refraction=False, max_depth=1)
    assert rays.first_t[0] > 1.5  # the far side of the sphere (chord ~ 2), not ~1e-16
    vertex = prepared.points[corner[0]]
    rays = trace_rays(scene, [vertex], [-vertex / np.linalg.norm(vertex)], refraction=False, max_depth=1)
    assert rays.first_t[0] > 1.5


def test_straight_through_equals_the_rasterized_compositing():
    scene = glass_vase(size=(96, 96), kay=True)
    traced = trace_refraction(scene, refraction=False)
    frame = render(scene)
    difference = np.abs(traced.to_uint8().astype(int) - frame.to_uint8().astype(int)).max(axis=-1)
    assert np.mean(difference <= 1) > 0.999, np.bincount(difference.ravel())  # edge pixels may differ
    assert not traced.capped.any()


def test_refraction_moves_what_is_seen():
    scene = glass_sphere(size=(96, 96))
    bent, straight = trace_refraction(scene), trace_refraction(scene, refraction=False)
    assert bent.coverage.sum() == straight.coverage.sum()
    changed = np.abs(bent.rgb - straight.rgb).max(axis=-1) > 0.05
    assert changed[bent.coverage].mean() > 0.1  # measured: 0.15 (the floor's squares seen elsewhere)
    assert not changed[~bent.coverage].any()  # outside the sphere nothing changes
    assert np.isfinite(bent.rgb).all()


def test_recursion_cap_fallback():
    """A path cut by the cap takes its last hit as opaque; with a cap of 1 the glass is opaque."""
    scene = sphere_scene(resolution=32, kt=0.9)
    scene = Scene(scene.surfaces, [DirectionalLight((0, 0, 1))], scene.camera, size=(32, 32), background=(1, 1, 1))
    one = trace_refraction(scene, max_depth=1)
    assert one.capped[one.coverage].all()
    opaque = Scene([Surface(scene.surfaces[0].mesh, Material(kt=0.0))], scene.lights, scene.camera, size=(32, 32),
                   background=(1, 1, 1))
    np.testing.assert_allclose(one.rgb, trace_refraction(opaque).rgb, atol=1e-12)
    full = trace_refraction(scene, max_depth=8)
    assert not full.capped.any() and full.hits.max() == 2


def test_flat_normals_give_total_internal_reflection_but_stay_finite():
    scene = Scene([Surface(pv.Sphere(theta_resolution=24, phi_resolution=24), Material(kt=0.85, refractive_index=1.5))],
                  [DirectionalLight((0, 0, 1))], Camera((0, 0, 5)), size=(64, 64))
    traced = trace_refraction(scene, model="flat", max_depth=6)
    assert traced.total_internal.sum() > 0 and np.isfinite(traced.rgb).all()


def test_primary_rays_pass_through_pixel_centres():
    from shadekit.raster import project

    scene = glass_sphere(size=(20, 10))
    origins, directions = primary_rays(scene)
    clip = project(scene, origins + 3.0 * directions)
    ndc = clip[:, :2] / clip[:, 3:]
    column = (ndc[:, 0] + 1) / 2 * 20 - 0.5
    row = (1 - ndc[:, 1]) / 2 * 10 - 0.5
    np.testing.assert_allclose(column, np.tile(np.arange(20), 10), atol=1e-9)
    np.testing.assert_allclose(row, np.repeat(np.arange(10), 20), atol=1e-9)


def test_trace_rays_rejects_bad_arguments():
    scene = sphere_scene(resolution=8)
    with pytest.raises(ValueError, match="max_depth"):
        trace_rays(scene, [[0, 0, 5]], [[0, 0, -1]], max_depth=0)
    with pytest.raises(ValueError, match="directions"):
        trace_rays(scene, [[0, 0, 5]], [[0, 0, 0]])
    with pytest.raises(ValueError, match="model"):
        trace_rays(scene, [[0, 0, 5]], [[0, 0, -1]], model="gouraud")
