"""Distances from points to triangles (exact, float64)."""

from __future__ import annotations

import numpy as np

__all__ = ["point_triangle_distance"]


def point_triangle_distance(point, corners) -> np.ndarray:
    """Distance from one point to each of many triangles (nearest point on the triangle).

    Parameters
    ----------
    point : array_like, shape (3,)
        World coordinates.
    corners : array_like, shape (m, 3, 3)
        The triangles' corners, world coordinates.

    Returns
    -------
    numpy.ndarray, shape (m,)
        Euclidean distances, world units; degenerate triangles fall back to their edges.

    Examples
    --------
    >>> tri = np.array([[[0., 0, 0], [2, 0, 0], [0, 2, 0]]])
    >>> point_triangle_distance([0.5, 0.5, 3], tri).tolist()   # above the inside
    [3.0]
    >>> point_triangle_distance([-1, 0, 0], tri).tolist()      # beside a corner
    [1.0]
    """
    p = np.asarray(point, dtype=float)
    corners = np.asarray(corners, dtype=float)
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    normal = np.cross(b - a, c - a)
    length = np.linalg.norm(normal, axis=1)
    unit = np.divide(normal, length[:, None], out=np.zeros_like(normal), where=length[:, None] > 0)
    height = np.einsum("ij,ij->i", p - a, unit)
    q = p - height[:, None] * unit
    inside = length > 0
    for start, end in ((a, b), (b, c), (c, a)):
        inside &= np.einsum("ij,ij->i", np.cross(end - start, q - start), normal) >= 0
    edge_distance = np.full(len(a), np.inf)
    for start, end in ((a, b), (b, c), (c, a)):
        edge = end - start
        squared = np.einsum("ij,ij->i", edge, edge)
        t = np.clip(np.einsum("ij,ij->i", p - start, edge) / np.where(squared > 0, squared, 1.0), 0.0, 1.0)
        edge_distance = np.minimum(edge_distance, np.linalg.norm(p - (start + t[:, None] * edge), axis=1))
    return np.where(inside, np.abs(height), edge_distance)
