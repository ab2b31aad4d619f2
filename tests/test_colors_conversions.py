"""Colour conversions: oracle tests against colorsys, edge cases, properties."""

import colorsys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from shadekit.colors import (
    YIQ_COEFFICIENTS,
    cmy_to_rgb,
    hls_to_rgb,
    hsv_to_rgb,
    rgb_to_cmy,
    rgb_to_hls,
    rgb_to_hsv,
    rgb_to_yiq,
    wrap_hue,
    yiq_to_rgb,
)

N_ORACLE = 100_000
FLOAT64_TOL = 1e-12  # degrees for hue (360 x colorsys's [0, 1) scale), unit for the rest


@pytest.fixture(scope="module")
def random_rgb():
    rng = np.random.default_rng(20240604)
    rgb = rng.random((N_ORACLE, 3))
    # Include exact ties and greys, which take the other branches.
    rgb[:1000, 1] = rgb[:1000, 0]
    rgb[1000:2000, 2] = rgb[1000:2000, 0]
    rgb[2000:2500] = rgb[2000:2500, :1]
    return rgb


def _oracle(function, colours):
    return np.array([function(*c) for c in colours.tolist()])


def _hue_error(a, b):
    """Hue difference in degrees on the circle."""
    d = np.abs(a - b) % 360
    return np.minimum(d, 360 - d)


# --------------------------------------------------------- oracle: colorsys


def test_rgb_to_hsv_matches_colorsys(random_rgb):
    ours = rgb_to_hsv(random_rgb, undefined_hue=0.0)
    ref = _oracle(colorsys.rgb_to_hsv, random_rgb)
    ref[:, 0] *= 360
    hue_err = _hue_error(ours[:, 0], ref[:, 0]).max()
    sv_err = np.abs(ours[:, 1:] - ref[:, 1:]).max()
    print(f"rgb_to_hsv vs colorsys on {N_ORACLE}: max hue error {hue_err:.3g} deg, S/V {sv_err:.3g}")
    assert hue_err < FLOAT64_TOL and sv_err < FLOAT64_TOL


def test_hsv_to_rgb_matches_colorsys(random_rgb):
    hsv = _oracle(colorsys.rgb_to_hsv, random_rgb)
    ref = _oracle(colorsys.hsv_to_rgb, hsv)
    ours = hsv_to_rgb(hsv * [360, 1, 1])
    err = np.abs(ours - ref).max()
    print(f"hsv_to_rgb vs colorsys on {N_ORACLE}: max error {err:.3g}")
    assert err < FLOAT64_TOL


def test_rgb_to_hls_matches_colorsys(random_rgb):
    ours = rgb_to_hls(random_rgb, undefined_hue=0.0)
    ref = _oracle(colorsys.rgb_to_hls, random_rgb)
    ref[:, 0] *= 360
    hue_err = _hue_error(ours[:, 0], ref[:, 0]).max()
    ls_err = np.abs(ours[:, 1:] - ref[:, 1:]).max()
    print(f"rgb_to_hls vs colorsys on {N_ORACLE}: max hue error {hue_err:.3g} deg, L/S {ls_err:.3g}")
    assert hue_err < FLOAT64_TOL and ls_err < FLOAT64_TOL


def test_hls_to_rgb_matches_colorsys(random_rgb):
    hls = _oracle(colorsys.rgb_to_hls, random_rgb)
    ref = _oracle(colorsys.hls_to_rgb, hls)
    ours = hls_to_rgb(hls * [360, 1, 1])
    err = np.abs(ours - ref).max()
    print(f"hls_to_rgb vs colorsys on {N_ORACLE}: max error {err:.3g}")
    assert err < FLOAT64_TOL


def test_yiq_fcc_matches_colorsys(random_rgb):
    ref = _oracle(colorsys.rgb_to_yiq, random_rgb)
    ours = rgb_to_yiq(random_rgb)
    err = np.abs(ours - ref).max()
    back = yiq_to_rgb(ref)
    ref_back = _oracle(colorsys.yiq_to_rgb, ref)
    err_back = np.abs(back - ref_back).max()
    print(f"rgb_to_yiq (fcc) vs colorsys: {err:.3g}; yiq_to_rgb: {err_back:.3g}")
    assert err < FLOAT64_TOL and err_back < FLOAT64_TOL


