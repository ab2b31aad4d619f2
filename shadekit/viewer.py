"""``shadekit view``: a browser view where the light moves, VTK's shading beside shadekit's.

Two parts:

- :class:`ViewerModel`, the engine without a browser: one scene, rasterized once; each
  change of the model, the light or the material re-shades the existing fragments
  (:func:`shadekit.shade_fragments`), redraws VTK's built-in picture of the same scene
  and measures the difference (grey levels, interior pixels). Its timings are what the
  viewer's update costs (``benchmarks/bench_viewer.py``).
- :func:`build_app` / :func:`serve`, the trame app (trame, trame-vtk, trame-vuetify;
  imported here only when a server is built, so ``import shadekit`` does not need
  them): the three pictures (VTK's built-in shading, shadekit's, the signed difference
  map and its numbers), controls for the model, the light (a "light" azimuth and
  elevation, or a drag on shadekit's picture) and ka, kd, ks, n and kt, and an
  interactive VTK view (trame-vtk's remote view, rendered on the server) of the same
  mesh drawn through the course's shaders (:mod:`shadekit.course_shader`), to be
  turned with the mouse.

The server binds to 127.0.0.1 unless told otherwise; Ctrl-C stops it.
"""

from __future__ import annotations

import base64
import copy
import inspect
import struct
import time
import zlib
from dataclasses import dataclass

import numpy as np
import pyvista as pv
import vtk

from shadekit._validate import as_choice, as_scalar
from shadekit.compare import difference_stats
from shadekit.course_shader import course_mesh, course_shading, interior_pixels
from shadekit.pipeline import render
from shadekit.plan import plan as make_plan
from shadekit.plots.images import signed_difference
from shadekit.raster import rasterize
from shadekit.scene import Material, PointLight, Scene
from shadekit.scenes import default_scene, mesh_scene
from shadekit.shading.fragment import MODELS, shade_fragments
from shadekit.vtkref import apply_material, scene_plotter, surface_actor, vtk_coverage, vtk_light

__all__ = ["AUTO", "DIFFERENCE_SCALE", "Update", "ViewerModel", "ViewerState", "build_app", "png_data_url", "serve",
           "viewer_models"]

#: Grey levels of full colour in the viewer's difference map.
DIFFERENCE_SCALE = 16.0
#: VTK's interpolation that stands for each shadekit model in the built-in panel ("auto": Phong's).
_VTK_INTERPOLATION = {"flat": "flat", "gouraud": "gouraud", "phong": "phong"}
#: The budgeted choice of a model per surface (the planner's ``model="auto"``), offered where the planner has it.
AUTO = "auto"


def viewer_models() -> tuple[str, ...]:
    """The models the viewer offers: flat, Gouraud, Phong, and "auto" where the planner budgets models.

    Examples
    --------
    >>> viewer_models()[:3]
    ('flat', 'gouraud', 'phong')
    """
    return MODELS + ((AUTO,) if "model" in inspect.signature(make_plan).parameters else ())


def png_data_url(image) -> str:
    """An RGB uint8 image as a ``data:image/png;base64,...`` URL (zlib level 1: fast, lossless).

    Parameters
    ----------
    image : array_like of uint8, shape (H, W, 3)

    Returns
    -------
    str

    Examples
    --------
    >>> png_data_url(np.zeros((2, 3, 3), np.uint8))[:30]
    'data:image/png;base64,iVBORw0K'
    """
    image = np.ascontiguousarray(image, np.uint8)
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"image must have shape (H, W, 3), got {image.shape}")
    height, width = image.shape[:2]
    rows = np.empty((height, 1 + 3 * width), np.uint8)
    rows[:, 0] = 0  # filter type 0 per row
    rows[:, 1:] = image.reshape(height, -1)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
           + chunk(b"IDAT", zlib.compress(rows.tobytes(), 1)) + chunk(b"IEND", b""))
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


