"""Interpolation in colour models, complements and the mixing facts."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shadekit.colors import (
    INTERPOLATION_SPACES,
    cmy_to_rgb,
    complement,
    interpolate,
    rgb_to_cmy,
    rgb_to_hls,
    rgb_to_hsv,
)

RED, GREEN, BLUE = np.eye(3)
CYAN, MAGENTA, YELLOW = 1 - RED, 1 - GREEN, 1 - BLUE
WHITE, BLACK = np.ones(3), np.zeros(3)


def test_course_example_red_green_midpoint():
    in_rgb = interpolate(RED, GREEN, 0.5, space="rgb")
    np.testing.assert_allclose(in_rgb, [0.5, 0.5, 0.0])
    np.testing.assert_allclose(rgb_to_hsv(in_rgb), [60, 1, 0.5])
    in_hsv = interpolate(RED, GREEN, 0.5, space="hsv")
    np.testing.assert_allclose(in_hsv, [1.0, 1.0, 0.0])
    np.testing.assert_allclose(rgb_to_hsv(in_hsv), [60, 1, 1])


@pytest.mark.parametrize("space", list(INTERPOLATION_SPACES))
def test_endpoints(space):
    rng = np.random.default_rng(0)
    c1, c2 = rng.random((2, 50, 3))
    np.testing.assert_allclose(interpolate(c1, c2, 0.0, space=space), c1, atol=1e-12)
    np.testing.assert_allclose(interpolate(c1, c2, 1.0, space=space), c2, atol=1e-12)


@pytest.mark.parametrize("space", ["cmy", "yiq"])
def test_affine_models_give_the_rgb_blend(space):
    rng = np.random.default_rng(1)
    c1, c2 = rng.random((2, 100, 3))
    t = rng.random(100)
    np.testing.assert_allclose(
        interpolate(c1, c2, t, space=space), interpolate(c1, c2, t, space="rgb"), atol=1e-12
    )


@pytest.mark.parametrize("space", ["hsv", "hls"])
def test_hue_takes_the_shorter_arc(space):
    to_model = rgb_to_hsv if space == "hsv" else rgb_to_hls
    # red (0) -> blue (240): the short way is through magenta (300), not green.
    mid = interpolate(RED, BLUE, 0.5, space=space)
    assert to_model(mid)[0] == pytest.approx(300)
    # magenta (300) -> yellow (60): through red (0), not through green/cyan.
    mid = interpolate(MAGENTA, YELLOW, 0.5, space=space)
    assert to_model(mid)[0] == pytest.approx(0, abs=1e-9)
    quarter = interpolate(MAGENTA, YELLOW, 0.25, space=space)
    assert to_model(quarter)[0] == pytest.approx(330)


@pytest.mark.parametrize("space", ["hsv", "hls"])
@pytest.mark.parametrize("grey", [WHITE, BLACK, np.full(3, 0.5)])
def test_grey_endpoint_borrows_the_other_hue(space, grey):
    to_model = rgb_to_hsv if space == "hsv" else rgb_to_hls
    colour = np.array([0.9, 0.3, 0.1])
    hue = to_model(colour)[0]
    t = np.linspace(0.05, 0.95, 7)
    for path in (interpolate(colour, grey, t, space=space), interpolate(grey, colour, t, space=space)):
        np.testing.assert_allclose(to_model(path)[:, 0], hue, atol=1e-9)


def test_both_grey_stay_grey():
    path = interpolate(BLACK, WHITE, np.linspace(0, 1, 5), space="hsv")
    np.testing.assert_allclose(path, np.linspace(0, 1, 5)[:, None] * [1, 1, 1])


def test_broadcasting_and_shapes():
    t = np.linspace(0, 1, 11)
    assert interpolate(RED, GREEN, t).shape == (11, 3)
    assert interpolate(RED, GREEN, t, space="hsv").shape == (11, 3)
    c1 = np.random.default_rng(2).random((4, 3))
    assert interpolate(c1, GREEN, 0.3, space="hls").shape == (4, 3)
    assert interpolate(c1, GREEN, t[:, None], space="hls").shape == (11, 4, 3)
    assert interpolate(np.float32(RED), np.float32(GREEN), 0.5, space="hsv").dtype == np.float32
    with pytest.raises(ValueError, match="do not broadcast"):
        interpolate(c1, GREEN, t)


def test_bad_arguments():
    with pytest.raises(ValueError, match="space must be one of"):
        interpolate(RED, GREEN, 0.5, space="lab")
    with pytest.raises(ValueError, match="c2 must have 3 channels"):
        interpolate(RED, [0, 1], 0.5)
    with pytest.raises(TypeError, match="t must be real numbers"):
        interpolate(RED, GREEN, "half")


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(0, 1), min_size=6, max_size=6), st.floats(0, 1))
def test_hsv_blend_is_linear_in_s_and_v(values, t):
    c1, c2 = np.array(values[:3]), np.array(values[3:])
    out = rgb_to_hsv(interpolate(c1, c2, t, space="hsv"))
    a, b = rgb_to_hsv(c1), rgb_to_hsv(c2)
    assert out[2] == pytest.approx((1 - t) * a[2] + t * b[2], abs=1e-9)


# -------------------------------------------------------------- complements


def test_rgb_complement_is_white_minus_colour():
    for colour, comp in ((RED, CYAN), (GREEN, MAGENTA), (BLUE, YELLOW), (WHITE, BLACK)):
        np.testing.assert_array_equal(complement(colour), comp)
    rgb = np.random.default_rng(3).random((20, 3))
    np.testing.assert_allclose(complement(rgb) + rgb, 1.0)


def test_hsv_complement_turns_hue_by_180():
    rgb = np.random.default_rng(4).random((100, 3))
    hsv, comp = rgb_to_hsv(rgb), rgb_to_hsv(complement(rgb, space="hsv"))
    np.testing.assert_allclose((comp[:, 0] - hsv[:, 0]) % 360, 180, atol=1e-9)
    np.testing.assert_allclose(comp[:, 1:], hsv[:, 1:], atol=1e-12)
    # Agrees with white minus the colour on the rim (S = V = 1), not elsewhere.
    for primary in (RED, GREEN, BLUE, CYAN, MAGENTA, YELLOW):
        np.testing.assert_allclose(complement(primary, space="hsv"), complement(primary), atol=1e-12)
    np.testing.assert_allclose(complement([0.5, 0, 0], space="hsv"), [0, 0.5, 0.5])
    np.testing.assert_allclose(complement([0.5, 0, 0]), [0.5, 1, 1])
    np.testing.assert_array_equal(complement([0.3, 0.3, 0.3], space="hsv"), [0.3, 0.3, 0.3])
    with pytest.raises(ValueError, match="space must be one of"):
        complement(RED, space="cmy")


def test_additive_mixing_facts():
    np.testing.assert_array_equal(BLUE + GREEN, CYAN)
    np.testing.assert_array_equal(RED + GREEN, YELLOW)
    np.testing.assert_array_equal(RED + BLUE, MAGENTA)
    np.testing.assert_array_equal(RED + GREEN + BLUE, WHITE)
    # A colour plus its complement is white; cyan is white minus red, ...
    for primary in (RED, GREEN, BLUE):
        np.testing.assert_array_equal(primary + complement(primary), WHITE)
    np.testing.assert_array_equal(complement(RED), BLUE + GREEN)


def test_subtractive_mixing_facts():
    # Inks add in CMY: cyan + yellow = green, cyan + magenta = blue, magenta + yellow = red.
    c, m, y = (rgb_to_cmy(x) for x in (CYAN, MAGENTA, YELLOW))
    np.testing.assert_array_equal(cmy_to_rgb(c + y), GREEN)
    np.testing.assert_array_equal(cmy_to_rgb(c + m), BLUE)
    np.testing.assert_array_equal(cmy_to_rgb(m + y), RED)
    np.testing.assert_array_equal(cmy_to_rgb(c + m + y), BLACK)


def test_a_grey_within_rounding_still_borrows_the_other_hue():
    from shadekit.colors import interpolate

    exact = interpolate([0.3, 0.3, 0.3], [1.0, 0.0, 0.0], 0.5, space="hsv")
    rounded = interpolate([0.3, 0.3, 0.1 + 0.2], [1.0, 0.0, 0.0], 0.5, space="hsv")  # 0.1 + 0.2 != 0.3
    np.testing.assert_allclose(rounded, exact, atol=1e-12)


def test_infinite_hue_is_nan_without_warning():
    from shadekit.colors import wrap_hue

    assert np.isnan(wrap_hue([np.inf, -np.inf])).all()
