"""Mesh preparation: triangulate, weld, drop degenerate faces, split creases, normals.

Nothing is hidden: every change is counted in a :class:`PreparationReport`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import cached_property

import numpy as np
import pyvista as pv
from vtkmodules.util.numpy_support import vtk_to_numpy

from shadekit import fields
from shadekit.geometry.normals import CHUNK, _cross, _dot, face_geometry, normalize, vertex_normals

#: Coordinates beyond this magnitude are refused: squared areas grow with the fourth power of
#: the coordinates, and 1e50 ** 4 = 1e200 is still far from float64's 1.8e308.
MAX_COORDINATE = 1e50

__all__ = ["MAX_COORDINATE", "PreparedMesh", "PreparationReport", "prepare_mesh", "split_creases", "weld_points"]


@dataclass(frozen=True)
class PreparationReport:
    """What preparation changed, for the user to read (never silently).

    Attributes
    ----------
    input_points, input_cells : counts as given
    polygons_triangulated : input cells with more than 3 vertices (or strips) split into triangles
    points_welded : points merged into another coincident point
    degenerate_faces_dropped : zero-area faces (also faces that collapsed by welding)
    zero_normal_vertices : referenced vertices whose normal sum vanished (normal set to 0)
    unreferenced_points : points no valid face uses (normal 0; they do not shade)
    boundary_edges : edges used by one face only, with points compared by position
        (so texture seams do not count); 0 for a closed surface
    orientation_flipped : a closed surface wound inward was turned outward (only when
        its normals are computed)
    inward_kept : a closed surface wound inward kept as it is, because its normals are
        given (the user's data); per-fragment shading still lights its visible side,
        as VTK does, by flipping back-facing normals
    crease_vertices_added : copies made by feature-angle splitting
    normals_source : "given" (the mesh's active point normals) or the rule used
    """

    input_points: int
    input_cells: int
    output_points: int
    output_triangles: int
    polygons_triangulated: int
    points_welded: int
    degenerate_faces_dropped: int
    zero_normal_vertices: int
    unreferenced_points: int
    crease_vertices_added: int
    normals_source: str
    boundary_edges: int = 0
    orientation_flipped: bool = False
    inward_kept: bool = False

    def as_dict(self) -> dict:
        return asdict(self)

    def summary(self) -> str:
        """One line for logs and figure captions."""
        return (
            f"{self.input_cells} cells -> {self.output_triangles} triangles; "
            f"{self.polygons_triangulated} polygons triangulated, {self.points_welded} points welded, "
            f"{self.degenerate_faces_dropped} degenerate faces dropped, "
            f"{self.zero_normal_vertices} zero-normal vertices, {self.crease_vertices_added} crease copies, "
            f"{self.boundary_edges} boundary edges{', winding flipped outward' if self.orientation_flipped else ''}"
            f"{', wound inward (kept: normals given)' if self.inward_kept else ''}; "
            f"normals: {self.normals_source}"
        )


@dataclass(frozen=True, eq=False)
class PreparedMesh:
    """A triangle mesh ready to shade. World frame, float64.

    Attributes
    ----------
    points : (n, 3)
    triangles : (m, 3) int64, counter-clockwise = front
    face_normals : (m, 3) unit
    face_areas : (m,)
    vertex_normals : (n, 3) unit, or 0 where undefined (see the report)
    source_cell : (m,) index of the input cell each triangle came from
    report : PreparationReport
    source_point : (n,) index of the input point each point is (or copies)
    source : pyvista.PolyData or None
        The input surface those indices refer to (the input mesh itself for a PolyData),
        whose arrays :meth:`to_polydata` carries over. Not modified.
    """

    points: np.ndarray
    triangles: np.ndarray
    face_normals: np.ndarray
    face_areas: np.ndarray
    vertex_normals: np.ndarray
    source_cell: np.ndarray
    report: PreparationReport
    source_point: np.ndarray | None = None
    source: pv.PolyData | None = None

    @cached_property
    def face_centroids(self) -> np.ndarray:
        """(m, 3) centroids, where the flat model takes L and V (computed once, on first use)."""
        centroids = np.empty((len(self.triangles), 3))
        for start in range(0, len(self.triangles), CHUNK):  # no (m, 3, 3) temporary on huge meshes
            block = self.triangles[start:start + CHUNK]
            centroids[start:start + CHUNK] = (self.points[block[:, 0]] + self.points[block[:, 1]]
                                              + self.points[block[:, 2]]) / 3.0
        return centroids

    def to_polydata(self, *, carry_arrays: bool = True) -> pv.PolyData:
        """A new PolyData of the prepared triangles.

        Parameters
        ----------
        carry_arrays : bool, keyword-only
            Copy the input's own point and cell arrays over (through ``source_point``
            and ``source_cell``: a triangle gets its polygon's values, a welded or split
            point its representative's), so the result is the user's mesh plus fields.

        Returns
        -------
        pyvista.PolyData
            With ``Normals`` (active point normals), and ``face_normals`` and
            ``source_cell`` as cell data.

        Examples
        --------
        >>> import pyvista as pv
        >>> quad = pv.Plane(i_resolution=1, j_resolution=1)
        >>> quad.cell_data["region"] = [7]
        >>> prepare_mesh(quad).to_polydata().cell_data["region"].tolist()
        [7, 7]
        """
        faces = np.hstack([np.full((len(self.triangles), 1), 3), self.triangles]).ravel()
        mesh = pv.PolyData(self.points.copy(), faces=faces)
        if carry_arrays and self.source is not None:
            for name in self.source.point_data.keys():
                if name != self.source.point_data.active_normals_name:
                    mesh.point_data[name] = np.asarray(self.source.point_data[name])[self.source_point]
            for name in self.source.cell_data.keys():
                mesh.cell_data[name] = np.asarray(self.source.cell_data[name])[self.source_cell]
        mesh.point_data["Normals"] = self.vertex_normals
        mesh.point_data.active_normals_name = "Normals"
        mesh.cell_data["face_normals"] = self.face_normals
        mesh.cell_data[fields.SOURCE_CELL] = self.source_cell
        return mesh


def _triangles_of(mesh: pv.DataSet):
    """Points, triangles, source cells, given point normals, the number of polygons split,
    and the surface whose point and cell indices those refer to."""
    surface = mesh if isinstance(mesh, pv.PolyData) else mesh.extract_surface(algorithm=None)
    if surface.n_lines or surface.n_verts:
        raise ValueError(
            f"mesh has {surface.n_lines} line and {surface.n_verts} vertex cells (first: cell 0), which "
            "cannot be triangulated; pass a surface mesh (polygons or triangle strips only)"
        )
    if surface.n_cells == 0:
        raise ValueError("mesh has no polygons to shade")
    given = surface.point_data.active_normals
    given = None if given is None else np.asarray(given, dtype=float)
    polys = surface.GetPolys()
    offsets = vtk_to_numpy(polys.GetOffsetsArray())
    sizes = np.diff(offsets)
    _check_indices(polys, offsets, 0, surface.n_points, "face")
    if surface.n_strips:
        strips = surface.GetStrips()
        _check_indices(strips, vtk_to_numpy(strips.GetOffsetsArray()), len(sizes), surface.n_points, "strip")
    if surface.n_strips == 0 and len(sizes) and (sizes == 3).all():
        # Triangles already: read VTK's connectivity directly (one copy, no intermediate mesh).
        triangles = vtk_to_numpy(polys.GetConnectivityArray()).reshape(-1, 3).astype(np.int64)
        points = _finite_points(surface)
        return points, triangles, np.arange(len(triangles), dtype=np.int64), given, 0, surface
    work = pv.PolyData(_finite_points(surface), faces=surface.faces, strips=surface.strips)
    work.cell_data[fields.SOURCE_CELL] = np.arange(work.n_cells)
    polygons_split = int(np.sum(sizes > 3)) + int(surface.n_strips)
    if not work.is_all_triangles:
        work = work.triangulate()
    triangles = work.regular_faces.astype(np.int64) if work.n_cells else np.zeros((0, 3), np.int64)
    source = np.asarray(work.cell_data[fields.SOURCE_CELL], dtype=np.int64)
    return np.asarray(work.points, dtype=float), triangles, source, given, polygons_split, surface


def _finite_points(surface: pv.PolyData) -> np.ndarray:
    """The surface's points as a new float64 array, or a ValueError naming the first non-finite point."""
    points = np.array(surface.points, dtype=float)
    finite = np.isfinite(points).all(axis=1)
    if not finite.all():
        raise ValueError(f"mesh has {int(np.sum(~finite))} points with NaN or inf coordinates "
                         f"(first: point {int(np.argmax(~finite))})")
    if len(points) and np.abs(points).max() > MAX_COORDINATE:
        huge = np.abs(points).max(axis=1) > MAX_COORDINATE
        raise ValueError(f"mesh has {int(np.sum(huge))} points with a coordinate beyond +-{MAX_COORDINATE:g} "
                         f"(first: point {int(np.argmax(huge))}, {points[int(np.argmax(huge))].tolist()}); "
                         "face areas and normal lengths (fourth powers of coordinates) would overflow: rescale the mesh")
    return points


def _check_indices(cells, offsets: np.ndarray, first_cell: int, n_points: int, kind: str) -> None:
    """Raise ValueError naming the first cell of ``cells`` (a vtkCellArray) whose point index is
    outside ``[0, n_points)``; one min and one max over the connectivity when all are in range."""
    connectivity = vtk_to_numpy(cells.GetConnectivityArray())
    if len(connectivity) == 0 or (connectivity.min() >= 0 and connectivity.max() < n_points):
        return
    position = int(np.argmax((connectivity < 0) | (connectivity >= n_points)))
    cell = int(np.searchsorted(offsets, position, side="right")) - 1
    raise ValueError(
        f"{kind} {first_cell + cell} names point {int(connectivity[position])}, but the mesh has "
        f"{n_points} points (valid indices 0 to {n_points - 1})"
    )


def position_groups(columns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Group equal rows: a stable lexsort of the columns, then runs of equal rows (O(n log n)).

    Parameters
    ----------
    columns : (n, k) float
        Rows to compare exactly (``-0.0`` equals ``0.0``).

    Returns
    -------
    group : (n,) int64
        Each row's group, numbered by the group's first row in input order (0, 1, ...).
    first : (g,) int64
        The first row (input order) of each group, ascending.

    Examples
    --------
    >>> group, first = position_groups(np.array([[1., 0, 0], [0, 0, 0], [1, 0, 0], [-0.0, 0, 0]]))
    >>> group.tolist(), first.tolist()
    ([0, 1, 0, 1], [0, 1])
    """
    columns = np.asarray(columns, dtype=np.float64) + 0.0  # -0.0 + 0.0 = 0.0: one key for both zeros
    n = len(columns)
    if n == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    order = np.lexsort(columns.T[::-1])  # stable: within a group, input order
    ordered = columns[order]
    starts = np.ones(n, bool)
    starts[1:] = (ordered[1:] != ordered[:-1]).any(axis=1)
    first_sorted = order[starts]  # each group's first row, groups in key order
    rank = np.empty(len(first_sorted), np.int64)
    by_first = np.argsort(first_sorted, kind="stable")
    rank[by_first] = np.arange(len(first_sorted))
    group = np.empty(n, np.int64)
    group[order] = rank[np.cumsum(starts) - 1]
    return group, first_sorted[by_first]


def weld_points(points: np.ndarray, triangles: np.ndarray, given_normals: np.ndarray | None = None):
    """Merge exactly coincident points (and, with given normals, only those whose normals agree).

    Parameters
    ----------
    points : (n, 3) float ; triangles : (m, 3) int ; given_normals : (n, 3) or None

    Returns
    -------
    points : (k, 3), triangles : (m, 3) re-indexed, normals : (k, 3) or None, welded : int,
    kept : (k,) the input point each output point is

    Examples
    --------
    >>> p = np.array([[0., 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0]])
    >>> _, t, _, n, kept = weld_points(p, np.array([[0, 1, 2], [3, 2, 0]]))
    >>> t.tolist(), n, kept.tolist()
    ([[0, 1, 2], [1, 2, 0]], 1, [0, 1, 2])
    """
    key = points if given_normals is None else np.hstack([points, given_normals])
    # Groups numbered by their first occurrence, so welded meshes stay recognisable.
    new_index, kept = position_groups(key)
    normals = None if given_normals is None else given_normals[kept]
    return points[kept], new_index[triangles], normals, len(points) - len(kept), kept


def split_creases(triangles: np.ndarray, face_normals: np.ndarray, feature_angle: float,
                  n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """Give each smooth fan around a vertex its own copy of the vertex.

    Two faces that share an edge belong to the same fan at both of the edge's ends
    when the angle between their normals is at most ``feature_angle`` degrees.

    Parameters
    ----------
    triangles : (m, 3) int ; face_normals : (m, 3) unit
    feature_angle : float
        Degrees.
    n_points : int
        Number of input points (new copies are numbered after them).

    Returns
    -------
    triangles : (m, 3) re-indexed into the new points
    point_source : (k,) the input point each new point copies

    Examples
    --------
    >>> tri = np.array([[0, 1, 2], [1, 0, 3]])
    >>> n = np.array([[0., 0, 1], [0, 1, 0]])  # a 90-degree crease along edge 0-1
    >>> t, src = split_creases(tri, n, 30.0, 4)
    >>> t.tolist(), src.tolist()
    ([[0, 1, 2], [5, 4, 3]], [0, 1, 2, 3, 0, 1])
    """
    m = len(triangles)
    corner_vertex = triangles.ravel()
    label = np.arange(3 * m)
    # Each face's three directed edges (a, b) and the corners they start and end at.
    start_corner = np.arange(3 * m)
    end_corner = (np.arange(3 * m) // 3) * 3 + (np.arange(3 * m) % 3 + 1) % 3
    key = edge_keys(triangles, n_points)
    order = np.argsort(key, kind="stable")
    same = key[order][1:] == key[order][:-1]
    first, second = order[:-1][same], order[1:][same]
    cosine = np.einsum("ki,ki->k", face_normals[first // 3], face_normals[second // 3])
    smooth = cosine >= np.cos(np.radians(feature_angle)) - 1e-12
    first, second = first[smooth], second[smooth]
    # Corners of the same vertex on the two faces: match by vertex id.
    a_start, a_end = start_corner[first], end_corner[first]
    b_start, b_end = start_corner[second], end_corner[second]
    aligned = corner_vertex[a_start] == corner_vertex[b_start]
    left = np.concatenate([a_start, a_end])
    right = np.concatenate([np.where(aligned, b_start, b_end), np.where(aligned, b_end, b_start)])
    # Label propagation to the smallest corner index of each fan: fans are small.
    while True:
        low = np.minimum(label[left], label[right])
        changed = (label[left] != low) | (label[right] != low)
        if not changed.any():
            break
        np.minimum.at(label, left, low)
        np.minimum.at(label, right, low)
        label = label[label]
    unique_labels, new_corner_vertex = np.unique(label, return_inverse=True)
    point_source = corner_vertex[unique_labels]
    # The first fan of each vertex keeps the vertex's id, so unsplit meshes are unchanged;
    # the other fans get new ids after the input points.
    by_vertex = np.lexsort((unique_labels, point_source))
    sorted_source = point_source[by_vertex]
    is_first = np.ones(len(by_vertex), bool)
    is_first[1:] = sorted_source[1:] != sorted_source[:-1]
    index_of_fan = np.empty(len(unique_labels), np.int64)
    index_of_fan[by_vertex[is_first]] = sorted_source[is_first]
    extra = by_vertex[~is_first]
    index_of_fan[extra] = n_points + np.arange(len(extra))
    sources = np.concatenate([np.arange(n_points), point_source[extra]])
    return index_of_fan[new_corner_vertex.ravel()].reshape(m, 3), sources


def edge_keys(corners: np.ndarray, n_points: int) -> np.ndarray:
    """Each triangle's three undirected edges as int64 keys ``low * n + high``: (3m,), edge k of face f at 3f + k.

    Examples
    --------
    >>> edge_keys(np.array([[0, 1, 2]]), 3).tolist()
    [1, 5, 2]
    """
    corners = np.asarray(corners, dtype=np.int64)
    start = corners.ravel()
    end = corners[:, [1, 2, 0]].ravel()
    keys = np.minimum(start, end)
    np.maximum(start, end, out=end)  # in place: a few arrays of 3m keys at most, on huge meshes too
    keys *= np.int64(n_points)
    keys += end
    return keys


def boundary_edge_count(points: np.ndarray, triangles: np.ndarray) -> int:
    """Edges used by exactly one triangle, points identified by position.

    Examples
    --------
    >>> boundary_edge_count(np.eye(3), np.array([[0, 1, 2]]))
    3
    """
    if len(triangles) == 0:
        return 0
    # Closed by index means closed by position too (merging points only merges edges, and an
    # edge whose ends coincide belongs to a zero-area face): then the position sort is skipped.
    if _single_edges(edge_keys(triangles, len(points))) == 0:
        return 0
    by_position, first = position_groups(points)
    return _single_edges(edge_keys(by_position[triangles], len(first)))


def _single_edges(keys: np.ndarray) -> int:
    """How many keys occur exactly once (``keys`` is sorted in place)."""
    keys.sort()
    differs = keys[1:] != keys[:-1]
    single = np.ones(len(keys), bool)
    single[1:] &= differs
    single[:-1] &= differs
    return int(np.count_nonzero(single))


def signed_volume(points: np.ndarray, triangles: np.ndarray) -> float:
    """Volume enclosed by a closed triangle mesh, positive when wound outward (CCW seen from outside).

    Examples
    --------
    >>> import pyvista as pv
    >>> cube = prepare_mesh(pv.Cube())
    >>> round(signed_volume(cube.points, cube.triangles), 12)
    1.0
    """
    centre = points.mean(axis=0)
    total = 0.0
    for start in range(0, len(triangles), CHUNK):  # in blocks: small temporaries on huge meshes
        a, b, c = (points[triangles[start:start + CHUNK, k]] - centre for k in range(3))
        # a . (b x c) = a . ((b - a) x (c - a)): the product the face normals are made of.
        total += float(_dot(a, _cross(b - a, c - a)).sum())
    return total / 6.0


def _volume_sign(points, triangles, face_normals, face_areas) -> float:
    """:func:`signed_volume` from the face normals and areas already at hand (one gather, not three).

    ``a . (b x c) = a . (2 A n)`` with a the first corner relative to the centroid.
    """
    centre = points.mean(axis=0)
    total = 0.0
    for start in range(0, len(triangles), CHUNK):
        a = points[triangles[start:start + CHUNK, 0]] - centre
        total += float((_dot(a, face_normals[start:start + CHUNK]) * face_areas[start:start + CHUNK]).sum())
    return total / 3.0


def prepare_mesh(mesh: pv.DataSet, *, normals: str = "mean", weld: bool = False,
                 feature_angle: float | None = None) -> PreparedMesh:
    """Triangulate, optionally weld and split creases, drop degenerate faces, compute normals.

    Parameters
    ----------
    mesh : pyvista.DataSet
        Surface to prepare (not modified). Active point normals, if present, are used
        as given (renormalised; feature-angle splitting is then not applied).
    normals : {"mean", "area", "angle"}
        Vertex-normal rule when the mesh carries none.
    weld : bool
        Merge coincident points first.
    feature_angle : float or None
        Split vertices on edges sharper than this many degrees.

    Returns
    -------
    PreparedMesh

    Examples
    --------
    >>> import pyvista as pv
    >>> prepared = prepare_mesh(pv.Cube(), normals="area")
    >>> prepared.report.polygons_triangulated, len(prepared.triangles)
    (6, 12)
    """
    points, triangles, source, given, polygons_split, surface = _triangles_of(mesh)
    input_points, input_cells = int(mesh.n_points), int(mesh.n_cells)
    welded = 0
    source_point = np.arange(len(points))
    if weld:
        points, triangles, given, welded, source_point = weld_points(points, triangles, given)
    face_normals, face_areas, degenerate = face_geometry(points, triangles)
    valid = ~degenerate
    triangles, source = triangles[valid], source[valid]
    face_normals, face_areas = face_normals[valid], face_areas[valid]
    boundary = boundary_edge_count(points, triangles) if len(triangles) else 0
    # A closed surface wound inward would get inward normals; turn it outward. An open
    # surface has no inside, and given normals are the user's word: both are kept.
    inward = bool(boundary == 0 and len(triangles) and _volume_sign(points, triangles, face_normals, face_areas) < 0)
    flipped = inward and given is None
    if flipped:
        triangles = triangles[:, ::-1].copy()
        face_normals = -face_normals
    added = 0
    if given is not None:
        point_normals, zero = normalize(given)
        source_rule = "given"
    else:
        if feature_angle is not None and len(triangles):
            triangles, point_source = split_creases(triangles, face_normals, feature_angle, len(points))
            added = len(point_source) - len(points)
            points = points[point_source]
            source_point = source_point[point_source]
        point_normals, zero = vertex_normals(points, triangles, face_normals, face_areas,
                                             np.ones(len(triangles), bool), normals)
        source_rule = normals if feature_angle is None else f"{normals}, creases over {feature_angle:g} deg split"
    referenced = np.zeros(len(points), bool)
    referenced[triangles.ravel()] = True
    report = PreparationReport(
        input_points=input_points, input_cells=input_cells, output_points=len(points),
        output_triangles=len(triangles), polygons_triangulated=polygons_split, points_welded=int(welded),
        degenerate_faces_dropped=int(degenerate.sum()), zero_normal_vertices=int(np.sum(zero & referenced)),
        unreferenced_points=int(np.sum(~referenced)), crease_vertices_added=int(added), normals_source=source_rule,
        boundary_edges=boundary, orientation_flipped=flipped, inward_kept=inward and not flipped,
    )
    if len(triangles) == 0:
        raise ValueError(f"mesh has no non-degenerate faces ({report.degenerate_faces_dropped} degenerate)")
    return PreparedMesh(points, triangles, face_normals, face_areas, point_normals, source, report,
                        source_point, surface)