#: Foley et al. (1990), eq. 13.x, as printed (rows Y, I, Q): written here, not read from the module.
FOLEY_PRINTED = np.array([[0.299, 0.587, 0.114], [0.596, -0.275, -0.321], [0.212, -0.523, 0.311]])


def test_yiq_foley_is_the_printed_matrix():
    """The primaries' YIQ are the printed matrix's columns (exactly: one product by 1, two by 0)."""
    np.testing.assert_array_equal(rgb_to_yiq(np.eye(3), coefficients="foley"), FOLEY_PRINTED.T)
    np.testing.assert_array_equal(YIQ_COEFFICIENTS["foley"], FOLEY_PRINTED)


def test_yiq_foley_within_the_coefficient_difference_of_colorsys(random_rgb):
    # The bound the coefficient choice implies: for RGB in [0, 1], each output
    # differs by at most the row sum of |M_foley - M_fcc| (colorsys is the FCC set).
    bound = np.abs(FOLEY_PRINTED - YIQ_COEFFICIENTS["fcc"]).sum(axis=1)
    ours = rgb_to_yiq(random_rgb, coefficients="foley")
    ref = _oracle(colorsys.rgb_to_yiq, random_rgb)
    err = np.abs(ours - ref).max(axis=0)
    print(f"rgb_to_yiq (foley) vs colorsys: max error per channel {err}, bound {bound}")
    assert np.all(err <= bound + 1e-15)
    assert np.all(err > 1e-4)  # they really are different coefficient sets
    np.testing.assert_allclose(
        yiq_to_rgb(ours, coefficients="foley"), random_rgb, atol=1e-13
    )


# --------------------------------------------------------------- edge cases


PRIMARIES = {
    "red": ([1, 0, 0], 0),
    "yellow": ([1, 1, 0], 60),
    "green": ([0, 1, 0], 120),
    "cyan": ([0, 1, 1], 180),
    "blue": ([0, 0, 1], 240),
    "magenta": ([1, 0, 1], 300),
}


@pytest.mark.parametrize("name", PRIMARIES)
def test_hexcone_corners(name):
    rgb, hue = PRIMARIES[name]
    np.testing.assert_array_equal(rgb_to_hsv(rgb), [hue, 1, 1])
    np.testing.assert_array_equal(rgb_to_hls(rgb), [hue, 0.5, 1])  # S = 1, L = 0.5
    np.testing.assert_allclose(hsv_to_rgb([hue, 1, 1]), rgb, atol=1e-15)
    np.testing.assert_allclose(hls_to_rgb([hue, 0.5, 1]), rgb, atol=1e-15)


@pytest.mark.parametrize("grey", [0.0, 0.25, 1.0])
def test_grey_hue_is_nan_by_default_and_optionally_zero(grey):
    rgb = [grey] * 3
    hsv = rgb_to_hsv(rgb)
    hls = rgb_to_hls(rgb)
    assert np.isnan(hsv[0]) and np.isnan(hls[0])
    assert hsv[1] == 0 and hsv[2] == grey
    assert hls[1] == grey and hls[2] == 0
    np.testing.assert_array_equal(rgb_to_hsv(rgb, undefined_hue=0.0), [0, 0, grey])
    np.testing.assert_array_equal(rgb_to_hls(rgb, undefined_hue=0.0), [0, grey, 0])
    # The NaN hue goes back to the grey.
    np.testing.assert_array_equal(hsv_to_rgb(hsv), rgb)
    np.testing.assert_array_equal(hls_to_rgb(hls), rgb)


def test_nan_hue_with_chroma_is_nan():
    assert np.all(np.isnan(hsv_to_rgb([np.nan, 0.5, 0.5])))
    assert np.all(np.isnan(hls_to_rgb([np.nan, 0.5, 0.5])))


