"""Transparency without VTK: the fragment-list raster mode, Kay's kt, compositing, the planner gate, hard cases."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv
from hypothesis import given, settings
from hypothesis import strategies as st

from shadekit.plan import plan
from shadekit.raster import kernels, rasterize, rasterize_layers
from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
from shadekit.scenes import default_scene
from shadekit.pipeline import render
from shadekit.transparency import (composite_layers, fragment_transmission, kay_transmission, material_transmission,
                                   render_transparent)
from shadekit.transparency.scenes import crossing_planes, layered_planes


def with_kt(scene: Scene, kt: float) -> Scene:
    """The same scene with every material's kt replaced."""
    import dataclasses

    surfaces = [dataclasses.replace(s, material=dataclasses.replace(s.material, kt=kt)) for s in scene.surfaces]
    return Scene(surfaces, scene.lights, scene.camera, ambient=scene.ambient, size=scene.size,
                 background=scene.background)


# --------------------------------------------------------------------------- Kay's formula


def test_kay_values_by_hand():
    # m = 2: Nz = 0.5 -> 1 - 0.25 = 0.75 of the way from kt_min to kt_max.
    assert kay_transmission([0.0, 0.5, 1.0], 0.2, 0.6).tolist() == pytest.approx([0.2, 0.5, 0.6])
    assert float(kay_transmission(0.5, 0.0, 1.0, 3.0)) == pytest.approx(1 - 0.5 ** 3)


def test_kay_with_nz_slightly_above_one_or_negative():
    """|Nz| is clamped to [0, 1]: no NaN from a negative base, back faces like front faces."""
    nz = np.array([1 + 4e-7, -1 - 4e-7, -0.5, 0.5, -0.0, -1e-300])
    kt = kay_transmission(nz, 0.1, 0.9, 2.5)  # a fractional exponent would NaN on a negative base
    assert np.isfinite(kt).all()
    assert kt[0] == kt[1] == pytest.approx(0.9)
    assert kt[2] == kt[3]
    assert kt[4] == pytest.approx(0.1) and kt[5] == pytest.approx(0.1)
    assert np.isnan(kay_transmission([np.nan], 0.1, 0.9)).all()  # NaN is not hidden


@settings(max_examples=60, deadline=None)
@given(st.floats(-2, 2), st.floats(0, 1), st.floats(0, 1), st.floats(0.1, 8))
def test_kay_stays_between_its_bounds(nz, kt_min, kt_max, m):
    kt = float(kay_transmission(nz, kt_min, kt_max, m))
    assert min(kt_min, kt_max) - 1e-12 <= kt <= max(kt_min, kt_max) + 1e-12


def test_kay_rejects_bad_arguments():
    with pytest.raises(ValueError, match="kt_min"):
        kay_transmission(0.5, -0.1, 0.5)
    with pytest.raises(ValueError, match="exponent"):
        kay_transmission(0.5, 0.1, 0.5, 0)
    with pytest.raises(TypeError, match="kt_max"):
        kay_transmission(0.5, 0.1, "a")
    with pytest.raises(ValueError, match="normal_z"):
        material_transmission(Material(kt_min=0.1, kt_max=0.5))


# --------------------------------------------------------------------------- compositing rule


def test_composite_is_the_course_recursion():
    rng = np.random.default_rng(3)
    colors = rng.random((4, 3, 5, 3))
    kt = rng.random((4, 3, 5))
    count = rng.integers(0, 5, (3, 5))
    background = np.array([0.1, 0.2, 0.3])
    rgb, share = composite_layers(colors, kt, count, background)
    for r in range(3):
        for c in range(5):
            def colour(k):  # I = (1 - kt1) I1 + kt1 I2, recursively, to the background
                if k == count[r, c]:
                    return background
                return (1 - kt[k, r, c]) * colors[k, r, c] + kt[k, r, c] * colour(k + 1)
            np.testing.assert_allclose(rgb[r, c], colour(0), rtol=0, atol=1e-14)
            assert share[r, c] == pytest.approx(np.prod(kt[:count[r, c], r, c]))


def test_composite_kt_exactly_zero_and_one():
    colors = np.array([[[[0.2, 0.4, 0.6]]], [[[0.9, 0.1, 0.3]]]])
    opaque_front, _ = composite_layers(colors, [[[0.0]], [[0.5]]], [[2]], (1.0, 1.0, 1.0))
    assert opaque_front[0, 0].tolist() == [0.2, 0.4, 0.6]  # kt = 0: the surface's own colour, exactly
    invisible_front, _ = composite_layers(colors, [[[1.0]], [[0.0]]], [[2]], (1.0, 1.0, 1.0))
    assert invisible_front[0, 0].tolist() == [0.9, 0.1, 0.3]  # kt = 1: exactly what lies behind


