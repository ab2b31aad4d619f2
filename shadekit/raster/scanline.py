"""The course's incremental scanline interpolation of vertex values (Gouraud's algorithm).

For each triangle, scanlines are walked from top to bottom. Along each edge the
intersection's x and value change by a constant per scanline (the *edge constants*
``dx/dy`` and ``dI/dy``); along each span the value changes by a constant per pixel
(the *span constant* ``C = (I_b - I_a) / (x_b - x_a)``), so every pixel costs one
addition: ``I' = I + C``. No barycentrics are computed. The values are linear in
screen space (the course's rule; OpenGL's ``noperspective``).

Which pixels a triangle colours comes from the z-buffer (``fragments.primitive_id``),
so coverage and visibility are exactly :func:`shadekit.raster.rasterize`'s; only the
interpolation differs. Rounding error accumulates with every addition, more in
float32: ``tests/test_raster_scanline.py`` bounds it against direct (screen-linear)
barycentric evaluation on long spans.
"""

from __future__ import annotations

import math

import numpy as np

from shadekit._jit import kernel
from shadekit._threads import run_chunks
from shadekit.raster.fragments import Fragments

__all__ = ["scanline_interpolate", "corner_values"]


def corner_values(fragments: Fragments, values) -> np.ndarray:
    """The values at the three corners of every drawn (possibly clipped) triangle.

    Parameters
    ----------
    fragments : Fragments
    values : array_like, shape (n_points, C), or a sequence of one such array per surface
        Vertex values of the scene's surfaces (e.g. ``gouraud_rgb``).

    Returns
    -------
    numpy.ndarray, shape (t, 3, C) float64
        Corner k of ``fragments.screen.triangles[t]``; a corner made by clipping gets the
        mix of its source face's vertex values (linear in clip space, so exact).
    """
    screen = fragments.screen
    n_points = int(screen.point_offsets[-1])
    if isinstance(values, (list, tuple)):
        values = np.concatenate([np.asarray(v, dtype=float) for v in values])
    values = np.asarray(values, dtype=float)
    if values.ndim != 2 or values.shape[0] != n_points:
        raise ValueError(f"values must have shape ({n_points}, C) (the scene's vertices), got {values.shape}")
    triangles = screen.triangles
    clipped = screen.clip_slot >= 0
    safe = np.where(triangles < n_points, triangles, 0)
    corners = values[safe]
    if clipped.any():
        source = values[screen.faces[screen.source_face[clipped]]]  # (c, 3, C)
        mix = screen.clip_barycentric[screen.clip_slot[clipped]]  # (c, 3 corners, 3 source)
        corners[clipped] = np.einsum("tks,tsc->tkc", mix, source)
    return corners


