"""The same scene drawn by VTK's built-in shading (the reference panels).

VTK facts this module relies on are measured in ARCHITECTURE.md ("What VTK really
computes"): only scene lights, no light kit; ambient = ka * ambient colour (never
times a light); light colour = diffuse colour * intensity; unclamped attenuation;
Phong R·V specular capped at power 128; per-fragment lighting for both "gouraud"
and "phong"; anti-aliasing off so silhouette pixels are not blended.
"""

from __future__ import annotations

import math
import warnings

import numpy as np



import pyvista as pv  # noqa: E402
import vtk  # noqa: E402

from shadekit import fields  # noqa: E402
from shadekit._validate import as_choice  # noqa: E402
from shadekit.course_shader import course_mesh, course_shading  # noqa: E402
from shadekit.geometry.distance import point_triangle_distance  # noqa: E402
from shadekit.limits import VTK_BYTES_PER_PIXEL, check_scene  # noqa: E402
from shadekit.raster import rasterize_layers  # noqa: E402
from shadekit.scene import PointLight, Scene  # noqa: E402

__all__ = ["VTKFidelityWarning", "apply_material", "surface_actor", "surface_mesh", "fidelity_warnings", "screenshot", "vtk_light", "vtk_render",
           "vtk_coverage", "render_fields", "scene_plotter", "to_display_uint8", "MAX_VTK_SHININESS"]

#: VTK's shader caps the specular power here.
MAX_VTK_SHININESS = 128.0


class VTKFidelityWarning(UserWarning):
    """VTK cannot express part of the scene; the message says what it drew instead."""


def _scaled(rgb) -> tuple[float, tuple[float, float, float]]:
    """Split per-channel coefficients into VTK's (scalar coefficient, colour).

    VTK clamps the coefficient to [0, 1] but not the colour, so a coefficient above 1
    is carried by the colour.
    """
    rgb = np.asarray(rgb, dtype=float)
    coefficient = min(float(rgb.max()), 1.0)
    return (0.0, (1.0, 1.0, 1.0)) if coefficient == 0 else (coefficient, tuple(rgb / coefficient))


def scene_plotter(scene: Scene) -> pv.Plotter:
    """An off-screen plotter set up like the scene, with nothing in it yet.

    Parameters
    ----------
    scene : Scene
        Gives the window size, background, camera (position, focal point, view up,
        view angle or parallel scale) and the clipping range.

    Returns
    -------
    pyvista.Plotter
        No lights (``lighting="none"``), multisampling and anti-aliasing off, the
        camera fixed (pyvista will not reset it). Add actors and lights, then render.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> plotter = scene_plotter(default_scene((40, 30)))
    >>> plotter.window_size, plotter.camera.GetViewAngle()
    ([40, 30], 35.0)
    >>> plotter.close()
    """
    check_scene(scene, bytes_per_pixel=VTK_BYTES_PER_PIXEL, what="VTK window")  # before the window exists
    width, height = scene.size
    plotter = pv.Plotter(off_screen=True, window_size=[width, height], lighting="none")
    plotter.render_window.SetMultiSamples(0)
    plotter.disable_anti_aliasing()
    plotter.set_background(scene.background)
    plotter.renderer.SetBackground(*scene.background)
    camera = plotter.camera
    camera.SetPosition(*scene.camera.position)
    camera.SetFocalPoint(*scene.camera.focal_point)
    camera.SetViewUp(*scene.camera.view_up)
    camera.SetViewAngle(scene.camera.view_angle)
    if scene.camera.parallel:
        camera.ParallelProjectionOn()
        camera.SetParallelScale(scene.camera.parallel_scale)
    camera.SetClippingRange(*scene.clipping_range())
    plotter.camera_set = True
    return plotter


def screenshot(plotter: pv.Plotter, scene: Scene) -> np.ndarray:
    """Render ``plotter`` (from :func:`scene_plotter`) once and read its pixels, then close it.

    Parameters
    ----------
    plotter : pyvista.Plotter
    scene : Scene
        Its clipping range is re-applied first, so nothing resets it.

    Returns
    -------
    numpy.ndarray of uint8, shape (H, W, 3)
        Row 0 at the top.
    """
    plotter.renderer.ResetCameraClippingRange = lambda *args: None  # pyvista may call it
    plotter.camera.SetClippingRange(*scene.clipping_range())
    plotter.render()
    image = plotter.screenshot(return_img=True)
    plotter.close()
    return np.ascontiguousarray(image[..., :3])


