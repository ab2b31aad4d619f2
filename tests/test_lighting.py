"""The local model: hand-computed values, an independent scalar reference, hard cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from shadekit.lighting import (
    SPECULAR_CUTOFF, attenuation, blinn_specular, illuminate, lambert, light_vectors, phong_specular, view_vectors,
)
from shadekit.scene import DirectionalLight, Material, PointLight

S = math.sqrt(0.5)
UP = np.array([0.0, 0.0, 1.0])


# ---------------------------------------------------------------- hand-computed values

def test_lambert_at_0_45_90_and_behind():
    L = [[0, 0, 1], [0, S, S], [0, 1, 0], [0, 0, -1], [0, S, -S]]
    assert lambert(UP, L) == pytest.approx([1.0, S, 0.0, 0.0, 0.0], abs=1e-15)


def test_phong_highlight_on_the_mirror_direction_and_off_it():
    L = np.array([0, S, S])
    assert phong_specular(UP, L, [0, -S, S], 10) == pytest.approx(1.0)
    # V along N: R·V = cos 45 deg, so (R·V)^2 = 1/2
    assert phong_specular(UP, L, UP, 2) == pytest.approx(0.5)
    # V on the light's side: R·V = cos 90 deg
    assert phong_specular(UP, L, L, 3) == pytest.approx(0.0, abs=1e-15)


def test_blinn_halfway_value():
    L, V = np.array([0, S, S]), UP
    H = (L + V) / np.linalg.norm(L + V)  # 22.5 degrees from N
    assert UP @ H == pytest.approx(math.cos(math.radians(22.5)))
    assert blinn_specular(UP, L, V, 8) == pytest.approx(math.cos(math.radians(22.5)) ** 8)


def test_lum_gate_blocks_highlight_where_light_is_behind():
    # R·V would be positive (R = -L reflected), but N·L < 0: no highlight, even for n = 0.
    L = np.array([0, S, -S])
    for n in (0.0, 1.0, 50.0):
        assert phong_specular(UP, L, [0, -S, -S], n) == 0.0
        assert blinn_specular(UP, L, [0, -S, -S], n) == 0.0


def test_zero_shininess_gives_constant_highlight_where_lit():
    assert phong_specular(UP, [0, S, S], [0, 1, 0], 0.0) == 1.0


def test_attenuation_clamp_and_inverse_square():
    d = np.array([0.0, 0.5, 1.0, 2.0, 4.0])
    assert attenuation(d, (0, 0, 1)) == pytest.approx([1, 1, 1, 0.25, 1 / 16])
    assert attenuation(d[1:], (0, 0, 1), clamp=False) == pytest.approx([4, 1, 0.25, 1 / 16])
    assert attenuation(d, (1, 0.5, 0.25), clamp=False) == pytest.approx(1 / (1 + 0.5 * d + 0.25 * d * d))


@given(st.floats(0, 1e3), st.floats(0, 1e3), st.tuples(st.floats(0, 10), st.floats(0, 10), st.floats(0, 10))
       .filter(lambda c: sum(c) > 1e-3), st.booleans())
def test_attenuation_never_increases_with_distance(d1, d2, coefficients, clamp):
    near, far = sorted((d1, d2))
    a, b = attenuation([near, far], coefficients, clamp=clamp)
    assert b <= a
    if clamp:
        assert a <= 1.0


def test_two_lights_are_the_sum_of_each_alone():
    material = Material(color=(0.9, 0.5, 0.2), ka=0.1, kd=0.7, ks=0.4, shininess=15)
    points = np.random.default_rng(1).normal(size=(50, 3))
    normals = points / np.linalg.norm(points, axis=1, keepdims=True)
    V = np.array([0.0, 0.0, 1.0])
    a = DirectionalLight((1, 1, 2), color=(1, 0.5, 0.2))
    b = PointLight((0, 3, 2), attenuation=(0.2, 0.1, 0.05), color=(0.2, 0.4, 1.0), intensity=2)
    both = illuminate(points, normals, V, [a, b], material, (0, 0, 0))
    only_a = illuminate(points, normals, V, [a], material, (0, 0, 0))
    only_b = illuminate(points, normals, V, [b], material, (0, 0, 0))
    np.testing.assert_allclose(both.rgb, only_a.rgb + only_b.rgb, rtol=0, atol=1e-15)


def test_per_channel_colours():
    material = Material(color=(1.0, 0.5, 0.25), ka=(0.1, 0.2, 0.3), kd=0.8, ks=(1, 0, 0.5),
                        specular_color=(0.5, 1, 1), shininess=1)
    light = DirectionalLight((0, 0, 1), color=(1.0, 0.5, 1.0), intensity=2)
    out = illuminate([[0, 0, 0]], [UP], UP, [light], material, (0.5, 1.0, 2.0))
    np.testing.assert_allclose(out.ambient[0], [0.5 * 0.1 * 1, 1.0 * 0.2 * 0.5, 2.0 * 0.3 * 0.25])
    Il = np.array([2.0, 1.0, 2.0])
    np.testing.assert_allclose(out.diffuse[0], Il * 0.8 * np.array([1.0, 0.5, 0.25]))
    np.testing.assert_allclose(out.specular[0], Il * np.array([1 * 0.5, 0, 0.5 * 1]))


# ---------------------------------------------------------------- independent reference

def reference_intensity(p, n, eye, lights, material, ambient):
    """The course's formula, one point, scalar Python arithmetic, written independently."""
    def sub(a, b): return [a[i] - b[i] for i in range(3)]
    def dot(a, b): return sum(a[i] * b[i] for i in range(3))
    def unit(a):
        length = math.sqrt(dot(a, a))
        return [x / length for x in a]
    V = unit(sub(eye, p))
    out = [ambient[c] * material.ka[c] * material.color[c] for c in range(3)]
    for light in lights:
        if isinstance(light, PointLight):
            to = sub(light.position, p)
            d = math.sqrt(dot(to, to))
            L = [x / d for x in to]
            c1, c2, c3 = light.attenuation
            fat = 1 / (c1 + c2 * d + c3 * d * d)
            if light.clamp:
                fat = min(fat, 1.0)
        else:
            L, fat = list(light.to_light), 1.0
        n_dot_l = dot(n, L)
        lum = 1.0 if n_dot_l > 0 else 0.0
        if material.specular == "phong":
            R = [2 * n[i] * n_dot_l - L[i] for i in range(3)]
            cosine = max(dot(R, V), 0.0)
        else:
            H = unit([L[i] + V[i] for i in range(3)])
            cosine = max(dot(n, H), 0.0)
        highlight = lum * cosine ** material.shininess
        for c in range(3):
            Il = light.color[c] * light.intensity
            kd = material.kd[c] * material.color[c]
            ks = material.ks[c] * material.specular_color[c]
            out[c] += fat * Il * (kd * max(n_dot_l, 0.0) + ks * highlight)
    return out


