"""Face adjacency, silhouette edges and shadow volumes.

The course builds one shadow volume per lit polygon (the generator): its side faces
(shadow polygons) run from the polygon's edges away from the light, with normals
pointing out of the volume, and the volume is capped. Adjacent lit polygons share
side faces that cancel, so for a closed 2-manifold surface only the silhouette
edges (between a lit and an unlit face) need shadow polygons.

shadekit keeps that construction but counts every edge with its *multiplicity*
(Aldridge and Woods, "Robust, geometry-independent shadow volumes", GRAPHITE 2004),
so open surfaces (the teapot, the bunny with its holes), non-manifold edges and
several surfaces need no special case:

- every triangle blocks light, whichever side faces the light (surfaces are
  two-sided, as in ray casting and in VTK's lighting). Each triangle ``f`` not
  edge-on to the light gets ``s_f = +1`` if it faces the light, ``-1`` if not;
- the frustum of a triangle (the points it hides from the light) is closed by the
  triangle oriented toward the light (near cap), one side face per edge, and the
  far cap; its winding number is 1 inside and 0 outside, so the sum over all
  triangles counts the surface crossings on the segment from a point to the light;
- side faces of the same edge add up: edge ``(u, v)`` gets the multiplicity
  ``m = sum over its faces of s_f * (+1 if f runs u -> v, else -1)``. Between two
  lit (or two unlit) faces of a consistently wound surface ``m = 0`` and nothing is
  drawn; between a lit and an unlit face ``|m| = 2``; a boundary edge has
  ``|m| = 1``; a non-manifold edge whatever its faces sum to;
- a point is in shadow where the sum of the multiplicities of the shadow polygons
  crossed, +m entering and -m leaving, is positive.

Extrusion is finite (no homogeneous w = 0 vertices): every vertex is moved to the
far distance ``R`` from a point light (``L + R (v - L) / |v - L|``) or by ``K``
against a directional light (``v - K * to_light``), with ``R`` or ``K`` chosen so
that everything of the volume that truncation cuts off lies outside a region of
interest (the scene's bounding box and the eye). Inside that region the finite
volume is exactly the infinite one. Where no such distance exists (a light almost
on a large face), the volume says so (``reliable = False`` and a note).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import pyvista as pv

from shadekit.scene import DirectionalLight, PointLight, Scene

__all__ = [
    "EdgeAdjacency", "ShadowVolume", "ShadowVolumeWarning", "face_adjacency", "light_facing",
    "silhouette_edges", "shadow_volume", "shadow_volumes", "NEAR_CAP", "SIDE", "FAR_CAP",
]

#: ``ShadowVolume.kind`` of the triangles oriented toward the light (the surfaces themselves).
NEAR_CAP = 0
#: ``ShadowVolume.kind`` of the shadow polygons extruded from silhouette edges.
SIDE = 1
#: ``ShadowVolume.kind`` of the far caps.
FAR_CAP = 2

# Faces whose plane passes closer than this (relative) to the light count as edge-on.
_EDGE_ON = 1e-12
# Pieces each shadow polygon is cut into along the extrusion (see shadow_volume).
_SIDE_PIECES = 12
# Far distance is at most this many times the region's radius; beyond, the volume is unreliable.
_MAX_FAR_FACTOR = 1e6


class ShadowVolumeWarning(UserWarning):
    """A shadow volume cannot be trusted everywhere; the message says where and why."""


@dataclass(frozen=True, eq=False)
class EdgeAdjacency:
    """Undirected edges of a triangle mesh with the faces on each (non-manifold safe).

    Vertices are identified by position, so split seams (spot.obj) do not open edges.

    Attributes
    ----------
    edges : (E, 2) int64
        Vertex ids ``(u, v)``, ``u < v`` after identification by position (the first
        point at that position represents it).
    offsets : (E + 1,) int64
        Edge ``e`` has incidences ``offsets[e]:offsets[e + 1]``.
    faces : (3m,) int64
        Face of each incidence.
    direction : (3m,) int8
        +1 where that face runs ``u -> v``, -1 where it runs ``v -> u``.
    """

    edges: np.ndarray
    offsets: np.ndarray
    faces: np.ndarray
    direction: np.ndarray

    @property
    def face_count(self) -> np.ndarray:
        """(E,) number of faces on each edge: 1 boundary, 2 manifold, more non-manifold."""
        return np.diff(self.offsets)

    @property
    def edge_of_incidence(self) -> np.ndarray:
        """(3m,) edge id of each incidence."""
        return np.repeat(np.arange(len(self.edges)), self.face_count)

    def summary(self) -> dict:
        """Counts of boundary, manifold and non-manifold edges, and of badly wound manifold edges."""
        count = self.face_count
        signed = np.add.reduceat(self.direction.astype(np.int64), self.offsets[:-1]) if len(count) else count
        return {
            "edges": int(len(count)), "boundary": int(np.sum(count == 1)), "manifold": int(np.sum(count == 2)),
            "non_manifold": int(np.sum(count > 2)),
            "inconsistent_winding": int(np.sum((count == 2) & (signed != 0))),
        }


def face_adjacency(points, triangles) -> EdgeAdjacency:
    """Edges of a triangle mesh and the faces on each, vertices identified by position.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    triangles : array_like of int, shape (m, 3)

    Returns
    -------
    EdgeAdjacency

    Examples
    --------
    >>> import pyvista as pv
    >>> cube = pv.Cube().triangulate().clean()
    >>> adjacency = face_adjacency(cube.points, cube.regular_faces)
    >>> adjacency.summary()["edges"], adjacency.summary()["boundary"]
    (18, 0)
    """
    points = np.asarray(points, dtype=float)
    triangles = np.asarray(triangles, dtype=np.int64)
    if triangles.ndim != 2 or triangles.shape[1] != 3:
        raise ValueError(f"triangles must have shape (m, 3), got {triangles.shape}")
    _, first, by_position = np.unique(points, axis=0, return_index=True, return_inverse=True)
    representative = first[by_position.ravel()]
    corners = representative[triangles]
    start = corners.ravel()
    end = np.roll(corners, -1, axis=1).ravel()
    low, high = np.minimum(start, end), np.maximum(start, end)
    direction = np.where(start < end, 1, -1).astype(np.int8)
    face = np.repeat(np.arange(len(triangles)), 3)
    keep = low != high  # an edge collapsed by identification is no edge
    low, high, direction, face = low[keep], high[keep], direction[keep], face[keep]
    order = np.lexsort((face, high, low))
    low, high, direction, face = low[order], high[order], direction[order], face[order]
    new = np.ones(len(low), bool)
    new[1:] = (low[1:] != low[:-1]) | (high[1:] != high[:-1])
    starts = np.flatnonzero(new)
    offsets = np.append(starts, len(low)).astype(np.int64)
    edges = np.stack([low[starts], high[starts]], axis=1)
    return EdgeAdjacency(edges, offsets, face, direction)


def _orientation(points, triangles, light) -> tuple[np.ndarray, np.ndarray]:
    """Signed ``n_f · (L - p0)`` (or ``n_f · to_light``) and its rounding bound."""
    corners = points[triangles]
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    if isinstance(light, PointLight):
        toward = np.asarray(light.position) - corners[:, 0]
    else:
        toward = np.broadcast_to(np.asarray(light.to_light), normal.shape)
    value = np.einsum("ij,ij->i", normal, toward)
    bound = _EDGE_ON * np.linalg.norm(normal, axis=1) * np.linalg.norm(toward, axis=1)
    return value, bound


def light_facing(points, triangles, light) -> np.ndarray:
    """Which side of each triangle faces the light: +1 front, -1 back, 0 edge-on.

    Parameters
    ----------
    points : array_like, shape (n, 3)
    triangles : array_like of int, shape (m, 3)
        Counter-clockwise = front.
    light : DirectionalLight or PointLight

    Returns
    -------
    numpy.ndarray, shape (m,), int8
        0 where the light lies in the triangle's plane within rounding
        (``|n · L| <= 1e-12 |n| |L|``): such a face hides nothing and casts no volume.

    Examples
    --------
    >>> from shadekit.scene import DirectionalLight
    >>> light_facing(np.eye(3), [[0, 1, 2], [0, 2, 1]], DirectionalLight((1, 1, 1))).tolist()
    [1, -1]
    """
    _check_light(light)
    points = np.asarray(points, dtype=float)
    triangles = np.asarray(triangles, dtype=np.int64)
    value, bound = _orientation(points, triangles, light)
    return np.where(value > bound, 1, np.where(value < -bound, -1, 0)).astype(np.int8)


def _check_light(light):
    if not isinstance(light, (DirectionalLight, PointLight)):
        raise TypeError(f"light must be a DirectionalLight or PointLight, got {type(light).__name__}")


def silhouette_edges(points, triangles, light, *, adjacency: EdgeAdjacency | None = None,
                     facing: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Edges that need shadow polygons, each with its multiplicity.

    Parameters
    ----------
    points : array_like, shape (n, 3)
        World coordinates.
    triangles : array_like of int, shape (m, 3)
        Counter-clockwise = front.
    light : DirectionalLight or PointLight
    adjacency : EdgeAdjacency, optional
        From :func:`face_adjacency` (computed if not given).
    facing : (m,) int, optional
        From :func:`light_facing` (computed if not given).

    Returns
    -------
    edges : (k, 2) int64
        Vertex ids ``(u, v)`` ordered so that the triangle ``(L, u, v)`` (the light
        first) is wound with its normal pointing out of the shadow volume.
    multiplicity : (k,) int64
        > 0: 2 between a lit and an unlit face of a well-wound surface, 1 on the
        boundary of an open surface (lit or unlit: the back of an open sheet blocks
        light too), anything on non-manifold or badly wound edges.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import DirectionalLight
    >>> cube = pv.Cube().triangulate().clean()
    >>> edges, m = silhouette_edges(cube.points, cube.regular_faces, DirectionalLight((0.1, 0.2, 1)))
    >>> len(edges), sorted(set(m.tolist()))   # the hexagon between the 3 lit and the 3 unlit sides
    (6, [2])
    """
    _check_light(light)
    points = np.asarray(points, dtype=float)
    triangles = np.asarray(triangles, dtype=np.int64)
    if adjacency is None:
        adjacency = face_adjacency(points, triangles)
    if facing is None:
        facing = light_facing(points, triangles, light)
    contribution = facing[adjacency.faces].astype(np.int64) * adjacency.direction
    if len(contribution) == 0:
        return np.zeros((0, 2), np.int64), np.zeros(0, np.int64)
    multiplicity = np.add.reduceat(contribution, adjacency.offsets[:-1])
    keep = multiplicity != 0
    edges, multiplicity = adjacency.edges[keep], multiplicity[keep]
    edges = np.where((multiplicity > 0)[:, None], edges, edges[:, ::-1])
    return np.ascontiguousarray(edges), np.abs(multiplicity)


