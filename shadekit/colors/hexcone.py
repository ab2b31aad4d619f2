"""Geometry of the HSV hexcone and the HLS double hexcone.

The hexcone is the RGB cube seen down its grey diagonal: projecting a colour
onto the plane perpendicular to (1, 1, 1) gives a hexagon whose corners are
the primaries and their complements, at a distance proportional to the
chroma C = max - min.  Here a colour is placed at height V (HSV) or L (HLS)
above the black point, at ``C * corner(H)`` in the plane, where the hue H
moves linearly along the hexagon's straight edges between the corners
(red at 0 degrees on the +x axis, yellow at 60, green at 120, ...).  So the
HSV hexcone has its apex (black) at the origin and its hexagonal base
(V = 1, the brightest colours, white in the centre) at z = 1; the HLS
double hexcone has black at z = 0, white at z = 1 and the pure colours on
the widest hexagon at z = 0.5.

Point functions are pure numpy; the mesh builders return pyvista objects
(pyvista is imported inside them).
"""

from __future__ import annotations

import numpy as np

from ._validation import as_channels, as_float_array
from .conversions import hls_to_rgb, hsv_to_rgb, wrap_hue

__all__ = [
    "double_hexcone_mesh",
    "double_hexcone_xyz",
    "hexagon_point",
    "hexagon_hue_chroma",
    "hexcone_mesh",
    "hexcone_xyz",
]

_CORNERS = np.stack(
    [np.cos(np.deg2rad(np.arange(7) * 60.0)), np.sin(np.deg2rad(np.arange(7) * 60.0))], axis=-1
)


def hexagon_point(hue, chroma=1.0):
    """Position in the hexcone's cross-section of a hue at a given chroma.

    Parameters
    ----------
    hue : array_like, shape (...)
        Hue in degrees (any value, wrapped).  NaN (a grey) is placed on the axis.
    chroma : array_like, shape (...), default 1
        Distance factor: 0 on the grey axis, 1 on the unit hexagon whose
        corners are the primaries and secondaries.

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        x, y in the plane; corners at unit distance, red on +x.

    Notes
    -----
    ========== ======= ==========================================
    Domain     hue     degrees, any value; NaN for greys
               chroma  [0, 1]
    Range      x, y    inside the unit hexagon for chroma in [0, 1]
    ========== ======= ==========================================

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import hexagon_point
    >>> np.round(hexagon_point([0.0, 90.0, 120.0], 1.0), 4).tolist()
    [[1.0, 0.0], [0.0, 0.866], [-0.5, 0.866]]
    """
    hue = as_float_array(hue, "hue")
    chroma = as_float_array(chroma, "chroma")
    grey = np.isnan(hue)
    sector = wrap_hue(np.where(grey, 0.0, hue)) / 60
    index = np.minimum(np.floor(sector).astype(np.intp), 5)
    fraction = (sector - index)[..., None]
    point = (1 - fraction) * _CORNERS[index] + fraction * _CORNERS[index + 1]
    chroma = np.where(grey, 0.0, chroma)
    return point * chroma[..., None]


def hexagon_hue_chroma(xy):
    """Inverse of :func:`hexagon_point`: hue (degrees) and chroma of plane points.

    Parameters
    ----------
    xy : array_like, shape (..., 2)
        Points in the hexcone's cross-section plane.

    Returns
    -------
    hue : numpy.ndarray, shape (...)
        Degrees in [0, 360); NaN at the origin.
    chroma : numpy.ndarray, shape (...)
        Hexagonal distance: 1 on the unit hexagon, above 1 outside it.

    Notes
    -----
    ========== ======= ==========================================
    Domain     x, y    any real
    Range      hue     [0, 360) or NaN; chroma >= 0
    ========== ======= ==========================================

    Examples
    --------
    >>> from shadekit.colors import hexagon_hue_chroma
    >>> hue, chroma = hexagon_hue_chroma([[0.5, 0.0], [-0.25, 0.4330127018922193]])
    >>> [round(v, 6) for v in hue.tolist()], [round(v, 6) for v in chroma.tolist()]
    ([0.0, 120.0], [0.5, 0.5])
    """
    xy = as_channels(xy, "xy", channels=2).astype(np.float64, copy=False)
    angle = np.rad2deg(np.arctan2(xy[..., 1], xy[..., 0]))
    index = np.minimum(np.floor(wrap_hue(angle) / 60).astype(np.intp), 5)
    a, b = _CORNERS[index], _CORNERS[index + 1]
    # xy = alpha * a + beta * b (2 x 2 solve per point); chroma = alpha + beta.
    det = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    alpha = (xy[..., 0] * b[..., 1] - xy[..., 1] * b[..., 0]) / det
    beta = (a[..., 0] * xy[..., 1] - a[..., 1] * xy[..., 0]) / det
    chroma = alpha + beta
    with np.errstate(invalid="ignore", divide="ignore"):
        fraction = beta / chroma
    hue = wrap_hue(60 * (index + fraction))
    hue = np.where(chroma == 0, np.nan, hue)
    return hue, chroma


def hexcone_xyz(hsv):
    """3-D position of HSV colours in the hexcone (apex black at 0, base V = 1 at z = 1).

    Parameters
    ----------
    hsv : array_like, shape (..., 3)
        H (degrees), S, V.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        x, y = V S * corner(H) (see :func:`hexagon_point`), z = V.

    Notes
    -----
    ========== ======= ==========================================
    Domain     H, S, V hue any (NaN for greys), S and V in [0, 1]
    Range      x, y    in the unit hexagon; z in [0, 1]
    ========== ======= ==========================================

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import hexcone_xyz
    >>> np.round(hexcone_xyz([[0.0, 1.0, 1.0], [240.0, 0.5, 0.5]]), 4).tolist()
    [[1.0, 0.0, 1.0], [-0.125, -0.2165, 0.5]]
    """
    hsv = as_channels(hsv, "hsv").astype(np.float64, copy=False)
    plane = hexagon_point(hsv[..., 0], hsv[..., 1] * hsv[..., 2])
    return np.concatenate([plane, hsv[..., 2:3]], axis=-1)