@dataclass(frozen=True)
class ViewerState:
    """What the viewer's controls set.

    Parameters
    ----------
    model : str
        One of :func:`viewer_models`: ``"flat"``, ``"gouraud"``, ``"phong"``, or ``"auto"``
        (each surface the model the planner's accuracy budget chooses) where available.
    azimuth, elevation : float
        Degrees: where the light is, seen from the mesh's centre in the camera's frame
        (azimuth 0, elevation 0: straight toward the eye; azimuth to the right,
        elevation up), at the framing light's distance.
    ka, kd, ks : float
        In [0, 1] (VTK clamps its coefficients there).
    shininess : float
        n, >= 0.
    kt : float
        Transmission in [0, 1): 0 opaque.

    Examples
    --------
    >>> ViewerState(model="flat").model
    'flat'
    """

    model: str = "phong"
    azimuth: float = 35.0
    elevation: float = 30.0
    ka: float = 0.1
    kd: float = 0.6
    ks: float = 0.3
    shininess: float = 30.0
    kt: float = 0.0

    def __post_init__(self):
        as_choice(self.model, "model", viewer_models())
        for name in ("azimuth", "elevation", "ka", "kd", "ks", "shininess", "kt"):
            value = as_scalar(getattr(self, name), name)
            if name in ("ka", "kd", "ks") and not 0 <= value <= 1:
                raise ValueError(f"{name} must be in [0, 1], got {value!r}")
            if name == "kt" and not 0 <= value < 1:
                raise ValueError(f"kt must be in [0, 1), got {value!r}")
            if name == "shininess" and value < 0:
                raise ValueError(f"shininess must be >= 0, got {value!r}")
            object.__setattr__(self, name, value)


@dataclass(frozen=True)
class Update:
    """One update of the viewer: the pictures, their difference and what each step took.

    Attributes
    ----------
    shadekit, vtk, difference : numpy.ndarray of uint8, shape (H, W, 3)
        shadekit's picture, VTK's built-in one, the signed difference map (VTK - shadekit).
    stats : dict
        :func:`shadekit.compare.difference_stats` on interior pixels.
    seconds : dict
        ``"shade"`` (re-shading the fragments, or a full render where the scene is
        transparent), ``"vtk"``, ``"difference"``, ``"total"``.
    reshaded : bool
        True when the existing fragments were re-shaded (opaque scenes).
    """

    shadekit: np.ndarray
    vtk: np.ndarray
    difference: np.ndarray
    stats: dict
    seconds: dict
    reshaded: bool


