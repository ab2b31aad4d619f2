"""Hexcone geometry, meshes, and an off-screen image check of the hexcone figure."""

import os

import numpy as np
import pytest

from shadekit.colors import (
    double_hexcone_mesh,
    double_hexcone_xyz,
    hexagon_hue_chroma,
    hexagon_point,
    hexcone_mesh,
    hexcone_xyz,
    hls_to_rgb,
    hsv_to_rgb,
    rgb_to_hls,
    rgb_to_hsv,
)


def test_hexagon_corners_and_inverse():
    corners = hexagon_point(np.arange(0, 360, 60.0))
    np.testing.assert_allclose(np.hypot(*corners.T), 1.0)
    rng = np.random.default_rng(0)
    hue, chroma = rng.uniform(0, 360, 1000), rng.random(1000)
    back_hue, back_chroma = hexagon_hue_chroma(hexagon_point(hue, chroma))
    np.testing.assert_allclose(back_chroma, chroma, atol=1e-12)
    d = np.abs(back_hue - hue) % 360
    assert np.minimum(d, 360 - d).max() < 1e-9


def test_hexcone_is_the_cube_seen_down_its_diagonal():
    # The plane position is the projection of RGB perpendicular to (1, 1, 1),
    # scaled so that the primaries land on the unit hexagon.
    rgb = np.random.default_rng(1).random((500, 3))
    plane = hexcone_xyz(rgb_to_hsv(rgb, undefined_hue=0.0))[:, :2]
    basis = np.array([[2, -1, -1], [0, np.sqrt(3), -np.sqrt(3)]]) / 2  # red at (1, 0)
    projected = rgb @ basis.T
    np.testing.assert_allclose(plane, projected, atol=1e-12)
    # HLS puts the same colour at the same plane position (same chroma, same hue).
    np.testing.assert_allclose(double_hexcone_xyz(rgb_to_hls(rgb, undefined_hue=0.0))[:, :2], plane,
                               atol=1e-12)


def test_hexcone_landmarks():
    np.testing.assert_allclose(hexcone_xyz([[np.nan, 0, 0], [np.nan, 0, 1], [0, 1, 1]]),
                               [[0, 0, 0], [0, 0, 1], [1, 0, 1]])
    np.testing.assert_allclose(double_hexcone_xyz([[np.nan, 0, 0], [np.nan, 1, 0], [120, 0.5, 1]]),
                               [[0, 0, 0], [0, 0, 1], [-0.5, np.sqrt(3) / 2, 0.5]], atol=1e-12)


@pytest.mark.parametrize("builder", [hexcone_mesh, double_hexcone_mesh])
def test_meshes_are_coloured_by_their_own_colours(builder):
    mesh = builder(hue_steps=36, radial_steps=8)
    points, rgb = mesh.points, mesh.point_data["rgb"]
    if builder is hexcone_mesh:
        expected = hexcone_xyz(rgb_to_hsv(rgb, undefined_hue=0.0))
    else:
        expected = double_hexcone_xyz(rgb_to_hls(rgb, undefined_hue=0.0))
    np.testing.assert_allclose(points, expected, atol=1e-5)
    assert mesh.bounds[4] == pytest.approx(0) and mesh.bounds[5] == pytest.approx(1)


def _render_top_view(mesh, size=200):
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, window_size=(size, size), lighting="none")
    plotter.disable_anti_aliasing()
    plotter.set_background("black")
    plotter.add_mesh(mesh, scalars="rgb", rgb=True, lighting=False)
    plotter.enable_parallel_projection()
    plotter.camera_position = [(0, 0, 5), (0, 0, 0.5), (0, 1, 0)]
    plotter.camera.parallel_scale = 1.0
    image = plotter.screenshot(return_img=True)
    plotter.close()
    return image[..., :3].astype(float) / 255


@pytest.fixture(scope="module")
def offscreen():
    os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    pv = pytest.importorskip("pyvista")
    pv.OFF_SCREEN = True
    return pv


def test_hexcone_image_seen_from_above(offscreen):
    """Off-screen image check: looking down on the V = 1 face, every pixel has
    the colour HSV(H, S, 1) of where it is, white in the centre, hues round."""
    size = 200
    image = _render_top_view(hexcone_mesh(), size)
    # Pixel centres -> plane coordinates (row 0 at the top; parallel scale 1).
    coords = (np.arange(size) + 0.5) / size * 2 - 1
    xx, yy = np.meshgrid(coords, -coords)
    hue, chroma = hexagon_hue_chroma(np.stack([xx, yy], -1))
    inside = chroma < 0.95
    expected = hsv_to_rgb(np.stack([np.where(np.isnan(hue), 0, hue), chroma, np.ones_like(chroma)], -1))
    error = np.abs(image - expected)[inside]
    print(f"hexcone top view: mean error {error.mean() * 255:.2f}/255, 99th percentile "
          f"{np.percentile(error, 99) * 255:.1f}/255 over {inside.sum()} pixels")
    assert np.percentile(error, 99) < 6 / 255
    assert np.all(image[chroma > 1.05] == 0)  # outside the hexagon: background
    np.testing.assert_allclose(image[size // 2, size // 2], 1.0, atol=3 / 255)  # white centre


def test_double_hexcone_image_from_above_shows_light_colours(offscreen):
    image = _render_top_view(double_hexcone_mesh(), 120)
    # From above one sees the upper cone (L >= 0.5): at the rim pure hue, white in the middle.
    np.testing.assert_allclose(image[60, 60], 1.0, atol=3 / 255)
    red_pixel = image[60, 116]  # near (x = 0.95, y = 0): close to hue 0 at the rim
    expected = hls_to_rgb([0.0, 0.5 + 0.5 * (1 - 0.95), 1.0])
    np.testing.assert_allclose(red_pixel, expected, atol=0.05)


def test_hexcone_figure_image_regression(verify_image_cache):
    """The figure ``shadekit hexcone`` writes, small, off-screen, anti-aliasing off, against its baseline."""
    from shadekit.colors.plots import plot_hexcones

    plotter = plot_hexcones(window_size=(1200, 400))
    plotter.disable_anti_aliasing()
    plotter.render_window.SetMultiSamples(0)
    plotter.show()
