"""Ray casting against triangles: a BVH and a watertight ray/triangle test.

The ray/triangle test is Woop, Benthin and Wald's watertight test ("Watertight
Ray/Triangle Intersection", JCGT 2(1), 2013), in float64: the ray is sheared so it
runs along +z from the origin, and the three 2D edge functions of the projected
triangle decide the hit. Two triangles sharing an edge evaluate that edge's function
from the same projected vertices in the opposite order, and IEEE arithmetic makes
the two results exact negatives of each other, so no ray slips between them.

The paper accepts a hit when an edge function is exactly 0, so a ray through an
edge or a vertex is reported by every triangle that touches it (two on an edge, the
whole fan on a vertex). Counting crossings needs exactly one: where an edge function
is exactly 0 its sign is decided by a symbolic perturbation of the ray, moved by
``(eps, eps**2)`` in the sheared plane (Edelsbrunner and Mücke's simulation of
simplicity). The perturbed sign is ``sign(Py - Qy)``, or ``sign(Qx - Px)`` when
that is 0 too, for the edge from P to Q: exact and antisymmetric, so the two sides
of a shared edge always disagree and exactly one triangle of a closed fan owns a
vertex. A ray through a vertex or an edge of a closed mesh therefore crosses it
exactly once.

Box tests use Ize's conservative slab test ("Robust BVH Ray Traversal", JCGT 2(2),
2013): the far distance is scaled by ``1 + 2 gamma_3`` so rounding cannot cull a
triangle whose vertex lies on its box. The BVH is built with binned SAH (16 bins,
leaves of at most 4 triangles, or 16 where splitting does not pay).

Parameters ``t`` are in units of the direction vector: a point on a ray is
``origin + t * direction``; directions need not be unit (a shadow ray toward a
point light uses ``light - origin`` and ``t`` in (0, 1)).

Every kernel of this module and its jitted helpers live here (numba's on-disk
cache is keyed on this file).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import prange

from shadekit._jit import kernel
from shadekit._validate import as_points, freeze

__all__ = [
    "BVH", "RayHits", "build_bvh", "scene_bvh", "closest_hit", "any_hit", "count_hits", "crossing_sum",
    "ray_offset", "shadow_rays", "LEAF_SIZE", "OFFSET_SCALE", "OFFSET_MAGNITUDE",
]

#: Triangles per leaf the SAH build aims for.
LEAF_SIZE = 4
#: Shadow-ray start offset, relative to the scene's size (bounding-box diagonal).
OFFSET_SCALE = 1e-9
#: Shadow-ray start offset, relative to the largest coordinate of the point (float64
#: rounding grows with the coordinates' magnitude: a point at 1e6 needs more).
OFFSET_MAGNITUDE = 1024 * np.finfo(np.float64).eps

_BINS = 16
_MAX_LEAF = 16
_STACK = 256
_FORCE_MEDIAN_DEPTH = 64
_BLOCK = 64
_EPS = np.finfo(np.float64).eps
_GAMMA3 = 3 * _EPS / (1 - 3 * _EPS)
#: Placeholders for the outputs (and weights) a query of the other kind does not use.
_NO_WEIGHTS, _NO_SUM, _NO_SLOT = np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0, np.int64)
_NO_T, _NO_BARY = np.zeros(0), np.zeros((0, 3))


# --------------------------------------------------------------------------- kernels


@kernel()
def _edge_sign(e, py, qy, px, qx):
    """Sign of the edge function ``e`` of the edge P -> Q, perturbed where it is exactly 0."""
    if e > 0.0:
        return 1
    if e < 0.0:
        return -1
    # e == 0: the origin is on the edge's line; move it by (eps, eps^2) symbolically:
    # e(s) = e + sx (Py - Qy) + sy (Qx - Px).
    if py > qy:
        return 1
    if py < qy:
        return -1
    if qx > px:
        return 1
    if qx < px:
        return -1
    return 0


@kernel()
def _ray_frame(dx, dy, dz):
    """Woop's shear: axes kx, ky, kz (kz = largest |d|) and Sx, Sy, Sz."""
    ax, ay, az = abs(dx), abs(dy), abs(dz)
    kz = 0
    if ay > ax:
        kz = 1
        if az > ay:
            kz = 2
    elif az > ax:
        kz = 2
    kx = (kz + 1) % 3
    ky = (kx + 1) % 3
    d = (dx, dy, dz)
    dkz = d[kz]
    if dkz < 0.0:
        # Swapping keeps the winding, so the determinant's sign means the same for every ray.
        kx, ky = ky, kx
    return kx, ky, kz, d[kx] / dkz, d[ky] / dkz, 1.0 / dkz