class ViewerModel:
    """The viewer's engine: a scene rasterized once, re-shaded on every change.

    Parameters
    ----------
    mesh : pyvista.DataSet or None
        The mesh to view (framed by :func:`shadekit.mesh_scene`); None: the built-in
        sphere-over-plane scene (:func:`shadekit.default_scene`).
    size : (W, H)
        Picture size in pixels.

    Attributes
    ----------
    base : Scene
        The framed scene (its light and materials are replaced by each state's).
    fragments : Fragments
        Rasterized once, from ``base``.
    interior : numpy.ndarray of bool, shape (H, W)
        Where the difference is measured (:func:`shadekit.course_shader.interior_pixels`
        of shadekit's and VTK's coverage).
    plotter : pyvista.Plotter
        VTK's off-screen window for the built-in panel.
    plotters : list of pyvista.Plotter
        Further windows closed with the viewer (the app's interactive view).

    Examples
    --------
    >>> model = ViewerModel(size=(40, 30))
    >>> first = model.update(ViewerState(azimuth=0.0))
    >>> moved = model.update(ViewerState(azimuth=60.0))
    >>> moved.reshaded, bool((first.shadekit != moved.shadekit).any())
    (True, True)
    >>> model.close()
    """

    def __init__(self, mesh: pv.DataSet | None = None, size: tuple[int, int] = (400, 300)):
        if mesh is not None and not isinstance(mesh, pv.DataSet):
            raise TypeError(f"mesh must be a pyvista DataSet or None, got {type(mesh).__name__}")
        self.base = default_scene(size) if mesh is None else mesh_scene(mesh, size=size)
        self.fragments = rasterize(self.base)  # once: lights and materials do not move pixels
        self.coverage = vtk_coverage(self.base)
        self.interior = interior_pixels(self.fragments.coverage & self.coverage, self.fragments.surface_id)
        camera = self.base.camera
        self._centre = np.mean([s.prepared.points.mean(axis=0) for s in self.base.surfaces], axis=0)
        self._distance = float(np.linalg.norm(np.subtract(self.base.lights[0].position, self._centre))) \
            if isinstance(self.base.lights[0], PointLight) else 2.0 * float(np.linalg.norm(
                np.subtract(camera.position, camera.focal_point)))
        self._attenuation = getattr(self.base.lights[0], "attenuation", (1.0, 0.0, 0.0))
        toward = np.subtract(camera.position, camera.focal_point)
        self._back = toward / np.linalg.norm(toward)
        up = np.asarray(camera.view_up, float)
        up = up - up.dot(self._back) * self._back
        self._up = up / np.linalg.norm(up)
        self._right = np.cross(self._up, self._back)
        self.plotter = scene_plotter(self.base)
        self._interpolation = None
        self._actors: list = []
        self.plotters: list = []

    def light(self, azimuth: float, elevation: float) -> PointLight:
        """The point light at ``azimuth``, ``elevation`` (degrees, camera frame) around the mesh's centre.

        Parameters
        ----------
        azimuth, elevation : float

        Returns
        -------
        PointLight
            Unclamped (as VTK draws it), with the framing light's attenuation.
        """
        a, e = np.radians(azimuth), np.radians(elevation)
        direction = np.cos(e) * (np.sin(a) * self._right + np.cos(a) * self._back) + np.sin(e) * self._up
        return PointLight(tuple(self._centre + self._distance * direction), attenuation=self._attenuation, clamp=False)

    def scene(self, state: ViewerState) -> Scene:
        """The base scene under ``state``'s light and material (same Surface geometry, so the fragments hold).

        Parameters
        ----------
        state : ViewerState

        Returns
        -------
        Scene
        """
        surfaces = []
        for surface in self.base.surfaces:
            material = surface.material
            changed = Material(color=material.color, ka=state.ka, kd=state.kd, ks=state.ks, shininess=state.shininess,
                               specular_color=material.specular_color, kt=state.kt)
            # A shallow copy shares the prepared mesh (it depends on the geometry only): no new preparation.
            shaded = copy.copy(surface)
            object.__setattr__(shaded, "material", changed)
            surfaces.append(shaded)
        return Scene(surfaces, [self.light(state.azimuth, state.elevation)], self.base.camera,
                     ambient=self.base.ambient, size=self.base.size, background=self.base.background)

    def surface_models(self, state: ViewerState, scene: Scene | None = None) -> tuple[str, ...]:
        """The model each surface is shaded with: ``state.model``, or the planner's budgeted choice for "auto".

        Parameters
        ----------
        state : ViewerState
        scene : Scene or None
            ``self.scene(state)`` if the caller has it.

        Returns
        -------
        tuple of str, one per surface
        """
        if state.model != AUTO:
            return (state.model,) * len(self.base.surfaces)
        return tuple(make_plan(self.scene(state) if scene is None else scene, model=AUTO).models)

    def _vtk_picture(self, scene: Scene, model: str) -> np.ndarray:
        renderer = self.plotter.renderer
        interpolation = _VTK_INTERPOLATION.get(model, "phong")
        if interpolation != self._interpolation:  # flat and the others draw different normals: new actors
            for actor in self._actors:
                renderer.RemoveActor(actor)
            self._actors = [surface_actor(surface, scene.ambient, interpolation) for surface in scene.surfaces]
            for actor in self._actors:
                renderer.AddActor(actor)
            self._interpolation = interpolation
        transparent = any(surface.material.transparent for surface in scene.surfaces)
        if transparent:
            self.plotter.enable_depth_peeling(4, 0.0)
        for actor, surface in zip(self._actors, scene.surfaces):
            apply_material(actor.GetProperty(), surface.material, scene.ambient)
            actor.GetProperty().SetOpacity(1.0 - surface.material.kt)
        renderer.RemoveAllLights()
        for light in scene.lights:
            renderer.AddLight(vtk_light(light))
        renderer.ResetCameraClippingRange = lambda *args: None
        self.plotter.camera.SetClippingRange(*scene.clipping_range())
        self.plotter.render()  # the screenshot alone reads the last picture, not this one
        return np.ascontiguousarray(self.plotter.screenshot(return_img=True)[..., :3])

    def update(self, state: ViewerState) -> Update:
        """Shade ``state`` and draw it with VTK; measure the difference.

        Parameters
        ----------
        state : ViewerState

        Returns
        -------
        Update
        """
        if not isinstance(state, ViewerState):
            raise TypeError(f"state must be a ViewerState, got {type(state).__name__}")
        start = time.perf_counter()
        scene = self.scene(state)
        reshaded = not any(surface.material.transparent for surface in scene.surfaces)
        models = self.surface_models(state, scene)
        chosen = models if state.model == AUTO else state.model
        frame = shade_fragments(scene, self.fragments, chosen) if reshaded else render(scene, state.model)
        ours = frame.to_uint8()
        shaded = time.perf_counter()
        theirs = self._vtk_picture(scene, state.model)
        drawn = time.perf_counter()
        difference = signed_difference(theirs, ours, scale=DIFFERENCE_SCALE, mask=self.interior)
        stats = difference_stats(theirs, ours, self.interior)
        done = time.perf_counter()
        return Update(ours, theirs, difference, stats, {"shade": shaded - start, "vtk": drawn - shaded,
                                                        "difference": done - drawn, "total": done - start}, reshaded)

    def close(self) -> None:
        """Close VTK's windows."""
        for plotter in [self.plotter, *self.plotters]:
            plotter.close()
        self.plotters.clear()


