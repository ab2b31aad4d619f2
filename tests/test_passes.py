"""The plan's passes and how effects combine: each combination against brute-force float64 rays.

The brute force (tests/_raycast.py) casts every ray against every triangle with
Möller and Trumbore's test in numpy float64 and shares no code with shadekit's BVH,
its watertight test or its shadow volumes.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import pyvista as pv

from _raycast import pixel_rays, refract_direction, scene_triangles, segment_hits
from shadekit import plan, render
from shadekit.pipeline import light_visibility
from shadekit.raster import rasterize_layers
from shadekit.scene import DirectionalLight, Material, PointLight, Surface
from shadekit.shading.fragment import fragment_positions, list_positions
from shadekit.shadows.scenes import caster_over_plane
from shadekit.transparency.scenes import STRIP_COLORS, glass_over_strips

pv.OFF_SCREEN = True

GLASS = Material(color=(0.6, 0.8, 1.0), ka=0.1, kd=0.5, ks=0.3, shininess=20, kt=0.5)
KAY_GLASS = Material(color=(0.6, 0.8, 1.0), ka=0.1, kd=0.5, ks=0.3, shininess=20, kt_min=0.2, kt_max=0.9,
                     kay_exponent=2.0)


def glass_caster(material=GLASS, *, light=None, size=(72, 54), shadows="zpass", receiver=None):
    """A transparent sphere over an opaque plane (or ``receiver``), one light."""
    scene = caster_over_plane(light="directional", size=size)
    sphere, plane = scene.surfaces
    caster = Surface(sphere.mesh, material, name="glass")
    floor = plane if receiver is None else Surface(plane.mesh, receiver, name="plane")
    lights = [light] if light is not None else list(scene.lights)
    return dataclasses.replace(scene, surfaces=(caster, floor), lights=lights, shadows=shadows)


def brute_share(scene, points, *, model="phong"):
    """Per light and point: 0 if an opaque triangle is crossed, else the product of kt at the crossings.

    Rays start on the viewer's side of the point (1e-7 back along the view ray), like shadekit's.
    """
    all_points, triangles, owner, face = scene_triangles(scene)
    eye = np.asarray(scene.camera.position, float)
    view = points - eye
    view /= np.linalg.norm(view, axis=1, keepdims=True)
    start = points - 1e-7 * view
    share = np.ones((len(scene.lights), len(points)))
    for row, light in enumerate(scene.lights):
        if isinstance(light, PointLight):
            directions = np.asarray(light.position) - start
            t_max = np.full(len(points), 1.0 - 1e-9)
        else:
            directions = np.broadcast_to(np.asarray(light.to_light, float), start.shape).copy()
            t_max = np.full(len(points), np.inf)
        for ray, hits in enumerate(segment_hits(start, directions, t_max, all_points, triangles)):
            for _, k, w in hits:
                material = scene.surfaces[owner[k]].material
                if not material.transparent:
                    share[row, ray] = 0.0
                    break
                if material.kay:
                    prepared = scene.surfaces[owner[k]].prepared
                    if model == "flat":
                        normal = prepared.face_normals[face[k]]
                    else:
                        normal = w @ prepared.vertex_normals[prepared.triangles[face[k]]]
                        normal = normal / np.linalg.norm(normal)
                    to_light = directions[ray] / np.linalg.norm(directions[ray])
                    cosine = min(abs(float(normal @ to_light)), 1.0)
                    kt = material.kt_min + (material.kt_max - material.kt_min) * (
                        1 - (1 - cosine) ** material.kay_exponent)
                else:
                    kt = material.kt
                share[row, ray] *= kt
    return share


def listed_positions(scene):
    layers = rasterize_layers(scene)
    return layers, list_positions(scene, layers.fragment_surface_id, layers.fragment_face_id,
                                  layers.fragment_barycentric)


# ------------------------------------------------------------------------------------------ the plan


def test_the_plan_lists_the_passes_in_order_and_render_runs_exactly_those(monkeypatch):
    import shadekit.pipeline as pipeline

    opaque = caster_over_plane(size=(40, 30))
    assert plan(opaque).step_names == ("rasterize", "shade")
    assert plan(dataclasses.replace(opaque, shadows="zpass")).step_names == ("rasterize", "visibility", "shade")
    glass = glass_caster()
    assert plan(glass).step_names == ("rasterize_layers", "visibility", "shade", "composite")
    strips = glass_over_strips(size=(40, 30), shadows="raycast")
    assert plan(strips).step_names == ("rasterize_layers", "visibility", "shade", "composite", "refraction")
    # render runs only what the plan lists: no visibility pass without it, no refraction without it.
    called = []
    monkeypatch.setattr(pipeline, "light_visibility", lambda *a, **k: called.append("visibility"))
    monkeypatch.setattr(pipeline, "refraction_pass", lambda *a, **k: called.append("refraction"))
    render(opaque)
    render(glass_over_strips(size=(40, 30), refractive_index=1.0))
    assert called == []


def test_print_and_as_dict_show_every_pass_and_each_surfaces_model_and_why():
    scene = glass_over_strips(size=(48, 36), shadows="zpass")
    text = str(plan(scene, tolerance=1.0))
    assert text.startswith("passes:\n  1. rasterize_layers")
    for name in ("visibility", "shade", "composite", "refraction"):
        assert f". {name}" in text
    assert "surface 'glass': model " in text and "budget: expected RMS error" in text
    data = json.loads(json.dumps(plan(scene, tolerance=1.0).as_dict()))
    assert [step["name"] for step in data["steps"]] == list(plan(scene).step_names)
    assert set(data["models"]) == {s.name for s in plan(scene).surfaces}
    assert data["models"]["glass"]["estimates"]["errors"]["flat"] > 0
    assert data["tolerance"] == 1.0


def test_plan_and_render_reject_bad_budgets():
    scene = caster_over_plane(size=(32, 24))
    for bad in (float("nan"), float("inf"), 0.0, -1.0):
        with pytest.raises(ValueError, match="tolerance"):
            plan(scene, tolerance=bad)
    with pytest.raises(TypeError, match="tolerance"):
        plan(scene, tolerance="1")
    with pytest.raises(ValueError, match="tolerance"):
        render(scene, "phong", tolerance=1.0)
    with pytest.raises(ValueError, match="model"):
        plan(scene, model="toon")


# ------------------------------------------------------------------------------------------ shadows + glass


@pytest.mark.parametrize("method", ["zpass", "raycast"])
def test_light_through_a_transparent_caster_is_multiplied_by_kt_at_each_crossing(method):
    scene = glass_caster(shadows=method)
    layers, positions = listed_positions(scene)
    share, count = light_visibility(scene, positions, method=method)
    expected = brute_share(scene, positions)
    # Every fragment of every layer: the plane under the glass and the glass's own far side.
    agree = np.isclose(share, expected, rtol=0, atol=1e-12)
    assert agree.mean() >= 0.999, f"{(~agree).sum()} of {agree.size} fragments disagree"
    under = (layers.fragment_surface_id == 1) & (count[0] == 2)
    assert under.sum() > 20 and np.allclose(share[0, under], 0.25)  # the closed caster: kt^2
    assert set(np.unique(count[0])) <= {0, 1, 2}


def test_kays_caster_uses_kt_from_the_angle_to_the_light():
    scene = glass_caster(KAY_GLASS, light=DirectionalLight((0.3, -0.2, 1.0)))
    layers, positions = listed_positions(scene)
    share, _ = light_visibility(scene, positions, method="zpass")
    expected = brute_share(scene, positions)
    agree = np.isclose(share, expected, rtol=0, atol=1e-5)  # the rays start 1e-7 apart: kt moves ~1e-7
    assert agree.mean() >= 0.999
    shaded = share[0][(share[0] > 0) & (share[0] < 1)]
    assert len(np.unique(shaded.round(6))) > 20  # kt varies with |N.L| across the sphere
    flat_share, _ = light_visibility(scene, positions, method="zpass", model="flat")
    assert np.isclose(flat_share, brute_share(scene, positions, model="flat"), atol=1e-5).mean() >= 0.999


def test_transparent_receivers_show_the_shadow_of_an_opaque_caster():
    floor_glass = Material(color=(0.7, 0.7, 0.6), ka=0.15, kd=0.6, kt=0.4)
    scene = caster_over_plane(light="directional", size=(72, 54))
    sphere, plane = scene.surfaces
    scene = dataclasses.replace(scene, surfaces=(sphere, Surface(plane.mesh, floor_glass, name="glass floor")),
                                shadows="zfail")
    frame = render(scene, "phong")
    unshadowed = render(dataclasses.replace(scene, shadows=False), "phong")
    front_is_floor = frame.surface_id == 1
    layers, positions = listed_positions(scene)
    front = layers.offsets[:-1][layers.count.ravel() > 0]
    expected = np.ones(frame.surface_id.shape)
    expected[layers.count > 0] = brute_share(scene, positions[front])[0]
    blocked = front_is_floor & (expected == 0)
    assert blocked.sum() > 30
    assert np.mean(frame.light_visibility[0][front_is_floor] == expected[front_is_floor]) >= 0.995
    # In its shadow the glass floor keeps its ambient term only (its diffuse is gone).
    np.testing.assert_allclose(frame.diffuse[blocked & (frame.layer_count == 1)], 0.0, atol=1e-12)
    assert np.all(frame.rgb[blocked].sum(axis=1) < unshadowed.rgb[blocked].sum(axis=1))


def test_shadows_through_glass_reach_the_picture():
    scene = glass_caster(shadows="zpass")
    frame = render(scene, "gouraud")
    plain = render(dataclasses.replace(scene, shadows=False), "gouraud")
    floor_seen = (frame.surface_id == 1) & (frame.layer_count == 1)
    share = frame.light_visibility[0]
    dimmed = floor_seen & (share == 0.25)
    assert dimmed.sum() > 20
    # Gouraud: each light's interpolated direct terms scaled by the share reaching the fragment.
    np.testing.assert_allclose(frame.diffuse[dimmed], 0.25 * plain.diffuse[dimmed], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(frame.ambient, plain.ambient, atol=1e-12)
    assert frame.shadow_mask[dimmed].all()


# ------------------------------------------------------------------------------------------ scanline + shadows


@pytest.mark.parametrize("method", ["zpass", "raycast"])
def test_scanline_gouraud_with_shadows_matches_the_barycentric_walk_and_the_rays(method):
    scene = dataclasses.replace(caster_over_plane(light="point", size=(80, 60)), shadows=method)
    walked = render(scene, "gouraud", scanline=True)
    direct = render(scene, "gouraud", perspective_correct=False)
    covered = walked.coverage
    np.testing.assert_allclose(walked.rgb[covered], direct.rgb[covered], atol=1e-9)
    np.testing.assert_array_equal(walked.shadow_mask, direct.shadow_mask)
    positions = fragment_positions(scene, walked.fragments)[covered]
    expected = brute_share(scene, positions)[0] == 0
    agree = walked.shadow_mask[covered] == expected
    assert agree.mean() >= 0.995 and expected.sum() > 50, int((~agree).sum())
    shadowed = walked.shadow_mask & covered
    np.testing.assert_allclose(walked.diffuse[shadowed], 0.0, atol=1e-12)


def test_scanline_with_two_lights_drops_only_the_blocked_light():
    scene = caster_over_plane(light="point", size=(64, 48))
    second = DirectionalLight((-0.5, 0.4, 1.0), color=(0.3, 0.5, 1.0))
    scene = dataclasses.replace(scene, lights=(*scene.lights, second), shadows="zpass")
    walked = render(scene, "gouraud", scanline=True)
    direct = render(scene, "gouraud", perspective_correct=False)
    np.testing.assert_allclose(walked.rgb[walked.coverage], direct.rgb[walked.coverage], atol=1e-9)
    only_first = (walked.light_visibility[0] == 0) & (walked.light_visibility[1] == 1) & walked.coverage
    assert only_first.sum() > 10 and np.all(walked.diffuse[only_first].sum(axis=1) > 0)


# ------------------------------------------------------------------------------------------ refraction


def _strip_of(x):
    return np.floor(x + 3.0).astype(int)  # strips k = 0..5 cover x in [-3 + k, -2 + k)


def _brute_refracted_strip(scene, origin, direction, sphere_points, sphere_triangles, sphere_normals):
    """Follow one ray through the sphere by Snell's law (brute force); the strip it lands on, or None."""
    n_glass = scene.surfaces[0].material.refractive_index
    position, d = origin, direction
    for _ in range(8):
        hits = segment_hits(position[None], d[None], np.inf, sphere_points, sphere_triangles, t_min=1e-7)[0]
        if not hits:
            break
        t, k, w = hits[0]
        position = position + t * d
        normal = w @ sphere_normals[sphere_triangles[k]]
        normal /= np.linalg.norm(normal)
        entering = float(normal @ d) < 0
        facing = normal if entering else -normal
        bent = refract_direction(d, facing, 1.0 / n_glass if entering else n_glass)
        d = d - 2 * float(d @ facing) * facing if bent is None else bent / np.linalg.norm(bent)
    if d[2] >= 0:
        return None, None
    landing = position - position[2] / d[2] * d  # the floor z = 0
    if abs(landing[1]) > 2.0 or not -3.0 <= landing[0] < 3.0:
        return None, None
    return _strip_of(landing[0]), landing


