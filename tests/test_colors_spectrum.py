"""The spectrum: spectral colours, V(lambda), dominant wavelength and purity."""

import warnings

import numpy as np
import pytest

from shadekit.colors import (
    dominant_wavelength,
    excitation_purity,
    luminous_efficiency,
    rgb_to_hsv,
    rgb_to_xy,
    srgb_decode,
    srgb_encode,
    wavelength_to_rgb,
    wavelength_to_xy,
    wavelength_to_xyz,
)


def test_srgb_primaries_dominant_wavelengths():
    wl = dominant_wavelength(np.eye(3))
    print("dominant wavelength of sRGB red, green, blue:", wl)
    np.testing.assert_allclose(wl, [611, 549, 464], atol=1.0)
    assert np.all(excitation_purity(np.eye(3)) < 1)


def test_secondaries_and_purples():
    wl = dominant_wavelength([[0, 1, 1], [1, 1, 0], [1, 0, 1]])
    assert 485 < wl[0] < 495  # cyan
    assert 565 < wl[1] < 575  # yellow
    assert wl[2] < 0  # magenta is a purple: complementary wavelength, negative
    # Its complementary wavelength is green's side: the ray through white hits ~549.
    assert 540 < -wl[2] < 560


def test_round_trip_over_the_visible_range():
    nm = np.random.default_rng(0).uniform(400, 699, 20_000)
    for encoded in (True, False):
        back = dominant_wavelength(wavelength_to_rgb(nm, encoded=encoded), encoded=encoded)
        err = np.abs(back - nm).max()
        print(f"wavelength_to_rgb -> dominant_wavelength, 400-699 nm, encoded={encoded}: max error {err:.2g} nm")
        assert err < 1e-6
    # 699-700 nm: the tabulated chromaticity has stopped moving (to 7 digits).
    tail = np.linspace(699, 700, 11)
    assert np.abs(dominant_wavelength(wavelength_to_rgb(tail)) - tail).max() <= 1.01


def test_wavelengths_above_699_are_not_purples():
    nm = np.arange(699.0, 831.0)
    wl = dominant_wavelength(wavelength_to_rgb(nm))
    assert np.all(wl > 698.9) and np.all(wl <= 699.0)
    purity = excitation_purity(wavelength_to_rgb(nm, desaturate=False, encoded=False), encoded=False)
    np.testing.assert_allclose(purity, 1.0, atol=1e-3)


def test_wavelength_to_rgb_is_in_gamut_normalised_and_hue_preserving():
    nm = np.linspace(380, 780, 401)
    rgb = wavelength_to_rgb(nm)
    assert rgb.min() >= 0 and np.allclose(rgb.max(axis=1), 1)
    raw = wavelength_to_rgb(nm, desaturate=False, encoded=False)
    assert np.all(raw.min(axis=1) < 0)  # every spectral colour is outside sRGB
    # Adding white keeps the hexcone hue of the linear values.
    lin = wavelength_to_rgb(nm, encoded=False)
    raw_hue = rgb_to_hsv(raw - raw.min(axis=1, keepdims=True))[:, 0]
    np.testing.assert_allclose(rgb_to_hsv(lin)[:, 0], raw_hue, atol=1e-9)
    # The encoded values are the sRGB curve applied to the linear ones.
    np.testing.assert_allclose(srgb_decode(rgb), lin, atol=1e-12)


def test_monochromatic_purity_is_one():
    nm = np.linspace(380, 699, 200)
    mono = wavelength_to_rgb(nm, desaturate=False, encoded=False)
    np.testing.assert_allclose(excitation_purity(mono, encoded=False), 1.0, atol=1e-9)
    np.testing.assert_allclose(dominant_wavelength(mono, encoded=False), nm, atol=1e-6)


@pytest.mark.parametrize("grey", [0.0, 0.2, 0.5, 1.0])
def test_achromatic_has_nan_wavelength_and_zero_purity(grey):
    assert np.isnan(dominant_wavelength([grey] * 3))
    assert excitation_purity([grey] * 3) == 0.0


def test_purity_is_a_ratio_of_distances_along_the_ray():
    white = np.ones(3)
    red = np.array([1.0, 0.0, 0.0])
    # Adding white in linear light moves the colour straight towards white.
    for amount in (0.0, 0.5, 2.0):
        mix = red + amount * white
        wl = dominant_wavelength(mix, encoded=False)
        assert wl == pytest.approx(dominant_wavelength(red, encoded=False), abs=1e-9)
    p = excitation_purity([red, red + white, red + 3 * white], encoded=False)
    assert p[0] > p[1] > p[2] > 0


def test_nan_input_gives_nan_and_shapes_are_kept():
    assert np.isnan(dominant_wavelength([np.nan, 0.2, 0.1]))
    assert np.isnan(excitation_purity([np.nan, 0.2, 0.1]))
    rgb = np.random.default_rng(1).random((4, 5, 3))
    assert dominant_wavelength(rgb).shape == (4, 5)
    assert excitation_purity(rgb).shape == (4, 5)
    with pytest.raises(ValueError, match="rgb must have 3 channels"):
        dominant_wavelength([0.1, 0.2])
    with pytest.raises(TypeError, match="rgb must be real numbers"):
        dominant_wavelength(["red", "green", "blue"])
    with pytest.raises(TypeError, match="nm must be real numbers"):
        wavelength_to_rgb("550")


def test_luminous_efficiency_peaks_at_555():
    nm = np.arange(360.0, 831.0)
    v = luminous_efficiency(nm)
    assert nm[np.argmax(v)] == 555 and v.max() == pytest.approx(1.0)
    assert luminous_efficiency(507.5) == pytest.approx(0.5 * (luminous_efficiency(507) + luminous_efficiency(508)))
    # V(lambda) is the CIE 1931 y-bar (they are the same function by construction).
    np.testing.assert_allclose(v, wavelength_to_xyz(nm)[:, 1], atol=1e-3)


def test_outside_the_tables_is_nan():
    assert np.isnan(luminous_efficiency(300.0))
    assert np.all(np.isnan(wavelength_to_rgb([900.0, np.nan])))
    assert np.all(np.isnan(wavelength_to_xy(359.0)))


def test_srgb_curve_round_trip_and_white_point():
    x = np.linspace(-0.1, 1.2, 1001)
    np.testing.assert_allclose(srgb_decode(srgb_encode(x)), x, atol=1e-12)
    np.testing.assert_allclose(rgb_to_xy([1.0, 1.0, 1.0]), [0.3127, 0.3290], atol=1e-12)


def test_agrees_with_colour_science_where_it_is_right():  # colour-science needs scipy: in the test extra
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import colour

        xy = rgb_to_xy(np.eye(3))
        cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
        ref = colour.dominant_wavelength(xy, [0.3127, 0.3290], cmfs)[0]
    np.testing.assert_allclose(dominant_wavelength(np.eye(3)), ref, atol=0.5)


def test_right_where_colour_science_is_wrong():
    nm = np.array([700.0, 720.0, 800.0])
    rgb = wavelength_to_rgb(nm)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import colour

        cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
        theirs = colour.dominant_wavelength(rgb_to_xy(rgb), [0.3127, 0.3290], cmfs)[0]
    print("colour-science on 700, 720, 800 nm light:", theirs)
    ours = dominant_wavelength(rgb)
    assert np.all(ours > 698.9)  # spectral, not purple
    assert np.any(theirs < 0)  # the peer bug this guards against (purples above ~699 nm)