@kernel()
def _walk(start, stop, x, y, corners, primitive, out):
    """Fill ``out[row, i]`` for every pixel whose z-buffer winner is triangle t, incrementally.

    x, y : (t, 3) window x and y-from-the-top of each corner, working dtype
    corners : (t, 3, C) working dtype
    out : (H, W, C) working dtype, written in place (triangles ``start:stop``; each writes
        only the pixels it won, so ranges of triangles run in parallel threads)
    """
    height, width = primitive.shape
    n_channels = corners.shape[2]
    for t in range(start, stop):
        order = np.argsort(y[t])
        top, mid, bottom = order[0], order[1], order[2]
        y0, y1, y2 = y[t, top], y[t, mid], y[t, bottom]
        if y2 == y0:
            continue
        # Every value the walk updates lives in an array of the working dtype, so each
        # step rounds to that precision (float32 steps are exact float32 additions).
        x_long = np.empty(1, x.dtype)
        x_short = np.empty(1, x.dtype)
        edge = np.empty(3, x.dtype)  # dx/dy of the long, upper and lower edges
        i_long = np.empty(n_channels, corners.dtype)
        i_short = np.empty(n_channels, corners.dtype)
        d_long = np.empty(n_channels, corners.dtype)
        d_short = np.empty(n_channels, corners.dtype)
        span = np.empty(n_channels, corners.dtype)
        step = np.empty(n_channels, corners.dtype)
        edge[0] = (x[t, bottom] - x[t, top]) / (y2 - y0)
        first_row = max(0, math.ceil(y0 - 0.5))
        last_row = min(height - 1, math.floor(y2 - 0.5))
        if first_row > last_row:
            continue
        x_long[0] = x[t, top] + (first_row + 0.5 - y0) * edge[0]
        for c in range(n_channels):
            d_long[c] = (corners[t, bottom, c] - corners[t, top, c]) / (y2 - y0)
            i_long[c] = corners[t, top, c] + (first_row + 0.5 - y0) * d_long[c]
        on_lower = True
        if first_row + 0.5 < y1:  # start on the upper short edge
            on_lower = False
            edge[1] = (x[t, mid] - x[t, top]) / (y1 - y0)
            x_short[0] = x[t, top] + (first_row + 0.5 - y0) * edge[1]
            for c in range(n_channels):
                d_short[c] = (corners[t, mid, c] - corners[t, top, c]) / (y1 - y0)
                i_short[c] = corners[t, top, c] + (first_row + 0.5 - y0) * d_short[c]
        started_lower = False
        for row in range(first_row, last_row + 1):
            centre = row + 0.5
            if centre >= y1 and not started_lower and y2 > y1:
                on_lower = True
            if on_lower and not started_lower:
                # Switch to the lower short edge: new edge constants from the middle vertex.
                started_lower = True
                edge[2] = (x[t, bottom] - x[t, mid]) / (y2 - y1) if y2 > y1 else 0.0
                x_short[0] = x[t, mid] + (centre - y1) * edge[2]
                for c in range(n_channels):
                    d_short[c] = (corners[t, bottom, c] - corners[t, mid, c]) / (y2 - y1) if y2 > y1 else 0.0
                    i_short[c] = corners[t, mid, c] + (centre - y1) * d_short[c]
            # The span between the two edge intersections, left to right.
            long_is_left = x_long[0] <= x_short[0]
            x_left = x_long[0] if long_is_left else x_short[0]
            x_right = x_short[0] if long_is_left else x_long[0]
            for c in range(n_channels):
                left = i_long[c] if long_is_left else i_short[c]
                right = i_short[c] if long_is_left else i_long[c]
                step[c] = (right - left) / (x_right - x_left) if x_right > x_left else 0.0
            # One pixel of margin each side: the edges' x drifts by rounding, and the
            # z-buffer decides which pixels are really this triangle's.
            first = math.ceil(x_left - 0.5) - 1
            last = math.floor(x_right - 0.5) + 1
            for c in range(n_channels):
                left = i_long[c] if long_is_left else i_short[c]
                span[c] = left + (first + 0.5 - x_left) * step[c]
            for i in range(first, last + 1):
                if 0 <= i < width and primitive[row, i] == t:
                    for c in range(n_channels):
                        out[row, i, c] = span[c]
                for c in range(n_channels):
                    span[c] = span[c] + step[c]  # I' = I + C
            # Next scanline: the edge constants.
            x_long[0] = x_long[0] + edge[0]
            x_short[0] = x_short[0] + (edge[2] if on_lower else edge[1])
            for c in range(n_channels):
                i_long[c] = i_long[c] + d_long[c]
                i_short[c] = i_short[c] + d_short[c]


def scanline_interpolate(fragments: Fragments, values, *, back_values=None, dtype=np.float64) -> np.ndarray:
    """Interpolate vertex values over the picture with the course's incremental scanline.

    Parameters
    ----------
    fragments : Fragments
        From :func:`shadekit.raster.rasterize` (either barycentric flag; only the
        coverage and the drawn triangles are used).
    values : array_like, shape (n_points, C), or a sequence of one such array per surface
        Vertex values, e.g. ``shade(scene, "gouraud").point_data["gouraud_rgb"]``.
    back_values : same form as ``values``, or None, keyword-only
        Values for triangles that are clockwise on screen (back faces), e.g. the
        colours lit with flipped normals; ``None`` uses ``values`` everywhere.
    dtype : {numpy.float64, numpy.float32}, keyword-only
        Working precision of every incremental step.

    Returns
    -------
    numpy.ndarray, shape (H, W, C), ``dtype``
        Row 0 at the top; 0 where uncovered.

    Examples
    --------
    >>> from shadekit import shade
    >>> from shadekit.raster import rasterize
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((80, 60))
    >>> colours = [m.point_data["gouraud_rgb"] for m in shade(scene, "gouraud")]
    >>> image = scanline_interpolate(rasterize(scene), colours, dtype=np.float32)
    >>> image.shape, image.dtype
    ((60, 80, 3), dtype('float32'))
    """
    dtype = np.dtype(dtype)
    if dtype not in (np.dtype(np.float32), np.dtype(np.float64)):
        raise ValueError(f"dtype must be float32 or float64, got {dtype}")
    if not isinstance(fragments, Fragments):
        raise TypeError(f"fragments must be Fragments, got {type(fragments).__name__}")
    screen = fragments.screen
    width, height = fragments.size
    corners = corner_values(fragments, values)
    if back_values is not None:
        X, Y = screen.window_x[screen.triangles], screen.window_y[screen.triangles]
        area = (X[:, 1] - X[:, 0]) * (Y[:, 2] - Y[:, 0]) - (Y[:, 1] - Y[:, 0]) * (X[:, 2] - X[:, 0])
        back = area < 0
        corners[back] = corner_values(fragments, back_values)[back]
    scale = float(screen.subpixel)
    # Snapped window coordinates, so the walk sees the triangles the rasterizer drew.
    x = (screen.window_x[screen.triangles] / scale).astype(dtype)
    y = (height - screen.window_y[screen.triangles] / scale).astype(dtype)
    out = np.zeros((height, width, corners.shape[2]), dtype)
    run_chunks(_walk, len(x), x, y, corners.astype(dtype), np.asarray(fragments.primitive_id), out, grain=2000)
    return out