def vtk_light(light) -> vtk.vtkLight:
    """The VTK scene light that draws a shadekit light.

    Parameters
    ----------
    light : DirectionalLight or PointLight

    Returns
    -------
    vtk.vtkLight
        A scene light; positional with a 180-degree cone (no spot) and the same
        attenuation coefficients for a point light; colour and intensity as given.

    Examples
    --------
    >>> from shadekit.scene import PointLight
    >>> vtk_light(PointLight((0, 0, 2), attenuation=(1, 0.5, 0))).GetAttenuationValues()
    (1.0, 0.5, 0.0)
    """
    vtk_light = vtk.vtkLight()
    vtk_light.SetLightTypeToSceneLight()
    vtk_light.SetDiffuseColor(*light.color)
    vtk_light.SetSpecularColor(*light.color)
    vtk_light.SetAmbientColor(0.0, 0.0, 0.0)
    vtk_light.SetIntensity(light.intensity)
    if isinstance(light, PointLight):
        vtk_light.SetPositional(True)
        vtk_light.SetPosition(*light.position)
        vtk_light.SetFocalPoint(0.0, 0.0, 0.0)
        vtk_light.SetConeAngle(180.0)  # >= 90 turns VTK's spot cone off
        vtk_light.SetAttenuationValues(*light.attenuation)
    else:
        vtk_light.SetPositional(False)
        vtk_light.SetPosition(*light.to_light)
        vtk_light.SetFocalPoint(0.0, 0.0, 0.0)
    return vtk_light


def fidelity_warnings(scene: Scene) -> None:
    """Warn (:class:`VTKFidelityWarning`) about whatever in ``scene`` VTK cannot draw as shadekit computes it.

    Blinn highlights, shininess above 128, a clamped attenuation that matters
    somewhere on a surface, a parallel camera with highlights.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    None
    """
    for surface in scene.surfaces:
        material = surface.material
        if any(material.ks):
            if material.specular == "blinn":
                warnings.warn(f"surface {surface.name!r}: VTK has no Blinn highlight; it draws Phong's (R·V)^n",
                              VTKFidelityWarning, stacklevel=3)
            if material.shininess > MAX_VTK_SHININESS:
                warnings.warn(f"surface {surface.name!r}: shininess {material.shininess:g} > 128; VTK draws 128",
                              VTKFidelityWarning, stacklevel=3)
    if scene.camera.parallel and any(any(s.material.ks) for s in scene.surfaces):
        warnings.warn("parallel camera: shadekit takes V constant (viewer at infinity); VTK draws highlights with "
                      "V = normalize(eye - P)", VTKFidelityWarning, stacklevel=3)
    for light in scene.lights:
        if isinstance(light, PointLight) and light.clamp and light.attenuates:
            c1, c2, c3 = light.attenuation
            # The nearest surface point may lie inside a face, far from every vertex.
            d = min(float(point_triangle_distance(light.position, s.prepared.points[s.prepared.triangles]).min())
                    for s in scene.surfaces)
            if c1 + c2 * d + c3 * d * d < 1:
                warnings.warn(f"point light at {light.position}: the clamp min(fat, 1) matters in this scene; "
                              "VTK draws the unclamped 1 / (c1 + c2 d + c3 d^2)", VTKFidelityWarning, stacklevel=3)


def apply_material(prop: vtk.vtkProperty, material, ambient) -> None:
    """Set a VTK property to draw ``material`` under the scene's ambient light ``ambient``.

    VTK's ambient term is ``ka * ambient_color`` and never meets a light, so the
    scene's Ia is folded into the ambient colour; per-channel coefficients become a
    scalar coefficient (at most 1, VTK clamps it) times a colour; the specular power
    is capped at 128 as VTK's shader does.

    Parameters
    ----------
    prop : vtk.vtkProperty
    material : Material
    ambient : array_like, shape (3,)
        The scene's Ia.

    Returns
    -------
    None

    Examples
    --------
    >>> from shadekit.scene import Material
    >>> prop = vtk.vtkProperty()
    >>> apply_material(prop, Material(color=(1, 0.5, 0), kd=0.8), (1, 1, 1))
    >>> round(prop.GetDiffuse(), 6), [round(c, 6) for c in prop.GetDiffuseColor()]
    (0.8, [1.0, 0.5, 0.0])
    """
    ambient_coefficient, ambient_color = _scaled(np.multiply(ambient, material.ka_rgb))
    diffuse, diffuse_color = _scaled(material.kd_rgb)
    specular, specular_color = _scaled(material.ks_rgb)
    prop.SetAmbient(ambient_coefficient)
    prop.SetAmbientColor(*ambient_color)
    prop.SetDiffuse(diffuse)
    prop.SetDiffuseColor(*diffuse_color)
    prop.SetSpecular(specular)
    prop.SetSpecularColor(*specular_color)
    prop.SetSpecularPower(min(material.shininess, MAX_VTK_SHININESS))