@kernel()
def _intersect(verts, i, o, kx, ky, kz, sx, sy, sz):
    """Watertight test of triangle ``verts[i]`` against the sheared ray.

    Returns (hit, t, b0, b1, b2, facing) with barycentrics of vertices 0, 1, 2 and
    facing = sign of the determinant: +1 where the ray meets the triangle's front
    (its counter-clockwise normal points against the ray), -1 where it meets the back.
    """
    az_ = verts[i, 0, kz] - o[kz]
    bz_ = verts[i, 1, kz] - o[kz]
    cz_ = verts[i, 2, kz] - o[kz]
    ax = (verts[i, 0, kx] - o[kx]) - sx * az_
    ay = (verts[i, 0, ky] - o[ky]) - sy * az_
    bx = (verts[i, 1, kx] - o[kx]) - sx * bz_
    by = (verts[i, 1, ky] - o[ky]) - sy * bz_
    cx = (verts[i, 2, kx] - o[kx]) - sx * cz_
    cy = (verts[i, 2, ky] - o[ky]) - sy * cz_
    u = cx * by - cy * bx
    v = ax * cy - ay * cx
    w = bx * ay - by * ax
    su = _edge_sign(u, cy, by, cx, bx)
    sv = _edge_sign(v, ay, cy, ax, cx)
    sw = _edge_sign(w, by, ay, bx, ax)
    if su == 0 or su != sv or su != sw:
        return False, 0.0, 0.0, 0.0, 0.0, 0
    det = u + v + w
    if det == 0.0:
        return False, 0.0, 0.0, 0.0, 0.0, 0
    t = (u * (sz * az_) + v * (sz * bz_) + w * (sz * cz_)) / det
    return True, t, u / det, v / det, w / det, su


@kernel()
def _box_entry(o, d, inv, bmin, bmax, node, t0, t1):
    """Entry distance of the ray into box ``node`` within [t0, t1], or inf where it misses."""
    near = t0
    far = t1
    for a in range(3):
        if d[a] == 0.0:
            if o[a] < bmin[node, a] or o[a] > bmax[node, a]:
                return np.inf
        else:
            ta = (bmin[node, a] - o[a]) * inv[a]
            tb = (bmax[node, a] - o[a]) * inv[a]
            if ta > tb:
                ta, tb = tb, ta
            tb *= 1.0 + 2.0 * _GAMMA3
            if ta > near:
                near = ta
            if tb < far:
                far = tb
    if near > far:
        return np.inf
    return near


@kernel()
def _box_area(lo0, lo1, lo2, hi0, hi1, hi2):
    x, y, z = hi0 - lo0, hi1 - lo1, hi2 - lo2
    return 2.0 * (x * y + y * z + z * x)


