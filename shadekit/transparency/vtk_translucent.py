"""The same transparent scenes drawn by VTK's translucency modes (the reference panels).

What VTK computes for a translucent fragment was measured here (ARCHITECTURE.md,
"Translucency (measured)"): it outputs ``(ambient + diffuse + specular, opacity)`` and
blends ``a C_src + (1 - a) C_dst`` from the background, the course's linear rule with
``a = 1 - kt``. Whether the blends happen in depth order depends on the mode:

- ``"peeling"``: ``enable_depth_peeling(n, 0.0)`` (dual depth peeling on Mesa), with
  ``n >= ceil(L / 2)`` peels for L layers (the default here: ``ceil(L / 2) + 1``, L from
  shadekit's own fragment count). Depth-ordered: **the mode that is right**, up to
  its 8-bit intermediates (about 1.6 grey levels at 6 layers). VTK bug: where every
  translucent pixel has opaque geometry behind it, peeling stops after one peel;
  keep some translucent pixels over the background.
- ``"oit"``: pyvista's default (depth peeling off): VTK's order-independent pass, a
  weighted average that ignores depth order. Wrong whenever the layers differ in
  colour (12 to 36 levels measured).
- ``"sorted"``: each surface's cells sorted back to front by ``vtkDepthSortPolyData``
  (centre of each cell, ``(centre - eye) · view direction``), drawn with
  ``SetUseOIT(False)`` in that order, no depth writes: the painter's algorithm
  (surfaces are drawn in scene order; cells sort within their surface).
- ``"unsorted"``: ``SetUseOIT(False)``, cells in their mesh order.

Kay's model has no VTK property: a fragment-shader replacement after
``//VTK::Light::Impl`` sets the fragment's alpha to ``1 - kt`` with kt from
``|normalVCVSOutput.z|`` clamped to [0, 1] (the interpolated view-space normal, the one
VTK lights with), and ``actor.ForceTranslucentOn()`` sends the actor to the
translucent pass (otherwise VTK draws it opaque). Lights and materials are mapped as
:func:`shadekit.vtkref.vtk_render` maps them.
"""

from __future__ import annotations

import math

import numpy as np
import pyvista as pv
import vtk

from shadekit._validate import as_choice
from shadekit.scene import Material, Scene
from shadekit.vtkref import fidelity_warnings, scene_plotter, screenshot, surface_actor, surface_mesh, vtk_light

__all__ = ["VTK_MODES", "vtk_translucent", "kay_shader_code", "default_peels"]

#: Translucency modes :func:`vtk_translucent` knows.
VTK_MODES = ("peeling", "oit", "sorted", "unsorted")


def kay_shader_code(material: Material) -> str:
    """GLSL that replaces the fragment's alpha with ``1 - kt`` of Kay's model.

    Inserted after VTK's ``//VTK::Light::Impl`` (which has just written
    ``gl_FragData[0] = vec4(ambient + diffuse + specular, opacity)``).

    Parameters
    ----------
    material : Material
        With Kay's model (``kt_min`` and ``kt_max`` given).

    Returns
    -------
    str

    Examples
    --------
    >>> "1.0 - kt" in kay_shader_code(Material(kt_min=0.2, kt_max=0.8))
    True
    """
    if not isinstance(material, Material):
        raise TypeError(f"material must be a Material, got {type(material).__name__}")
    if not material.kay:
        raise ValueError("material must use Kay's model (kt_min and kt_max given)")
    return (
        "//VTK::Light::Impl\n"
        "  {\n"
        "  float kayNz = clamp(abs(normalize(normalVCVSOutput).z), 0.0, 1.0);\n"
        f"  float kt = {material.kt_min!r} + ({material.kt_max!r} - {material.kt_min!r})"
        f" * (1.0 - pow(1.0 - kayNz, {material.kay_exponent!r}));\n"
        "  gl_FragData[0].a = 1.0 - kt;\n"
        "  }\n"
    )


