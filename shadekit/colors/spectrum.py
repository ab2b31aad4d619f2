"""The visible spectrum: spectral colours, luminous efficiency, dominant wavelength and purity.

Data (from colour-science, loaded on first use):

- the CIE 1931 2 degree colour matching functions x-bar, y-bar, z-bar,
  360-830 nm at 1 nm (``colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]``);
- the CIE 1924 photopic luminous efficiency V(lambda), peak 1 at 555 nm
  (``colour.colorimetry.SDS_LEFS_PHOTOPIC["CIE 1924 Photopic Standard Observer"]``);
- the sRGB primaries and D65 white point (IEC 61966-2-1), from which the
  RGB <-> XYZ matrices are computed, so RGB (1, 1, 1) is exactly D65.

Between the 1 nm samples the tables are interpolated linearly in
wavelength.  Wavelengths outside 360-830 nm have no data: NaN comes out.

"RGB" here means sRGB.  Functions that take or return RGB say whether the
values are *encoded* (the usual 0-1 pixel values, with the sRGB transfer
curve, ``encoded=True``, the default) or *linear* (proportional to light,
``encoded=False``).  Chromaticity needs linear values, so encoded input is
decoded first.

Dominant wavelength and excitation purity are read off the CIE 1931 xy
chromaticity diagram: the ray from the white point (D65) through the
colour meets the spectral locus at the dominant wavelength; excitation
purity is the distance white -> colour over the distance white -> locus
(0 for white and greys, 1 on the locus).  A ray that meets the line of
purples instead has no dominant wavelength: the colour is reported by its
**complementary wavelength as a negative number** (the wavelength hit by the
ray in the opposite direction), the convention of CIE 15 and colour-science,
and its purity is measured to the line of purples.

From 699 nm on the CIE 1931 chromaticity no longer changes (x = 0.73469,
y = 0.26531 to seven digits, all the way to 830 nm): light of
699-830 nm has one colour, and its dominant wavelength is reported as
699 nm, the shortest wavelength with that chromaticity.  It is never
reported as a purple (colour-science's ``dominant_wavelength`` does that
above about 699 nm).

References
----------
.. [1] CIE 15:2004, *Colorimetry*, 3rd ed., section 9.1 (dominant wavelength,
   excitation purity).
.. [2] IEC 61966-2-1:1999, sRGB.
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass

import numpy as np

from ._validation import as_channels, as_float_array

__all__ = [
    "dominant_wavelength",
    "excitation_purity",
    "luminous_efficiency",
    "rgb_to_xy",
    "srgb_decode",
    "srgb_encode",
    "wavelength_to_rgb",
    "wavelength_to_xy",
    "wavelength_to_xyz",
]

#: Chromaticity distance from the white point below which a colour is
#: achromatic (dominant wavelength NaN, purity 0).
ACHROMATIC_TOLERANCE = 1e-9

# An angle step (radians, seen from the white point) below this is not a move
# along the spectral locus but noise in the tabulated data (~1e-7 above 700 nm).
_LOCUS_ANGLE_EPS = 1e-6
_ANGLE_SLACK = 1e-9


def _import_colour():
    """Import colour-science without its "SciPy is not installed" usage warning."""
    print_options = np.get_printoptions()  # colour-science switches numpy to legacy printing on import
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r'.*"SciPy" related API features')
        import colour  # noqa: PLC0415
        import colour.colorimetry  # noqa: PLC0415
    np.set_printoptions(**print_options)
    return colour


@dataclass(frozen=True)
class _Tables:
    wavelengths: np.ndarray  # (N,) nm, 1 nm steps
    cmfs: np.ndarray  # (N, 3) x-bar, y-bar, z-bar
    v_lambda: np.ndarray  # (N,)
    rgb_to_xyz: np.ndarray  # (3, 3), linear sRGB -> XYZ
    xyz_to_rgb: np.ndarray  # (3, 3)
    white_xy: np.ndarray  # (2,)
    # The spectral locus as used for dominant wavelength: only points where
    # it moves round the white point, ordered by increasing angle (i.e. by
    # decreasing wavelength).
    locus_angle: np.ndarray  # (M,)
    locus_xy: np.ndarray  # (M, 2)
    locus_sum: np.ndarray  # (M,) X + Y + Z, for the projective interpolation
    locus_nm: np.ndarray  # (M,)
    reference_direction: np.ndarray  # (2,) unit vector white -> 555 nm
    angle_min: np.ndarray  # scalar: smallest angle of any tabulated wavelength
    angle_max: np.ndarray  # scalar: largest


@functools.cache
def _tables() -> _Tables:
    colour = _import_colour()
    cmfs_sd = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    wavelengths = np.asarray(cmfs_sd.wavelengths, dtype=np.float64)
    cmfs = np.asarray(cmfs_sd.values, dtype=np.float64)
    lef = colour.colorimetry.SDS_LEFS_PHOTOPIC["CIE 1924 Photopic Standard Observer"]
    v_lambda = np.interp(wavelengths, np.asarray(lef.wavelengths), np.asarray(lef.values))

    srgb = colour.RGB_COLOURSPACES["sRGB"]
    rgb_to_xyz = np.asarray(
        colour.normalised_primary_matrix(srgb.primaries, srgb.whitepoint), dtype=np.float64
    )
    xyz_to_rgb = np.linalg.inv(rgb_to_xyz)
    white_xyz = rgb_to_xyz.sum(axis=1)
    white_xy = white_xyz[:2] / white_xyz.sum()

    xy = cmfs[:, :2] / cmfs.sum(axis=1, keepdims=True)
    offsets = xy - white_xy
    peak = int(np.argmin(np.abs(wavelengths - 555.0)))
    reference = offsets[peak] / np.hypot(*offsets[peak])
    angle = _signed_angle(reference, offsets)  # decreases with wavelength

    keep = [peak]
    for i in range(peak + 1, len(wavelengths)):  # towards the red end
        if angle[i] < angle[keep[-1]] - _LOCUS_ANGLE_EPS:
            keep.append(i)
    low = [peak]
    for i in range(peak - 1, -1, -1):  # towards the violet end
        if angle[i] > angle[low[-1]] + _LOCUS_ANGLE_EPS:
            low.append(i)
    order = np.array(keep[::-1] + low[1:])  # decreasing wavelength: increasing angle
    frozen = [
        np.ascontiguousarray(a)
        for a in (angle[order], xy[order], cmfs[order].sum(axis=1), wavelengths[order])
    ]
    for a in (wavelengths, cmfs, v_lambda, rgb_to_xyz, xyz_to_rgb, white_xy, *frozen):
        a.flags.writeable = False
    return _Tables(
        wavelengths,
        cmfs,
        v_lambda,
        rgb_to_xyz,
        xyz_to_rgb,
        white_xy,
        *frozen,
        reference_direction=reference,
        angle_min=angle.min(),
        angle_max=angle.max(),
    )


def _signed_angle(reference: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """Angle from ``reference`` (2,) to ``vectors`` (..., 2), in (-pi, pi]."""
    cross = reference[0] * vectors[..., 1] - reference[1] * vectors[..., 0]
    dot = reference[0] * vectors[..., 0] + reference[1] * vectors[..., 1]
    return np.arctan2(cross, dot)


# ------------------------------------------------------------ sRGB encoding


def srgb_encode(linear):
    """Apply the sRGB transfer function (linear light -> encoded pixel values).

    ``12.92 x`` for ``x <= 0.0031308``, ``1.055 x**(1/2.4) - 0.055`` above
    (IEC 61966-2-1).

    Parameters
    ----------
    linear : array_like, shape (...)
        Linear sRGB values, any shape (channels are independent).

    Returns
    -------
    numpy.ndarray, shape (...)
        Encoded values; same floating dtype as ``linear``.

    Notes
    -----
    ========== ===================================================
    Domain     [0, 1]; negatives use the linear segment, values
               above 1 the power segment (not clipped)
    Range      [0, 1]
    ========== ===================================================

    Examples
    --------
    >>> from shadekit.colors import srgb_encode
    >>> [round(v, 4) for v in srgb_encode([0.0, 0.0031308, 0.18, 1.0]).tolist()]
    [0.0, 0.0404, 0.4614, 1.0]
    """
    x = as_float_array(linear, "linear")
    with np.errstate(invalid="ignore"):
        power = 1.055 * np.power(np.maximum(x, 0), 1 / 2.4) - 0.055
    return np.where(x <= 0.0031308, 12.92 * x, power).astype(x.dtype, copy=False)


def srgb_decode(encoded):
    """Invert the sRGB transfer function (encoded pixel values -> linear light).

    ``x / 12.92`` for ``x <= 0.04045``, ``((x + 0.055) / 1.055)**2.4`` above.

    Parameters
    ----------
    encoded : array_like, shape (...)
        Encoded sRGB values, any shape.

    Returns
    -------
    numpy.ndarray, shape (...)
        Linear values; same floating dtype as ``encoded``.

    Notes
    -----
    ========== ===================================================
    Domain     [0, 1]; negatives use the linear segment, values
               above 1 the power segment (not clipped)
    Range      [0, 1]
    ========== ===================================================

    Examples
    --------
    >>> from shadekit.colors import srgb_decode
    >>> [round(v, 4) for v in srgb_decode([0.0, 0.5, 1.0]).tolist()]
    [0.0, 0.214, 1.0]
    """
    x = as_float_array(encoded, "encoded")
    power = np.power((np.maximum(x, 0.04045) + 0.055) / 1.055, 2.4)
    return np.where(x <= 0.04045, x / 12.92, power).astype(x.dtype, copy=False)


# ----------------------------------------------------------- the spectrum


def _interp_table(nm, table: np.ndarray) -> np.ndarray:
    """Linear interpolation of a (N,) or (N, k) table at ``nm``; NaN outside."""
    tables = _tables()
    nm = np.asarray(nm, dtype=np.float64)
    grid = tables.wavelengths
    outside = ~((nm >= grid[0]) & (nm <= grid[-1]))  # NaN counts as outside
    if table.ndim == 1:
        return np.where(outside, np.nan, np.interp(nm, grid, table))
    result = np.stack([np.interp(nm, grid, table[:, k]) for k in range(table.shape[1])], axis=-1)
    return np.where(outside[..., None], np.nan, result)


def _wavelength_array(nm) -> np.ndarray:
    return as_float_array(nm, "nm")


def wavelength_to_xyz(nm):
    """CIE 1931 tristimulus values (x-bar, y-bar, z-bar) of unit-power monochromatic light.

    Parameters
    ----------
    nm : float or array_like, shape (...)
        Wavelengths in nanometres.

    Returns
    -------
    numpy.ndarray, shape (..., 3), float64
        X, Y, Z: the CIE 1931 2 degree colour matching functions, linearly
        interpolated between the 1 nm samples; NaN outside 360-830 nm.

    Notes
    -----
    ========== ================================================
    Domain     nm in [360, 830]; NaN outside (and for NaN)
    Range      X in [0, 1.06], Y in [0, 1], Z in [0, 1.78]
    ========== ================================================

    Examples
    --------
    >>> from shadekit.colors import wavelength_to_xyz
    >>> [round(v, 4) for v in wavelength_to_xyz(555.0).tolist()]
    [0.5121, 1.0, 0.0057]
    """
    nm = _wavelength_array(nm)
    return _interp_table(nm, _tables().cmfs)


def wavelength_to_xy(nm):
    """CIE 1931 xy chromaticity of monochromatic light: the spectral locus.

    Parameters
    ----------
    nm : float or array_like, shape (...)
        Wavelengths in nanometres.

    Returns
    -------
    numpy.ndarray, shape (..., 2), float64
        x, y; NaN outside 360-830 nm.

    Notes
    -----
    ========== ================================================
    Domain     nm in [360, 830]; NaN outside
    Range      x in [0.0036, 0.7347], y in [0.0048, 0.8338]
    ========== ================================================

    Examples
    --------
    >>> from shadekit.colors import wavelength_to_xy
    >>> [round(v, 4) for v in wavelength_to_xy(700.0).tolist()]
    [0.7347, 0.2653]
    """
    xyz = wavelength_to_xyz(nm)
    return xyz[..., :2] / xyz.sum(axis=-1, keepdims=True)


def luminous_efficiency(nm):
    """The CIE 1924 photopic luminous efficiency function V(lambda).

    How bright the eye finds light of each wavelength for the same power,
    relative to the peak (1 at 555 nm, yellow-green).

    Parameters
    ----------
    nm : float or array_like, shape (...)
        Wavelengths in nanometres.

    Returns
    -------
    numpy.ndarray, shape (...), float64
        V(lambda) in [0, 1], linearly interpolated between the 1 nm samples;
        NaN outside 360-830 nm.

    Notes
    -----
    ========== ================================================
    Domain     nm in [360, 830]; NaN outside
    Range      [0, 1], 1 at 555 nm
    ========== ================================================

    Examples
    --------
    >>> from shadekit.colors import luminous_efficiency
    >>> [round(v, 4) for v in luminous_efficiency([450.0, 555.0, 650.0]).tolist()]
    [0.038, 1.0, 0.107]
    """
    nm = _wavelength_array(nm)
    return _interp_table(nm, _tables().v_lambda)


#: Ways :func:`wavelength_to_rgb` brings a spectral colour into the sRGB gamut.
GAMUT_MAPPINGS = ("add_white", "clip")


def wavelength_to_rgb(nm, *, encoded: bool = True, desaturate: bool = True, gamut: str = "add_white"):
    """The sRGB colour of monochromatic light, by the colorimetric route.

    1. **CMFs -> XYZ**: the CIE 1931 colour matching functions at ``nm``.
    2. **XYZ -> linear sRGB** with the sRGB matrix (D65 white).  Every
       spectral colour lies outside the sRGB triangle, so at least one
       channel is negative.
    3. **Into gamut** (``desaturate=True``), by ``gamut``:

       - ``"add_white"`` (default, colorimetrically faithful): subtract the most
         negative channel from all three, i.e. add the least amount of D65 white
         that brings the colour into gamut.  The chromaticity moves straight
         towards the white point, so hue and dominant wavelength are unchanged;
         only purity is lost.  Two consequences look like bugs and are not: the
         channel that is most negative changes near 465, 550 and 612 nm, so the
         strip's slope changes there (seams); and above about 611 nm (the
         dominant wavelength of the sRGB red primary) the colours of that
         dominant wavelength inside sRGB lie between red and magenta, so the
         strip turns pink-crimson instead of staying red.
       - ``"clip"`` (the common display choice): set negative channels to 0.
         The colour moves to the nearest gamut edge along the channel axes, not
         toward white: hues shift (every wavelength above ~611 nm becomes pure
         red, 490-510 nm cyan), but the strip reads as the rainbow one expects.

       With ``desaturate=False`` the negative channels are kept.
    4. **Normalise**: divide by the largest channel, so each wavelength gets
       the brightest colour of its chromaticity (max channel = 1).  The
       brightness the eye would see for equal power is V(lambda) (see
       :func:`luminous_efficiency`), not encoded here.
    5. **Encode** with the sRGB transfer curve (``encoded=True``, for
       display) or leave linear (``encoded=False``).

    No piecewise-linear approximation is used.

    Parameters
    ----------
    nm : float or array_like, shape (...)
        Wavelengths in nanometres.
    encoded : bool, default True
        Return sRGB-encoded values (True) or linear sRGB (False).
    desaturate : bool, default True
        Bring the colour into gamut (step 3).
    gamut : {"add_white", "clip"}, default "add_white"
        How (step 3); see above.

    Returns
    -------
    numpy.ndarray, shape (..., 3), float64
        R, G, B; NaN outside 360-830 nm.

    Notes
    -----
    ========== ================================================================
    Domain     nm in [360, 830]; NaN outside (and for NaN)
    Range      RGB in [0, 1] with ``desaturate=True``, max channel 1; with
               ``desaturate=False`` some channel is negative
    ========== ================================================================

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import wavelength_to_rgb, dominant_wavelength
    >>> rgb = wavelength_to_rgb([450.0, 520.0, 580.0, 650.0])
    >>> np.round(rgb, 3).tolist()
    [[0.435, 0.0, 1.0], [0.0, 1.0, 0.661], [1.0, 0.732, 0.0], [1.0, 0.0, 0.317]]
    >>> np.round(dominant_wavelength(rgb), 6).tolist()  # adding white keeps the hue
    [450.0, 520.0, 580.0, 650.0]
    >>> np.round(wavelength_to_rgb([650.0], gamut="clip"), 3).tolist()  # clipping: pure red, hue moved
    [[1.0, 0.0, 0.0]]
    """
    if gamut not in GAMUT_MAPPINGS:
        raise ValueError(f"gamut must be one of {GAMUT_MAPPINGS}, got {gamut!r}")
    tables = _tables()
    rgb = wavelength_to_xyz(nm) @ tables.xyz_to_rgb.T
    if desaturate and gamut == "add_white":
        rgb -= np.minimum(rgb.min(axis=-1, keepdims=True), 0)
    elif desaturate:
        rgb = np.maximum(rgb, 0)
    rgb /= rgb.max(axis=-1, keepdims=True)
    return srgb_encode(rgb) if encoded else rgb


# ------------------------------------------------ chromaticity and purity


def _linear_rgb(rgb, encoded: bool) -> np.ndarray:
    rgb = as_channels(rgb, "rgb").astype(np.float64, copy=False)
    return srgb_decode(rgb) if encoded else rgb


def rgb_to_xy(rgb, *, encoded: bool = True):
    """CIE 1931 xy chromaticity of sRGB colours.

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        sRGB colours on the last axis.
    encoded : bool, default True
        Whether ``rgb`` is sRGB-encoded (decoded first) or linear.

    Returns
    -------
    numpy.ndarray, shape (..., 2), float64
        x, y; NaN for black (X + Y + Z = 0).

    Raises
    ------
    ValueError
        If the last axis of ``rgb`` is not of length 3.
    TypeError
        If ``rgb`` is not real-numeric.

    Notes
    -----
    ========== =========================================================
    Domain     RGB in [0, 1]
    Range      xy inside the sRGB triangle; D65 (0.3127, 0.3290) for greys
    ========== =========================================================

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import rgb_to_xy
    >>> np.round(rgb_to_xy([[1.0, 0.0, 0.0], [1.0, 1.0, 1.0]]), 4).tolist()
    [[0.64, 0.33], [0.3127, 0.329]]
    """
    xyz = _linear_rgb(rgb, encoded) @ _tables().rgb_to_xyz.T
    with np.errstate(invalid="ignore", divide="ignore"):
        return xyz[..., :2] / xyz.sum(axis=-1, keepdims=True)


@dataclass(frozen=True)
class _Construction:
    wavelength: np.ndarray  # (...) nm; negative: complementary wavelength of a purple
    purity: np.ndarray  # (...)
    xy: np.ndarray  # (..., 2) the colour
    boundary_xy: np.ndarray  # (..., 2) where the ray meets the locus / line of purples
    locus_xy: np.ndarray  # (..., 2) the spectral point of |wavelength|
    purple: np.ndarray  # (...) bool


def _ray_segment(white, direction, start, end):
    """Parameter u in [0, 1] along start->end where the ray white + r*direction meets it."""
    edge = end - start
    offset = start - white
    denominator = direction[..., 0] * edge[..., 1] - direction[..., 1] * edge[..., 0]
    numerator = offset[..., 0] * direction[..., 1] - offset[..., 1] * direction[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):
        u = numerator / denominator
    return np.clip(u, 0.0, 1.0)


def _locus_hit(direction: np.ndarray, tables: _Tables):
    """Wavelength and xy where the ray from white along ``direction`` meets the locus.

    ``direction`` must point into the locus's angular range.
    """
    angle = _signed_angle(tables.reference_direction, direction)
    m = len(tables.locus_angle)
    k = np.clip(np.searchsorted(tables.locus_angle, angle), 1, m - 1)
    start, end = tables.locus_xy[k - 1], tables.locus_xy[k]
    u = _ray_segment(tables.white_xy, direction, start, end)
    # The segment is the image of XYZ interpolated linearly in wavelength, a
    # projective map: fraction u along the xy segment is fraction s in nm.
    sum_a, sum_b = tables.locus_sum[k - 1], tables.locus_sum[k]
    with np.errstate(invalid="ignore", divide="ignore"):
        s = u * sum_a / ((1 - u) * sum_b + u * sum_a)
    nm = tables.locus_nm[k - 1] + s * (tables.locus_nm[k] - tables.locus_nm[k - 1])
    hit = start + u[..., None] * (end - start)
    return nm, hit


def _construction(rgb, encoded: bool) -> _Construction:
    tables = _tables()
    xy = rgb_to_xy(rgb, encoded=encoded)
    white = tables.white_xy
    direction = xy - white
    distance = np.hypot(direction[..., 0], direction[..., 1])
    angle = _signed_angle(tables.reference_direction, direction)
    # Black has no chromaticity (NaN xy): achromatic too.  NaN input stays NaN.
    linear = _linear_rgb(rgb, encoded)
    black = np.all(linear == 0, axis=-1)
    achromatic = black | (distance <= ACHROMATIC_TOLERANCE)
    # Rounding (decode, matrix) moves the angle by ~1e-15: a 1e-9 rad slack keeps
    # every tabulated wavelength's own chromaticity spectral.
    purple = ~achromatic & (
        (angle < tables.angle_min - _ANGLE_SLACK) | (angle > tables.angle_max + _ANGLE_SLACK)
    )

    spectral_nm, spectral_hit = _locus_hit(direction, tables)
    complement_nm, complement_hit = _locus_hit(-direction, tables)
    red_end, violet_end = tables.locus_xy[0], tables.locus_xy[-1]
    u = _ray_segment(white, direction, red_end, violet_end)
    purple_hit = red_end + u[..., None] * (violet_end - red_end)

    wavelength = np.where(purple, -complement_nm, spectral_nm)
    boundary = np.where(purple[..., None], purple_hit, spectral_hit)
    locus = np.where(purple[..., None], complement_hit, spectral_hit)
    with np.errstate(invalid="ignore", divide="ignore"):
        purity = distance / np.hypot(*np.moveaxis(boundary - white, -1, 0))
    wavelength = np.where(achromatic, np.nan, wavelength)
    purity = np.where(achromatic, 0.0, purity)
    boundary = np.where(achromatic[..., None], np.nan, boundary)
    locus = np.where(achromatic[..., None], np.nan, locus)
    return _Construction(wavelength, purity, xy, boundary, locus, purple)


def dominant_wavelength(rgb, *, encoded: bool = True):
    """Dominant wavelength of sRGB colours (CIE 1931 2 degree observer, D65 white).

    The ray from the white point through the colour's xy chromaticity meets
    the spectral locus at the dominant wavelength.  For purples (the ray
    meets the line of purples) the **complementary wavelength is returned as
    a negative number**: the ray from the colour through white meets the
    locus at ``-result`` nm.

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        sRGB colours on the last axis.  Linear values outside [0, 1]
        (e.g. a monochromatic colour with a negative channel) are accepted.
    encoded : bool, default True
        Whether ``rgb`` is sRGB-encoded (decoded first) or linear.

    Returns
    -------
    numpy.ndarray, shape (...), float64
        Wavelength in nm: in [360, 699] for spectral hues, in [-567, -492]
        (about) for purples, NaN for achromatic colours (black, white, greys:
        chromaticity within 1e-9 of D65) and NaN input.

    Raises
    ------
    ValueError
        If the last axis of ``rgb`` is not of length 3.
    TypeError
        If ``rgb`` is not real-numeric.

    Notes
    -----
    ========== ==============================================================
    Domain     RGB in [0, 1] (encoded or linear)
    Range      [360, 699] nm, or negative complementary wavelength, or NaN
    ========== ==============================================================

    Between the 1 nm table samples the locus is the xy image of the CMFs
    interpolated linearly in wavelength, and the returned wavelength is the
    exact inverse of that interpolation, so ``dominant_wavelength(
    wavelength_to_rgb(nm))`` gives ``nm`` back to about 1e-11 nm for 360-699
    nm.  Light of 699-830 nm has one chromaticity (to the table's seven
    digits) and gives 699 nm (698.99 to 699.0): never a purple.

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import dominant_wavelength
    >>> primaries = np.eye(3)  # sRGB red, green, blue
    >>> np.round(dominant_wavelength(primaries), 1).tolist()
    [611.3, 549.1, 464.3]
    >>> round(float(dominant_wavelength([1.0, 0.0, 1.0])), 1)  # magenta: a purple
    -549.1
    """
    return _construction(rgb, encoded).wavelength


def excitation_purity(rgb, *, encoded: bool = True):
    """Excitation purity of sRGB colours (CIE 1931 2 degree observer, D65 white).

    The distance from the white point to the colour divided by the
    distance from the white point to the spectral locus (or, for purples,
    to the line of purples) along the same ray, in the xy diagram.  0 for
    achromatic light, 1 for monochromatic light.

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        sRGB colours on the last axis.
    encoded : bool, default True
        Whether ``rgb`` is sRGB-encoded (decoded first) or linear.

    Returns
    -------
    numpy.ndarray, shape (...), float64
        Purity: 0 for black, white and greys; below 1 for every sRGB colour
        (the sRGB triangle is inside the locus); 1 on the spectral locus;
        NaN for NaN input.

    Raises
    ------
    ValueError
        If the last axis of ``rgb`` is not of length 3.
    TypeError
        If ``rgb`` is not real-numeric.

    Notes
    -----
    ========== ==============================================================
    Domain     RGB in [0, 1] (encoded or linear)
    Range      [0, 1)
    ========== ==============================================================

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import excitation_purity, wavelength_to_rgb
    >>> np.round(excitation_purity([[0.5, 0.5, 0.5], [1.0, 0.0, 0.0]]), 3).tolist()
    [0.0, 0.917]
    >>> monochromatic = wavelength_to_rgb(500.0, desaturate=False, encoded=False)
    >>> round(float(excitation_purity(monochromatic, encoded=False)), 9)
    1.0
    """
    return _construction(rgb, encoded).purity
