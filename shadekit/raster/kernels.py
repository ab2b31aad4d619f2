"""The rasterizer's numba kernels: transform and snap, clipping, row binning, the raster loop, resolve.

The hot kernels take an index range ``(start, stop, ...)`` first and write into
arrays the caller allocated: :func:`shadekit._threads.run_chunks` runs the ranges on
every core (they release the GIL), and numpy's allocations are reused from frame to
frame where a kernel's own would fault in fresh pages (:mod:`shadekit._memory`).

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

from shadekit._jit import kernel

#: Sub-pixel grid: vertex window coordinates are rounded to multiples of 1 / SUBPIXEL.
SUBPIXEL = 256
#: Which horizontal edges own the pixel centres lying exactly on them: +1 = bottom
#: edges (what llvmpipe does for OpenGL's lower-left window origin), -1 = top edges.
FILL_RULE = 1
_HALF = SUBPIXEL // 2


@kernel(inline=True)
def _edge(ax, ay, bx, by, px, py):
    """Twice the signed area of (a, b, p): > 0 when p is left of a -> b (y up). int64, exact."""
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax)


@kernel(inline=True)
def _owns_ties(dx, dy, fill_rule):
    """1 if a counter-clockwise edge with direction (dx, dy) owns pixel centres on it, else 0.

    Left edges (going down, dy < 0) always own them; of horizontal edges, bottom edges
    (going right, dx > 0) own them when ``fill_rule == 1``, top edges when -1.
    """
    if dy < 0 or (dy == 0 and dx * fill_rule > 0):
        return 1
    return 0


@kernel(inline=True)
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


@kernel()
def _snap(cx, cy, cz, cw, width, height, limit):
    """Window coordinates snapped to 1 / SUBPIXEL, NDC depth and 1 / w of one clip-space vertex."""
    if cw > 0:  # vertices with w <= 0 are only used by triangles clipping replaces
        x_window = min(max((cx / cw + 1.0) * (width / 2.0), -limit), limit)
        y_window = min(max((cy / cw + 1.0) * (height / 2.0), -limit), limit)
        return np.int64(np.rint(x_window * SUBPIXEL)), np.int64(np.rint(y_window * SUBPIXEL)), cz / cw, 1.0 / cw
    return np.int64(0), np.int64(0), 0.0, 0.0


@kernel()
def _outcode(planes, cx, cy, cz, cw):
    code = 0
    for p in range(planes.shape[0]):
        if planes[p, 0] * cx + planes[p, 1] * cy + planes[p, 2] * cz + planes[p, 3] * cw < 0:
            code |= 1 << p
    return code


@kernel()
def snap_vertices(clip, planes, width, height, limit):
    """Outcodes, snapped window coordinates, NDC depth and 1 / w of clip-space vertices.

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
    outcode = np.empty(n, np.int64)
    X = np.empty(n, np.int64)
    Y = np.empty(n, np.int64)
    z = np.empty(n)
    inv_w = np.empty(n)
    for v in range(n):
        outcode[v] = _outcode(planes, clip[v, 0], clip[v, 1], clip[v, 2], clip[v, 3])
        X[v], Y[v], z[v], inv_w[v] = _snap(clip[v, 0], clip[v, 1], clip[v, 2], clip[v, 3], width, height, limit)
    return outcode, X, Y, z, inv_w


@kernel()
def transform_vertices(start, stop, points, matrix, planes, width, height, limit, outcode, X, Y, z, inv_w):
    """:func:`snap_vertices` of world points: the 4 x 4 clip matrix applied on the fly.

    Parameters
    ----------
    points : (n, 3) float64, world positions
    matrix : (4, 4) float64, world -> clip (projection @ view)
    outcode, X, Y, z, inv_w : (n,) outputs, as :func:`snap_vertices` returns them
        (allocated by the caller: numpy's allocations are reused, numba's fault in afresh)

    Vertices ``start:stop`` (the kernels here run on index ranges, in parallel threads:
    :func:`shadekit._threads.run_chunks`).
    """
    for v in range(start, stop):
        x, y, w_ = points[v, 0], points[v, 1], points[v, 2]
        cx = matrix[0, 0] * x + matrix[0, 1] * y + matrix[0, 2] * w_ + matrix[0, 3]
        cy = matrix[1, 0] * x + matrix[1, 1] * y + matrix[1, 2] * w_ + matrix[1, 3]
        cz = matrix[2, 0] * x + matrix[2, 1] * y + matrix[2, 2] * w_ + matrix[2, 3]
        cw = matrix[3, 0] * x + matrix[3, 1] * y + matrix[3, 2] * w_ + matrix[3, 3]
        outcode[v] = _outcode(planes, cx, cy, cz, cw)
        X[v], Y[v], z[v], inv_w[v] = _snap(cx, cy, cz, cw, width, height, limit)