@kernel()
def _build(tri_min, tri_max, cent, leaf_size):
    """Binned-SAH BVH. Nodes come in sibling pairs: an inner node's children are
    ``start`` and ``start + 1``; a leaf (count > 0) owns ``order[start:start + count]``."""
    m = cent.shape[0]
    cap = 2 * m + 1
    node_min = np.empty((cap, 3))
    node_max = np.empty((cap, 3))
    node_start = np.zeros(cap, np.int64)
    node_count = np.zeros(cap, np.int64)
    order = np.arange(m)
    stack = np.empty((cap, 4), np.int64)
    sp = 0
    stack[sp, 0], stack[sp, 1], stack[sp, 2], stack[sp, 3] = 0, 0, m, 0
    sp += 1
    n_nodes = 1
    bin_count = np.zeros(_BINS, np.int64)
    bin_lo = np.empty((_BINS, 3))
    bin_hi = np.empty((_BINS, 3))
    right_area = np.empty(_BINS)
    right_count = np.zeros(_BINS, np.int64)
    while sp > 0:
        sp -= 1
        node, start, count, depth = stack[sp, 0], stack[sp, 1], stack[sp, 2], stack[sp, 3]
        lo = np.full(3, np.inf)
        hi = np.full(3, -np.inf)
        clo = np.full(3, np.inf)
        chi = np.full(3, -np.inf)
        for k in range(start, start + count):
            t = order[k]
            for a in range(3):
                lo[a] = min(lo[a], tri_min[t, a])
                hi[a] = max(hi[a], tri_max[t, a])
                clo[a] = min(clo[a], cent[t, a])
                chi[a] = max(chi[a], cent[t, a])
        for a in range(3):
            node_min[node, a] = lo[a]
            node_max[node, a] = hi[a]
        node_start[node] = start
        node_count[node] = count
        if count <= leaf_size:
            continue
        best_axis = -1
        best_split = -1
        best_cost = np.inf
        if depth < _FORCE_MEDIAN_DEPTH:
            for axis in range(3):
                extent = chi[axis] - clo[axis]
                if not extent > 0.0:
                    continue
                bin_count[:] = 0
                bin_lo[:] = np.inf
                bin_hi[:] = -np.inf
                scale = _BINS / extent
                for k in range(start, start + count):
                    t = order[k]
                    b = int((cent[t, axis] - clo[axis]) * scale)
                    if b >= _BINS:
                        b = _BINS - 1
                    if b < 0:
                        b = 0
                    bin_count[b] += 1
                    for a in range(3):
                        bin_lo[b, a] = min(bin_lo[b, a], tri_min[t, a])
                        bin_hi[b, a] = max(bin_hi[b, a], tri_max[t, a])
                # Sweep from the right: area and count of bins b.._BINS-1.
                r0, r1, r2 = np.inf, np.inf, np.inf
                s0, s1, s2 = -np.inf, -np.inf, -np.inf
                n_right = 0
                for b in range(_BINS - 1, 0, -1):
                    n_right += bin_count[b]
                    r0, r1, r2 = min(r0, bin_lo[b, 0]), min(r1, bin_lo[b, 1]), min(r2, bin_lo[b, 2])
                    s0, s1, s2 = max(s0, bin_hi[b, 0]), max(s1, bin_hi[b, 1]), max(s2, bin_hi[b, 2])
                    right_count[b] = n_right
                    right_area[b] = _box_area(r0, r1, r2, s0, s1, s2) if n_right > 0 else 0.0
                l0, l1, l2 = np.inf, np.inf, np.inf
                m0, m1, m2 = -np.inf, -np.inf, -np.inf
                n_left = 0
                for b in range(_BINS - 1):
                    n_left += bin_count[b]
                    l0, l1, l2 = min(l0, bin_lo[b, 0]), min(l1, bin_lo[b, 1]), min(l2, bin_lo[b, 2])
                    m0, m1, m2 = max(m0, bin_hi[b, 0]), max(m1, bin_hi[b, 1]), max(m2, bin_hi[b, 2])
                    if n_left == 0 or right_count[b + 1] == 0:
                        continue
                    cost = _box_area(l0, l1, l2, m0, m1, m2) * n_left + right_area[b + 1] * right_count[b + 1]
                    if cost < best_cost:
                        best_cost = cost
                        best_axis = axis
                        best_split = b
        leaf_cost = _box_area(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]) * count
        if best_axis >= 0 and best_cost >= leaf_cost and count <= _MAX_LEAF:
            continue
        n_left = 0
        if best_axis >= 0:
            extent = chi[best_axis] - clo[best_axis]
            scale = _BINS / extent
            i = start
            j = start + count - 1
            while i <= j:
                b = int((cent[order[i], best_axis] - clo[best_axis]) * scale)
                if b >= _BINS:
                    b = _BINS - 1
                if b <= best_split:
                    i += 1
                else:
                    order[i], order[j] = order[j], order[i]
                    j -= 1
            n_left = i - start
        if n_left == 0 or n_left == count:
            # Coincident centroids or a very deep tree: an object median keeps the depth logarithmic.
            axis = 0
            for a in range(3):
                if chi[a] - clo[a] > chi[axis] - clo[axis]:
                    axis = a
            keys = np.empty(count)
            for k in range(count):
                keys[k] = cent[order[start + k], axis]
            sorted_k = np.argsort(keys, kind="mergesort")
            chunk = order[start:start + count].copy()
            for k in range(count):
                order[start + k] = chunk[sorted_k[k]]
            n_left = count // 2
        left = n_nodes
        n_nodes += 2
        node_start[node] = left
        node_count[node] = 0
        stack[sp, 0], stack[sp, 1], stack[sp, 2], stack[sp, 3] = left + 1, start + n_left, count - n_left, depth + 1
        sp += 1
        stack[sp, 0], stack[sp, 1], stack[sp, 2], stack[sp, 3] = left, start, n_left, depth + 1
        sp += 1
    return node_min[:n_nodes].copy(), node_max[:n_nodes].copy(), node_start[:n_nodes].copy(), \
        node_count[:n_nodes].copy(), order


