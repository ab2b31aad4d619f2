"""Frames above the memory budget: rendered in tiles, pixel-identical, in bounded memory."""

from __future__ import annotations

import dataclasses
import tracemalloc

import imageio.v3 as iio
import numpy as np
import pytest
import pyvista as pv

from shadekit import limits, render
from shadekit.cli import main
from shadekit.raster import rasterize
from shadekit.raster.rasterize import rasterize_window, screen_triangles
from shadekit.scene import Camera
from shadekit.scenes import default_scene
from shadekit.shadows.scenes import caster_over_plane
from shadekit.tiles import render_tiles, render_to_png, tile_size_for
from shadekit.transparency.scenes import layered_planes

pv.OFF_SCREEN = True


def stitched(scene, model, tile, **options):
    width, height = scene.size
    out = np.full((height, width, 3), np.nan)
    for row0, col0, rgb in render_tiles(scene, model, tile=tile, **options):
        out[row0:row0 + rgb.shape[0], col0:col0 + rgb.shape[1]] = rgb
    return out


@pytest.mark.parametrize("model", ["flat", "gouraud", "phong", "auto"])
@pytest.mark.parametrize("tile", [7, 33])
def test_tiles_are_bit_identical_to_the_whole_frame(model, tile):
    scene = default_scene((90, 70))
    np.testing.assert_array_equal(stitched(scene, model, tile), render(scene, model).rgb)


@pytest.mark.parametrize("method", ["zpass", "zfail", "raycast"])
def test_tiles_with_shadows_are_bit_identical(method):
    scene = dataclasses.replace(caster_over_plane(light="point", size=(96, 72)), shadows=method)
    np.testing.assert_array_equal(stitched(scene, "gouraud", 40), render(scene, "gouraud").rgb)


def test_tiles_of_clipped_triangles_and_screen_linear_weights_are_identical():
    base = default_scene((80, 60))
    close = dataclasses.replace(base, camera=Camera(position=(0.3, -0.2, 0.4), focal_point=(0, 0, -1.0),
                                                    clipping_range=(0.05, 20.0)))
    whole = rasterize(close)
    assert whole.screen.clip_slot_array.size  # some triangles were clipped
    tile, _ = rasterize_window(close, screen_triangles(close), (13, 9, 31, 27))
    for name in ("face_id", "surface_id", "depth", "front_facing", "barycentric"):
        np.testing.assert_array_equal(getattr(tile, name), getattr(whole, name)[9:36, 13:44])
    np.testing.assert_array_equal(stitched(close, "phong", 25, perspective_correct=False),
                                  render(close, "phong", perspective_correct=False).rgb)


def test_the_png_is_the_untiled_pictures_pixels(tmp_path):
    scene = default_scene((101, 77))
    path = render_to_png(scene, tmp_path / "frame.png", "phong", tile=32)
    np.testing.assert_array_equal(iio.imread(path), render(scene, "phong").to_uint8())


def test_a_frame_above_the_budget_renders_in_tiles_within_it(tmp_path):
    scene = default_scene((1600, 1200))
    reference = render(scene, "phong").to_uint8()
    limits.set_memory_budget("48M")
    try:
        with pytest.raises(limits.MemoryBudgetError, match="render it in tiles"):
            render(scene, "phong")
        tile = tile_size_for(scene)
        tracemalloc.start()
        path = render_to_png(scene, tmp_path / "big.png", "phong")
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    finally:
        limits.set_memory_budget(None)
    assert tile < 1024 and peak < 48 * 2**20, (tile, peak)
    np.testing.assert_array_equal(iio.imread(path), reference)


def test_transparent_scenes_are_not_tiled_and_say_why():
    with pytest.raises(ValueError, match="transparent scenes are not tiled"):
        next(render_tiles(layered_planes(2)))


def test_the_command_line_renders_a_frame_above_the_budget_in_tiles(tmp_path, monkeypatch):
    mesh = tmp_path / "sphere.vtk"
    pv.Sphere().save(mesh)
    monkeypatch.setenv("SHADEKIT_MEMORY_BUDGET", "40M")
    out = tmp_path / "big.png"
    assert main(["render", str(mesh), "--size", "1500", "1100", "--out", str(out)]) == 0
    assert iio.imread(out).shape == (1100, 1500, 3)
