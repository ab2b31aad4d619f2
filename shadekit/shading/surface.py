"""Flat and Gouraud shading as fields on mesh copies (per face and per vertex)."""

from __future__ import annotations

import json

import numpy as np
import pyvista as pv

from shadekit import fields
from shadekit._validate import as_choice
from shadekit.lighting import Illumination, illuminate, view_vectors
from shadekit.terms import scene_terms
from shadekit.scene import Scene, Surface

__all__ = ["shade", "shade_surface", "sample_points", "toward_viewer"]


def sample_points(surface: Surface, model: str) -> tuple[np.ndarray, np.ndarray]:
    """Where the model evaluates light, and the normals there.

    Parameters
    ----------
    surface : Surface
    model : {"flat", "gouraud"}

    Returns
    -------
    points, normals : numpy.ndarray, shape (k, 3), world frame
        Face centroids and face normals for ``"flat"`` (the course's rule), vertices
        and vertex normals for ``"gouraud"``.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Material, Surface
    >>> points, normals = sample_points(Surface(pv.Plane(i_resolution=1, j_resolution=1), Material()), "flat")
    >>> points.shape, normals[:, 2].tolist()
    ((2, 3), [1.0, 1.0])
    """
    prepared = surface.prepared
    if model == "flat":
        return prepared.face_centroids, prepared.face_normals
    return prepared.points, prepared.vertex_normals


def toward_viewer(face_normals: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Flip the normals of faces seen from behind: VTK's two-sided rule, per face.

    A planar face is seen from the same side at all its points, so testing ``N·V``
    at the centroid decides exactly what VTK decides per fragment (``gl_FrontFacing``).

    Parameters
    ----------
    face_normals : (m, 3) ; V : (m, 3) or (3,) unit vectors toward the viewer

    Returns
    -------
    numpy.ndarray, shape (m, 3)
        The normals, negated where ``N·V < 0``.

    Examples
    --------
    >>> toward_viewer(np.array([[0., 0, 1], [0, 0, -1]]), np.array([0., 0, 1]))[:, 2].tolist()
    [1.0, 1.0]
    """
    facing = np.sum(face_normals * V, axis=-1)
    return np.where((facing < 0)[..., None], -face_normals, face_normals)


def shade_surface(scene: Scene, index: int, model: str, *, terms=None) -> tuple[pv.PolyData, Illumination]:
    """Shade one surface of ``scene``.

    Parameters
    ----------
    scene : Scene
    index : int
        Which of ``scene.surfaces``.
    model : {"flat", "gouraud"}
    terms : set of str or None, keyword-only
        What :func:`shadekit.lighting.illuminate` computes (``None``: everything).

    Returns
    -------
    mesh : pyvista.PolyData
        The prepared copy carrying the fields (see :func:`shade`).
    terms : Illumination
        The raw per-face or per-vertex terms, shape (k, 3).

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> mesh, terms = shade_surface(default_scene((40, 30)), 1, "gouraud")
    >>> terms.rgb.shape == (mesh.n_points, 3)
    True
    """
    surface = scene.surfaces[index]
    points, normals = sample_points(surface, model)
    V = view_vectors(points, scene.camera)
    if model == "flat":
        normals = toward_viewer(normals, V)
    result = illuminate(points, normals, V, scene.lights, surface.material, scene.ambient, terms=terms)
    mesh = surface.prepared.to_polydata()
    data = mesh.cell_data if model == "flat" else mesh.point_data
    data[fields.MODEL_FIELDS[model]] = result.rgb
    data[fields.AMBIENT] = result.ambient
    data[fields.DIFFUSE] = result.diffuse
    data[fields.SPECULAR] = result.specular
    data.active_scalars_name = fields.MODEL_FIELDS[model]
    mesh.field_data["shadekit_preparation"] = [json.dumps(surface.prepared.report.as_dict())]
    return mesh, result


def shade(scene: Scene, model: str = "gouraud", *, plan=None) -> pv.PolyData | pv.MultiBlock:
    """Shade every surface of ``scene`` per face or per vertex, as fields on mesh copies.

    Parameters
    ----------
    scene : Scene
    model : {"flat", "gouraud"}
        ``"flat"``: one colour per face from the face normal, with L and V at the
        face centroid, in ``cell_data["flat_rgb"]``; a face seen from behind is lit
        with its normal flipped (VTK's two-sided rule). ``"gouraud"``: one colour per
        vertex from the vertex normal, in ``point_data["gouraud_rgb"]``. Vertex
        normals are not flipped (a vertex has no facing; the per-fragment renderer
        chooses per triangle), so the inside of an open surface is lit as its outside.
    plan : Plan, optional, keyword-only
        Defaults to ``shadekit.plan(scene)``; terms it skips are zero.

    Returns
    -------
    pyvista.PolyData or pyvista.MultiBlock
        For one surface, a copy of its prepared mesh (triangulated, possibly welded
        or split, degenerate faces dropped: see ``field_data["shadekit_preparation"]``)
        carrying the colour and the ``ambient``, ``diffuse``, ``specular`` terms,
        linear RGB, float64, unclamped (values above 1 are kept; display clamps).
        For several surfaces, a MultiBlock keyed by surface name.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
    >>> scene = Scene([Surface(pv.Sphere(), Material(ka=0.1, kd=0.8))],
    ...               [DirectionalLight((0, 0, 1))], Camera((0, 0, 3)))
    >>> mesh = shade(scene, "flat")
    >>> mesh.cell_data["flat_rgb"].shape == (mesh.n_cells, 3)
    True
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    as_choice(model, "model", ("flat", "gouraud"))
    surface_terms = scene_terms(scene) if plan is None else plan.surfaces
    meshes = [shade_surface(scene, i, model, terms=surface_terms[i].terms)[0] for i in range(len(scene.surfaces))]
    if len(meshes) == 1:
        return meshes[0]
    block = pv.MultiBlock()
    for surface_plan, mesh in zip(surface_terms, meshes):
        block[surface_plan.name] = mesh
    return block