@kernel(parallel=True)
def _traverse(closest, origins, directions, t_min, t_max, node_min, node_max, node_start, node_count, verts,
              weights, signed, stop_at_first, out_t, out_slot, out_bary, out_sum):
    """The one BVH traversal, for both kinds of query.

    ``closest``: the nearest hit in (t_min, t_max): the interval shrinks to it as hits are
    found and the nearer child is searched first; writes ``out_t``, ``out_slot`` (-1: no
    hit) and ``out_bary``. Otherwise: the sum over every hit in (t_min, t_max) of its
    slot's weight (times the facing sign if ``signed``; only the first hit if
    ``stop_at_first``) into ``out_sum``.
    """
    n = origins.shape[0]
    n_blocks = (n + _BLOCK - 1) // _BLOCK
    for block in prange(n_blocks):
        stack = np.empty(_STACK, np.int64)
        inv = np.empty(3)
        for r in range(block * _BLOCK, min(n, (block + 1) * _BLOCK)):
            o = origins[r]
            d = directions[r]
            for a in range(3):
                inv[a] = 1.0 / d[a] if d[a] != 0.0 else 0.0
            kx, ky, kz, sx, sy, sz = _ray_frame(d[0], d[1], d[2])
            lo = t_min[r]
            hi = t_max[r]
            best_slot = -1
            b0 = b1 = b2 = 0.0
            total = 0
            stack[0] = 0
            sp = 1
            done = False
            while sp > 0 and not done:
                sp -= 1
                node = stack[sp]
                if _box_entry(o, d, inv, node_min, node_max, node, lo, hi) == np.inf:
                    continue
                count = node_count[node]
                if count > 0:
                    first = node_start[node]
                    for s in range(first, first + count):
                        hit, t, c0, c1, c2, facing = _intersect(verts, s, o, kx, ky, kz, sx, sy, sz)
                        if hit and t > lo and t < hi:
                            if closest:
                                hi = t
                                best_slot = s
                                b0, b1, b2 = c0, c1, c2
                            else:
                                total += weights[s] * facing if signed else weights[s]
                                if stop_at_first:
                                    done = True
                                    break
                else:
                    left = node_start[node]
                    if closest:
                        t_left = _box_entry(o, d, inv, node_min, node_max, left, lo, hi)
                        t_right = _box_entry(o, d, inv, node_min, node_max, left + 1, lo, hi)
                        # Push the farther child first so the nearer one is searched first;
                        # a child the ray misses is not pushed.
                        near, far, t_near, t_far = (left, left + 1, t_left, t_right) if t_left <= t_right \
                            else (left + 1, left, t_right, t_left)
                        if t_far < np.inf:
                            stack[sp] = far
                            sp += 1
                        if t_near < np.inf:
                            stack[sp] = near
                            sp += 1
                    else:
                        stack[sp] = left + 1
                        stack[sp + 1] = left
                        sp += 2
            if closest:
                out_slot[r] = best_slot
                if best_slot >= 0:
                    out_t[r] = hi
                    out_bary[r, 0] = b0
                    out_bary[r, 1] = b1
                    out_bary[r, 2] = b2
            else:
                out_sum[r] = total


# --------------------------------------------------------------------------- Python API


