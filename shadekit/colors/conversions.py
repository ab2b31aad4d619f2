"""Conversions between RGB and the CMY, YIQ, HSV (hexcone) and HLS (double hexcone) models.

Every function is a pure array function: colours are on the last axis
(``shape (..., 3)``), any leading shape is kept, float32 input gives float32
output and float64 (or integer / bool) input gives float64.  Inputs are never
clipped: the formulas are applied to whatever finite values come in, and each
docstring says what happens outside the nominal domain.  A NaN channel gives
NaN in the outputs that depend on it, never an error.

Hues are in degrees.  Any hue given to ``hsv_to_rgb`` / ``hls_to_rgb`` is
wrapped into [0, 360) first (-30 -> 330, 720 -> 0).  The hue of a grey
(R = G = B, including black and white) is undefined: it is NaN by default,
or the number passed as ``undefined_hue``.

References
----------
.. [1] A. R. Smith, "Color gamut transform pairs", SIGGRAPH '78, 12-19 (1978).
.. [2] J. D. Foley, A. van Dam, S. K. Feiner, J. F. Hughes, *Computer Graphics:
   Principles and Practice*, 2nd ed., section 13.3 (1990).
.. [3] Python's :mod:`colorsys` module (same hexcone formulas, hue in [0, 1)).
"""

from __future__ import annotations

import numpy as np

from ._validation import as_channels, as_float_array

__all__ = [
    "YIQ_COEFFICIENTS",
    "cmy_to_rgb",
    "hls_to_rgb",
    "hsv_to_rgb",
    "rgb_to_cmy",
    "rgb_to_hls",
    "rgb_to_hsv",
    "rgb_to_yiq",
    "wrap_hue",
    "yiq_to_rgb",
]


def _fcc_1953_matrix() -> np.ndarray:
    """RGB -> YIQ from the FCC 1953 defining equations (the set colorsys uses).

    Y = 0.30 R + 0.59 G + 0.11 B, I = 0.74 (R - Y) - 0.27 (B - Y),
    Q = 0.48 (R - Y) + 0.41 (B - Y).
    """
    y = np.array([0.30, 0.59, 0.11])
    r_minus_y = np.array([1.0, 0.0, 0.0]) - y
    b_minus_y = np.array([0.0, 0.0, 1.0]) - y
    i = 0.74 * r_minus_y - 0.27 * b_minus_y
    q = 0.48 * r_minus_y + 0.41 * b_minus_y
    return np.stack([y, i, q])


#: RGB -> YIQ matrices, rows Y, I, Q.  ``"fcc"``: the FCC 1953 defining
#: equations (Y = 0.30 R + 0.59 G + 0.11 B, I and Q from the 0.74 / 0.27 /
#: 0.48 / 0.41 weights of R - Y and B - Y), the set Python's colorsys uses.
#: ``"foley"``: the three-decimal matrix printed in Foley et al. (1990), eq.
#: 13.x, with Y = 0.299 R + 0.587 G + 0.114 B.  They differ by up to 0.003
#: per coefficient.
YIQ_COEFFICIENTS: dict[str, np.ndarray] = {
    "fcc": _fcc_1953_matrix(),
    "foley": np.array(
        [
            [0.299, 0.587, 0.114],
            [0.596, -0.275, -0.321],
            [0.212, -0.523, 0.311],
        ]
    ),
}
for _matrix in YIQ_COEFFICIENTS.values():
    _matrix.flags.writeable = False
_YIQ_INVERSES = {name: np.linalg.inv(m) for name, m in YIQ_COEFFICIENTS.items()}


