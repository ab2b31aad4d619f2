"""Interpolating two colours in a chosen colour model, and complementary colours.

Interpolating in RGB, CMY or YIQ gives the same colours (to rounding): the
three are affine images of one another, and straight lines map to straight
lines.  HSV and HLS are not affine: the path bends round the hexcone and the
midpoint differs.  The course's example: red and green halfway in RGB give
(0.5, 0.5, 0), which is HSV (60, 1, 0.5); halfway in HSV gives HSV (60, 1, 1)
= (1, 1, 0), a yellow twice as bright.
"""

from __future__ import annotations

import numpy as np

from ._validation import as_channels, as_float_array, result_dtype
from .conversions import (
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

__all__ = ["COMPLEMENT_SPACES", "INTERPOLATION_SPACES", "complement", "interpolate"]

#: The colour models :func:`interpolate` accepts, each with its pair of
#: conversions (from RGB, to RGB).
INTERPOLATION_SPACES = {
    "rgb": (None, None),
    "cmy": (rgb_to_cmy, cmy_to_rgb),
    "yiq": (rgb_to_yiq, yiq_to_rgb),
    "hsv": (rgb_to_hsv, hsv_to_rgb),
    "hls": (rgb_to_hls, hls_to_rgb),
}

#: The models :func:`complement` accepts.
COMPLEMENT_SPACES = ("rgb", "hsv")


def _check_space(space, allowed, name="space") -> str:
    if not isinstance(space, str) or space.lower() not in allowed:
        raise ValueError(f"{name} must be one of {list(allowed)}, got {space!r}")
    return space.lower()


def _near_grey(rgb):
    """True where max - min of the RGB channels is below 1e-12 of their size (grey up to rounding)."""
    chroma = rgb.max(axis=-1) - rgb.min(axis=-1)
    return chroma <= 1e-12 * np.maximum(np.abs(rgb).max(axis=-1), np.finfo(np.float64).tiny)


def _shorter_arc(hue1, hue2):
    """Signed hue step from ``hue1`` to ``hue2`` along the shorter arc, in (-180, 180].

    Hues exactly opposite (180 degrees apart) go the increasing-hue way (+180).
    A NaN (undefined, grey) hue borrows the other endpoint's hue, so its step is 0.
    """
    start = np.where(np.isnan(hue1), hue2, hue1)
    end = np.where(np.isnan(hue2), start, hue2)
    start = np.where(np.isnan(start), end, start)
    # Both grey: the hue is irrelevant (S = 0 at both ends); use 0.
    start = np.where(np.isnan(start), start.dtype.type(0), start)
    end = np.where(np.isnan(end), start, end)
    step = np.mod(end - start, 360)
    step = np.where(step > 180, step - 360, step)
    return start, step


def interpolate(c1, c2, t, space: str = "rgb"):
    """Interpolate between two RGB colours in the colour model ``space``.

    Both colours are converted to ``space``, blended as
    ``(1 - t) * a + t * b`` channel by channel, and converted back to RGB.
    In HSV and HLS the hue takes the shorter way round the hexcone, and a
    grey endpoint (undefined hue) borrows the hue of the other endpoint, so
    red -> white passes through pinks and not through green.

    Parameters
    ----------
    c1, c2 : array_like, shape (..., 3)
        The endpoint colours, RGB on the last axis; leading shapes broadcast.
    t : float or array_like, shape (...)
        Blend parameter: 0 gives ``c1``, 1 gives ``c2``; it broadcasts
        against the leading shape of ``c1`` and ``c2``.  Values outside
        [0, 1] extrapolate (not clipped).
    space : {"rgb", "hsv", "hls", "cmy", "yiq"}, default "rgb"
        The model the blend is linear in.  "cmy" and "yiq" are affine maps of
        RGB, so they give the RGB result up to rounding.

    Returns
    -------
    numpy.ndarray, shape broadcast(c1[..., 0], c2[..., 0], t) + (3,)
        RGB colours on the last axis; float32 if both colours are float32 and
        ``t`` is a scalar or float32.

    Raises
    ------
    ValueError
        If a colour's last axis is not 3, ``space`` is unknown, or the
        shapes do not broadcast.
    TypeError
        If an input is not real-numeric.

    Notes
    -----
    ========== ======= =========================================================
    Domain     c1, c2  RGB in [0, 1]
               t       [0, 1] (other values extrapolate)
    Range      RGB     [0, 1] for t in [0, 1]
    ========== ======= =========================================================

    Hues exactly 180 degrees apart are interpolated in the direction of
    increasing hue.  If both endpoints are grey the hue is irrelevant.

    Examples
    --------
    >>> from shadekit.colors import interpolate, rgb_to_hsv
    >>> red, green = [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]
    >>> interpolate(red, green, 0.5).tolist()
    [0.5, 0.5, 0.0]
    >>> rgb_to_hsv(interpolate(red, green, 0.5)).tolist()
    [60.0, 1.0, 0.5]
    >>> interpolate(red, green, 0.5, space="hsv").tolist()
    [1.0, 1.0, 0.0]
    >>> interpolate(red, green, [0.0, 0.25, 1.0], space="hsv").tolist()
    [[1.0, 0.0, 0.0], [1.0, 0.5, 0.0], [0.0, 1.0, 0.0]]
    """
    space = _check_space(space, INTERPOLATION_SPACES)
    c1 = as_channels(c1, "c1")
    c2 = as_channels(c2, "c2")
    t = as_float_array(t, "t")
    # A scalar t (e.g. a Python float) does not change the colours' dtype.
    dtype = np.result_type(c1.dtype, c2.dtype)
    if t.ndim > 0:
        dtype = np.result_type(dtype, result_dtype(t.dtype))
    c1, c2, t = c1.astype(dtype, copy=False), c2.astype(dtype, copy=False), t.astype(dtype)
    try:
        shape = np.broadcast_shapes(c1.shape[:-1], c2.shape[:-1], t.shape)
    except ValueError:
        raise ValueError(
            f"c1 {c1.shape}, c2 {c2.shape} and t {t.shape} do not broadcast: t must "
            f"broadcast against the colours' leading shapes"
        ) from None
    to_space, from_space = INTERPOLATION_SPACES[space]
    weight = t[..., None]
    if to_space is None:
        return np.broadcast_to((1 - weight) * c1 + weight * c2, shape + (3,)).copy()
    a = to_space(c1)
    b = to_space(c2)
    blended = (1 - weight) * a + weight * b
    if space in ("hsv", "hls"):
        # A colour within rounding of grey has a meaningless hue (1e-16 of chroma can
        # give any hue): treat it as grey so it borrows the other endpoint's hue.
        start, step = _shorter_arc(np.where(_near_grey(c1), np.nan, a[..., 0]),
                                   np.where(_near_grey(c2), np.nan, b[..., 0]))
        blended[..., 0] = wrap_hue(start + t * step)
    return np.broadcast_to(from_space(blended), shape + (3,)).copy()


def complement(rgb, space: str = "rgb"):
    """The complementary colour of ``rgb``.

    ``space="rgb"``: white minus the colour, ``[1, 1, 1] - [R, G, B]`` (the
    colour that added to it gives white: red + cyan = white).
    ``space="hsv"``: the hexcone's opposite hue, H + 180 with S and V kept.
    The two agree on the hexcone's rim (S = 1 and V = 1, e.g. red -> cyan)
    and differ elsewhere: HSV keeps the brightness (V = max(R, G, B)) and
    saturation, while white minus a dark colour is a light one.  (Rotating
    the hue in HLS gives the same RGB as in HSV: both keep max and min.)

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        RGB colours on the last axis.
    space : {"rgb", "hsv"}, default "rgb"
        Which complement.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        RGB complements, same floating dtype as ``rgb``.  A grey's HSV
        complement is the grey itself (no hue to turn); its RGB complement
        is 1 minus it (black <-> white).

    Raises
    ------
    ValueError
        If the last axis is not 3 or ``space`` is unknown.
    TypeError
        If ``rgb`` is not real-numeric.

    Notes
    -----
    ========== ======= =========================================================
    Domain     rgb     [0, 1]
    Range      rgb     [0, 1]
    ========== ======= =========================================================

    Examples
    --------
    >>> from shadekit.colors import complement
    >>> complement([1.0, 0.0, 0.0]).tolist()  # red -> cyan
    [0.0, 1.0, 1.0]
    >>> complement([0.5, 0.0, 0.0]).tolist()  # dark red -> light cyan
    [0.5, 1.0, 1.0]
    >>> complement([0.5, 0.0, 0.0], space="hsv").tolist()  # dark red -> dark cyan
    [0.0, 0.5, 0.5]
    """
    space = _check_space(space, COMPLEMENT_SPACES)
    rgb = as_channels(rgb, "rgb")
    if space == "rgb":
        return 1 - rgb
    hsv = rgb_to_hsv(rgb)
    hsv[..., 0] += 180
    return hsv_to_rgb(hsv)