def surface_mesh(surface, interpolation: str) -> pv.PolyData:
    """The prepared mesh as VTK should get it, with the normals of ``interpolation``.

    Parameters
    ----------
    surface : Surface
    interpolation : {"flat", "gouraud", "phong"}
        Flat draws with the face normals, the others with the vertex normals (``Normals``).

    Returns
    -------
    pyvista.PolyData
        A new mesh.
    """
    mesh = surface.prepared.to_polydata(carry_arrays=False)
    if interpolation == "flat":
        mesh.point_data.remove(fields.NORMALS)
        mesh.cell_data.active_normals_name = fields.FACE_NORMALS
    return mesh


def surface_actor(surface, ambient, interpolation: str = "phong", *, mesh: pv.PolyData | None = None) -> vtk.vtkActor:
    """A VTK actor that draws ``surface`` with its material and VTK's ``interpolation``.

    Parameters
    ----------
    surface : Surface
    ambient : array_like, shape (3,)
        The scene's Ia (see :func:`apply_material`).
    interpolation : {"flat", "gouraud", "phong"}
    mesh : pyvista.PolyData, optional, keyword-only
        What the mapper draws; default :func:`surface_mesh` (e.g. pass a depth-sorted copy).

    Returns
    -------
    vtk.vtkActor
        Scalar colouring off; add it to a renderer from :func:`scene_plotter`.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Material, Surface
    >>> actor = surface_actor(Surface(pv.Sphere(), Material(kd=0.5)), (1, 1, 1), "flat")
    >>> actor.GetProperty().GetInterpolationAsString(), actor.GetProperty().GetDiffuse()
    ('Flat', 0.5)
    """
    as_choice(interpolation, "interpolation", ("flat", "gouraud", "phong"))
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(surface_mesh(surface, interpolation) if mesh is None else mesh)
    mapper.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    prop = actor.GetProperty()
    {"flat": prop.SetInterpolationToFlat, "gouraud": prop.SetInterpolationToGouraud,
     "phong": prop.SetInterpolationToPhong}[interpolation]()
    apply_material(prop, surface.material, ambient)
    return actor