@dataclass(frozen=True, eq=False)
class BVH:
    """A bounding volume hierarchy over triangles, ready for the ray queries.

    World frame, float64. Arrays are read-only.

    Attributes
    ----------
    points : (n, 3) float64
        Vertices as given.
    triangles : (m, 3) int64
        Vertex indices as given; query results name triangles by their row here.
    face_offsets : (k + 1,) int64
        For a scene BVH, surface ``s`` owns triangles ``face_offsets[s]:face_offsets[s + 1]``
        (its ``prepared.triangles`` in order); ``[0, m]`` otherwise.
    face_normals : (m, 3) float64
        Unit normals by winding (counter-clockwise = front), 0 for degenerate triangles.
    scale : float
        Diagonal of the points' bounding box (world units), what offsets scale with.
    node_min, node_max : (N, 3) float64
        Node boxes.
    node_start, node_count : (N,) int64
        Leaves (count > 0) own leaf slots ``start:start + count``; an inner node's
        children are nodes ``start`` and ``start + 1``.
    order : (m,) int64
        Triangle (row of ``triangles``) in each leaf slot.
    slot_vertices : (m, 3, 3) float64
        Vertex coordinates of each leaf slot's triangle, copied bit for bit.
    """

    points: np.ndarray
    triangles: np.ndarray
    face_offsets: np.ndarray
    face_normals: np.ndarray
    scale: float
    node_min: np.ndarray
    node_max: np.ndarray
    node_start: np.ndarray
    node_count: np.ndarray
    order: np.ndarray
    slot_vertices: np.ndarray

    def __post_init__(self):
        freeze(self)

    @property
    def n_triangles(self) -> int:
        """Number of triangles."""
        return len(self.triangles)

    @property
    def n_nodes(self) -> int:
        """Number of nodes (inner and leaves)."""
        return len(self.node_count)

    def depth(self) -> int:
        """Longest root-to-leaf path (1 for a single leaf)."""
        best, stack = 0, [(0, 1)]
        while stack:
            node, level = stack.pop()
            best = max(best, level)
            if self.node_count[node] == 0:
                left = int(self.node_start[node])
                stack += [(left, level + 1), (left + 1, level + 1)]
        return best

    def locate(self, triangle) -> tuple[np.ndarray, np.ndarray]:
        """Scene-wide triangle ids -> (surface index, face index in that surface); -1 stays -1.

        Examples
        --------
        >>> import pyvista as pv
        >>> bvh = build_bvh(pv.Sphere().points, pv.Sphere().regular_faces)
        >>> [a.tolist() for a in bvh.locate([0, -1])]
        [[0, -1], [0, -1]]
        """
        triangle = np.asarray(triangle, dtype=np.int64)
        surface = np.searchsorted(self.face_offsets, triangle, side="right") - 1
        surface = np.where(triangle < 0, -1, surface)
        face = np.where(triangle < 0, -1, triangle - self.face_offsets[np.maximum(surface, 0)])
        return surface, face


@dataclass(frozen=True, eq=False)
class RayHits:
    """Closest hits of a batch of rays.

    Attributes
    ----------
    hit : (n,) bool
    t : (n,) float64
        Ray parameter of the hit (units of the direction vector), inf where missed.
    triangle : (n,) int64
        Row of ``bvh.triangles`` hit, -1 where missed.
    barycentric : (n, 3) float64
        Weights of the triangle's vertices 0, 1, 2 at the hit (sum 1), 0 where missed.
    """

    hit: np.ndarray
    t: np.ndarray
    triangle: np.ndarray
    barycentric: np.ndarray

    def points(self, origins, directions) -> np.ndarray:
        """World positions ``origin + t * direction`` of the hits, NaN where missed."""
        t = np.where(self.hit, self.t, np.nan)
        return np.asarray(origins, float) + t[:, None] * np.asarray(directions, float)


def build_bvh(points, triangles, *, face_offsets=None) -> BVH:
    """Build a BVH (binned SAH) over triangles.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        World coordinates, finite.
    triangles : array_like of int, shape (m, 3)
        Vertex indices into ``points``, m >= 1. Degenerate triangles are kept; no ray hits them.
    face_offsets : array_like of int, shape (k + 1,), optional
        Where each surface's triangles start (see :attr:`BVH.face_offsets`).

    Returns
    -------
    BVH

    Examples
    --------
    >>> import pyvista as pv
    >>> cube = pv.Cube().triangulate()
    >>> bvh = build_bvh(cube.points, cube.regular_faces)
    >>> bvh.n_triangles, bool(bvh.scale > 1.7)
    (12, True)
    """
    points = as_points(points, "points")
    try:
        triangles = np.asarray(triangles)
    except (TypeError, ValueError):
        raise TypeError(f"triangles must be an integer array, got {type(triangles).__name__}") from None
    if triangles.ndim != 2 or triangles.shape[1] != 3 or len(triangles) == 0:
        raise ValueError(f"triangles must have shape (m, 3) with m >= 1, got shape {triangles.shape}")
    if not np.issubdtype(triangles.dtype, np.integer):
        raise TypeError(f"triangles must hold integer vertex indices, got dtype {triangles.dtype}")
    triangles = np.ascontiguousarray(triangles, dtype=np.int64)
    if triangles.min() < 0 or triangles.max() >= len(points):
        raise ValueError(f"triangles index vertices 0..{len(points) - 1}, got indices "
                         f"{int(triangles.min())}..{int(triangles.max())}")
    if face_offsets is None:
        face_offsets = np.array([0, len(triangles)], dtype=np.int64)
    face_offsets = np.asarray(face_offsets, dtype=np.int64)
    if face_offsets[0] != 0 or face_offsets[-1] != len(triangles) or np.any(np.diff(face_offsets) < 0):
        raise ValueError(f"face_offsets must rise from 0 to {len(triangles)}, got {face_offsets.tolist()}")
    corners = points[triangles]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    length = np.linalg.norm(normals, axis=1)
    normals = np.divide(normals, length[:, None], out=np.zeros_like(normals), where=length[:, None] > 0)
    scale = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0))) if len(points) else 0.0
    # Boxes grown by a hair so a vertex on a box face is never culled by rounding (the
    # slab test is conservative as well; this covers boxes of zero thickness).
    pad = 1e-12 * (scale + np.abs(points).max())
    tri_min = corners.min(axis=1) - pad
    tri_max = corners.max(axis=1) + pad
    node_min, node_max, node_start, node_count, order = _build(tri_min, tri_max, corners.mean(axis=1), LEAF_SIZE)
    slot_vertices = np.ascontiguousarray(corners[order])
    return BVH(points, triangles, face_offsets, normals, scale, node_min, node_max, node_start, node_count,
               order, slot_vertices)