@pytest.mark.parametrize(
    ("hue", "wrapped"), [(-30, 330), (720, 0), (360, 0), (-360, 0), (-1e-15, 0), (365, 5), (1080.5, 0.5)]
)
def test_any_hue_wraps(hue, wrapped):
    assert wrap_hue(hue) == pytest.approx(wrapped, abs=1e-9)
    assert 0 <= wrap_hue(hue) < 360
    base = hsv_to_rgb([wrapped, 0.8, 0.9])
    np.testing.assert_allclose(hsv_to_rgb([hue, 0.8, 0.9]), base, atol=1e-12)
    np.testing.assert_allclose(hls_to_rgb([hue, 0.4, 0.8]), hls_to_rgb([wrapped, 0.4, 0.8]), atol=1e-12)


def test_tiny_negatives_from_rounding_do_not_raise_and_stay_in_range():
    rgb = np.array([[-1e-17, 0.5, 0.5], [0.3, -1e-17, 0.3], [-1e-17, -1e-17, -1e-17],
                    [-1e-17, -1e-17, 0.0], [1.0, 1.0, 1.0 + 1e-16]])
    hsv = rgb_to_hsv(rgb)
    hls = rgb_to_hls(rgb)
    assert np.all((hsv[:, 0] >= 0) & (hsv[:, 0] < 360) | np.isnan(hsv[:, 0]))
    assert np.all((hls[:, 0] >= 0) & (hls[:, 0] < 360) | np.isnan(hls[:, 0]))
    np.testing.assert_allclose(hsv[0], [180, 1, 0.5])
    np.testing.assert_allclose(hsv[1], [300, 1, 0.3])
    assert hsv[2, 1] == 0 and hls[3, 2] == 0  # documented: S = 0 where max <= 0 / L <= 0
    np.testing.assert_allclose(hsv_to_rgb(hsv)[:2], rgb[:2], atol=1e-15)


def test_values_above_one_are_not_clipped():
    hsv = rgb_to_hsv([1.5, 0.75, 0.0])
    np.testing.assert_allclose(hsv, [30, 1, 1.5])
    np.testing.assert_allclose(hsv_to_rgb(hsv), [1.5, 0.75, 0.0])
    np.testing.assert_allclose(hls_to_rgb(rgb_to_hls([1.2, 0.1, 0.3])), [1.2, 0.1, 0.3])


def test_nan_channel_gives_nan_not_error():
    assert np.all(np.isnan(rgb_to_hsv([np.nan, 0.2, 0.3])))
    assert np.all(np.isnan(rgb_to_hls([np.nan, 0.2, 0.3])))


def test_cmy_is_white_minus_rgb():
    rgb = np.array([[1, 0, 0], [0.2, 0.4, 0.6]])
    np.testing.assert_allclose(rgb_to_cmy(rgb), [[0, 1, 1], [0.8, 0.6, 0.4]])
    np.testing.assert_allclose(cmy_to_rgb(rgb_to_cmy(rgb)), rgb)


# ------------------------------------------------------- shapes and dtypes

FUNCTIONS = [rgb_to_cmy, cmy_to_rgb, rgb_to_yiq, yiq_to_rgb, rgb_to_hsv, hsv_to_rgb, rgb_to_hls, hls_to_rgb]


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
@pytest.mark.parametrize("shape", [(3,), (5, 3), (2, 4, 3), (0, 3)])
def test_leading_shape_kept(function, shape):
    rng = np.random.default_rng(1)
    x = rng.random(shape)
    out = function(x)
    assert out.shape == shape
    flat = function(x.reshape(-1, 3)).reshape(shape)
    np.testing.assert_array_equal(np.nan_to_num(out), np.nan_to_num(flat))


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
def test_float32_stays_float32(function):
    x = np.random.default_rng(2).random((7, 3)).astype(np.float32)
    out = function(x)
    assert out.dtype == np.float32
    # float32's unit roundoff u = 2**-24: each output goes through at most ~8 float32 operations
    # (min/max, differences, a division, * 60, the sector's offset, the wrap to [0, 360) or a 3x3
    # matrix product), each off by at most u of a value no larger than the output's own scale
    # (1 for channels, 360 for hue). Measured: 3e-8 to 1.6e-7 on channels, 1.3e-5 on hue.
    u = 2.0 ** -24
    np.testing.assert_allclose(out, function(x.astype(np.float64)), rtol=8 * u, atol=8 * u)