def vtk_render(scene: Scene, interpolation: str = "phong", shader: str = "vtk") -> np.ndarray:
    """Draw ``scene`` with VTK's built-in flat, "Gouraud" or Phong shading, or with the course's.

    Parameters
    ----------
    scene : Scene
    interpolation : {"flat", "gouraud", "phong"}
        VTK's property interpolation. In VTK's OpenGL2 backend "gouraud" and "phong"
        give identical pixels: both interpolate normals and light per fragment.
    shader : {"vtk", "course"}
        ``"vtk"``: VTK's own lighting (above). ``"course"``: VTK draws the course's models
        through shader replacements (:mod:`shadekit.course_shader`): flat at the face
        centroid, the true Gouraud (the model per vertex, colours interpolated), Phong
        with the lum gate, clamped attenuation, Blinn and Kay's transparency; its pixels
        equal ``shadekit.render(scene, interpolation).to_uint8()`` within a grey level.

    Returns
    -------
    numpy.ndarray, shape (H, W, 3), uint8
        Row 0 at the top, linear values rounded and saturated by OpenGL.

    Warns
    -----
    VTKFidelityWarning
        Where VTK cannot express the scene (Blinn, shininess above 128, a clamped
        attenuation that matters); the message says what VTK drew instead. Never
        with ``shader="course"``, which draws all of these.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
    >>> scene = Scene([Surface(pv.Sphere(), Material())], [DirectionalLight((0, 0, 1))],
    ...               Camera((0, 0, 3)), size=(32, 24))
    >>> vtk_render(scene, "flat").shape
    (24, 32, 3)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    as_choice(interpolation, "interpolation", ("flat", "gouraud", "phong"))
    as_choice(shader, "shader", ("vtk", "course"))
    if shader == "course":
        return _course_render(scene, interpolation)
    fidelity_warnings(scene)
    plotter = scene_plotter(scene)
    for surface in scene.surfaces:
        plotter.renderer.AddActor(surface_actor(surface, scene.ambient, interpolation))
    for light in scene.lights:
        plotter.renderer.AddLight(vtk_light(light))
    return screenshot(plotter, scene)


def _course_render(scene: Scene, model: str) -> np.ndarray:
    """``vtk_render(scene, model, shader="course")``: every surface through :func:`shadekit.course_shader.course_shading`.

    A scene with transparent surfaces is composited by VTK's depth peeling with
    ``ceil(L / 2) + 1`` peels for L layers (as ``vtk_translucent`` peels; 8-bit
    intermediates). Shadows and refraction are not drawn, and a VTKFidelityWarning says so.
    """
    if scene.shadows:
        warnings.warn(f"shadows={scene.shadows!r}: the course shader draws no shadows (every light reaches every "
                      "point)", VTKFidelityWarning, stacklevel=3)
    for surface in scene.surfaces:
        if surface.material.refracts:
            warnings.warn(f"surface {surface.name!r}: the course shader does not refract; it composites the layers "
                          "straight through", VTKFidelityWarning, stacklevel=3)
    plotter = scene_plotter(scene)
    if any(surface.material.transparent for surface in scene.surfaces):
        layers = int(rasterize_layers(scene).count.max())  # dual peeling removes two layers per peel
        plotter.enable_depth_peeling(max(1, math.ceil(layers / 2)) + 1, 0.0)
    for index, surface in enumerate(scene.surfaces):
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(course_mesh(surface, model))
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        plotter.renderer.AddActor(course_shading(actor, scene, model, surface=index))
    return screenshot(plotter, scene)


def to_display_uint8(rgb) -> np.ndarray:
    """Linear float colours to uint8: round to nearest, saturate (as OpenGL writes them).

    Parameters
    ----------
    rgb : array_like, shape (..., 3)
        Linear colours, any range.

    Returns
    -------
    numpy.ndarray of uint8, same shape

    Examples
    --------
    >>> to_display_uint8([[0.5, 1.2, -0.1]]).tolist()
    [[128, 255, 0]]
    """
    return np.clip(np.rint(np.asarray(rgb, dtype=float) * 255.0), 0, 255).astype(np.uint8)


def render_fields(scene: Scene, meshes, field: str) -> np.ndarray:
    """Draw shadekit's own colours with VTK's lighting off, so the pixels are shadekit's numbers.

    Parameters
    ----------
    scene : Scene
        Gives the camera, size and background.
    meshes : pyvista.PolyData or MultiBlock
        From :func:`shadekit.shade`, carrying ``field``.
    field : str
        ``"flat_rgb"`` (cell colours, drawn flat) or ``"gouraud_rgb"`` (vertex colours,
        interpolated by the rasteriser: the course's Gouraud).

    Returns
    -------
    numpy.ndarray, shape (H, W, 3), uint8

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> from shadekit.shading import shade
    >>> scene = default_scene((40, 30))
    >>> render_fields(scene, shade(scene, "flat"), "flat_rgb").shape
    (30, 40, 3)
    """
    plotter = scene_plotter(scene)
    blocks = [meshes] if isinstance(meshes, pv.PolyData) else [meshes[k] for k in meshes.keys()]
    for mesh in blocks:
        if field in mesh.cell_data:
            colours, mode = mesh.cell_data[field], "cell"
        elif field in mesh.point_data:
            colours, mode = mesh.point_data[field], "point"
        else:
            raise ValueError(f"field {field!r} is not on the mesh; it has {mesh.array_names}")
        shown = pv.PolyData(mesh.points, faces=mesh.faces)
        data = shown.cell_data if mode == "cell" else shown.point_data
        data["display_rgb"] = to_display_uint8(colours)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(shown)
        mapper.ScalarVisibilityOn()
        mapper.SetColorModeToDirectScalars()
        if mode == "cell":
            mapper.SetScalarModeToUseCellFieldData()
        else:
            mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray("display_rgb")
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().LightingOff()
        actor.GetProperty().SetInterpolationToGouraud()
        plotter.renderer.AddActor(actor)
    return screenshot(plotter, scene)


def vtk_coverage(scene: Scene) -> np.ndarray:
    """Which pixels VTK covers with any surface (an unlit white render).

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    numpy.ndarray of bool, shape (H, W)
        Row 0 at the top.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> coverage = vtk_coverage(default_scene((40, 30)))
    >>> coverage.shape, bool(coverage.any())
    ((30, 40), True)
    """
    plotter = scene_plotter(scene)
    plotter.renderer.SetBackground(0.0, 0.0, 0.0)
    for surface in scene.surfaces:
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(surface.prepared.to_polydata())
        mapper.ScalarVisibilityOff()
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().LightingOff()
        actor.GetProperty().SetColor(1.0, 1.0, 1.0)
        plotter.renderer.AddActor(actor)
    return screenshot(plotter, scene).max(axis=-1) > 127