def wrap_hue(hue):
    """Wrap hues in degrees into [0, 360).

    Parameters
    ----------
    hue : array_like, shape (...)
        Hue angles in degrees, any real value; NaN stays NaN.

    Returns
    -------
    numpy.ndarray, shape (...)
        ``hue`` modulo 360, guaranteed ``0 <= h < 360`` (a tiny negative such
        as -1e-15, whose modulo rounds to 360.0, gives 0).

    Notes
    -----
    ========== ==========================================
    Domain     any real number (degrees), NaN, +-inf
    Range      [0, 360), NaN where the input is NaN or infinite
    ========== ==========================================

    Examples
    --------
    >>> from shadekit.colors import wrap_hue
    >>> wrap_hue([-30.0, 720.0, 360.0, -1e-15, 45.0]).tolist()
    [330.0, 0.0, 0.0, 0.0, 45.0]
    """
    hue = as_float_array(hue, "hue")
    with np.errstate(invalid="ignore"):  # an infinite hue has no angle: NaN, as documented
        wrapped = np.mod(hue, 360)
    # np.mod(-1e-15, 360) rounds to 360.0: fold it back to 0.
    wrapped = np.where(wrapped >= 360, wrapped.dtype.type(0), wrapped)
    return wrapped


def _stack3(a, b, c, dtype) -> np.ndarray:
    out = np.empty(np.shape(a) + (3,), dtype=dtype)
    out[..., 0] = a
    out[..., 1] = b
    out[..., 2] = c
    return out


# --------------------------------------------------------------------- CMY


def rgb_to_cmy(rgb):
    """Convert RGB to CMY: ``[C, M, Y] = [1, 1, 1] - [R, G, B]``.

    Cyan is white minus red, magenta white minus green, yellow white minus
    blue: the subtractive primaries of inks on white paper.

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        R, G, B on the last axis.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        C, M, Y on the last axis, same floating dtype as ``rgb``.

    Raises
    ------
    ValueError
        If the last axis of ``rgb`` is not of length 3.
    TypeError
        If ``rgb`` is not real-numeric.

    Notes
    -----
    ========== ========= ======================================
    Domain     ``rgb``   [0, 1]; other values are not clipped
    Range      ``cmy``   [0, 1] for RGB in [0, 1]
    ========== ========= ======================================

    Examples
    --------
    >>> from shadekit.colors import rgb_to_cmy
    >>> rgb_to_cmy([1.0, 0.0, 0.0]).tolist()  # red -> no cyan, full magenta and yellow
    [0.0, 1.0, 1.0]
    """
    rgb = as_channels(rgb, "rgb")
    return 1 - rgb


def cmy_to_rgb(cmy):
    """Convert CMY to RGB: ``[R, G, B] = [1, 1, 1] - [C, M, Y]``.

    Parameters
    ----------
    cmy : array_like, shape (..., 3)
        C, M, Y on the last axis.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        R, G, B on the last axis, same floating dtype as ``cmy``.

    Raises
    ------
    ValueError
        If the last axis of ``cmy`` is not of length 3.
    TypeError
        If ``cmy`` is not real-numeric.

    Notes
    -----
    ========== ========= ======================================
    Domain     ``cmy``   [0, 1]; other values are not clipped
    Range      ``rgb``   [0, 1] for CMY in [0, 1]
    ========== ========= ======================================

    Examples
    --------
    >>> from shadekit.colors import cmy_to_rgb
    >>> cmy_to_rgb([1.0, 0.0, 1.0]).tolist()  # cyan ink + yellow ink = green
    [0.0, 1.0, 0.0]
    """
    cmy = as_channels(cmy, "cmy")
    return 1 - cmy


# --------------------------------------------------------------------- YIQ


def _yiq_matrix(coefficients: str, inverse: bool) -> np.ndarray:
    table = _YIQ_INVERSES if inverse else YIQ_COEFFICIENTS
    try:
        return table[coefficients]
    except (KeyError, TypeError):
        raise ValueError(
            f"coefficients must be one of {sorted(YIQ_COEFFICIENTS)}, got {coefficients!r}"
        ) from None