def test_float32_round_trip_accuracy():
    x = np.random.default_rng(3).random((10_000, 3)).astype(np.float32)
    assert np.abs(hsv_to_rgb(rgb_to_hsv(x)) - x).max() < 1e-6
    assert np.abs(hls_to_rgb(rgb_to_hls(x)) - x).max() < 1e-6


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
def test_integer_input_computed_in_float64(function):
    assert function([1, 0, 0]).dtype == np.float64


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
@pytest.mark.parametrize("bad", [[0.1, 0.2], [[0.1, 0.2, 0.3, 0.4]], 0.5])
def test_wrong_last_axis_is_a_value_error_naming_the_argument(function, bad):
    name = function.__name__.split("_to_")[0]
    with pytest.raises(ValueError, match=rf"{name} must have 3 channels.*got shape"):
        function(bad)


@pytest.mark.parametrize("function", FUNCTIONS, ids=lambda f: f.__name__)
@pytest.mark.parametrize("bad", [["a", "b", "c"], [1 + 1j, 0, 0], [None, 0, 0]])
def test_non_numeric_is_a_type_error_naming_the_argument(function, bad):
    name = function.__name__.split("_to_")[0]
    with pytest.raises(TypeError, match=rf"{name} must be real numbers"):
        function(bad)


def test_bad_options():
    with pytest.raises(ValueError, match="coefficients must be one of"):
        rgb_to_yiq([0, 0, 0], coefficients="ntsc2000")
    with pytest.raises(TypeError, match="undefined_hue"):
        rgb_to_hsv([0, 0, 0], undefined_hue="zero")


def test_inputs_are_not_mutated():
    x = np.random.default_rng(4).random((10, 3))
    copy = x.copy()
    for function in FUNCTIONS:
        function(x)
    np.testing.assert_array_equal(x, copy)


# ---------------------------------------------------------------- properties

unit = st.floats(0, 1, allow_nan=False, width=64)
rgb_arrays = arrays(np.float64, st.tuples(st.integers(1, 20), st.just(3)), elements=unit)


@settings(max_examples=200, deadline=None)
@given(rgb_arrays)
def test_round_trips(rgb):
    np.testing.assert_allclose(hsv_to_rgb(rgb_to_hsv(rgb)), rgb, atol=1e-12)
    np.testing.assert_allclose(hls_to_rgb(rgb_to_hls(rgb)), rgb, atol=1e-12)
    np.testing.assert_allclose(yiq_to_rgb(rgb_to_yiq(rgb)), rgb, atol=1e-12)
    np.testing.assert_allclose(cmy_to_rgb(rgb_to_cmy(rgb)), rgb, atol=1e-15)


@settings(max_examples=200, deadline=None)
@given(rgb_arrays)
def test_ranges(rgb):
    for model in (rgb_to_hsv(rgb, undefined_hue=0.0), rgb_to_hls(rgb, undefined_hue=0.0)):
        assert np.all((model[:, 0] >= 0) & (model[:, 0] < 360))
        assert np.all((model[:, 1:] >= 0) & (model[:, 1:] <= 1 + 1e-15))


@settings(max_examples=200, deadline=None)
@given(st.floats(-1e4, 1e4), st.integers(-5, 5), unit, unit)
def test_hue_wrap_property(hue, turns, s, v):
    a = hsv_to_rgb([hue, s, v])
    b = hsv_to_rgb([hue + 360.0 * turns, s, v])
    np.testing.assert_allclose(a, b, atol=1e-9)
    assert 0 <= wrap_hue(hue) < 360
