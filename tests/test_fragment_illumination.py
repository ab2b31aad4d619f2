"""The compiled per-sample model computes exactly what shadekit.lighting.illuminate computes."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings, strategies as st

from shadekit.lighting import illuminate
from shadekit.shading.kernels import illuminate_samples, pack_lights, pack_material
from shadekit.scene import DirectionalLight, Material, PointLight

TERMS = ("ambient", "diffuse", "specular", "attenuation")


def _compiled(points, normals, view, from_eye, lights, material, ambient, terms):
    return illuminate_samples(points, normals, view, from_eye, *pack_lights(lights),
                              *pack_material(material, ambient, terms))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), shininess=st.sampled_from([0.0, 1.0, 7.5, 128.0, 1e4]),
       specular=st.sampled_from(["phong", "blinn"]), clamp=st.booleans(), from_eye=st.booleans(),
       terms=st.sets(st.sampled_from(TERMS)))
def test_compiled_model_equals_illuminate(seed, shininess, specular, clamp, from_eye, terms):
    rng = np.random.default_rng(seed)
    n = 64
    points = rng.normal(size=(n, 3))
    normals = rng.normal(size=(n, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    normals[:3] = 0.0  # zero normals: ambient only
    lights = [PointLight(tuple(rng.normal(size=3) * 2), color=(1, 0.5, 0.25), intensity=1.5,
                         attenuation=(0.5, 0.3, 0.2), clamp=clamp),
              DirectionalLight(tuple(rng.normal(size=3)), color=(0.2, 0.4, 1.0))]
    points[3] = lights[0].position  # a sample exactly at the point light
    material = Material(color=(0.9, 0.6, 0.3), ka=0.2, kd=(0.5, 0.6, 0.7), ks=0.4, shininess=shininess,
                        specular=specular)
    ambient = (0.3, 0.3, 0.4)
    if from_eye:
        eye = rng.normal(size=3) * 4
        points[4] = eye  # a sample at the eye: V undefined, zero
        V = eye - points
        length = np.linalg.norm(V, axis=1, keepdims=True)
        V = np.where(length > 0, V / np.where(length > 0, length, 1), 0.0)
        view = eye
    else:
        V = np.array([0.0, 0.6, 0.8])
        view = V
    expected = illuminate(points, normals, V, lights, material, ambient, terms=terms)
    got = _compiled(points, normals, view, from_eye, lights, material, ambient, terms)
    for want, have in zip((expected.ambient, expected.diffuse, expected.specular), got):
        np.testing.assert_allclose(have, want, rtol=0, atol=1e-12)