def test_refraction_reaches_the_picture_and_agrees_with_snell():
    scene = glass_over_strips(size=(96, 72), kt=1.0)  # a sphere that shows only what lies behind it
    frame = render(scene, "phong")
    prepared = scene.surfaces[0].prepared
    origins, directions = pixel_rays(scene)
    strip_rgb = np.array([0.35 * np.array(c) + 0.65 * np.array(c) for c in STRIP_COLORS])
    sphere_pixels = np.argwhere(frame.surface_id == 0)
    checked = agree = straight_differs = 0
    for row, col in sphere_pixels[::3]:
        strip, landing = _brute_refracted_strip(scene, origins[row, col], directions[row, col], prepared.points,
                                                prepared.triangles, prepared.vertex_normals)
        if strip is None or abs(landing[0] - np.round(landing[0])) < 0.03:  # off the floor, or on a seam
            continue
        checked += 1
        agree += np.abs(frame.rgb[row, col] - strip_rgb[strip]).max() * 255 <= 1.0
        # Straight through, the same pixel would show the strip on the incident ray.
        d = directions[row, col]
        behind = origins[row, col] - origins[row, col][2] / d[2] * d
        straight_differs += _strip_of(behind[0]) != strip
    assert checked > 150
    assert agree / checked >= 0.99, (agree, checked)
    assert straight_differs / checked > 0.5
    assert frame.traced is not None and frame.traced[frame.surface_id == 0].all()
    assert not frame.traced[frame.surface_id > 0].any()  # nothing traced where no glass is seen