@kernel()
def setup_triangles(start, stop, X, Y, outcode, triangles, width, height, band_height, kind, first_band, last_band):
    """Classify every triangle and find the bands of rows whose pixel centres it may cover.

    Outputs (allocated by the caller)
    ---------------------------------
    kind : (m,) int8, 0: every corner inside every plane; 1: all corners outside one
        plane (dropped); 2: crosses a plane (to clip)
    first_band, last_band : (m,) int64, the bands of ``band_height`` window rows its
        bounding box reaches; ``first > last`` when it covers no pixel centre (sub-pixel
        slivers, off screen, zero area, or kind != 0)
    """
    for t in range(start, stop):
        a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
        oa, ob, oc = outcode[a], outcode[b], outcode[c]
        first_band[t], last_band[t] = 0, -1
        if (oa | ob | oc) == 0:
            kind[t] = 0
        elif (oa & ob & oc) != 0:
            kind[t] = 1
            continue
        else:
            kind[t] = 2
            continue
        i0, i1 = _centre_range(min(X[a], X[b], X[c]), max(X[a], X[b], X[c]), width)
        j0, j1 = _centre_range(min(Y[a], Y[b], Y[c]), max(Y[a], Y[b], Y[c]), height)
        if i0 <= i1 and j0 <= j1 and _edge(X[a], Y[a], X[b], Y[b], X[c], Y[c]) != 0:
            first_band[t], last_band[t] = j0 // band_height, j1 // band_height


@kernel()
def bin_bands(first_band, last_band, n_bands):
    """Group triangles by band, keeping the draw order within each band (which decides depth ties).

    A counting sort: count per band, prefix sum, write.

    Returns
    -------
    band_start : (n_bands + 1,) int64, band b's triangles are band_triangles[band_start[b]:band_start[b+1]]
    band_triangles : (total,) int64
    """
    band_start = np.zeros(n_bands + 1, np.int64)
    for t in range(first_band.shape[0]):
        for band in range(first_band[t], last_band[t] + 1):
            band_start[band + 1] += 1
    for band in range(n_bands):
        band_start[band + 1] += band_start[band]
    fill = band_start[:-1].copy()
    band_triangles = np.empty(band_start[n_bands], np.int64)
    for t in range(first_band.shape[0]):
        for band in range(first_band[t], last_band[t] + 1):
            band_triangles[fill[band]] = t
            fill[band] += 1
    return band_start, band_triangles


#: What :func:`raster_bands` does with each covered pixel centre.
NEAREST, COUNT, WRITE = 0, 1, 2


@kernel(inline=True)
def _in_front(z, other):
    """The depth rule, in one place: OpenGL's ``GL_LEQUAL`` (VTK's): of two fragments at
    equal depth, the one drawn later wins (is put in front)."""
    return z <= other


