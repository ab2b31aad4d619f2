"""Every surface of a scene in one index space: what the raster and shading kernels read.

A scene of one surface uses its prepared arrays as they are (no copy); several
surfaces are concatenated once and the result is kept while the surfaces live, so a
scene that differs only in lights or materials (same ``Surface`` objects) reuses it.
"""

from __future__ import annotations

import weakref
from collections import OrderedDict
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from shadekit._validate import read_only_view

__all__ = ["SceneGeometry", "scene_geometry"]

#: How many multi-surface geometries are kept (least recently used dropped first).
CACHE_SIZE = 4
_cache: OrderedDict = OrderedDict()


@dataclass(frozen=True, eq=False)
class SceneGeometry:
    """The scene's surfaces as one mesh. World frame, float64; indices int64, C-contiguous.

    Attributes
    ----------
    points, vertex_normals : (n, 3)
    triangles : (m, 3) int64, scene-wide vertex indices
    face_normals : (m, 3)
    face_centroids : (m, 3), built on first use (flat shading)
    face_offsets : (n_surfaces + 1,) int64, surface s owns faces ``face_offsets[s]:face_offsets[s+1]``
    point_offsets : (n_surfaces + 1,) int64, and vertices ``point_offsets[s]:point_offsets[s+1]``
    """

    points: np.ndarray
    vertex_normals: np.ndarray
    triangles: np.ndarray
    face_normals: np.ndarray
    face_offsets: np.ndarray
    point_offsets: np.ndarray
    surface_refs: tuple = ()  # weak: the cache must not keep the surfaces alive

    @cached_property
    def face_centroids(self) -> np.ndarray:
        prepared = [ref().prepared for ref in self.surface_refs]
        if len(prepared) == 1:
            return read_only_view(prepared[0].face_centroids, np.float64)
        return read_only_view(np.concatenate([p.face_centroids for p in prepared]), np.float64)

    @property
    def n_faces(self) -> int:
        return len(self.triangles)

    @property
    def n_points(self) -> int:
        return len(self.points)


def _build(surfaces) -> SceneGeometry:
    prepared = [surface.prepared for surface in surfaces]
    point_offsets = np.cumsum([0] + [len(p.points) for p in prepared]).astype(np.int64)
    face_offsets = np.cumsum([0] + [len(p.triangles) for p in prepared]).astype(np.int64)
    if len(prepared) == 1:
        only = prepared[0]
        return SceneGeometry(read_only_view(only.points, np.float64), read_only_view(only.vertex_normals, np.float64),
                             read_only_view(only.triangles, np.int64), read_only_view(only.face_normals, np.float64),
                             face_offsets, point_offsets, tuple(weakref.ref(s) for s in surfaces))
    triangles = np.concatenate([p.triangles.astype(np.int64) + offset for p, offset in zip(prepared, point_offsets)])
    return SceneGeometry(read_only_view(np.concatenate([p.points for p in prepared]), np.float64),
                         read_only_view(np.concatenate([p.vertex_normals for p in prepared]), np.float64),
                         read_only_view(triangles, np.int64),
                         read_only_view(np.concatenate([p.face_normals for p in prepared]), np.float64),
                         face_offsets, point_offsets, tuple(weakref.ref(s) for s in surfaces))


def scene_geometry(surfaces) -> SceneGeometry:
    """The surfaces' prepared meshes in one index space (built once per tuple of surfaces).

    Parameters
    ----------
    surfaces : sequence of Surface

    Returns
    -------
    SceneGeometry

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> geometry = scene_geometry(default_scene().surfaces)
    >>> geometry.face_offsets.tolist()
    [0, 144, 162]
    """
    surfaces = tuple(surfaces)
    key = tuple(id(surface) for surface in surfaces)
    entry = _cache.get(key)
    if entry is not None and all(ref() is surface for ref, surface in zip(entry[0], surfaces)):
        _cache.move_to_end(key)
        return entry[1]
    geometry = _build(surfaces)
    _cache[key] = (tuple(weakref.ref(surface) for surface in surfaces), geometry)
    weakref.finalize(surfaces[0], _cache.pop, key, None)  # arrays die with their surfaces
    while len(_cache) > CACHE_SIZE:
        _cache.popitem(last=False)
    return geometry
