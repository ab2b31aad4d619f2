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

    def course_shading(self, actor, scene: Scene | None = None, model: str = "phong", *,
                       material: Material | None = None, lights=None, plotter=None):
        """Make ``actor`` (e.g. from ``plotter.add_mesh(mesh)``) draw this mesh with the course's ``model``.

        VTK then lights it as shadekit does (:mod:`shadekit.course_shader`): flat at the
        face centroids, the true Gouraud, Phong with Blinn, clamped attenuation and
        coloured lights, Kay's transparency; the camera can be turned interactively.

        Parameters
        ----------
        actor : vtk.vtkActor or pyvista.Actor
            Its mapper is replaced by one drawing this mesh with the arrays the shaders read.
        scene : Scene, optional
            Lights, ambient and material (of its first surface); default
            :func:`shadekit.mesh_scene` of this mesh.
        model : {"flat", "gouraud", "phong"}
        material : Material, optional, keyword-only
            Instead of the scene's.
        lights : sequence of lights, optional, keyword-only
            Instead of the scene's.
        plotter : pyvista.Plotter, optional, keyword-only
            The window the actor is in: V then follows its camera as it is turned
            (without it V comes from the scene's camera).

        Returns
        -------
        vtk.vtkActor
            ``actor``.

        Examples
        --------
        >>> import pyvista as pv
        >>> import shadekit
        >>> mesh = pv.Sphere()
        >>> plotter = pv.Plotter(off_screen=True, window_size=(40, 30))
        >>> actor = mesh.shadekit.course_shading(plotter.add_mesh(mesh), model="gouraud", plotter=plotter)
        >>> plotter.screenshot(return_img=True).shape
        (30, 40, 3)
        >>> plotter.close()
        """
        import vtk

        from shadekit.course_shader import course_mesh, course_shading

        scene = scene if scene is not None else mesh_scene(self._mesh)
        if not isinstance(scene, Scene):
            raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
        surface = Surface(self._mesh, material or scene.surfaces[0].material)
        scene = Scene([surface], scene.lights if lights is None else lights, scene.camera, ambient=scene.ambient,
                      size=scene.size, background=scene.background)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(course_mesh(surface, model))
        actor.SetMapper(mapper)
        return course_shading(actor, scene, model, renderer=None if plotter is None else plotter.renderer)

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
