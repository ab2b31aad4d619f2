"""``mesh.shadekit``: shadekit's shading as a pyvista dataset accessor.

Registered on import of :mod:`shadekit` (pyvista >= 0.48). A thin layer: it builds a
one-surface :class:`~shadekit.scene.Scene` and calls :func:`shadekit.shade`.
"""

from __future__ import annotations

import pyvista as pv

from shadekit.geometry.prepare import PreparationReport
from shadekit.scene import Camera, Material, Scene, Surface
from shadekit.scenes import mesh_scene
from shadekit.shading import shade

__all__ = ["ShadekitAccessor"]


@pv.register_dataset_accessor("shadekit", pv.DataSet)
class ShadekitAccessor:
    """Shade a mesh in place of building a Scene by hand.

    Parameters
    ----------
    mesh : pyvista.DataSet
        The mesh the accessor is read from (``mesh.shadekit``); never modified.

    Examples
    --------
    >>> import pyvista as pv
    >>> import shadekit
    >>> from shadekit import DirectionalLight
    >>> shaded = pv.Sphere().shadekit.shade("flat", lights=[DirectionalLight((0, 0, 1))])
    >>> "flat_rgb" in shaded.cell_data
    True
    """

    def __init__(self, mesh: pv.DataSet):
        self._mesh = mesh

    def shade(self, model: str = "gouraud", *, material: Material | None = None, lights=None,
              camera: Camera | None = None, ambient=(1.0, 1.0, 1.0), normals: str = "mean", weld: bool = False,
              feature_angle: float | None = None) -> pv.PolyData:
        """A shaded copy of the mesh (see :func:`shadekit.shade`).

        Parameters
        ----------
        model : {"flat", "gouraud"}
        material : Material, optional
            Default: :func:`shadekit.mesh_scene`'s material.
        lights : sequence of lights, optional
            Default: :func:`shadekit.mesh_scene`'s point light.
        camera : Camera, optional
            Default: framing the mesh as :func:`shadekit.mesh_scene` does (V depends on it).
        ambient, normals, weld, feature_angle : see :class:`Scene` and :class:`Surface`
        """
        framed = mesh_scene(self._mesh, weld=weld, feature_angle=feature_angle)
        surface = Surface(self._mesh, material or framed.surfaces[0].material, normals=normals, weld=weld,
                          feature_angle=feature_angle)
        scene = Scene([surface], framed.lights if lights is None else lights, camera or framed.camera,
                      ambient=ambient)
        return shade(scene, model)

    def preparation(self, *, normals: str = "mean", weld: bool = False,
                    feature_angle: float | None = None) -> PreparationReport:
        """What :func:`shadekit.prepare_mesh` would change on this mesh.

        Parameters
        ----------
        normals, weld, feature_angle : keyword-only
            As for :class:`shadekit.Surface`.

        Returns
        -------
        PreparationReport
        """
        return Surface(self._mesh, Material(), normals=normals, weld=weld, feature_angle=feature_angle).prepared.report