def rgb_to_yiq(rgb, *, coefficients: str = "fcc"):
    """Convert RGB to NTSC YIQ (luminance Y, chrominance I and Q).

    ``[Y, I, Q] = M @ [R, G, B]`` with ``M = YIQ_COEFFICIENTS[coefficients]``.

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        R, G, B on the last axis (gamma-corrected NTSC R'G'B' in the
        standard; here simply the device values).
    coefficients : {"fcc", "foley"}, default "fcc"
        ``"fcc"``: the FCC 1953 defining equations, Y = 0.30 R + 0.59 G +
        0.11 B, I = 0.74 (R - Y) - 0.27 (B - Y), Q = 0.48 (R - Y) + 0.41 (B - Y);
        this is the set :mod:`colorsys` uses, so the two agree to rounding
        (about 1e-16).  ``"foley"``: the three-decimal matrix of Foley et al.
        (Y = 0.299 R + 0.587 G + 0.114 B, I = 0.596 R - 0.275 G - 0.321 B,
        Q = 0.212 R - 0.523 G + 0.311 B); it differs from the FCC set by up
        to 0.003 per coefficient, so from colorsys by up to about 0.005.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        Y, I, Q on the last axis, same floating dtype as ``rgb``.

    Raises
    ------
    ValueError
        If the last axis is not of length 3 or ``coefficients`` is unknown.
    TypeError
        If ``rgb`` is not real-numeric.

    Notes
    -----
    ========== ======= =====================================================
    Domain     R, G, B [0, 1]; other values are not clipped (linear map)
    Range      Y       [0, 1]
               I       about [-0.60, 0.60] ("fcc": +-0.599)
               Q       about [-0.53, 0.53] ("fcc": +-0.525)
    ========== ======= =====================================================

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import rgb_to_yiq
    >>> np.round(rgb_to_yiq([1.0, 1.0, 1.0]), 12).tolist()  # white: no chrominance
    [1.0, 0.0, 0.0]
    >>> np.round(rgb_to_yiq([1.0, 0.0, 0.0]), 4).tolist()
    [0.3, 0.599, 0.213]
    """
    rgb = as_channels(rgb, "rgb")
    matrix = _yiq_matrix(coefficients, inverse=False).astype(rgb.dtype)
    return rgb @ matrix.T


def yiq_to_rgb(yiq, *, coefficients: str = "fcc"):
    """Convert NTSC YIQ to RGB, the exact inverse of :func:`rgb_to_yiq`.

    ``[R, G, B] = inv(M) @ [Y, I, Q]`` with the same ``coefficients`` choice.
    Unlike :func:`colorsys.yiq_to_rgb`, the result is **not clipped** to
    [0, 1]: YIQ triples outside the RGB cube give RGB outside [0, 1].

    Parameters
    ----------
    yiq : array_like, shape (..., 3)
        Y, I, Q on the last axis.
    coefficients : {"fcc", "foley"}, default "fcc"
        See :func:`rgb_to_yiq`.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        R, G, B on the last axis, same floating dtype as ``yiq``.

    Raises
    ------
    ValueError
        If the last axis is not of length 3 or ``coefficients`` is unknown.
    TypeError
        If ``yiq`` is not real-numeric.

    Notes
    -----
    ========== ======= ====================================================
    Domain     Y       [0, 1]
               I, Q    the image of the RGB cube (see :func:`rgb_to_yiq`)
    Range      R, G, B [0, 1] for YIQ from the cube; not clipped otherwise
    ========== ======= ====================================================

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import rgb_to_yiq, yiq_to_rgb
    >>> np.round(yiq_to_rgb(rgb_to_yiq([0.2, 0.4, 0.6])), 12).tolist()
    [0.2, 0.4, 0.6]
    """
    yiq = as_channels(yiq, "yiq")
    matrix = _yiq_matrix(coefficients, inverse=True).astype(yiq.dtype)
    return yiq @ matrix.T


# ------------------------------------------------------------- HSV and HLS


def _check_undefined_hue(undefined_hue) -> float:
    try:
        return float(undefined_hue)
    except (TypeError, ValueError):
        raise TypeError(
            f"undefined_hue must be a real number (NaN allowed), got {undefined_hue!r}"
        ) from None