@kernel()
def raster_bands(first, stop, mode, X, Y, Z, triangles, band_start, band_triangles, width, height, band_height,
                 fill_rule, depth, primitive, count, offsets):
    """The rasterizer's one loop (tinyrenderer's shape): bounding box, edge functions, fill rule, then per mode.

    Bands ``first:stop`` of rows; bands run in parallel threads, each writing only its own rows. Per covered
    pixel centre, by ``mode``:

    - ``NEAREST``: the depth test (:func:`_in_front`) into ``depth`` / ``primitive``
      (flat (H * W,) buffers, row 0 at the top; initialised here to +inf / -1);
    - ``COUNT``: ``count`` += 1, every fragment (no depth test);
    - ``WRITE``: the fragment into its pixel's next free slot of the flat lists
      ``depth`` / ``primitive`` (pixel p owns ``offsets[p]:offsets[p + 1]``, the prefix
      sum of COUNT's counts; ``count`` is the per-pixel fill, initialised to
      ``offsets[:-1]``), then each pixel's list sorted front to back by an insertion
      sort with :func:`_in_front` (stable: equal depths keep the later-drawn fragment
      in front, so each list starts with NEAREST's winner).

    Parameters
    ----------
    X, Y : (v,) int64, snapped window coordinates; Z : (v,) float64 NDC depth
    triangles : (t, 3) int64; band_start, band_triangles : from :func:`bin_bands`
    depth : float64, primitive : int64, count : int64 buffers as above (unused ones may be empty)
    offsets : (H * W + 1,) int64 for WRITE (may be empty otherwise)
    """
    for band in range(first, stop):
        row_lo = band * band_height
        row_hi = min(height, row_lo + band_height) - 1
        if mode == NEAREST:
            for p in range((height - 1 - row_hi) * width, (height - row_lo) * width):
                depth[p] = np.inf
                primitive[p] = -1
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
                        p = pixel + i
                        if mode == COUNT:
                            count[p] += 1
                        else:
                            z = (wa * Z[a] + wb * Z[b] + wc * Z[c]) * inv_area
                            if mode == NEAREST:
                                if _in_front(z, depth[p]):
                                    depth[p] = z
                                    primitive[p] = t
                            else:
                                slot = count[p]
                                if slot < offsets[p + 1]:
                                    depth[slot] = z
                                    primitive[slot] = t
                                    count[p] = slot + 1
                    wa += step_a
                    wb += step_b
                    wc += step_c
        if mode == WRITE:
            for p in range((height - 1 - row_hi) * width, (height - row_lo) * width):
                first = offsets[p]
                for s in range(first + 1, count[p]):
                    z = depth[s]
                    drawn = primitive[s]
                    q = s - 1
                    while q >= first and _in_front(z, depth[q]):
                        depth[q + 1] = depth[q]
                        primitive[q + 1] = primitive[q]
                        q -= 1
                    depth[q + 1] = z
                    primitive[q + 1] = drawn


@kernel(inline=True)
def _weights(e0, e1, e2, area, inv_wa, inv_wb, inv_wc, perspective):
    """Barycentrics from the three exact edge functions: screen-linear (``e_k / area``), or
    perspective-correct as OpenGL does (``b_k / w_k`` renormalised; the area cancels)."""
    if perspective:
        wa, wb, wc = e0 * inv_wa, e1 * inv_wb, e2 * inv_wc
        scale = 1.0 / (wa + wb + wc)
        return wa * scale, wb * scale, wc * scale
    return e0 / area, e1 / area, e2 / area


@kernel(inline=True)
def _to_source(w0, w1, w2, mix):
    """A clipped sub-triangle's weights mapped back to its source triangle (``mix``: corner x source vertex)."""
    return (w0 * mix[0, 0] + w1 * mix[1, 0] + w2 * mix[2, 0], w0 * mix[0, 1] + w1 * mix[1, 1] + w2 * mix[2, 1],
            w0 * mix[0, 2] + w1 * mix[1, 2] + w2 * mix[2, 2])


@kernel()
def _owner(offsets, index):
    """The range ``offsets[k]:offsets[k+1]`` holding ``index`` (offsets ascending): a bisection."""
    low, high = 0, offsets.shape[0] - 2  # the answer lies in [low, high]
    while low < high:
        middle = (low + high + 1) // 2
        if index >= offsets[middle]:
            low = middle
        else:
            high = middle - 1
    return low


