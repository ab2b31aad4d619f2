"""render() with shadows: direct light dropped exactly where shadowed, only when the plan asks."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit import fields
from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
from shadekit.pipeline import render
from shadekit.shadows import caster_over_plane

SIZE = (96, 72)


def with_shadows(scene, method):
    return Scene(scene.surfaces, scene.lights, scene.camera, ambient=scene.ambient, size=scene.size,
                 background=scene.background, shadows=method)


@pytest.mark.parametrize("light", ["directional", "point"])
def test_shadow_volumes_in_render_match_shadow_rays(light):
    scene = caster_over_plane(light=light, size=SIZE)
    zpass = render(with_shadows(scene, "zpass"), "phong")
    truth = render(with_shadows(scene, "raycast"), "phong")
    covered = zpass.coverage
    agreement = np.mean(zpass.shadow_mask[covered] == truth.shadow_mask[covered])
    assert zpass.shadow_mask.any() and agreement >= 0.999
    plain = render(scene, "phong")
    assert plain.shadow_mask is None
    shadowed = zpass.shadow_mask
    # ambient stays, direct light goes, where shadowed; nothing changes elsewhere
    np.testing.assert_allclose(zpass.rgb[shadowed], plain.ambient[shadowed], atol=1e-12)
    np.testing.assert_allclose(zpass.rgb[~shadowed], plain.rgb[~shadowed], atol=1e-12)


def test_shadow_fields_on_the_image():
    frame = render(with_shadows(caster_over_plane(light="directional", size=SIZE), True), "gouraud")
    image = frame.to_image()
    assert image.cell_data[fields.SHADOW_MASK].sum() == frame.shadow_mask.sum()
    assert frame.shadow_count.shape == (1,) + SIZE[::-1]


def test_a_scene_that_cannot_cast_pays_nothing(monkeypatch):
    import shadekit.pipeline as pipeline

    calls = []
    monkeypatch.setattr(pipeline, "light_visibility", lambda *a, **k: calls.append(1))
    lone = Scene([Surface(pv.Sphere(), Material())], [DirectionalLight((0, 0, 1))], Camera((0, 0, 3)),
                 size=(40, 30), shadows=True)
    frame = render(lone, "phong")
    assert frame.shadow_mask is None and not calls