def test_composite_rejects_bad_input():
    with pytest.raises(ValueError, match="transmission"):
        composite_layers(np.zeros((1, 1, 1, 3)), [[[1.5]]], [[1]], (0, 0, 0))
    with pytest.raises(ValueError, match="count"):
        composite_layers(np.zeros((1, 1, 1, 3)), [[[0.5]]], [[2]], (0, 0, 0))
    with pytest.raises(ValueError, match="colors"):
        composite_layers(np.zeros((1, 3)), [[[0.5]]], [[1]], (0, 0, 0))


# --------------------------------------------------------------------------- the fragment-list raster mode


def test_layer_zero_is_the_z_buffer():
    scene = default_scene((120, 90))
    layers, zbuffer = rasterize_layers(scene), rasterize(scene)
    front = layers.layer(0)
    assert (front.face_id == zbuffer.face_id).all() and (front.surface_id == zbuffer.surface_id).all()
    assert (front.depth == zbuffer.depth).all()
    np.testing.assert_array_equal(front.barycentric, zbuffer.barycentric)
    assert ((layers.count > 0) == zbuffer.coverage).all()


def test_layers_are_sorted_and_padded():
    layers = rasterize_layers(layered_planes(6))
    present = layers.coverage
    assert (present.sum(axis=0) == layers.count).all()
    assert (np.isinf(layers.depth) == ~present).all()
    behind = present[1:]
    assert (layers.depth[1:][behind] >= layers.depth[:-1][behind]).all()
    assert layers.n_layers == 6 and int(layers.count.max()) == 6
    assert np.allclose(layers.barycentric[present].sum(axis=-1), 1)
    with pytest.raises(ValueError, match="index"):
        layers.layer(6)


def test_a_closed_sphere_has_two_layers_inside_its_outline():
    scene = Scene([Surface(pv.Sphere(theta_resolution=24, phi_resolution=24), Material(kt=0.5))], [],
                  Camera((0, 0, 4)), size=(64, 64))
    layers = rasterize_layers(scene)
    inside = layers.count > 0
    assert set(np.unique(layers.count[inside]).tolist()) <= {1, 2}  # 1 only at the rim's pixels
    assert np.mean(layers.count[inside] == 2) > 0.95
    assert layers.front_facing[0][layers.count == 2].all() and not layers.front_facing[1][layers.count == 2].any()


# --------------------------------------------------------------------------- render() and the planner


def test_opaque_scene_does_not_run_the_fragment_list_pass(monkeypatch):
    scene = default_scene((80, 60))
    assert not plan(scene).runs("transparency")

    raster_bands = kernels.raster_bands

    def nearest_only(first, stop, mode, *args):
        if mode != kernels.NEAREST:
            raise AssertionError("the fragment-list pass ran for an opaque scene")
        return raster_bands(first, stop, mode, *args)

    monkeypatch.setattr(kernels, "raster_bands", nearest_only)
    frame = render(scene, "phong")
    assert not frame.transparent and frame.kt is None and frame.layer_count is None
    assert "kt" not in frame.to_image().cell_data


def test_opaque_path_same_pixels():
    """The planner's skip: forcing the compositing on an opaque scene gives the same pixels bit for bit.

    That the skipped pass is not run is test_opaque_scene_does_not_run_the_fragment_list_pass;
    what it saves is timed in benchmarks/bench_plan.py (no timing assertion in the suite)."""
    scene = default_scene((120, 90))
    opaque, forced = render(scene, "phong"), render_transparent(scene, "phong")
    np.testing.assert_array_equal(opaque.rgb, forced.rgb)


def test_transparent_render_carries_kt_and_layer_count():
    scene = layered_planes(2, size=(64, 48))
    assert plan(scene).runs("transparency") and not plan(scene).runs("refraction")
    frame = render(scene, "phong")
    assert frame.transparent and frame.order == "depth"
    image = frame.to_image()
    for name in ("phong_rgb", "kt", "transmittance", "layer_count"):
        assert name in image.cell_data
    assert image.cell_data["layer_count"].max() == 2
    flipped = np.flipud(frame.layer_count).ravel()
    np.testing.assert_array_equal(image.cell_data["layer_count"], flipped)
    assert np.allclose(frame.kt[frame.layer_count > 0], scene.surfaces[0].material.kt)
    assert (frame.kt[frame.layer_count == 0] == 1).all()
    covered = frame.layer_count > 0
    terms = frame.ambient + frame.diffuse + frame.specular
    np.testing.assert_allclose(frame.rgb[covered],
                               (terms + frame.transmittance[..., None] * np.asarray(scene.background))[covered])


def test_scanline_refuses_transparency():
    with pytest.raises(ValueError, match="scanline"):
        render(layered_planes(2, size=(32, 24)), "gouraud", scanline=True)


def test_render_transparent_rejects_bad_arguments():
    scene = layered_planes(2, size=(32, 24))
    with pytest.raises(ValueError, match="order"):
        render_transparent(scene, order="bsp")
    with pytest.raises(TypeError, match="order"):
        render_transparent(scene, order=1)
    with pytest.raises(TypeError, match="scene"):
        render_transparent("scene")


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong"])
def test_every_model_composites(model):
    frame = render(layered_planes(3, size=(48, 36)), model)
    assert np.isfinite(frame.rgb).all() and frame.model == model