@kernel()
def resolve(first, stop, X, Y, inv_w, triangles, clip_slot, clip_barycentric, source, face_offsets, primitive, pixel, width,
            height, perspective, barycentric, linear, front, surface_id, face_id):
    """What each fragment is: its facing, surface and face, and (when asked) its barycentrics in its *source* face.

    Recomputes the three exact edge functions at the pixel centre (cheaper than
    storing them for every overdrawn fragment), divides by the area (screen-linear
    weights, the course's scanline), optionally makes them perspective-correct as
    OpenGL does (``b_k / w_k`` renormalised), and maps a clipped sub-triangle's
    weights back to its source triangle (:func:`_weights`, :func:`_to_source`). Serves the z-buffer
    (``pixel`` empty: fragment f is pixel f, row-major, row 0 at the top; uncovered
    where ``primitive < 0``) and the flat fragment lists (``pixel[f]`` its pixel).
    Rows ``first:stop`` of ``width`` fragments each (run in parallel threads).

    Parameters
    ----------
    primitive : (n,) int64, row of ``triangles`` of each fragment, -1 = none
    clip_slot, source : (t,) int64, or empty when no triangle was clipped (triangle t is face t)
    pixel : (n,) or (0,) int64
    face_offsets : (n_surfaces + 1,) int64, scene-wide face ranges of the surfaces
    perspective : bool, the weights of ``barycentric``

    Outputs (allocated by the caller)
    ---------------------------------
    barycentric : (n, 3) float64, 0 where uncovered; (0, 3) to skip (flat shading needs none)
    linear : (n, 3) float64, the screen-linear weights; (0, 3) to skip
    front : (n,) bool, counter-clockwise on screen (OpenGL's gl_FrontFacing), False where uncovered
    surface_id, face_id : (n,) int64, the surface and its face, -1 where uncovered
    """
    n = primitive.shape[0]
    weights = barycentric.shape[0] > 0
    screen_linear = linear.shape[0] > 0
    listed = pixel.shape[0] > 0
    for row in range(first, stop):  # a row of pixels (z-buffer) or of ``width`` consecutive fragments (lists)
        for f in range(row * width, min(n, (row + 1) * width)):
            t = primitive[f]
            if t < 0:
                if weights:
                    barycentric[f, 0] = barycentric[f, 1] = barycentric[f, 2] = 0.0
                if screen_linear:
                    linear[f, 0] = linear[f, 1] = linear[f, 2] = 0.0
                front[f] = False
                surface_id[f] = face_id[f] = -1
                continue
            p = pixel[f] if listed else f
            i, j = (p % width, height - 1 - p // width) if listed else (f - row * width, height - 1 - row)
            px, py = SUBPIXEL * i + _HALF, SUBPIXEL * j + _HALF
            a, b, c = triangles[t, 0], triangles[t, 1], triangles[t, 2]
            area = _edge(X[a], Y[a], X[b], Y[b], X[c], Y[c])
            front[f] = area > 0  # counter-clockwise on screen
            if weights or screen_linear:
                e0 = float(_edge(X[b], Y[b], X[c], Y[c], px, py))
                e1 = float(_edge(X[c], Y[c], X[a], Y[a], px, py))
                e2 = float(_edge(X[a], Y[a], X[b], Y[b], px, py))
                slot = clip_slot[t] if clip_slot.shape[0] > 0 else -1  # empty: nothing was clipped
                if weights:
                    w0, w1, w2 = _weights(e0, e1, e2, area, inv_w[a], inv_w[b], inv_w[c], perspective)
                    if slot >= 0:
                        w0, w1, w2 = _to_source(w0, w1, w2, clip_barycentric[slot])
                    barycentric[f, 0], barycentric[f, 1], barycentric[f, 2] = w0, w1, w2
                if screen_linear:
                    w0, w1, w2 = _weights(e0, e1, e2, area, inv_w[a], inv_w[b], inv_w[c], False)
                    if slot >= 0:
                        w0, w1, w2 = _to_source(w0, w1, w2, clip_barycentric[slot])
                    linear[f, 0], linear[f, 1], linear[f, 2] = w0, w1, w2
            face = source[t] if source.shape[0] > 0 else t  # empty: drawn triangle t is face t
            surface = _owner(face_offsets, face)
            surface_id[f] = surface
            face_id[f] = face - face_offsets[surface]