@dataclass(frozen=True, eq=False)
class ShadowVolume:
    """The shadow volume of every surface of a scene for one light, as oriented triangles.

    World frame. Triangles are wound counter-clockwise seen from outside the volume
    (normals point out). A shadow polygon (the side quad of a silhouette edge) is cut
    into 12 pieces along the extrusion, each two triangles (short boxes keep counting fast).

    Attributes
    ----------
    light : DirectionalLight or PointLight
    points : (p, 3) float64
        Every surface's vertices (in surface order), then the far vertices.
    triangles : (k, 3) int64
    weight : (k,) int64
        Multiplicity of each triangle (1 for caps), > 0.
    kind : (k,) int8
        :data:`NEAR_CAP`, :data:`SIDE` or :data:`FAR_CAP`.
    surface : (k,) int64
        Index of the surface each triangle comes from.
    far_distance : float
        Point light: distance of the far vertices from the light. Directional light:
        how far every vertex was moved against ``to_light``. World units.
    region : (2, 3) float64
        Box (min, max corners) inside which the volume is exact.
    reliable : bool
        False where the extrusion could not clear the region (see ``notes``).
    notes : tuple of str
        Counts of what construction met: edge-on faces, non-manifold edges, badly
        wound edges, and any reason the volume is not reliable.
    n_silhouette_edges : int
    """

    light: object
    points: np.ndarray
    triangles: np.ndarray
    weight: np.ndarray
    kind: np.ndarray
    surface: np.ndarray
    far_distance: float
    region: np.ndarray
    reliable: bool
    notes: tuple[str, ...] = field(default=())
    n_silhouette_edges: int = 0

    @cached_property
    def bvh(self):
        """BVH over every triangle of the volume (built on first use)."""
        from shadekit.shadows.rays import build_bvh

        return build_bvh(self.points, self.triangles)

    @property
    def n_triangles(self) -> int:
        """Number of triangles in the volume (caps and sides)."""
        return len(self.triangles)

    def to_polydata(self, *, caps: bool = True, camera_position=None) -> pv.PolyData:
        """A new PolyData with the volume's triangles.

        Cell data: ``multiplicity``, ``kind`` (0 near cap, 1 side, 2 far cap),
        ``surface``, ``Normals`` (outward, unit), and with ``camera_position``,
        ``front_facing`` (1 where the outward normal points toward the eye: the
        count rises by the multiplicity where a view ray crosses it).

        Parameters
        ----------
        caps : bool, keyword-only
            Keep the near and far caps, or only the shadow polygons (the course's figure).
        camera_position : array_like, shape (3,), optional
        """
        keep = np.ones(len(self.triangles), bool) if caps else self.kind == SIDE
        triangles = self.triangles[keep]
        used, inverse = np.unique(triangles.ravel(), return_inverse=True)
        local = inverse.reshape(-1, 3)
        mesh = pv.PolyData(self.points[used].copy(), faces=np.hstack([np.full((len(local), 1), 3), local]).ravel()
                           if len(local) else np.zeros(0, np.int64))
        corners = self.points[triangles]
        normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        length = np.linalg.norm(normal, axis=1, keepdims=True)
        normal = np.divide(normal, length, out=np.zeros_like(normal), where=length > 0)
        mesh.cell_data["multiplicity"] = self.weight[keep]
        mesh.cell_data["kind"] = self.kind[keep]
        mesh.cell_data["surface"] = self.surface[keep]
        mesh.cell_data["Normals"] = normal
        if camera_position is not None:
            eye = np.asarray(camera_position, dtype=float)
            facing = np.einsum("ij,ij->i", normal, eye - corners.mean(axis=1)) > 0
            mesh.cell_data["front_facing"] = facing.astype(np.uint8)
        return mesh