def scene_bvh(scene) -> BVH:
    """A BVH over every surface of a scene (their prepared triangles, in surface order).

    Parameters
    ----------
    scene : shadekit.Scene

    Returns
    -------
    BVH
        ``locate`` maps its triangle ids back to (surface, face).

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> bvh = scene_bvh(default_scene((40, 30)))
    >>> bvh.face_offsets.tolist()
    [0, 144, 162]
    """
    from shadekit.scene import Scene

    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    points, triangles, offsets, base = [], [], [0], 0
    for surface in scene.surfaces:
        prepared = surface.prepared
        points.append(prepared.points)
        triangles.append(prepared.triangles + base)
        base += len(prepared.points)
        offsets.append(offsets[-1] + len(prepared.triangles))
    return build_bvh(np.concatenate(points), np.concatenate(triangles), face_offsets=np.array(offsets))


def _rays(bvh, origins, directions, t_min, t_max):
    if not isinstance(bvh, BVH):
        raise TypeError(f"bvh must be a BVH (from build_bvh or scene_bvh), got {type(bvh).__name__}")
    origins = as_points(origins, "origins")
    directions = as_points(directions, "directions")
    if directions.shape != origins.shape:
        raise ValueError(f"directions must have the shape of origins {origins.shape}, got {directions.shape}")
    zero = ~directions.any(axis=1)
    if zero.any():
        raise ValueError(f"directions must be non-zero; {int(zero.sum())} are zero (first: row {int(np.argmax(zero))})")
    n = len(origins)
    bounds = []
    for value, name in ((t_min, "t_min"), (t_max, "t_max")):
        array = np.broadcast_to(np.asarray(value, dtype=np.float64), (n,))
        if np.isnan(array).any():
            raise ValueError(f"{name} must not be NaN")
        bounds.append(np.ascontiguousarray(array))
    return origins, directions, bounds[0], bounds[1]


def closest_hit(bvh: BVH, origins, directions, *, t_min=0.0, t_max=np.inf) -> RayHits:
    """The nearest triangle each ray meets with ``t_min < t < t_max``.

    Parameters
    ----------
    bvh : BVH
    origins, directions : array_like, shape (n, 3)
        World frame; directions non-zero, not necessarily unit.
    t_min, t_max : float or array_like of shape (n,)
        Open interval of accepted ray parameters (units of the direction vector).

    Returns
    -------
    RayHits

    Examples
    --------
    >>> import pyvista as pv
    >>> cube = pv.Cube().triangulate()
    >>> bvh = build_bvh(cube.points, cube.regular_faces)
    >>> hits = closest_hit(bvh, [[0, 0, 5.0]], [[0, 0, -1.0]])
    >>> hits.t.tolist(), hits.hit.tolist()
    ([4.5], [True])
    """
    origins, directions, lo, hi = _rays(bvh, origins, directions, t_min, t_max)
    n = len(origins)
    t = np.full(n, np.inf)
    slot = np.full(n, -1, np.int64)
    bary = np.zeros((n, 3))
    if n:
        _traverse(True, origins, directions, lo, hi, bvh.node_min, bvh.node_max, bvh.node_start, bvh.node_count,
                  bvh.slot_vertices, _NO_WEIGHTS, False, False, t, slot, bary, _NO_SUM)
    hit = slot >= 0
    triangle = np.where(hit, bvh.order[np.maximum(slot, 0)], -1)
    return RayHits(hit, t, triangle, bary)


