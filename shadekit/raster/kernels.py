"""The rasterizer's numba kernels: clipping, row binning, depth-tested coverage, resolve.

Every kernel and every jitted helper it calls live in this one module, because numba's
on-disk cache is keyed on the kernel's own source file (an edit to a helper elsewhere
would not invalidate it; ARCHITECTURE.md, "Tooling facts").

Conventions shared by all kernels (OpenGL's, as Mesa's llvmpipe implements them):

- *Window* coordinates: x to the right, y **up**, in pixels; pixel (column i, window
  row j) has its centre at (i + 0.5, j + 0.5). Buffers are stored with row 0 at the
  top, so window row j is buffer row ``H - 1 - j``.
- Vertex positions are snapped to a fixed-point grid of 1/256 pixel (``SUBPIXEL``,
  llvmpipe's 8 sub-pixel bits); edge functions are then exact int64 arithmetic, so the
  two triangles sharing an edge never both cover, nor both miss, a pixel centre on it.
- A pixel centre exactly on an edge belongs to the triangle for which that edge is a
  *left* edge or a *bottom* edge (``FILL_RULE``; measured against VTK on llvmpipe by
  ``tests/test_raster_vtk.py``).
- Depth is NDC z, interpolated linearly in window coordinates; the test is OpenGL's
  ``GL_LEQUAL`` (VTK's), so of two fragments at equal depth the later triangle wins.
"""

from __future__ import annotations

import numpy as np
from numba import prange

from shadekit._jit import kernel

#: Sub-pixel grid: vertex window coordinates are rounded to multiples of 1 / SUBPIXEL.
SUBPIXEL = 256
#: Which horizontal edges own the pixel centres lying exactly on them: +1 = bottom
#: edges (what llvmpipe does for OpenGL's lower-left window origin), -1 = top edges.
FILL_RULE = 1
_HALF = SUBPIXEL // 2


@kernel()
def _edge(ax, ay, bx, by, px, py):
    """Twice the signed area of (a, b, p): > 0 when p is left of a -> b (y up). int64, exact."""
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


@kernel()
def _owns_ties(dx, dy, fill_rule):
    """1 if a counter-clockwise edge with direction (dx, dy) owns pixel centres on it, else 0.

    Left edges (going down, dy < 0) always own them; of horizontal edges, bottom edges
    (going right, dx > 0) own them when ``fill_rule == 1``, top edges when -1.
    """
    if dy < 0 or (dy == 0 and dx * fill_rule > 0):
        return 1
    return 0


@kernel()
def _centre_range(lo, hi, n):
    """Indices k in [0, n) whose pixel centre ``SUBPIXEL * k + HALF`` lies in [lo, hi]."""
    first = (lo - _HALF + SUBPIXEL - 1) // SUBPIXEL
    last = (hi - _HALF) // SUBPIXEL
    return max(first, 0), min(last, n - 1)


@kernel(inline=True)
def _triangle_setup(X, Y, a, b, c, width, height, fill_rule):
    """What every raster loop needs of one screen triangle.

    Returns ``(sign, tie_a, tie_b, tie_c, i0, i1, j0, j1, inv_area)``: the winding
    (+1 counter-clockwise, -1 clockwise, 0 for zero area, which OpenGL does not draw),
    the fill-rule offset of the edge opposite each vertex (edge k's function is vertex
    k's weight), the range of pixel-centre columns and rows of the bounding box, and
    ``1 / |twice the area|``.
    """
    area = _edge(X[a], Y[a], X[b], Y[b], X[c], Y[c])
    if area == 0:
        return 0, 0, 0, 0, 0, -1, 0, -1, 0.0
    sign = 1 if area > 0 else -1
    tie_a = _owns_ties(sign * (X[c] - X[b]), sign * (Y[c] - Y[b]), fill_rule)
    tie_b = _owns_ties(sign * (X[a] - X[c]), sign * (Y[a] - Y[c]), fill_rule)
    tie_c = _owns_ties(sign * (X[b] - X[a]), sign * (Y[b] - Y[a]), fill_rule)
    i0, i1 = _centre_range(min(X[a], X[b], X[c]), max(X[a], X[b], X[c]), width)
    j0, j1 = _centre_range(min(Y[a], Y[b], Y[c]), max(Y[a], Y[b], Y[c]), height)
    return sign, tie_a, tie_b, tie_c, i0, i1, j0, j1, 1.0 / abs(area)