def _region_of(scene: Scene, extra=None) -> np.ndarray:
    corners = [scene.bounds_points(), np.asarray(scene.camera.position, float)[None]]
    if extra is not None:
        corners.append(np.asarray(extra, dtype=float).reshape(-1, 3))
    allpoints = np.concatenate(corners)
    return np.stack([allpoints.min(axis=0), allpoints.max(axis=0)])


def _box_corners(region: np.ndarray) -> np.ndarray:
    lo, hi = region
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


def _unit(vectors):
    length = np.linalg.norm(vectors, axis=-1, keepdims=True)
    return np.divide(vectors, length, out=np.zeros_like(vectors), where=length > 0)


def _point_light_far_distance(light_position, points, triangles, edges, region):
    """Smallest safe R for a point light, and the notes where none is."""
    r_region = np.linalg.norm(_box_corners(region) - light_position, axis=1).max()
    direction = _unit(points - light_position)
    ratios = []
    if len(edges):
        # The cut-off part of a side quad lies beyond its far chord, at >= R cos(theta / 2).
        ratios.append(np.linalg.norm(direction[edges[:, 0]] + direction[edges[:, 1]], axis=1) / 2)
    if len(triangles):
        # A far cap is a flat triangle inscribed in the sphere of radius R. Its nearest point
        # to the light is the foot of the perpendicular if that falls inside it (distance
        # R * plane distance), else on an edge, a chord whose nearest point is its midpoint.
        a, b, c = (direction[triangles[:, k]] for k in range(3))
        normal = np.cross(b - a, c - a)
        length = np.linalg.norm(normal, axis=1)
        unit_normal = np.divide(normal, length[:, None], out=np.zeros_like(normal), where=length[:, None] > 0)
        height = np.einsum("ij,ij->i", unit_normal, a)
        foot = height[:, None] * unit_normal
        inside = length > 0
        for p, q in ((a, b), (b, c), (c, a)):
            inside &= np.einsum("ij,ij->i", np.cross(q - p, foot - p), normal) >= 0
        chord = np.minimum.reduce([np.linalg.norm(p + q, axis=1) / 2 for p, q in ((a, b), (b, c), (c, a))])
        ratios.append(np.where(inside, np.abs(height), chord))
    ratio = np.concatenate(ratios) if ratios else np.ones(1)
    needed = 1.01 * r_region / np.maximum(ratio, 1e-300)
    limit = _MAX_FAR_FACTOR * r_region
    bad = int(np.sum(needed > limit))
    far = float(min(needed.max(), limit))
    notes = []
    if bad:
        notes.append(f"{bad} faces or silhouette edges subtend almost 180 degrees from the light (the light is "
                     f"almost on them): their far ends cannot clear the scene even at {limit:.3g}; counts near "
                     "them may be wrong")
    return max(far, 1.01 * r_region), notes