def build_app(viewer: ViewerModel, *, name: str = "shadekit-view"):
    """The trame server of ``viewer`` (not started): the pictures, the controls, the interactive view.

    Parameters
    ----------
    viewer : ViewerModel
    name : str, keyword-only
        trame's server name (one server per name and process).

    Returns
    -------
    trame_server.Server
        Start it with ``server.start(port=..., host=...)`` (see :func:`serve`).
    """
    from trame.app import get_server
    from trame.ui.vuetify3 import SinglePageWithDrawerLayout
    from trame.widgets import html
    from trame.widgets import vtk as vtk_widgets
    from trame.widgets import vuetify3 as v3

    server = get_server(name, client_type="vue3")
    state, ctrl = server.state, server.controller
    defaults = ViewerState()
    width, height = viewer.base.size
    state.update({"model": defaults.model, "models": list(viewer_models()), "light_azimuth": defaults.azimuth,
                  "light_elevation": defaults.elevation, "ka": defaults.ka, "kd": defaults.kd, "ks": defaults.ks,
                  "shininess": defaults.shininess, "kt": defaults.kt, "shadekit_image": "", "vtk_image": "",
                  "difference_image": "", "numbers": "", "timing": "", "updates": 0})

    # The interactive view: the same mesh in VTK's renderer, drawn through the course's shaders.
    interactive = scene_plotter(viewer.base)  # the scene's camera, no VTK lights (the shaders hold them)
    course_actors = []
    for surface in viewer.base.surfaces:
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(course_mesh(surface, "phong"))
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        interactive.renderer.AddActor(actor)
        course_actors.append(actor)
    interactive.renderer.ResetCameraClippingRange()
    interactor = vtk.vtkRenderWindowInteractor()
    interactor.SetRenderWindow(interactive.render_window)
    interactor.GetInteractorStyle().SetCurrentStyleToTrackballCamera()
    shaded_models = [None] * len(course_actors)

    def current() -> ViewerState:
        return ViewerState(model=state.model, azimuth=float(state.light_azimuth),
                           elevation=float(state.light_elevation), ka=float(state.ka), kd=float(state.kd),
                           ks=float(state.ks), shininess=float(state.shininess), kt=min(float(state.kt), 0.99))

    @state.change("model", "light_azimuth", "light_elevation", "ka", "kd", "ks", "shininess", "kt")
    def refresh(**_):
        chosen = current()
        result = viewer.update(chosen)
        state.shadekit_image = png_data_url(result.shadekit)
        state.vtk_image = png_data_url(result.vtk)
        state.difference_image = png_data_url(result.difference)
        stats = result.stats
        state.numbers = (f"interior pixels {stats['pixels']:,}: max {stats['max']} grey levels, mean {stats['mean']}, "
                         f"within 1 level {100 * stats['within_1']:.2f} %")
        route = "re-shaded existing fragments" if result.reshaded else "full render (transparent)"
        state.timing = (f"shadekit {1e3 * result.seconds['shade']:.1f} ms ({route}), VTK "
                        f"{1e3 * result.seconds['vtk']:.1f} ms, difference {1e3 * result.seconds['difference']:.1f} ms")
        scene = viewer.scene(chosen)
        if any(surface.material.transparent for surface in scene.surfaces):
            interactive.enable_depth_peeling(4, 0.0)
        for index, (actor, course_model) in enumerate(zip(course_actors, viewer.surface_models(chosen, scene))):
            if shaded_models[index] != course_model:  # flat draws an exploded mesh
                actor.GetMapper().SetInputData(course_mesh(scene.surfaces[index], course_model))
                shaded_models[index] = course_model
            course_shading(actor, scene, course_model, surface=index, renderer=interactive.renderer)
        ctrl.view_update()
        state.updates += 1

    def drag(x, y, buttons, shown_width, shown_height):
        """A drag on shadekit's picture puts the light where the pointer is (a hemisphere over the picture)."""
        if not buttons or not shown_width or not shown_height:
            return
        u = min(max(float(x) / float(shown_width), 0.0), 1.0) - 0.5
        v = 0.5 - min(max(float(y) / float(shown_height), 0.0), 1.0)
        state.light_azimuth = round(170.0 * u, 1)
        state.light_elevation = round(170.0 * v, 1)

    ctrl.drag_light = drag
    ctrl.refresh = refresh  # one whole update of the page (benchmarks/bench_viewer.py times it)

    def slider(label, key, low, high, step):
        v3.VSlider(label=label, v_model=(key,), min=low, max=high, step=step, thumb_label=True, hide_details=True,
                   density="compact", classes="my-1", id=f"control-{key}")

    picture = f"width: {width}px; height: {height}px; image-rendering: pixelated;"
    with SinglePageWithDrawerLayout(server) as layout:
        layout.title.set_text("shadekit view: VTK's shading beside shadekit's")
        with layout.drawer:
            with v3.VContainer():
                v3.VSelect(label="model", v_model=("model",), items=("models",), density="compact", id="control-model")
                html.Div("light", classes="text-subtitle-2 mt-2", id="light-label")
                slider("light azimuth (deg)", "light_azimuth", -180, 180, 1)
                slider("light elevation (deg)", "light_elevation", -89, 89, 1)
                html.Div("or drag on shadekit's picture", classes="text-caption mb-2")
                slider("ka", "ka", 0, 1, 0.01)
                slider("kd", "kd", 0, 1, 0.01)
                slider("ks", "ks", 0, 1, 0.01)
                slider("n", "shininess", 0, 200, 1)
                slider("kt", "kt", 0, 0.9, 0.01)
        with layout.content:
            with v3.VContainer(fluid=True):
                with html.Div(style="display: flex; flex-wrap: wrap; gap: 12px;"):
                    with html.Div():
                        html.Div("VTK built-in ({{ model }})", classes="text-subtitle-1")
                        html.Img(src=("vtk_image",), style=picture, id="vtk-picture", alt="VTK built-in shading")
                    with html.Div():
                        html.Div("shadekit ({{ model }})", classes="text-subtitle-1")
                        html.Img(src=("shadekit_image",), style=picture + " cursor: crosshair;", id="shadekit-picture",
                                 alt="shadekit shading", draggable="false", dragstart="$event.preventDefault()",
                                 mousedown=(ctrl.drag_light, "[$event.offsetX, $event.offsetY, 1, "
                                                             "$event.target.clientWidth, $event.target.clientHeight]"),
                                 mousemove=(ctrl.drag_light, "[$event.offsetX, $event.offsetY, $event.buttons, "
                                                             "$event.target.clientWidth, $event.target.clientHeight]"))
                    with html.Div():
                        html.Div("VTK - shadekit", classes="text-subtitle-1")
                        html.Img(src=("difference_image",), style=picture, id="difference-picture",
                                 alt="difference map")
                        html.Div(f"red: VTK brighter, blue: darker; full colour at {DIFFERENCE_SCALE:g} levels",
                                 classes="text-caption", style=f"max-width: {width}px")
                html.Div("{{ numbers }}", id="numbers", classes="mt-2")
                html.Div("{{ timing }}", id="timing", classes="text-caption")
                html.Div("The course's model inside VTK's renderer (shader replacements): turn it with the mouse",
                         classes="text-subtitle-1 mt-3")
                with html.Div(style=f"width: {width}px; height: {height}px;", id="course-view"):
                    view = vtk_widgets.VtkRemoteView(interactive.render_window, interactive_ratio=1)
                    ctrl.view_update = view.update
    refresh()
    viewer.plotters.append(interactive)  # closed with the viewer
    return server


def serve(mesh: pv.DataSet | None = None, *, port: int = 8080, host: str = "127.0.0.1",
          size: tuple[int, int] = (400, 300)) -> None:
    """Build the viewer of ``mesh`` and serve it until Ctrl-C.

    Parameters
    ----------
    mesh : pyvista.DataSet or None
        None: the built-in scene.
    port : int, keyword-only
        TCP port (0: a free one, printed on start).
    host : str, keyword-only
        Interface to bind; loopback unless told otherwise.
    size : (W, H), keyword-only
        Size of each picture.

    Returns
    -------
    None
    """
    if not isinstance(port, int) or isinstance(port, bool) or not 0 <= port <= 65535:
        raise ValueError(f"port must be an integer in [0, 65535], got {port!r}")
    if not isinstance(host, str) or not host:
        raise ValueError(f"host must be a non-empty string, got {host!r}")
    viewer = ViewerModel(mesh, size=size)
    server = build_app(viewer)
    try:
        server.start(port=port, host=host, open_browser=False, show_connection_info=True)
    finally:
        viewer.close()