@kernel(inline=True)
def _row_start(X, Y, a, b, c, sign, i0, j):
    """The three edge functions at pixel centre (i0, j) and their exact integer steps along the row."""
    py = SUBPIXEL * j + _HALF
    px = SUBPIXEL * i0 + _HALF
    wa = sign * _edge(X[b], Y[b], X[c], Y[c], px, py)
    wb = sign * _edge(X[c], Y[c], X[a], Y[a], px, py)
    wc = sign * _edge(X[a], Y[a], X[b], Y[b], px, py)
    return (wa, wb, wc, -sign * (Y[c] - Y[b]) * SUBPIXEL, -sign * (Y[a] - Y[c]) * SUBPIXEL,
            -sign * (Y[b] - Y[a]) * SUBPIXEL)


@kernel()
def _plane_distance(plane, point):
    return plane[0] * point[0] + plane[1] * point[1] + plane[2] * point[2] + plane[3] * point[3]


@kernel()
def clip_triangles(clip, triangles, candidates, planes, n_vertices):
    """Clip triangles against the planes ``planes @ (x, y, z, w) >= 0`` in clip space.

    Sutherland-Hodgman on each triangle, then a fan. An edge is always cut from its
    inside end toward its outside end, so neighbours sharing a clipped edge get
    bit-identical new vertices (no cracks).

    Parameters
    ----------
    clip : (n, 4) float64, clip coordinates of every vertex
    triangles : (m, 3) int64
    candidates : (k,) int64, triangles that cross at least one plane
    planes : (p, 4) float64
    n_vertices : int, index the first new vertex gets (new vertices are appended)

    Returns
    -------
    new_clip : (v, 4) float64, clip coordinates of the new vertices
    sub_triangles : (s, 3) int64, indices into [old vertices, new vertices]
    sub_source : (s,) int64, the triangle each sub-triangle came from
    sub_barycentric : (s, 3, 3) float64, barycentrics of each corner in its source triangle
    """
    capacity = 3 + planes.shape[0]
    new_clip = np.empty((len(candidates) * capacity, 4))
    sub_triangles = np.empty((len(candidates) * (capacity - 2), 3), np.int64)
    sub_source = np.empty(len(candidates) * (capacity - 2), np.int64)
    sub_barycentric = np.empty((len(candidates) * (capacity - 2), 3, 3))
    n_new = 0
    n_sub = 0
    pos = np.empty((capacity, 4))
    bary = np.empty((capacity, 3))
    index = np.empty(capacity, np.int64)
    out_pos = np.empty((capacity, 4))
    out_bary = np.empty((capacity, 3))
    out_index = np.empty(capacity, np.int64)
    for t in candidates:
        count = 3
        for k in range(3):
            pos[k] = clip[triangles[t, k]]
            bary[k] = 0.0
            bary[k, k] = 1.0
            index[k] = triangles[t, k]
        for p in range(planes.shape[0]):
            out = 0
            for k in range(count):
                nxt = (k + 1) % count
                d_cur = _plane_distance(planes[p], pos[k])
                d_nxt = _plane_distance(planes[p], pos[nxt])
                if d_cur >= 0:
                    out_pos[out] = pos[k]
                    out_bary[out] = bary[k]
                    out_index[out] = index[k]
                    out += 1
                if (d_cur >= 0) != (d_nxt >= 0):
                    a, b, da, db = (k, nxt, d_cur, d_nxt) if d_cur >= 0 else (nxt, k, d_nxt, d_cur)
                    s = da / (da - db)
                    out_pos[out] = pos[a] + s * (pos[b] - pos[a])
                    out_bary[out] = bary[a] + s * (bary[b] - bary[a])
                    out_index[out] = -1
                    out += 1
            count = out
            pos[:count] = out_pos[:count]
            bary[:count] = out_bary[:count]
            index[:count] = out_index[:count]
            if count == 0:
                break
        for k in range(count):
            if index[k] < 0:
                new_clip[n_new] = pos[k]
                index[k] = n_vertices + n_new
                n_new += 1
        for k in range(1, count - 1):
            for c, corner in enumerate((0, k, k + 1)):
                sub_triangles[n_sub, c] = index[corner]
                sub_barycentric[n_sub, c] = bary[corner]
            sub_source[n_sub] = t
            n_sub += 1
    return new_clip[:n_new], sub_triangles[:n_sub], sub_source[:n_sub], sub_barycentric[:n_sub]