def default_peels(scene: Scene) -> int:
    """Peels for ``"peeling"``: ``ceil(L / 2) + 1``, L the largest fragment count of a pixel.

    Dual depth peeling removes a front and a back layer per peel, so L layers need
    ``ceil(L / 2)``; one more costs little and covers a fragment VTK rasterizes that
    shadekit's fill rule does not.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> default_peels(default_scene((40, 30)))
    3
    """
    from shadekit.raster import rasterize_layers

    layers = int(rasterize_layers(scene).count.max())
    return max(1, math.ceil(layers / 2)) + 1


def _actor(scene: Scene, surface, interpolation: str, renderer, sort: bool) -> vtk.vtkActor:
    mesh = surface_mesh(surface, interpolation)
    if sort:
        sorter = vtk.vtkDepthSortPolyData()
        sorter.SetInputData(mesh)
        sorter.SetCamera(renderer.GetActiveCamera())
        sorter.SetDirectionToBackToFront()
        sorter.SetDepthSortModeToParametricCenter()
        sorter.Update()
        mesh = pv.wrap(sorter.GetOutput())
    actor = surface_actor(surface, scene.ambient, interpolation, mesh=mesh)
    prop = actor.GetProperty()
    material = surface.material
    if material.kay:
        if interpolation == "flat":
            raise ValueError("Kay's model in VTK needs interpolated normals: interpolation must be 'gouraud' or "
                             "'phong', got 'flat'")
        actor.GetShaderProperty().AddFragmentShaderReplacement("//VTK::Light::Impl", True,
                                                               kay_shader_code(material), False)
        actor.ForceTranslucentOn()
    elif material.transparent:
        prop.SetOpacity(1.0 - material.kt)
    return actor


def vtk_translucent(scene: Scene, mode: str = "peeling", *, peels: int | None = None,
                    interpolation: str = "phong") -> np.ndarray:
    """Draw a scene with transparent surfaces by one of VTK's translucency modes.

    Parameters
    ----------
    scene : Scene
        Materials with ``kt`` (opacity ``1 - kt``) or Kay's model (a shader replacement).
    mode : {"peeling", "oit", "sorted", "unsorted"}
        See the module docstring; ``"peeling"`` is the depth-ordered, correct one.
    peels : int or None, keyword-only
        Depth peels for ``"peeling"`` (>= 1); None: :func:`default_peels`.
    interpolation : {"flat", "gouraud", "phong"}, keyword-only
        VTK's property interpolation (Kay's model needs "gouraud" or "phong").

    Returns
    -------
    numpy.ndarray, shape (H, W, 3), uint8
        Row 0 at the top, anti-aliasing off.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Surface
    >>> scene = Scene([Surface(pv.Sphere(), Material(kt=0.5))], [DirectionalLight((0, 0, 1))],
    ...               Camera((0, 0, 3)), size=(32, 24))
    >>> vtk_translucent(scene, "peeling").shape
    (24, 32, 3)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(mode, str):
        raise TypeError(f"mode must be a str, one of {VTK_MODES}, got {mode!r}")
    as_choice(mode, "mode", VTK_MODES)
    as_choice(interpolation, "interpolation", ("flat", "gouraud", "phong"))
    if peels is not None:
        if not isinstance(peels, (int, np.integer)) or isinstance(peels, bool) or peels < 1:
            raise ValueError(f"peels must be an integer >= 1 (0 means zero peels in VTK), got {peels!r}")
        if mode != "peeling":
            raise ValueError(f"peels is only used by mode='peeling', got mode={mode!r}")
    fidelity_warnings(scene)
    plotter = scene_plotter(scene)
    renderer = plotter.renderer
    if mode == "peeling":
        plotter.enable_depth_peeling(int(peels if peels is not None else default_peels(scene)), 0.0)
    else:
        plotter.disable_depth_peeling()
        renderer.SetUseOIT(mode == "oit")
    for surface in scene.surfaces:
        renderer.AddActor(_actor(scene, surface, interpolation, renderer, sort=mode == "sorted"))
    for light in scene.lights:
        renderer.AddLight(vtk_light(light))
    return screenshot(plotter, scene)