def test_only_pixels_that_see_a_refracting_surface_are_traced(monkeypatch):
    import shadekit.transparency.refraction as refraction

    traced_rays = []
    original = refraction.trace_rays
    monkeypatch.setattr(refraction, "trace_rays", lambda scene, o, d, **k: traced_rays.append(len(o)) or
                        original(scene, o, d, **k))
    scene = glass_over_strips(size=(64, 48))
    frame = render(scene, "phong")
    assert traced_rays == [int(frame.traced.sum())]
    assert frame.traced.sum() == np.sum(np.any(frame.layers.to_layers(
        frame.layers.fragment_surface_id == 0, False), axis=0))


def test_refraction_with_shadows_and_total_internal_reflection_stays_finite():
    scene = glass_over_strips(size=(64, 48), refractive_index=2.4, shadows="raycast")
    frame = render(scene, "flat")
    assert np.isfinite(frame.rgb).all() and frame.traced.any()
    assert frame.light_visibility[0][frame.surface_id > 0].min() < 1.0  # the glass's shadow on the strips


def test_compare_json_carries_the_pass_list_and_the_models():
    from shadekit.compare import compare

    scene = caster_over_plane(size=(64, 48))
    data = json.loads(json.dumps(compare(scene).as_dict()))
    assert [step["name"] for step in data["plan"]["steps"]] == ["rasterize", "shade"]
    assert data["plan"]["models"]["caster"]["model"] == "phong"