@kernel(parallel=True)
def snap_vertices(clip, planes, width, height, limit):
    """Outcodes, snapped window coordinates, NDC depth and 1 / w of every vertex.

    Parameters
    ----------
    clip : (n, 4) float64
    planes : (p, 4) float64, inside is ``planes @ clip >= 0``
    width, height : int, viewport in pixels
    limit : float, window coordinates are clamped to +-limit pixels (only vertices of
        triangles that clipping replaces or drops can reach it)

    Returns
    -------
    outcode : (n,) int64, bit p set when the vertex is outside plane p
    X, Y : (n,) int64, window coordinates in 1 / SUBPIXEL pixel (y up)
    z : (n,) float64, NDC depth
    inv_w : (n,) float64
    """
    n = clip.shape[0]
    outcode = np.zeros(n, np.int64)
    X = np.zeros(n, np.int64)
    Y = np.zeros(n, np.int64)
    z = np.zeros(n)
    inv_w = np.zeros(n)
    for v in prange(n):
        code = 0
        for p in range(planes.shape[0]):
            if _plane_distance(planes[p], clip[v]) < 0:
                code |= 1 << p
        outcode[v] = code
        w = clip[v, 3]
        if w > 0:  # vertices with w <= 0 are only used by triangles clipping replaces
            x_window = min(max((clip[v, 0] / w + 1.0) * (width / 2.0), -limit), limit)
            y_window = min(max((clip[v, 1] / w + 1.0) * (height / 2.0), -limit), limit)
            X[v] = np.int64(np.rint(x_window * SUBPIXEL))
            Y[v] = np.int64(np.rint(y_window * SUBPIXEL))
            z[v] = clip[v, 2] / w
            inv_w[v] = 1.0 / w
    return outcode, X, Y, z, inv_w


@kernel(parallel=True)
def classify_triangles(triangles, outcode):
    """0: every corner inside every plane; 1: all corners outside one plane (dropped); 2: to clip."""
    result = np.empty(triangles.shape[0], np.int8)
    for t in prange(triangles.shape[0]):
        a, b, c = outcode[triangles[t, 0]], outcode[triangles[t, 1]], outcode[triangles[t, 2]]
        if (a | b | c) == 0:
            result[t] = 0
        elif (a & b & c) != 0:
            result[t] = 1
        else:
            result[t] = 2
    return result


@kernel()
def bin_rows(X, Y, triangles, width, height, band_height):
    """Group triangles by the bands of ``band_height`` window rows whose centres they may cover.

    Triangles that cover no pixel centre by their bounding box (sub-pixel slivers,
    triangles off screen) are left out here. Within a band, triangles keep their
    input order (the draw order, which decides depth ties).

    Returns
    -------
    band_start : (n_bands + 1,) int64, band b's triangles are band_triangles[band_start[b]:band_start[b+1]]
    band_triangles : (total,) int64
    """
    n_bands = (height + band_height - 1) // band_height
    first_band = np.full(len(triangles), -1, np.int64)
    last_band = np.full(len(triangles), -2, np.int64)
    counts = np.zeros(n_bands + 1, np.int64)
    for t in range(len(triangles)):
        a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        i0, i1 = _centre_range(min(X[a], X[b], X[c]), max(X[a], X[b], X[c]), width)
        j0, j1 = _centre_range(min(Y[a], Y[b], Y[c]), max(Y[a], Y[b], Y[c]), height)
        if i0 > i1 or j0 > j1:
            continue
        first_band[t] = j0 // band_height
        last_band[t] = j1 // band_height
        for band in range(first_band[t], last_band[t] + 1):
            counts[band + 1] += 1
    band_start = np.cumsum(counts)
    fill = band_start[:-1].copy()
    band_triangles = np.empty(band_start[-1], np.int64)
    for t in range(len(triangles)):
        for band in range(first_band[t], last_band[t] + 1):
            band_triangles[fill[band]] = t
            fill[band] += 1
    return band_start, band_triangles