def shadow_volume(scene: Scene, light, *, region=None, far_distance: float | None = None,
                  casters=None) -> ShadowVolume:
    """The shadow volume of every surface of ``scene`` for one light (multiplicity method).

    Parameters
    ----------
    scene : Scene
    light : DirectionalLight or PointLight
        Usually one of ``scene.lights``.
    region : array_like, shape (n, 3), optional
        Extra points (e.g. a parallel camera's near-plane corners) the volume must be
        exact around; the scene's bounding box and the camera position always are.
    far_distance : float, optional
        Force the extrusion: the far vertices' distance from a point light, or the
        shift against a directional light (world units). For pictures; the volume
        is then exact only where the automatic distance would not be larger
        (``reliable`` says whether it still clears the region).
    casters : sequence of int, optional
        Indices of the surfaces that cast (all by default). Counting needs them all;
        a figure may show one caster's volume alone.

    Returns
    -------
    ShadowVolume

    Warns
    -----
    ShadowVolumeWarning
        When the volume is not reliable everywhere in the region.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((40, 30))
    >>> volume = shadow_volume(scene, scene.lights[0])
    >>> volume.reliable, volume.n_silhouette_edges > 0
    (True, True)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    _check_light(light)
    casting = _casters(scene, casters)
    region_box = _region_of(scene, region)
    all_points, offsets = [], [0]
    for surface in scene.surfaces:
        all_points.append(surface.prepared.points)
        offsets.append(offsets[-1] + len(surface.prepared.points))
    points = np.concatenate(all_points)
    n = len(points)
    used_triangles, caps_surface, edge_list, edge_weight, edge_surface = [], [], [], [], []
    notes = []
    edge_on = non_manifold = inconsistent = 0
    for index, surface in enumerate(scene.surfaces):
        if index not in casting:
            continue
        prepared = surface.prepared
        triangles = prepared.triangles
        facing = light_facing(prepared.points, triangles, light)
        adjacency = face_adjacency(prepared.points, triangles)
        summary = adjacency.summary()
        non_manifold += summary["non_manifold"]
        inconsistent += summary["inconsistent_winding"]
        edge_on += int(np.sum(facing == 0))
        edges, multiplicity = silhouette_edges(prepared.points, triangles, light, adjacency=adjacency, facing=facing)
        lit = facing != 0
        oriented = np.where((facing[lit] > 0)[:, None], triangles[lit], triangles[lit][:, ::-1])
        used_triangles.append(oriented + offsets[index])
        caps_surface.append(np.full(len(oriented), index))
        edge_list.append(edges + offsets[index])
        edge_weight.append(multiplicity)
        edge_surface.append(np.full(len(edges), index))
    near = np.concatenate(used_triangles)
    near_surface = np.concatenate(caps_surface)
    edges = np.concatenate(edge_list)
    weights = np.concatenate(edge_weight)
    edge_surface = np.concatenate(edge_surface)
    if edge_on:
        notes.append(f"{edge_on} faces are edge-on to the light (it lies in their plane) and cast no volume")
    if non_manifold:
        notes.append(f"{non_manifold} non-manifold edges: counted with their multiplicities")
    if inconsistent:
        notes.append(f"{inconsistent} manifold edges with inconsistent winding: counted with their multiplicities")
    reliable = True
    if isinstance(light, PointLight):
        position = np.asarray(light.position)
        automatic, far_notes = _point_light_far_distance(position, points, near, edges, region_box)
        if far_notes:
            reliable = False
            notes += far_notes
        far = automatic if far_distance is None else float(far_distance)
        if far_distance is not None:
            nearest_needed = np.linalg.norm(points[np.unique(near)] - position, axis=1).max() if len(near) else 0.0
            if not far > nearest_needed:
                raise ValueError(f"far_distance must exceed the farthest vertex's distance from the light "
                                 f"({nearest_needed:.6g}), got {far_distance!r}")
            if far < automatic:
                reliable = False
                notes.append(f"far_distance {far:.6g} < {automatic:.6g}: the volume is truncated inside the region")
        offset = points - position
        length = np.linalg.norm(offset, axis=1, keepdims=True)
        # Vertices at the light belong only to edge-on faces, which are not extruded.
        far_points = np.where(length > 0, position + offset * (far / np.where(length > 0, length, 1.0)), position)
    else:
        to_light = np.asarray(light.to_light)
        region_reach = float(np.max(-_box_corners(region_box) @ to_light))
        vertex_reach = float(np.min(-points @ to_light))
        size = float(np.linalg.norm(region_box[1] - region_box[0]))
        automatic = region_reach - vertex_reach + 0.01 * size + 1e-12
        far = automatic if far_distance is None else float(far_distance)
        if far_distance is not None:
            if not far > 0:
                raise ValueError(f"far_distance must be > 0, got {far_distance!r}")
            if far < automatic:
                reliable = False
                notes.append(f"far_distance {far:.6g} < {automatic:.6g}: the volume is truncated inside the region")
        far_points = points - far * to_light
    # Each shadow polygon is cut into _SIDE_PIECES pieces along the extrusion (shorter near
    # the caster): long thin quads would have boxes that swallow the whole shadow and make
    # every counting ray test every polygon. A cut point depends on its vertex alone, so
    # neighbouring polygons share it bit for bit and the volume stays watertight.
    silhouette_vertices, slot = np.unique(edges.ravel(), return_inverse=True)
    slot = slot.reshape(-1, 2)
    fraction = (np.arange(1, _SIDE_PIECES) / _SIDE_PIECES) ** 2
    base = points[silhouette_vertices]
    cuts = base[:, None, :] + fraction[None, :, None] * (far_points[silhouette_vertices] - base)[:, None, :]
    cut_index = 2 * n + np.arange(cuts.shape[0] * cuts.shape[1]).reshape(cuts.shape[:2])
    ladder_u = np.column_stack([edges[:, 0], cut_index[slot[:, 0]], edges[:, 0] + n])
    ladder_v = np.column_stack([edges[:, 1], cut_index[slot[:, 1]], edges[:, 1] + n])
    u0, u1 = ladder_u[:, :-1].ravel(), ladder_u[:, 1:].ravel()
    v0, v1 = ladder_v[:, :-1].ravel(), ladder_v[:, 1:].ravel()
    side = np.concatenate([np.stack([v0, u0, u1], axis=1), np.stack([v0, u1, v1], axis=1)])
    weights = np.repeat(weights, _SIDE_PIECES)
    edge_surface = np.repeat(edge_surface, _SIDE_PIECES)
    far_cap = near[:, ::-1] + n
    triangles = np.concatenate([near, side, far_cap]).astype(np.int64)
    weight = np.concatenate([np.ones(len(near), np.int64), weights, weights, np.ones(len(near), np.int64)])
    kind = np.concatenate([np.full(len(near), NEAR_CAP), np.full(len(side), SIDE),
                           np.full(len(near), FAR_CAP)]).astype(np.int8)
    surface = np.concatenate([near_surface, edge_surface, edge_surface, near_surface]).astype(np.int64)
    if len(casting) < len(scene.surfaces):
        reliable = False
        notes.append(f"only surfaces {sorted(casting)} cast: shadows of the others are missing")
    volume = ShadowVolume(light, np.concatenate([points, far_points, cuts.reshape(-1, 3)]), triangles, weight,
                          kind, surface, far,
                          region_box, reliable, tuple(notes), int(len(edges)))
    if not reliable:
        warnings.warn("shadow volume not reliable everywhere: " + "; ".join(notes), ShadowVolumeWarning, stacklevel=2)
    return volume


def _casters(scene: Scene, casters) -> set[int]:
    if casters is None:
        return set(range(len(scene.surfaces)))
    chosen = set()
    for item in casters:
        if isinstance(item, bool) or not isinstance(item, (int, np.integer)) or not 0 <= item < len(scene.surfaces):
            raise ValueError(f"casters must hold surface indices in [0, {len(scene.surfaces)}), got {casters!r}")
        chosen.add(int(item))
    if not chosen:
        raise ValueError("casters must name at least one surface, got none")
    return chosen


def shadow_volumes(scene: Scene, *, caps: bool = False, far_distance: float | None = None,
                   casters=None) -> pv.MultiBlock:
    """The scene's shadow volumes as pyvista meshes, one block per light.

    Parameters
    ----------
    scene : Scene
    caps : bool, keyword-only
        False: only the shadow polygons (side faces), the course's figure. True: the
        closed volumes, with near caps (the surfaces' triangles turned toward the
        light) and far caps.
    far_distance : float, optional
        Extrusion length for pictures (see :func:`shadow_volume`); by default far
        enough to clear the scene and the camera, which can dwarf the scene.
    casters : sequence of int, optional
        Surfaces whose volumes are drawn (all by default).

    Returns
    -------
    pyvista.MultiBlock
        Block ``"light i"``: a PolyData with cell data ``multiplicity``, ``kind``,
        ``surface``, ``Normals`` (outward) and ``front_facing`` (seen from the scene's
        camera). Empty PolyData for a light no surface shadows.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> blocks = shadow_volumes(default_scene((40, 30)))
    >>> blocks.keys(), int(blocks["light 0"]["kind"].max())
    (['light 0'], 1)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    blocks = pv.MultiBlock()
    for i, light in enumerate(scene.lights):
        with warnings.catch_warnings():
            # A forced far distance or a choice of casters for a picture is partial on purpose.
            if far_distance is not None or casters is not None:
                warnings.simplefilter("ignore", ShadowVolumeWarning)
            volume = shadow_volume(scene, light, far_distance=far_distance, casters=casters)
        blocks[f"light {i}"] = volume.to_polydata(caps=caps, camera_position=scene.camera.position)
    return blocks