def _sum(bvh, origins, directions, t_min, t_max, weights, signed, stop):
    origins, directions, lo, hi = _rays(bvh, origins, directions, t_min, t_max)
    out = np.zeros(len(origins), np.int64)
    if len(origins):
        _traverse(False, origins, directions, lo, hi, bvh.node_min, bvh.node_max, bvh.node_start, bvh.node_count,
                  bvh.slot_vertices, weights, signed, stop, _NO_T, _NO_SLOT, _NO_BARY, out)
    return out


def any_hit(bvh: BVH, origins, directions, *, t_min=0.0, t_max=np.inf) -> np.ndarray:
    """Whether each ray meets any triangle with ``t_min < t < t_max`` (stops at the first found).

    Parameters
    ----------
    bvh : BVH
    origins, directions : array_like, shape (n, 3)
    t_min, t_max : float or array_like of shape (n,)

    Returns
    -------
    numpy.ndarray, shape (n,), bool

    Examples
    --------
    >>> import pyvista as pv
    >>> cube = pv.Cube().triangulate()
    >>> bvh = build_bvh(cube.points, cube.regular_faces)
    >>> any_hit(bvh, [[0, 0, 5.0], [0, 0, 5.0]], [[0, 0, -1.0], [0, 0, 1.0]]).tolist()
    [True, False]
    """
    ones = np.ones(bvh.n_triangles if isinstance(bvh, BVH) else 0, np.int64)
    return _sum(bvh, origins, directions, t_min, t_max, ones, False, True) > 0


def count_hits(bvh: BVH, origins, directions, *, t_min=0.0, t_max=np.inf) -> np.ndarray:
    """How many triangles each ray crosses with ``t_min < t < t_max``.

    A ray through an edge or a vertex counts once (the perturbed tie rule, see the
    module docstring), so the parity says whether a point is inside a closed mesh.

    Parameters
    ----------
    bvh : BVH
    origins, directions : array_like, shape (n, 3)
    t_min, t_max : float or array_like of shape (n,)

    Returns
    -------
    numpy.ndarray, shape (n,), int64

    Examples
    --------
    >>> import pyvista as pv
    >>> cube = pv.Cube().triangulate()   # corner (0.5, 0.5, 0.5): three faces meet there
    >>> bvh = build_bvh(cube.points, cube.regular_faces)
    >>> count_hits(bvh, [[0, 0, 0.0]], [[1, 1, 1.0]]).tolist()
    [1]
    """
    ones = np.ones(bvh.n_triangles if isinstance(bvh, BVH) else 0, np.int64)
    return _sum(bvh, origins, directions, t_min, t_max, ones, False, False)


def crossing_sum(bvh: BVH, origins, directions, weights, *, t_min=0.0, t_max=np.inf) -> np.ndarray:
    """Signed, weighted count of the triangles each ray crosses with ``t_min < t < t_max``.

    A crossing adds ``+weight`` where the ray meets the triangle's front (its
    counter-clockwise normal points against the ray: the ray *enters* through an
    outward-oriented face) and ``-weight`` where it meets the back (leaves).
    For outward-oriented closed volumes, minus the sum along a ray from a point to
    infinity is the number of volumes containing the point (its winding number).

    Parameters
    ----------
    bvh : BVH
    origins, directions : array_like, shape (n, 3)
    weights : array_like of int, shape (m,)
        One integer per triangle (row of ``bvh.triangles``).
    t_min, t_max : float or array_like of shape (n,)

    Returns
    -------
    numpy.ndarray, shape (n,), int64

    Examples
    --------
    >>> import pyvista as pv
    >>> cube = pv.Cube().triangulate()   # outward normals
    >>> bvh = build_bvh(cube.points, cube.regular_faces)
    >>> crossing_sum(bvh, [[0, 0, 5.0], [0, 0, 0.0]], [[0, 0, -1.0]] * 2, np.ones(12, int)).tolist()
    [0, -1]
    """
    if not isinstance(bvh, BVH):
        raise TypeError(f"bvh must be a BVH (from build_bvh or scene_bvh), got {type(bvh).__name__}")
    weights = np.asarray(weights)
    if weights.shape != (bvh.n_triangles,) or not np.issubdtype(weights.dtype, np.integer):
        raise ValueError(f"weights must be integers of shape ({bvh.n_triangles},), got {weights.dtype} {weights.shape}")
    slot_weights = np.ascontiguousarray(weights.astype(np.int64)[bvh.order])
    return _sum(bvh, origins, directions, t_min, t_max, slot_weights, True, False)