@kernel(parallel=True)
def draw_depth(X, Y, Z, triangles, band_start, band_triangles, width, height, band_height, fill_rule):
    """Depth-tested coverage: for every pixel, the nearest triangle and its NDC depth.

    The whole rasterizer in one loop (tinyrenderer's shape): bounding box, edge
    functions, fill rule, depth test, write. Bands of rows run in parallel; each band
    writes only its own rows.

    Returns
    -------
    depth : (H, W) float64, NDC z of the nearest fragment, +inf where uncovered
    primitive : (H, W) int64, index of that triangle in ``triangles``, -1 where uncovered
    """
    depth = np.full((height, width), np.inf)
    primitive = np.full((height, width), -1, np.int64)
    for band in prange(len(band_start) - 1):
        row_lo = band * band_height
        row_hi = min(height, row_lo + band_height) - 1
        for k in range(band_start[band], band_start[band + 1]):
            t = band_triangles[k]
            a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
            sign, tie_a, tie_b, tie_c, i0, i1, j0, j1, inv_area = _triangle_setup(X, Y, a, b, c, width, height,
                                                                               fill_rule)
            if sign == 0:
                continue  # zero area on screen: OpenGL draws nothing
            for j in range(max(j0, row_lo), min(j1, row_hi) + 1):
                wa, wb, wc, step_a, step_b, step_c = _row_start(X, Y, a, b, c, sign, i0, j)
                row = height - 1 - j
                for i in range(i0, i1 + 1):
                    if wa + tie_a > 0 and wb + tie_b > 0 and wc + tie_c > 0:
                        z = (wa * Z[a] + wb * Z[b] + wc * Z[c]) * inv_area
                        if z <= depth[row, i]:
                            depth[row, i] = z
                            primitive[row, i] = t
                    wa += step_a
                    wb += step_b
                    wc += step_c
    return depth, primitive


@kernel(parallel=True)
def resolve(X, Y, inv_w, triangles, clip_slot, clip_barycentric, source, primitive, perspective):
    """Barycentrics of each pixel's winning fragment, in its *source* triangle.

    Recomputes the three exact edge functions at the pixel centre (cheaper than
    storing them for every overdrawn fragment), divides by the area (screen-linear
    weights, the course's scanline), optionally makes them perspective-correct as
    OpenGL does (``b_k / w_k`` renormalised), and maps a clipped sub-triangle's
    weights back to its source triangle.

    Returns
    -------
    barycentric : (H, W, 3) float64, 0 where uncovered
    front : (H, W) bool, counter-clockwise on screen (OpenGL's gl_FrontFacing)
    face : (H, W) int64, source triangle, -1 where uncovered
    """
    height, width = primitive.shape
    barycentric = np.zeros((height, width, 3))
    front = np.zeros((height, width), np.bool_)
    face = np.full((height, width), -1, np.int64)
    for row in prange(height):
        py = SUBPIXEL * (height - 1 - row) + _HALF
        w = np.empty(3)
        for i in range(width):
            t = primitive[row, i]
            if t < 0:
                continue
            px = SUBPIXEL * i + _HALF
            a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
            area = _edge(X[a], Y[a], X[b], Y[b], X[c], Y[c])
            w[0] = _edge(X[b], Y[b], X[c], Y[c], px, py) / area
            w[1] = _edge(X[c], Y[c], X[a], Y[a], px, py) / area
            w[2] = _edge(X[a], Y[a], X[b], Y[b], px, py) / area
            if perspective:
                wa, wb, wc = w[0] * inv_w[a], w[1] * inv_w[b], w[2] * inv_w[c]
                total = wa + wb + wc
                w[0], w[1], w[2] = wa / total, wb / total, wc / total
            slot = clip_slot[t]
            if slot < 0:
                barycentric[row, i] = w
            else:
                for k in range(3):
                    barycentric[row, i, k] = (w[0] * clip_barycentric[slot, 0, k] + w[1] * clip_barycentric[slot, 1, k]
                                              + w[2] * clip_barycentric[slot, 2, k])
            front[row, i] = area > 0
            face[row, i] = source[t]
    return barycentric, front, face


# --------------------------------------------------------------------------- fragment lists
# Transparency needs every fragment of a pixel, not only the nearest. The two kernels
# below run draw_depth's band loop without the depth test: once to count fragments per
# pixel, once to write them into a (layers, H, W) buffer, then each pixel's list is
# sorted front to back. They sit in this module because they call its helpers.


