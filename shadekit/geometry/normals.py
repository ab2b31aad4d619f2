"""Face and vertex normals of triangle meshes, with explicit zero branches.

A zero-area face or an unreferenced vertex has no normal: it gets the zero vector
(never NaN), and callers count such cases. Frames: whatever frame the points are in.
"""

from __future__ import annotations

import numpy as np

#: A face is degenerate when twice its area is below this fraction of its longest
#: edge squared: then the cross product has fewer than ~6 correct digits (float64).
DEGENERATE_RATIO = 1e-10
#: Faces per block of the vectorised passes (bounds their temporaries: about 0.1 GB).
CHUNK = 2 ** 20


def normalize(vectors, *, out_zero: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors along ``vectors`` and a mask of those that had no direction.

    Parameters
    ----------
    vectors : array_like, shape (..., 3)

    Returns
    -------
    unit : numpy.ndarray, shape (..., 3)
        ``vectors / |vectors|``; exactly ``out_zero`` where the length is 0 or not finite.
    zero : numpy.ndarray of bool, shape (...)

    Examples
    --------
    >>> unit, zero = normalize([[3.0, 0, 4], [0, 0, 0]])
    >>> unit.tolist(), zero.tolist()
    ([[0.6, 0.0, 0.8], [0.0, 0.0, 0.0]], [False, True])
    """
    vectors = np.asarray(vectors, dtype=float)
    length = np.sqrt(np.einsum("...i,...i->...", vectors, vectors))
    zero = ~(length > 0) | ~np.isfinite(length)
    safe = np.where(zero, 1.0, length)
    unit = np.where(zero[..., None], out_zero, vectors / safe[..., None])
    return unit, zero


def face_geometry(points: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit face normals by winding (counter-clockwise = front), areas and a degenerate mask.

    Parameters
    ----------
    points : numpy.ndarray, shape (n, 3)
    triangles : numpy.ndarray of int, shape (m, 3)

    Returns
    -------
    normals : (m, 3) unit normals, zero for degenerate faces
    areas : (m,) areas in squared world units
    degenerate : (m,) bool: repeated vertex index or area below ``DEGENERATE_RATIO``

    Examples
    --------
    >>> n, a, d = face_geometry(np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2]]))
    >>> n.tolist(), a.tolist(), d.tolist()
    ([[0.0, 0.0, 1.0]], [0.5], [False])
    """
    # Relative to the centroid, so large coordinate offsets do not eat the digits.
    centre = points.mean(axis=0) if len(points) else np.zeros(3)
    m = len(triangles)
    normals, twice_area = np.empty((m, 3)), np.empty(m)
    degenerate = np.empty(m, bool)
    for start in range(0, m, CHUNK):  # in blocks, so the temporaries stay small on huge meshes
        block = triangles[start:start + CHUNK]
        a, b, c = (points[block[:, k]] - centre for k in range(3))
        ab, bc, ca = b - a, c - b, a - c
        cross = _cross(ab, c - a)
        area2 = np.sqrt(_dot(cross, cross))
        longest_squared = np.maximum(np.maximum(_dot(ab, ab), _dot(bc, bc)), _dot(ca, ca))
        repeated = (block[:, 0] == block[:, 1]) | (block[:, 1] == block[:, 2]) | (block[:, 0] == block[:, 2])
        bad = repeated | ~(area2 > DEGENERATE_RATIO * longest_squared)
        normals[start:start + CHUNK] = cross / np.where(bad, 1.0, area2)[:, None]
        normals[start:start + CHUNK][bad] = 0.0
        twice_area[start:start + CHUNK], degenerate[start:start + CHUNK] = area2, bad
    return normals, 0.5 * twice_area, degenerate


def _dot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Row-wise dot products of (m, 3) arrays, x + y + z in that order."""
    return u[:, 0] * v[:, 0] + u[:, 1] * v[:, 1] + u[:, 2] * v[:, 2]


def _cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Row-wise cross products of (m, 3) arrays (np.cross's formula, without its axis handling)."""
    out = np.empty_like(u)
    out[:, 0] = u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1]
    out[:, 1] = u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2]
    out[:, 2] = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    return out


def corner_angles(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Interior angle in radians at each corner, shape (m, 3); 0 at degenerate corners."""
    local = points - points.mean(axis=0)
    corners = local[triangles]  # (m, 3, 3)
    to_next = np.roll(corners, -1, axis=1) - corners
    to_previous = np.roll(corners, 1, axis=1) - corners
    u, _ = normalize(to_next)
    v, _ = normalize(to_previous)
    cosine = np.clip(np.einsum("mki,mki->mk", u, v), -1.0, 1.0)
    return np.arccos(cosine)


def vertex_normals(points: np.ndarray, triangles: np.ndarray, face_normals: np.ndarray,
                   face_areas: np.ndarray, valid: np.ndarray, rule: str = "mean") -> tuple[np.ndarray, np.ndarray]:
    """Vertex normals as a weighted sum of the adjacent unit face normals.

    Parameters
    ----------
    points : (n, 3) ; triangles : (m, 3) int ; face_normals : (m, 3) unit ;
    face_areas : (m,) ; valid : (m,) bool, faces that take part (degenerate ones do not)
    rule : {"mean", "area", "angle"}
        Weight 1 (the course's mean), the face area, or the corner angle.

    Returns
    -------
    normals : (n, 3) unit, zero where the weighted sum vanishes or no valid face touches
    zero : (n,) bool mask of those vertices

    Examples
    --------
    >>> pts = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> tri = np.array([[0, 1, 2], [0, 3, 1]])
    >>> fn, fa, deg = face_geometry(pts, tri)
    >>> vn, zero = vertex_normals(pts, tri, fn, fa, ~deg)
    >>> vn[0].round(4).tolist(), zero.tolist()
    ([0.0, 0.7071, 0.7071], [False, False, False, False])
    """
    if rule == "mean":
        weights = np.ones(triangles.shape)
    elif rule == "area":
        weights = np.repeat(face_areas[:, None], 3, axis=1)
    elif rule == "angle":
        weights = corner_angles(points, triangles)
    else:
        raise ValueError(f"rule must be 'mean', 'area' or 'angle', got {rule!r}")
    weights = weights * valid[:, None]
    # One weighted count per corner and axis: temporaries of m values, not (m, 3, 3).
    summed = np.zeros((len(points), 3))
    for corner in range(3):
        index = np.ascontiguousarray(triangles[:, corner])
        for k in range(3):
            summed[:, k] += np.bincount(index, weights=weights[:, corner] * face_normals[:, k], minlength=len(points))
    return normalize(summed)