def ray_offset(points, scale: float) -> np.ndarray:
    """Length of the start offset of rays leaving ``points`` (world units).

    ``OFFSET_SCALE * scale + OFFSET_MAGNITUDE * max|p_i|``: rounding in a computed
    surface point grows with the scene's size and with the coordinates' magnitude,
    and the offset must exceed it (about 1e-9 of the scene's size; 2.3e-7 at a
    coordinate of 1e6). It is far below a pixel, so contact shadows do not leak.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    scale : float
        The scene's size (e.g. :attr:`BVH.scale`), > 0.

    Returns
    -------
    numpy.ndarray, shape (n,)

    Examples
    --------
    >>> ray_offset([[0, 0, 0], [1e6, 0, 0]], 1.0).round(12).tolist()
    [1e-09, 2.28374e-07]
    """
    points = as_points(points, "points")
    if not (np.isfinite(scale) and scale > 0):
        raise ValueError(f"scale must be a positive finite size, got {scale!r}")
    return OFFSET_SCALE * scale + OFFSET_MAGNITUDE * np.abs(points).max(axis=1)


def shadow_rays(points, normals, light, scale: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shadow rays from surface points toward a light, started off the surface.

    Each origin is moved by :func:`ray_offset` along the normal, to the side of the
    surface that faces the light (``sign(n · L)``; points whose normal is 0 are moved
    toward the light instead). Toward a point light the ray is the segment to the
    light, ``t`` in (0, t_max) with ``t_max`` stopping one offset short of the light
    (a light lying on a surface does not shadow itself); toward a directional light
    it is unbounded.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        World positions on the surfaces.
    normals : array_like, shape (n, 3)
        Any non-zero normals of the surfaces there (length ignored), or 0.
    light : DirectionalLight or PointLight
    scale : float
        The scene's size.

    Returns
    -------
    origins : (n, 3), directions : (n, 3), t_max : (n,)

    Examples
    --------
    >>> from shadekit.scene import PointLight
    >>> o, d, t = shadow_rays([[0, 0, 0]], [[0, 0, 1]], PointLight((0, 0, 2)), 1.0)
    >>> bool(o[0, 2] > 0), d.round(6).tolist(), bool(t[0] < 1)
    (True, [[0.0, 0.0, 2.0]], True)
    """
    from shadekit.scene import DirectionalLight, PointLight

    points = as_points(points, "points")
    normals = as_points(normals, "normals")
    if normals.shape != points.shape:
        raise ValueError(f"normals must have the shape of points {points.shape}, got {normals.shape}")
    delta = ray_offset(points, scale)
    if isinstance(light, PointLight):
        toward = np.asarray(light.position) - points
    elif isinstance(light, DirectionalLight):
        toward = np.broadcast_to(np.asarray(light.to_light), points.shape)
    else:
        raise TypeError(f"light must be a DirectionalLight or PointLight, got {type(light).__name__}")
    length = np.linalg.norm(normals, axis=1)
    unit = np.divide(normals, length[:, None], out=np.zeros_like(normals), where=length[:, None] > 0)
    side = np.sign(np.einsum("ij,ij->i", unit, toward))
    toward_length = np.linalg.norm(toward, axis=1)
    toward_unit = np.divide(toward, toward_length[:, None], out=np.zeros_like(toward),
                            where=toward_length[:, None] > 0)
    # Where the normal is 0 or the light lies in the tangent plane, move toward the light.
    step = np.where((side != 0)[:, None], side[:, None] * unit, toward_unit)
    origins = points + delta[:, None] * step
    if isinstance(light, PointLight):
        directions = np.asarray(light.position) - origins
        distance = np.linalg.norm(directions, axis=1)
        t_max = np.where(distance > delta, 1.0 - delta / np.maximum(distance, 1e-300), 0.0)
        # A point at the light itself: any non-zero direction, and nothing to hit.
        directions[distance == 0] = (0.0, 0.0, 1.0)
    else:
        directions = np.array(toward, dtype=float)
        t_max = np.full(len(points), np.inf)
    return origins, directions, t_max
