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


@kernel(inline=True)
def _source_weights(X, Y, inv_w, triangles, clip_slot, clip_barycentric, t, px, py, perspective):
    """Barycentrics of pixel centre (px, py) in triangle t's *source* triangle, and its winding.

    The three exact edge functions divided by the area (screen-linear weights),
    optionally made perspective-correct as OpenGL does (``b_k / w_k`` renormalised),
    then a clipped sub-triangle's weights mapped back to its source triangle.
    Returns ``(w0, w1, w2, counter_clockwise)``.
    """
    a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
    area = _edge(X[a], Y[a], X[b], Y[b], X[c], Y[c])
    w0 = _edge(X[b], Y[b], X[c], Y[c], px, py) / area
    w1 = _edge(X[c], Y[c], X[a], Y[a], px, py) / area
    w2 = _edge(X[a], Y[a], X[b], Y[b], px, py) / area
    if perspective:
        wa, wb, wc = w0 * inv_w[a], w1 * inv_w[b], w2 * inv_w[c]
        total = wa + wb + wc
        w0, w1, w2 = wa / total, wb / total, wc / total
    slot = clip_slot[t]
    if slot >= 0:
        mix = clip_barycentric[slot]  # (corner, source vertex)
        s0 = w0 * mix[0, 0] + w1 * mix[1, 0] + w2 * mix[2, 0]
        s1 = w0 * mix[0, 1] + w1 * mix[1, 1] + w2 * mix[2, 1]
        s2 = w0 * mix[0, 2] + w1 * mix[1, 2] + w2 * mix[2, 2]
        w0, w1, w2 = s0, s1, s2
    return w0, w1, w2, area > 0


@kernel(parallel=True)
def resolve(X, Y, inv_w, triangles, clip_slot, clip_barycentric, source, primitive, perspective):
    """Barycentrics of each pixel's winning fragment, in its *source* triangle.

    Recomputes the three exact edge functions at the pixel centre (cheaper than
    storing them for every overdrawn fragment), divides by the area (screen-linear
    weights, the course's scanline), optionally makes them perspective-correct as
    OpenGL does (``b_k / w_k`` renormalised), and maps a clipped sub-triangle's
    weights back to its source triangle (:func:`_source_weights`).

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
        for i in range(width):
            t = primitive[row, i]
            if t < 0:
                continue
            w0, w1, w2, ccw = _source_weights(X, Y, inv_w, triangles, clip_slot, clip_barycentric, t,
                                              SUBPIXEL * i + _HALF, py, perspective)
            barycentric[row, i, 0] = w0
            barycentric[row, i, 1] = w1
            barycentric[row, i, 2] = w2
            front[row, i] = ccw
            face[row, i] = source[t]
    return barycentric, front, face


# --------------------------------------------------------------------------- fragment lists
# Transparency needs every fragment of a pixel, not only the nearest. The kernels
# below run draw_depth's band loop without the depth test: once to count fragments per
# pixel, once to write them into per-pixel lists stored flat (pixel p owns the slots
# ``offsets[p]:offsets[p + 1]`` of one array, ``offsets`` the prefix sum of the
# counts), each list then sorted front to back; resolve_fragments is resolve for every
# fragment of the lists. Memory grows with the number of fragments, not with the
# deepest pixel's count times the frame. They sit in this module because they call
# its helpers.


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
                    offsets):
    """Every fragment of every pixel, sorted front to back, into flat per-pixel lists.

    The loop of :func:`count_fragments` writing each fragment into the next free slot
    of its pixel's list (triangles of a band are visited in draw order), then an
    insertion sort of each list by depth (lists are short; insertion sort is stable).
    Of two fragments at exactly equal depth the later-drawn one is put in front, the
    choice OpenGL's ``GL_LEQUAL`` makes, so each list starts with the z-buffer's winner.

    Parameters
    ----------
    offsets : (H * W + 1,) int64, the prefix sum of :func:`count_fragments` (row-major
        pixels, row 0 at the top): pixel p's fragments go to ``offsets[p]:offsets[p + 1]``

    Returns
    -------
    depth : (n,) float64, NDC z of each fragment, ``n = offsets[-1]``
    primitive : (n,) int64, row of ``triangles``
    """
    n = offsets[-1]
    depth = np.full(n, np.inf)
    primitive = np.full(n, -1, np.int64)
    fill = offsets[:-1].copy()  # the next free slot of each pixel's list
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
                pixel = (height - 1 - j) * width
                for i in range(i0, i1 + 1):
                    if wa + tie_a > 0 and wb + tie_b > 0 and wc + tie_c > 0:
                        slot = fill[pixel + i]
                        if slot < offsets[pixel + i + 1]:
                            depth[slot] = (wa * Z[a] + wb * Z[b] + wc * Z[c]) * inv_area
                            primitive[slot] = t
                            fill[pixel + i] = slot + 1
                    wa += step_a
                    wb += step_b
                    wc += step_c
        for p in range((height - 1 - row_hi) * width, (height - row_lo) * width):
            first = offsets[p]
            for s in range(first + 1, fill[p]):
                z = depth[s]
                drawn = primitive[s]
                q = s - 1
                # `<=`: an equal-depth fragment drawn later moves in front (GL_LEQUAL).
                while q >= first and z <= depth[q]:
                    depth[q + 1] = depth[q]
                    primitive[q + 1] = primitive[q]
                    q -= 1
                depth[q + 1] = z
                primitive[q + 1] = drawn
    return depth, primitive


@kernel(parallel=True)
def resolve_fragments(X, Y, inv_w, triangles, clip_slot, clip_barycentric, source, primitive, pixel, width, height,
                      perspective):
    """:func:`resolve` for every fragment of flat per-pixel lists.

    Parameters
    ----------
    primitive : (n,) int64, row of ``triangles`` of each fragment
    pixel : (n,) int64, its row-major pixel index (row 0 at the top)

    Returns
    -------
    barycentric : (n, 3) float64, in the source triangle
    front : (n,) bool, counter-clockwise on screen (OpenGL's gl_FrontFacing)
    face : (n,) int64, source triangle
    """
    n = primitive.shape[0]
    barycentric = np.empty((n, 3))
    front = np.empty(n, np.bool_)
    face = np.empty(n, np.int64)
    for f in prange(n):
        t = primitive[f]
        row, i = pixel[f] // width, pixel[f] % width
        w0, w1, w2, ccw = _source_weights(X, Y, inv_w, triangles, clip_slot, clip_barycentric, t,
                                          SUBPIXEL * i + _HALF, SUBPIXEL * (height - 1 - row) + _HALF, perspective)
        barycentric[f, 0] = w0
        barycentric[f, 1] = w1
        barycentric[f, 2] = w2
        front[f] = ccw
        face[f] = source[t]
    return barycentric, front, face