# --------------------------------------------------------------------------- hard cases


def test_kt_exactly_zero_is_opaque_and_one_is_invisible():
    scene = layered_planes(2, size=(64, 48))
    opaque = with_kt(scene, 0.0)
    assert not plan(opaque).runs("transparency")
    np.testing.assert_array_equal(render_transparent(opaque).rgb, render(opaque).rgb)
    invisible = with_kt(scene, 1.0)
    assert plan(invisible).runs("transparency")
    frame = render(invisible)
    assert np.all(frame.rgb == np.asarray(scene.background))  # nothing at all is seen
    assert (frame.transmittance == 1).all() and frame.layer_count.max() == 2


def test_surface_seen_exactly_edge_on():
    """A transparent plane containing the eye projects to a line: no fragments, no NaN, nothing changes."""
    back = Surface(pv.Plane(center=(0, 0, -1), i_size=3, j_size=3), Material(color=(0.6, 0.5, 0.4), kd=0.6))
    edge_on = Surface(pv.Plane(center=(0, 0, 0), direction=(1, 0, 0), i_size=2, j_size=2),
                      Material(color=(1, 0, 0), kt_min=0.0, kt_max=0.5), name="edge_on")
    camera = Camera((0, 0, 4))
    light = [DirectionalLight((0.2, 0.3, 1))]
    with_it = Scene([back, edge_on], light, camera, size=(64, 48))
    without = Scene([back], light, camera, size=(64, 48))
    frame = render(with_it)
    assert frame.transparent and np.isfinite(frame.rgb).all()
    assert not (frame.layers.surface_id == 1).any()  # zero area on screen: OpenGL draws nothing
    np.testing.assert_allclose(frame.rgb, render(without).rgb, rtol=0, atol=1e-15)


def test_edge_on_kay_fragments_get_kt_min():
    """Nz = 0 exactly at the silhouette of Kay's sphere: kt_min, finite."""
    glass = Material(kt_min=0.2, kt_max=0.9)
    scene = Scene([Surface(pv.Sphere(theta_resolution=32, phi_resolution=32), glass)], [], Camera((0, 0, 4)),
                  size=(64, 64))
    layers = rasterize_layers(scene)
    kt = fragment_transmission(scene, layers)[layers.coverage]
    assert np.isfinite(kt).all() and kt.min() >= 0.2 and kt.max() <= 0.9 + 1e-12
    assert kt.min() < 0.45  # near the rim


def test_interpenetrating_transparent_surfaces():
    """Each pixel composites its own fragments by depth; the painter's whole-triangle order fails on one side."""
    from shadekit.transparency import painter_keys

    scene = crossing_planes()
    depth, painter = render(scene), render_transparent(scene, order="painter")
    layers = depth.layers
    two = layers.count == 2
    # The nearer plane really swaps sides across the crossing line (the first half of the faces is one plane).
    front_plane = layers.face_id[0][two] < len(scene.surfaces[0].prepared.triangles) // 2
    assert 0.2 < front_plane.mean() < 0.8
    # The painter's picture is wrong exactly where its triangle order contradicts the pixel's depth order.
    keys = painter_keys(scene, layers)
    contradicts = two & (keys[0] > keys[1])
    differ = np.abs(depth.rgb - painter.rgb).max(axis=-1) > 1e-9
    assert contradicts.sum() > 50
    np.testing.assert_array_equal(differ, contradicts)
    assert (np.abs(depth.rgb - painter.rgb).max(axis=-1)[contradicts] > 5 / 255).mean() > 0.9


def test_a_stack_of_32_planes():
    """32 layers at every central pixel; identical planes under a parallel camera give the closed form."""
    scene = layered_planes(32, size=(64, 48), kt=0.8, spacing=0.05, parallel=True)
    import dataclasses

    same = [dataclasses.replace(s, material=dataclasses.replace(scene.surfaces[0].material)) for s in scene.surfaces]
    scene = Scene(same, scene.lights, scene.camera, ambient=scene.ambient, size=scene.size, background=scene.background)
    frame = render(scene)
    assert frame.layer_count.max() == 32
    full = frame.layer_count == 32
    assert full.sum() > 100
    single = render(Scene([with_kt(scene, 0.0).surfaces[0]], scene.lights, scene.camera, ambient=scene.ambient,
                          size=scene.size, background=scene.background))
    colour = single.rgb  # every plane's own colour (parallel eye, directional light: the same on each)
    expected = colour * (1 - 0.8 ** 32) + 0.8 ** 32 * np.asarray(scene.background)
    np.testing.assert_allclose(frame.rgb[full], expected[full], rtol=0, atol=1e-12)
    np.testing.assert_allclose(frame.transmittance[full], 0.8 ** 32)
