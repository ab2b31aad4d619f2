"""Face and vertex normals of triangle meshes, with explicit zero branches.

A zero-area face or an unreferenced vertex has no normal: it gets the zero vector
(never NaN), and callers count such cases. Frames: whatever frame the points are in.
"""

from __future__ import annotations

import numpy as np

#: A face is degenerate when twice its area is below this fraction of its longest
#: edge squared: then the cross product has fewer than ~6 correct digits (float64).
DEGENERATE_RATIO = 1e-10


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
    local = points - points.mean(axis=0) if len(points) else points
    a, b, c = (local[triangles[:, k]] for k in range(3))
    cross = np.cross(b - a, c - a)
    twice_area = np.linalg.norm(cross, axis=1)
    edges = np.stack([b - a, c - b, a - c], axis=1)
    longest_squared = np.max(np.einsum("mki,mki->mk", edges, edges), axis=1)
    repeated = (triangles[:, 0] == triangles[:, 1]) | (triangles[:, 1] == triangles[:, 2]) | (triangles[:, 0] == triangles[:, 2])
    degenerate = repeated | ~(twice_area > DEGENERATE_RATIO * longest_squared)
    normals, _ = normalize(np.where(degenerate[:, None], 0.0, cross))
    return normals, 0.5 * twice_area, degenerate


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
    index = triangles.ravel()
    summed = np.stack(
        [np.bincount(index, weights=(weights * face_normals[:, None, k]).ravel(), minlength=len(points))
         for k in range(3)],
        axis=1,
    )
    return normalize(summed)