from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402


@settings(max_examples=12, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(shadows=st.sampled_from([False, "zpass", "zfail", "raycast", "stencil-zpass"]),
       kt=st.sampled_from([0.0, 0.3, 1.0]), kay=st.booleans(), index=st.sampled_from([1.0, 1.33, 2.4]),
       model=st.sampled_from(["flat", "gouraud", "phong", "auto"]), light=st.sampled_from(["directional", "point"]))
def test_every_combination_of_effects_renders_finite_pixels(shadows, kt, kay, index, model, light):
    scene = caster_over_plane(light=light, size=(40, 30))
    sphere, plane = scene.surfaces
    look = dict(color=(0.6, 0.8, 1.0), ka=0.1, kd=0.5, ks=0.3, shininess=20)
    if kay and kt > 0:
        material = Material(**look, kt_min=0.1, kt_max=kt, refractive_index=index)
    else:
        material = Material(**look, kt=kt, refractive_index=index)
    scene = dataclasses.replace(scene, surfaces=(Surface(sphere.mesh, material, name="s"), plane), shadows=shadows)
    frame = render(scene, model)
    current = plan(scene, model=model)
    assert np.isfinite(frame.rgb).all() and frame.rgb.min() >= 0
    assert frame.surface_models == current.models
    assert (frame.traced is not None) == current.runs("refraction")
    assert (frame.light_visibility is not None) == current.runs("visibility")
    if frame.light_visibility is not None:
        assert frame.light_visibility.min() >= 0 and frame.light_visibility.max() <= 1


def test_a_ray_with_exactly_max_crossings_crossings_is_not_blocked():
    from shadekit.transparency.transmission import light_transmission

    scene = glass_caster(light=DirectionalLight((0, 0, 1)))
    under = [[0.0, 0.0, 0.0]]
    assert light_transmission(scene, under, max_crossings=2).factor.tolist() == [[0.25]]
    assert light_transmission(scene, under, max_crossings=1).factor.tolist() == [[0.0]]


def test_the_traced_view_through_glass_shows_the_shadows_too():
    lit = render(glass_over_strips(size=(96, 72)), "phong")
    shadowed = render(glass_over_strips(size=(96, 72), shadows="raycast"), "phong")
    traced = shadowed.traced
    darker = shadowed.rgb[traced].sum(axis=1) < lit.rgb[traced].sum(axis=1) - 1e-9
    assert darker.sum() > 10  # the glass's own shadow on the strips, seen through the glass
    assert np.all(shadowed.rgb[traced] <= lit.rgb[traced] + 1e-12)