def _hue_max_min(rgb: np.ndarray, undefined_hue: float):
    """Hexcone hue in degrees, max and min of the channels."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    dtype = rgb.dtype
    maxc = np.maximum(np.maximum(r, g), b)
    minc = np.minimum(np.minimum(r, g), b)
    chroma = maxc - minc
    # The sector whose primary is largest; ties go to R, then G (as colorsys).
    r_is_max = r == maxc
    g_is_max = ~r_is_max & (g == maxc)
    numerator = np.where(r_is_max, g - b, np.where(g_is_max, b - r, r - g))
    offset = np.where(r_is_max, dtype.type(0), np.where(g_is_max, dtype.type(120), dtype.type(240)))
    with np.errstate(divide="ignore", invalid="ignore"):
        hue = numerator * dtype.type(60)
        hue /= chroma  # 0/0 = NaN for greys
    hue += offset
    # Only the red sector can be negative (-60, 0); a tiny negative plus 360
    # rounds to 360.0, which is folded back to 0.
    hue = np.where(hue < 0, hue + dtype.type(360), hue)
    hue[hue >= 360] = 0
    if not np.isnan(undefined_hue):
        hue[chroma == 0] = undefined_hue
    return hue, maxc, minc, chroma


def rgb_to_hsv(rgb, *, undefined_hue: float = np.nan):
    """Convert RGB to HSV, Smith's hexcone model.

    V = max(R, G, B), S = (max - min) / max (0 where max <= 0), and H the
    angle around the hexcone in degrees: 0 red, 60 yellow, 120 green, 180
    cyan, 240 blue, 300 magenta.  The same formulas as :mod:`colorsys`,
    with the hue multiplied by 360.

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        R, G, B on the last axis.
    undefined_hue : float, default NaN
        Hue given to greys (R = G = B, so S = 0), where the hue is undefined.
        Pass ``0.0`` to get colorsys's convention.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        H (degrees), S, V on the last axis, same floating dtype as ``rgb``.

    Raises
    ------
    ValueError
        If the last axis of ``rgb`` is not of length 3.
    TypeError
        If ``rgb`` or ``undefined_hue`` is not real-numeric.

    Notes
    -----
    ========== ======= =========================================================
    Domain     R, G, B [0, 1]
    Range      H       [0, 360) degrees; ``undefined_hue`` (NaN) where S = 0
               S       [0, 1]
               V       [0, 1]
    ========== ======= =========================================================

    Outside the cube nothing is clipped: V = max can exceed 1, and a channel
    below 0 gives S slightly above 1 (a rounding residue such as -1e-17 gives
    S = 1 exactly in float64; it never raises).  Where max <= 0 (black, or
    all channels negative) S is 0.  A NaN channel gives H, S and V NaN.
    :func:`hsv_to_rgb` inverts this exactly (to rounding) wherever max > 0.

    Examples
    --------
    >>> from shadekit.colors import rgb_to_hsv
    >>> rgb_to_hsv([1.0, 0.5, 0.0]).tolist()  # orange
    [30.0, 1.0, 1.0]
    >>> rgb_to_hsv([[0.5, 0.5, 0.5], [0.0, 0.0, 0.0]]).tolist()  # greys: no hue
    [[nan, 0.0, 0.5], [nan, 0.0, 0.0]]
    >>> rgb_to_hsv([0.5, 0.5, 0.5], undefined_hue=0.0).tolist()
    [0.0, 0.0, 0.5]
    """
    rgb = as_channels(rgb, "rgb")
    undefined_hue = _check_undefined_hue(undefined_hue)
    hue, maxc, _, chroma = _hue_max_min(rgb, undefined_hue)
    # S = chroma / max where max > 0 (NaN propagates: ~(NaN <= 0) is True).
    saturation = np.zeros_like(maxc)
    np.divide(chroma, maxc, out=saturation, where=~(maxc <= 0))
    return _stack3(hue, saturation, maxc, rgb.dtype)


def rgb_to_hls(rgb, *, undefined_hue: float = np.nan):
    """Convert RGB to HLS, the double hexcone model (H, L, S order).

    L = (max + min) / 2, S = (max - min) / (1 - abs(2 L - 1)), that is
    (max - min) / (max + min) for L <= 0.5 and (max - min) / (2 - max - min)
    above, and H the same hexcone hue as :func:`rgb_to_hsv`, in degrees.
    Pure primaries and their complements sit at S = 1, L = 0.5.  The order
    H, L, S is the course's and colorsys's (colour-science uses H, S, L).

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        R, G, B on the last axis.
    undefined_hue : float, default NaN
        Hue given to greys (R = G = B, so S = 0). Pass ``0.0`` for colorsys's.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        H (degrees), L, S on the last axis, same floating dtype as ``rgb``.

    Raises
    ------
    ValueError
        If the last axis of ``rgb`` is not of length 3.
    TypeError
        If ``rgb`` or ``undefined_hue`` is not real-numeric.

    Notes
    -----
    ========== ======= =========================================================
    Domain     R, G, B [0, 1]
    Range      H       [0, 360) degrees; ``undefined_hue`` (NaN) where S = 0
               L       [0, 1]
               S       [0, 1]
    ========== ======= =========================================================

    Outside the cube nothing is clipped.  S is (max - min) divided by
    ``min(max + min, 2 - max - min)`` where that is positive; where it is
    <= 0 (L <= 0 or L >= 1: only possible with channels outside [0, 1], e.g.
    (-1e-17, -1e-17, 0)) S is 0 and the colour comes back from
    :func:`hls_to_rgb` as the grey of the same L.  A NaN channel gives NaN.

    Examples
    --------
    >>> from shadekit.colors import rgb_to_hls
    >>> rgb_to_hls([1.0, 0.0, 0.0]).tolist()  # pure red: L = 0.5, S = 1
    [0.0, 0.5, 1.0]
    >>> rgb_to_hls([0.0, 0.5, 0.5]).tolist()  # dark cyan
    [180.0, 0.25, 1.0]
    """
    rgb = as_channels(rgb, "rgb")
    undefined_hue = _check_undefined_hue(undefined_hue)
    hue, maxc, minc, chroma = _hue_max_min(rgb, undefined_hue)
    total = maxc + minc
    lightness = total / 2
    # 2 - max - min rather than 2 - (max + min): the same rounding as colorsys.
    denominator = np.minimum(total, (2 - maxc) - minc)
    saturation = np.zeros_like(maxc)
    np.divide(chroma, denominator, out=saturation, where=~(denominator <= 0))
    return _stack3(hue, lightness, saturation, rgb.dtype)


def _prepare_hue(hue: np.ndarray, chroma: np.ndarray):
    """Wrapped hue / 60 in [0, 6) and the mask of undefined hues of colours."""
    nan_hue = np.isnan(hue)
    bad = None
    if nan_hue.any():
        # A NaN hue is "undefined": harmless for a grey (chroma 0), NaN otherwise.
        bad = nan_hue & (chroma != 0)
        hue = np.where(nan_hue, hue.dtype.type(0), hue)
    sector = wrap_hue(hue) / 60
    return sector, bad


def hsv_to_rgb(hsv):
    """Convert HSV (hexcone, H in degrees) to RGB.

    With C = V S and k = (n + H / 60) mod 6, each channel is
    ``V - C * clip(min(k, 4 - k), 0, 1)`` for n = 5 (R), 3 (G), 1 (B):
    the same colours as colorsys's sector formula.

    Parameters
    ----------
    hsv : array_like, shape (..., 3)
        H (degrees, any value: wrapped into [0, 360)), S, V on the last axis.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        R, G, B on the last axis, same floating dtype as ``hsv``.

    Raises
    ------
    ValueError
        If the last axis of ``hsv`` is not of length 3.
    TypeError
        If ``hsv`` is not real-numeric.

    Notes
    -----
    ========== ======= =========================================================
    Domain     H       any real (degrees), wrapped: -30 -> 330, 720 -> 0;
                       NaN allowed where S = 0 (grey)
               S       [0, 1]
               V       [0, 1]
    Range      R, G, B [0, 1]
    ========== ======= =========================================================

    S and V are not clipped: S > 1 or V > 1 extend the formulas linearly
    and give channels outside [0, 1].  A NaN hue with S = 0 (or V = 0)
    gives the grey (V, V, V); a NaN hue with a non-zero chroma V S gives NaN.

    Examples
    --------
    >>> from shadekit.colors import hsv_to_rgb
    >>> hsv_to_rgb([[60.0, 1.0, 1.0], [-120.0, 1.0, 1.0], [720.0, 1.0, 0.5]]).tolist()
    [[1.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.5, 0.0, 0.0]]
    >>> hsv_to_rgb([float("nan"), 0.0, 0.25]).tolist()  # a grey's undefined hue
    [0.25, 0.25, 0.25]
    """
    hsv = as_channels(hsv, "hsv")
    dtype = hsv.dtype
    hue, saturation, value = hsv[..., 0], hsv[..., 1], hsv[..., 2]
    chroma = value * saturation
    sector, bad = _prepare_hue(hue, chroma)
    out = np.empty(hsv.shape, dtype=dtype)
    six = dtype.type(6)
    for channel, n in enumerate((5, 3, 1)):
        k = sector + dtype.type(n)
        k = np.where(k >= six, k - six, k)
        ramp = np.clip(np.minimum(k, 4 - k), 0, 1)
        out[..., channel] = value - chroma * ramp
    if bad is not None:
        out[bad] = np.nan
    return out


def hls_to_rgb(hls):
    """Convert HLS (double hexcone, H in degrees, H L S order) to RGB.

    With a = S min(L, 1 - L) and k = (n + H / 30) mod 12, each channel is
    ``L - a * clip(min(k - 3, 9 - k), -1, 1)`` for n = 0 (R), 8 (G), 4 (B):
    the same colours as colorsys's ``hls_to_rgb``.

    Parameters
    ----------
    hls : array_like, shape (..., 3)
        H (degrees, any value: wrapped into [0, 360)), L, S on the last axis.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        R, G, B on the last axis, same floating dtype as ``hls``.

    Raises
    ------
    ValueError
        If the last axis of ``hls`` is not of length 3.
    TypeError
        If ``hls`` is not real-numeric.

    Notes
    -----
    ========== ======= =========================================================
    Domain     H       any real (degrees), wrapped: -30 -> 330, 720 -> 0;
                       NaN allowed where S = 0 (grey)
               L       [0, 1]
               S       [0, 1]
    Range      R, G, B [0, 1]
    ========== ======= =========================================================

    L and S are not clipped: S > 1 gives channels outside [0, 1]; for L
    outside [0, 1] the chroma 2 a is negative and the result is the
    formula's extension, not a meaningful colour.  A NaN hue with zero
    chroma gives the grey (L, L, L); with non-zero chroma it gives NaN.

    Examples
    --------
    >>> from shadekit.colors import hls_to_rgb
    >>> hls_to_rgb([[0.0, 0.5, 1.0], [180.0, 0.25, 1.0], [-60.0, 0.75, 1.0]]).tolist()
    [[1.0, 0.0, 0.0], [0.0, 0.5, 0.5], [1.0, 0.5, 1.0]]
    """
    hls = as_channels(hls, "hls")
    dtype = hls.dtype
    hue, lightness, saturation = hls[..., 0], hls[..., 1], hls[..., 2]
    half_chroma = saturation * np.minimum(lightness, 1 - lightness)
    sector, bad = _prepare_hue(hue, half_chroma)
    twelfth = sector * 2  # H / 30 in [0, 12)
    out = np.empty(hls.shape, dtype=dtype)
    twelve = dtype.type(12)
    for channel, n in enumerate((0, 8, 4)):
        k = twelfth + dtype.type(n)
        k = np.where(k >= twelve, k - twelve, k)
        ramp = np.clip(np.minimum(k - 3, 9 - k), -1, 1)
        out[..., channel] = lightness - half_chroma * ramp
    if bad is not None:
        out[bad] = np.nan
    return out