@kernel(parallel=True)
def count_fragments(X, Y, triangles, band_start, band_triangles, width, height, band_height, fill_rule):
    """How many triangles cover each pixel centre (every fragment, no depth test).

    Same coverage rule as :func:`draw_depth` (edge functions, fill rule, zero-area
    triangles skipped), so a pixel's count is the number of fragments OpenGL would
    generate there.

    Returns
    -------
    count : (H, W) int64, row 0 at the top
    """
    count = np.zeros((height, width), np.int64)
    for band in prange(len(band_start) - 1):
        row_lo = band * band_height
        row_hi = min(height, row_lo + band_height) - 1
        for k in range(band_start[band], band_start[band + 1]):
            t = band_triangles[k]
            a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
            sign, tie_a, tie_b, tie_c, i0, i1, j0, j1, inv_area = _triangle_setup(X, Y, a, b, c, width, height,
                                                                               fill_rule)
            if sign == 0:
                continue  # zero area on screen: OpenGL draws nothing
            for j in range(max(j0, row_lo), min(j1, row_hi) + 1):
                wa, wb, wc, step_a, step_b, step_c = _row_start(X, Y, a, b, c, sign, i0, j)
                row = height - 1 - j
                for i in range(i0, i1 + 1):
                    if wa + tie_a > 0 and wb + tie_b > 0 and wc + tie_c > 0:
                        count[row, i] += 1
                    wa += step_a
                    wb += step_b
                    wc += step_c
    return count


@kernel(parallel=True)
def write_fragments(X, Y, Z, triangles, band_start, band_triangles, width, height, band_height, fill_rule,
                    n_layers):
    """Every fragment of every pixel, sorted front to back: ``(depth, primitive)`` per layer.

    The loop of :func:`count_fragments` writing each fragment into the next free layer
    of its pixel (triangles of a band are visited in draw order), then an insertion sort
    of each pixel's list by depth (lists are short; insertion sort is stable). Of two
    fragments at exactly equal depth the later-drawn one is put in front, the choice
    OpenGL's ``GL_LEQUAL`` makes, so layer 0 is the z-buffer's winner.

    Parameters
    ----------
    n_layers : int, at least the largest count of :func:`count_fragments`

    Returns
    -------
    depth : (n_layers, H, W) float64, NDC z, +inf in unused layers
    primitive : (n_layers, H, W) int64, row of ``triangles``, -1 in unused layers
    count : (H, W) int64, fragments per pixel
    """
    depth = np.full((n_layers, height, width), np.inf)
    primitive = np.full((n_layers, height, width), -1, np.int64)
    count = np.zeros((height, width), np.int64)
    for band in prange(len(band_start) - 1):
        row_lo = band * band_height
        row_hi = min(height, row_lo + band_height) - 1
        for k in range(band_start[band], band_start[band + 1]):
            t = band_triangles[k]
            a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
            sign, tie_a, tie_b, tie_c, i0, i1, j0, j1, inv_area = _triangle_setup(X, Y, a, b, c, width, height,
                                                                               fill_rule)
            if sign == 0:
                continue  # zero area on screen: OpenGL draws nothing
            for j in range(max(j0, row_lo), min(j1, row_hi) + 1):
                wa, wb, wc, step_a, step_b, step_c = _row_start(X, Y, a, b, c, sign, i0, j)
                row = height - 1 - j
                for i in range(i0, i1 + 1):
                    if wa + tie_a > 0 and wb + tie_b > 0 and wc + tie_c > 0:
                        slot = count[row, i]
                        if slot < n_layers:
                            depth[slot, row, i] = (wa * Z[a] + wb * Z[b] + wc * Z[c]) * inv_area
                            primitive[slot, row, i] = t
                        count[row, i] = slot + 1
                    wa += step_a
                    wb += step_b
                    wc += step_c
        for row in range(height - 1 - row_hi, height - row_lo):
            for i in range(width):
                n = min(count[row, i], n_layers)
                for s in range(1, n):
                    z = depth[s, row, i]
                    p = primitive[s, row, i]
                    q = s - 1
                    # `<=`: an equal-depth fragment drawn later moves in front (GL_LEQUAL).
                    while q >= 0 and z <= depth[q, row, i]:
                        depth[q + 1, row, i] = depth[q, row, i]
                        primitive[q + 1, row, i] = primitive[q, row, i]
                        q -= 1
                    depth[q + 1, row, i] = z
                    primitive[q + 1, row, i] = p
    return depth, primitive, count