@pytest.mark.parametrize("specular", ["phong", "blinn"])
def test_illuminate_equals_the_formula_to_1e9(specular):
    rng = np.random.default_rng(7)
    points = rng.uniform(-1, 1, size=(300, 3))
    normals = rng.normal(size=(300, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    eye = np.array([0.3, -4.0, 2.5])
    material = Material(color=(0.9, 0.6, 0.3), ka=(0.1, 0.15, 0.2), kd=(0.6, 0.7, 0.8), ks=(0.5, 0.4, 0.3),
                        shininess=12.5, specular_color=(1.0, 0.9, 0.8), specular=specular)
    lights = [
        PointLight((0.5, 0.5, 0.5), attenuation=(0.5, 0.3, 0.2), clamp=True),  # clamp active near it
        PointLight((-2, 1, 3), color=(0.3, 0.6, 1.0), intensity=1.5, attenuation=(0, 0, 1), clamp=False),
        DirectionalLight((1, -1, 2), color=(1.0, 0.8, 0.6), intensity=0.7),
    ]
    V = (eye - points) / np.linalg.norm(eye - points, axis=1, keepdims=True)
    ours = illuminate(points, normals, V, lights, material, (0.8, 0.9, 1.0)).rgb
    expected = np.array([reference_intensity(p, n, eye, lights, material, (0.8, 0.9, 1.0))
                         for p, n in zip(points.tolist(), normals.tolist())])
    np.testing.assert_allclose(ours, expected, rtol=0, atol=1e-9)
    # the clamp really was active for some points
    d = np.linalg.norm(points - lights[0].position, axis=1)
    assert np.any(0.5 + 0.3 * d + 0.2 * d * d < 1)


# ---------------------------------------------------------------- hard cases

def test_point_exactly_at_the_light_is_finite_and_unlit():
    light = PointLight((0, 0, 0), attenuation=(0, 0, 1), clamp=False)
    L, fat = light_vectors([[0, 0, 0], [0, 0, 1]], light)
    assert np.all(np.isfinite(L)) and np.all(np.isfinite(fat))
    out = illuminate([[0, 0, 0]], [UP], UP, [light], Material(ks=1), (1, 1, 1))
    assert np.all(np.isfinite(out.rgb))
    np.testing.assert_allclose(out.diffuse, 0)


def test_halfway_undefined_when_L_plus_V_is_zero():
    assert blinn_specular(UP, [1, 0, 0], [-1, 0, 0], 10) == 0.0


def test_huge_exponent_underflows_to_exact_zero_without_nan():
    angles = np.radians(np.linspace(0, 89, 500))
    V = np.stack([np.zeros_like(angles), np.sin(angles), np.cos(angles)], axis=-1)
    value = phong_specular(UP, UP, V, 1e4)
    assert np.all(np.isfinite(value)) and value[0] == 1.0
    tiny = np.cos(angles) ** 1e4
    np.testing.assert_allclose(value, np.where(tiny < SPECULAR_CUTOFF, 0, tiny), rtol=1e-12, atol=0)


def test_float32_normals_slightly_longer_than_one():
    N = np.array([0, 0, 1 + 4e-7], dtype=np.float32)
    value = phong_specular(N, UP, UP, 0.5)
    assert np.isfinite(value) and value == pytest.approx(1.0)


def test_zero_normal_gets_ambient_only():
    out = illuminate([[0, 0, 0]], [[0, 0, 0]], UP, [DirectionalLight((0, 0, 1))], Material(ks=1), (1, 1, 1))
    np.testing.assert_allclose(out.diffuse, 0)
    np.testing.assert_allclose(out.specular, 0)


unit_vectors = hnp.arrays(np.float64, (3,), elements=st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 1e-3) \
    .map(lambda v: v / np.linalg.norm(v))


@settings(max_examples=200, deadline=None)
@given(unit_vectors, unit_vectors, unit_vectors, st.floats(0, 2000))
def test_terms_are_finite_bounded_and_gated(N, L, V, shininess):
    for highlight in (phong_specular(N, L, V, shininess), blinn_specular(N, L, V, shininess)):
        assert np.isfinite(highlight) and 0.0 <= highlight <= 1.0
        if N @ L <= 0:
            assert highlight == 0.0
    assert 0.0 <= lambert(N, L) <= 1.0


def test_view_vectors_point_toward_the_viewer_for_both_projections():
    """V is the unit vector from the point toward the eye: ``normalize(eye - P)``, or, for a
    parallel camera (viewer at infinity), minus the direction of projection."""
    from shadekit.scene import Camera

    perspective = view_vectors([[0.0, 0.0, 0.0], [3.0, 0.0, 2.0]], Camera((0, 0, 2)))
    np.testing.assert_allclose(perspective, [[0, 0, 1], [-1, 0, 0]], atol=1e-15)
    for position, toward in (((0, 0, 2), (0, 0, 1)), ((0, -4, 0), (0, -1, 0)), ((3, 0, 0), (1, 0, 0))):
        camera = Camera(position, view_up=(0, 0, 1) if position[2] == 0 else (0, 1, 0), parallel_scale=1)
        np.testing.assert_allclose(view_vectors([[5.0, 5.0, 0.0]], camera) + 0.0, toward, atol=1e-15)


def test_parallel_camera_sees_the_mirror_highlight():
    """A plane facing +z, light and viewer along +z at infinity: R = V, so (R.V)^n = 1 and the
    highlight is ks * Il everywhere; with V reversed it would be 0."""
    import pyvista as pv

    from shadekit.scene import Camera, Scene, Surface
    from shadekit.shading import shade

    scene = Scene([Surface(pv.Plane(), Material(ka=0, kd=0, ks=0.5, shininess=10))], [DirectionalLight((0, 0, 1))],
                  Camera((0, 0, 3), parallel_scale=1), ambient=(0, 0, 0))
    specular = shade(scene, "gouraud").point_data["specular"]
    np.testing.assert_allclose(specular, 0.5, rtol=0, atol=1e-12)