def double_hexcone_xyz(hls):
    """3-D position of HLS colours in the double hexcone (black z = 0, white z = 1).

    Parameters
    ----------
    hls : array_like, shape (..., 3)
        H (degrees), L, S.

    Returns
    -------
    numpy.ndarray, shape (..., 3)
        x, y = S (1 - abs(2 L - 1)) * corner(H), z = L; the pure hues are the
        widest hexagon, at z = 0.5.

    Notes
    -----
    ========== ======= ==========================================
    Domain     H, L, S hue any (NaN for greys), L and S in [0, 1]
    Range      x, y    in the unit hexagon; z in [0, 1]
    ========== ======= ==========================================

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit.colors import double_hexcone_xyz
    >>> np.round(double_hexcone_xyz([[0.0, 0.5, 1.0], [180.0, 0.75, 1.0]]), 4).tolist()
    [[1.0, 0.0, 0.5], [-0.5, 0.0, 0.75]]
    """
    hls = as_channels(hls, "hls").astype(np.float64, copy=False)
    lightness = hls[..., 1]
    plane = hexagon_point(hls[..., 0], hls[..., 2] * (1 - np.abs(2 * lightness - 1)))
    return np.concatenate([plane, lightness[..., None]], axis=-1)


def _grid_surface(points: np.ndarray, rgb: np.ndarray):
    """PolyData of quads over a (rows, cols) grid of points, with point_data 'rgb'."""
    import pyvista as pv  # noqa: PLC0415

    rows, cols = points.shape[:2]
    index = np.arange(rows * cols).reshape(rows, cols)
    quads = np.stack(
        [index[:-1, :-1], index[:-1, 1:], index[1:, 1:], index[1:, :-1]], axis=-1
    ).reshape(-1, 4)
    faces = np.hstack([np.full((len(quads), 1), 4), quads]).ravel()
    mesh = pv.PolyData(points.reshape(-1, 3), faces)
    mesh.point_data["rgb"] = np.clip(rgb.reshape(-1, 3), 0, 1)
    return mesh


def hexcone_mesh(*, hue_steps: int = 96, radial_steps: int = 24):
    """The HSV hexcone's surface as a mesh coloured by its own colours.

    The side (S = 1, V from 0 to 1) and the top face (V = 1, S from 0 to 1).

    Parameters
    ----------
    hue_steps : int, default 96
        Samples round the hue circle; rounded up to a multiple of 6 so the
        hexagon's corners are vertices.
    radial_steps : int, default 24
        Samples along V on the side and along S on the top.

    Returns
    -------
    pyvista.PolyData
        Quad surface; ``point_data["rgb"]`` (n_points, 3) in [0, 1] holds each
        vertex's RGB colour (``hsv_to_rgb`` of its H, S, V), for
        ``add_mesh(scalars="rgb", rgb=True)``.

    Examples
    --------
    >>> from shadekit.colors import hexcone_mesh
    >>> mesh = hexcone_mesh(hue_steps=12, radial_steps=4)
    >>> mesh.point_data["rgb"].shape[1], round(float(mesh.bounds[5]), 3)
    (3, 1.0)
    """
    hue_steps = 6 * max(1, -(-int(hue_steps) // 6))
    hue = np.linspace(0.0, 360.0, hue_steps + 1)
    ramp = np.linspace(0.0, 1.0, int(radial_steps) + 1)
    h, r = np.meshgrid(hue, ramp)
    side = np.stack([h, np.ones_like(r), r], axis=-1)  # S = 1, V = r
    top = np.stack([h, r, np.ones_like(r)], axis=-1)  # V = 1, S = r
    mesh = _grid_surface(hexcone_xyz(side), hsv_to_rgb(side)) + _grid_surface(
        hexcone_xyz(top), hsv_to_rgb(top)
    )
    return mesh.clean()


def double_hexcone_mesh(*, hue_steps: int = 96, radial_steps: int = 32):
    """The HLS double hexcone's surface (S = 1, L from 0 to 1) coloured by its colours.

    Parameters
    ----------
    hue_steps : int, default 96
        Samples round the hue circle, rounded up to a multiple of 6.
    radial_steps : int, default 32
        Samples along L (rounded up to even, so L = 0.5 is a vertex row).

    Returns
    -------
    pyvista.PolyData
        Quad surface with ``point_data["rgb"]`` (n_points, 3) in [0, 1].

    Examples
    --------
    >>> from shadekit.colors import double_hexcone_mesh
    >>> mesh = double_hexcone_mesh(hue_steps=12, radial_steps=4)
    >>> [round(float(b), 3) for b in mesh.bounds[4:]]
    [0.0, 1.0]
    """
    hue_steps = 6 * max(1, -(-int(hue_steps) // 6))
    radial_steps = 2 * max(1, -(-int(radial_steps) // 2))
    hue = np.linspace(0.0, 360.0, hue_steps + 1)
    lightness = np.linspace(0.0, 1.0, radial_steps + 1)
    h, l = np.meshgrid(hue, lightness)
    surface = np.stack([h, l, np.ones_like(l)], axis=-1)
    return _grid_surface(double_hexcone_xyz(surface), hls_to_rgb(surface)).clean()
