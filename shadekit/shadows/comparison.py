"""Shadows three ways on one scene: the course's shadow volumes, exact ray casting, VTK's shadow maps.

:func:`compare_shadows` draws the same scene

- ``"zpass"``: shadekit's shadow volumes, counted by z-pass (with the number of
  volumes containing the eye as the initial count) on the rasterizer's visible points
  (:func:`shadekit.pipeline.render`, world positions from its barycentrics);
- ``"raycast"``: the ground truth, fully ray-traced: visible points by camera rays
  (:func:`~shadekit.shadows.masks.visible_surface`), one shadow ray per pixel and light
  (:func:`~shadekit.shadows.masks.pixel_shadows` with ``method="raycast"``);
- ``"vtk"``: VTK's ``enable_shadows()`` (:mod:`shadekit.shadows.vtk_shadows`: exponential
  shadow maps; a point light becomes a spot light), its shadowed pixels read from its
  pictures.

shadekit's two pictures are shaded the course's way, from the per-fragment Phong terms
of ``render(scene, "phong")``: ``ambient + sum over lights of where(mask_i, 0, diffuse_i +
specular_i)`` (one shade pass per light on the same fragments when there are several).

Misclassified share: over the pixels covered in all three (rasterizer, camera rays, VTK),
the share where a method's mask differs from the ground truth for some light, counting
only pixels where that light's unshadowed diffuse + specular reaches
:data:`~shadekit.shadows.vtk_shadows.MIN_LIGHT_LEVELS` (elsewhere no mask changes the
picture, and VTK's cannot be read off its picture). For z-pass the share over *all*
covered pixels is given too (``misclassified_covered``): the issue's 99.9 % criterion.

Times: each method's whole picture (``"image"``) and its shadow stage alone
(``"shadows"``: z-pass: building the volumes and counting; ray casting: the BVH, the
camera rays and the shadow rays; VTK: its shadowed render minus the same render
without shadows), the median of ``repeats`` timed runs after one untimed first run,
which compiles or loads numba's kernels and warms VTK's OpenGL context.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np
import pyvista as pv

from shadekit.scene import Camera, DirectionalLight, PointLight, Scene
from shadekit.raster import rasterize
from shadekit.shading.fragment import fragment_positions, shade_fragments
from shadekit.shadows.masks import pixel_shadows, visible_surface
from shadekit.shadows.rays import scene_bvh
from shadekit.shadows.scenes import caster_over_plane
from shadekit.shadows.vtk_shadows import VTKShadows, vtk_shadow_render, vtk_shadows
from shadekit.vtkref import VTKFidelityWarning, to_display_uint8

__all__ = ["ShadowComparison", "compare_shadows", "shadow_scenes", "shadow_table", "format_table",
           "METHOD_LABELS"]

#: What to see in the scenes that need a word (the figure writes it on the ground truth).
SCENE_NOTES = {
    "viewer in a shadow volume": "The eye is under the sphere (lit from straight\nabove), inside its shadow "
                                 "volume: z-pass\nstarts at {count}. The sphere is above the view.\nDark: the floor "
                                 "in its shadow; grey: lit floor",
    "light in the view": "The point light (yellow ring) is inside the view:\nno VTK spot cone below 90 degrees holds "
                         "the scene",
    "grazing light": "Light 3 degrees above the floor: long shadows,\nthe hardest case for a shadow map",
    "caster touching": "The sphere touches the floor:\nits shadow starts at the contact point",
    "coplanar faces, two lights": "The cube's bottom face lies in the floor (coplanar);\ntwo lights, two shadows "
                                  "(labelled)",
}

#: Display names of the three methods.
METHOD_LABELS = {"raycast": "ray cast (ground truth)", "zpass": "shadow volumes (z-pass)",
                 "vtk": "VTK shadow map"}


def _unshadowed(scene: Scene, lights=None) -> Scene:
    """The scene without the shadows option (so the shade pass gives the unshadowed terms), optionally other lights."""
    return Scene(scene.surfaces, scene.lights if lights is None else lights, scene.camera, ambient=scene.ambient,
                 size=scene.size, background=scene.background)


def _light_terms(scene: Scene):
    """The full Phong frame and each light's diffuse + specular, (n_lights, H, W, 3).

    Rasterized once: each light alone is the shade pass on the same fragments (the
    comparison scenes are opaque, so no compositing pass runs).
    """
    unshadowed = _unshadowed(scene)
    fragments = rasterize(unshadowed)
    frame = shade_fragments(unshadowed, fragments, "phong")
    if len(scene.lights) == 1:
        return frame, (frame.diffuse + frame.specular)[None]
    per_light = []
    for light in scene.lights:
        alone = shade_fragments(_unshadowed(scene, [light]), fragments, "phong")
        per_light.append(alone.diffuse + alone.specular)
    return frame, np.stack(per_light)


def _compose(frame, per_light, mask) -> np.ndarray:
    """``ambient + sum_i where(mask_i, 0, diffuse_i + specular_i)`` as uint8, background where uncovered."""
    rgb = frame.ambient + np.where(mask[..., None], 0.0, per_light).sum(axis=0)
    rgb[~frame.coverage] = frame.rgb[~frame.coverage]
    return to_display_uint8(rgb)


def _zpass_image(scene: Scene):
    start = time.perf_counter()
    frame, per_light = _light_terms(scene)
    positions = fragment_positions(scene, frame.fragments)
    shadows = pixel_shadows(_unshadowed(scene), np.nan_to_num(positions), frame.coverage, method="zpass")
    image = _compose(frame, per_light, shadows.mask)
    return {"image": image, "mask": shadows.mask, "coverage": frame.coverage, "frame": frame,
            "per_light": per_light, "viewer_count": shadows.viewer_count,
            "seconds": {"shadows": shadows.seconds["total"], "image": time.perf_counter() - start}}


def _raycast_image(scene: Scene):
    start = time.perf_counter()
    plain = _unshadowed(scene)
    bvh = scene_bvh(plain)
    seen = visible_surface(plain, bvh=bvh)
    shadows = pixel_shadows(plain, seen.positions, seen.coverage, method="raycast", bvh=bvh)
    shadow_seconds = time.perf_counter() - start
    frame, per_light = _light_terms(scene)
    image = _compose(frame, per_light, shadows.mask)
    return {"image": image, "mask": shadows.mask, "coverage": seen.coverage,
            "seconds": {"shadows": shadow_seconds, "image": time.perf_counter() - start}}


def _vtk_times(scene: Scene) -> dict:
    start = time.perf_counter()
    vtk_shadow_render(scene)
    shadowed = time.perf_counter() - start
    start = time.perf_counter()
    vtk_shadow_render(scene, shadows=False)
    plain = time.perf_counter() - start
    return {"shadows": shadowed - plain, "image": shadowed}


def _median_seconds(runs: list[dict]) -> dict:
    return {key: float(np.median([run[key] for run in runs])) for key in runs[0]}


@dataclass(eq=False)
class ShadowComparison:
    """Shadow volumes, ray-cast ground truth and VTK's shadow maps on one scene.

    Images are (H, W, ...), row 0 at the top.

    Attributes
    ----------
    scene : Scene
    name : str
    images : dict of str to (H, W, 3) uint8
        ``"raycast"``, ``"zpass"``, ``"vtk"`` (each method's shadowed picture) and
        ``"unshadowed"`` (shadekit's Phong without shadows).
    masks : dict of str to (n_lights, H, W) bool
        Each method's shadowed pixels, per light.
    coverage : (H, W) bool
        Covered in all three (where the shares are counted).
    decidable : (n_lights, H, W) bool
        Where a light's unshadowed diffuse + specular reaches ``MIN_LIGHT_LEVELS``
        (VTK's unshadowed picture) and the pixel is covered.
    misclassified : dict of str to float
        Per method: share of covered pixels misclassified for some light, counting
        decidable pixels only (0 for ``"raycast"``, the reference).
    misclassified_covered : dict of str to float or None
        The same over every covered pixel (not defined for VTK: None).
    seconds : dict of str to dict
        Per method ``{"shadows": s, "image": s}``, medians of ``repeats`` runs after an
        untimed first run (see the module docstring).
    repeats : int
    vtk : VTKShadows
    viewer_count : (n_lights,) int64
        Volumes containing the eye (z-pass's initial count).
    notes : list of str
        VTK's fidelity warnings (collected here rather than raised) and anything else to know.
    """

    scene: Scene
    name: str
    images: dict
    masks: dict
    coverage: np.ndarray
    decidable: np.ndarray
    misclassified: dict
    misclassified_covered: dict
    seconds: dict
    repeats: int
    vtk: VTKShadows
    viewer_count: np.ndarray
    notes: list = field(default_factory=list)

    @property
    def shadowed_share(self) -> float:
        """Share of covered pixels the ground truth shadows from at least one light."""
        return float((self.masks["raycast"].any(axis=0) & self.coverage).sum() / max(self.coverage.sum(), 1))

    def error_image(self, method: str) -> np.ndarray:
        """(H, W, 3) uint8 map of ``method``'s mask against the ground truth (counted pixels).

        Parameters
        ----------
        method : str
            One of the compared methods (a key of ``masks``).

        Returns
        -------
        numpy.ndarray of uint8, shape (H, W, 3)
            Red: shadowed but lit in truth (false shadow); blue: lit but shadowed in truth
            (missed shadow, a leak); dark grey: rightly shadowed; light grey: rightly lit;
            olive: no light to shadow (not decidable for any light); black: not covered.
        """
        if method not in self.masks:
            raise ValueError(f"method must be one of {sorted(self.masks)}, got {method!r}")
        truth, mask = self.masks["raycast"], self.masks[method]
        counted = self.decidable & self.coverage[None]
        false_shadow = (mask & ~truth & counted).any(axis=0)
        missed = (~mask & truth & counted).any(axis=0)
        out = np.zeros(self.coverage.shape + (3,), np.uint8)
        out[self.coverage] = (170, 170, 170)
        out[self.coverage & (truth & counted).any(axis=0)] = (70, 70, 80)
        out[self.coverage & ~counted.any(axis=0)] = (95, 90, 40)
        out[missed] = (40, 140, 255)
        out[false_shadow] = (235, 40, 40)
        return out

    def _crop(self) -> tuple[int, int, int, int]:
        """The picture's region worth looking at: the caster and its true shadow, padded, at the frame's aspect.

        (x0, y0, x1, y1) pixels, the whole frame when that region fills most of it or the
        caster is behind the eye.
        """
        from shadekit.geometry.camera import world_to_screen  # noqa: PLC0415

        width, height = self.scene.size
        whole = (0, 0, width, height)
        corners = np.array(np.meshgrid(*np.reshape(self.scene.surfaces[0].mesh.bounds, (3, 2)))).reshape(3, -1).T
        screen = world_to_screen(corners, self.scene.camera.view_matrix(),
                                 self.scene.camera.projection_matrix(width / height, self.scene.clipping_range()),
                                 (width, height))
        if np.any(screen[:, 3] <= 0):
            return whole
        xs, ys = list(screen[:, 0]), list(screen[:, 1])
        rows, columns = np.nonzero(self.masks["raycast"].any(axis=0) & self.coverage)
        if len(rows):
            xs += [columns.min(), columns.max() + 1]
            ys += [rows.min(), rows.max() + 1]
        x0, x1 = max(min(xs), 0), min(max(xs), width)
        y0, y1 = max(min(ys), 0), min(max(ys), height)
        w, h = 1.3 * (x1 - x0), 1.3 * (y1 - y0)
        w, h = max(w, h * width / height), max(h, w * height / width)  # the frame's aspect
        if w >= 0.7 * width or h >= 0.7 * height:
            return whole
        cx = float(np.clip((x0 + x1) / 2, w / 2, width - w / 2))
        cy = float(np.clip((y0 + y1) / 2, h / 2, height - h / 2))
        return cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2

    def figure(self, *, scale: int = 2, off_screen: bool = True) -> pv.Plotter:
        """A 3 x 2 panel plotter: the three pictures, then the unshadowed one and each method's errors.

        When the caster and its shadow fill a small part of the frame (the bunny), every
        panel shows the same crop around them, enlarged. A point light inside the view
        is marked (yellow ring) on every panel; with several lights, each light's own
        shadow is labelled on the ground truth; scenes that need one get a line saying
        what is seen (:data:`SCENE_NOTES`).

        Parameters
        ----------
        scale : int, keyword-only
            Each image pixel drawn as ``scale x scale`` screen pixels (so the titles fit).
        off_screen : bool, keyword-only

        Returns
        -------
        pyvista.Plotter
            Not shown; ``screenshot`` it.
        """
        from shadekit.geometry.camera import world_to_screen  # noqa: PLC0415
        from shadekit.plots.images import image_panels  # noqa: PLC0415
        from shadekit.plots.labels import add_label, fit_font_size  # noqa: PLC0415

        if isinstance(scale, bool) or not isinstance(scale, (int, np.integer)) or scale < 1:
            raise ValueError(f"scale must be an int >= 1, got {scale!r}")
        width, height = self.scene.size
        x0, y0, x1, y1 = self._crop()
        zoom = width * scale / (x1 - x0)
        columns = np.clip((x0 + (np.arange(width * scale) + 0.5) / zoom).astype(int), 0, width - 1)
        rows = np.clip((y0 + (np.arange(height * scale) + 0.5) / zoom).astype(int), 0, height - 1)

        def to_panel(x, y):  # frame pixels -> panel pixels (row 0 at the top)
            return (x - x0) * zoom, (y - y0) * zoom

        lights_in_view = []
        for light in self.scene.lights:
            if isinstance(light, PointLight):
                sx, sy, depth, w = world_to_screen(np.asarray(light.position, float), self.scene.camera.view_matrix(),
                                                   self.scene.camera.projection_matrix(width / height,
                                                                                       self.scene.clipping_range()),
                                                   (width, height))
                px, py = to_panel(sx, sy)
                if w > 0 and 0 <= px < width * scale and 0 <= py < height * scale:
                    lights_in_view.append((px, py))
        yy, xx = np.mgrid[0:height * scale, 0:width * scale]

        def big(image):
            out = image[rows][:, columns].copy()
            for px, py in lights_in_view:  # a yellow ring round the light
                ring = np.abs(np.hypot(xx + 0.5 - px, yy + 0.5 - py) - 3.5 * scale) < 0.75 * scale
                out[ring] = (255, 230, 0)
            return out

        def seconds(method):
            return f"{self.seconds[method]['image']:.3f} s"

        percent = {m: 100 * v for m, v in self.misclassified.items()}
        cropped = (x0, y0, x1, y1) != (0, 0, width, height)
        panels = [
            (f"ray cast (ground truth)\n{100 * self.shadowed_share:.1f} % shadowed, {seconds('raycast')}",
             big(self.images["raycast"])),
            (f"shadow volumes (z-pass)\n{percent['zpass']:.3f} % wrong, {seconds('zpass')}",
             big(self.images["zpass"])),
            (f"VTK shadow map\n{percent['vtk']:.2f} % wrong, {seconds('vtk')}", big(self.images["vtk"])),
            (f"{self.name}\nno shadows" + (f" (zoom x{zoom / scale:.1f})" if cropped else ""),
             big(self.images["unshadowed"])),
            ("z-pass vs ground truth\nred false shadow, blue missed", big(self.error_image("zpass"))),
            ("VTK vs ground truth\nred false shadow, blue missed", big(self.error_image("vtk"))),
        ]
        footer = (f"times: whole picture, median of {self.repeats}\nruns after an untimed first run (numba)\n"
                  "error maps: olive = no light to shadow")
        plotter = image_panels(panels, columns=3, footer=footer, footer_panel=3, off_screen=off_screen,
                               title_size=9 * scale, footer_size=6 * scale)
        panel_w, panel_h = width * scale, height * scale
        text = 6 * scale
        plotter.subplot(0, 0)
        note = SCENE_NOTES.get(self.name)
        if note:
            note = note.format(count=", ".join(str(int(c)) for c in self.viewer_count))
            longest = max(note.split("\n"), key=len)
            add_label(plotter.renderer, note, (4, 4), font_size=fit_font_size(plotter.renderer, longest, text,
                                                                              panel_w - 8),
                      background=(0.0, 0.0, 0.0), background_opacity=0.7)
        for px, py in lights_in_view[:1]:
            for index in range(6):
                plotter.subplot(index // 3, index % 3)
                # Under the ring, and under the panel's title when the light is up there.
                title = [0.0] * 4
                actors = plotter.renderer.GetViewProps()
                for item in range(actors.GetNumberOfItems()):
                    actor = actors.GetItemAsObject(item)
                    if hasattr(actor, "GetInput") and actor.GetInput() == panels[index][0]:
                        actor.GetBoundingBox(plotter.renderer, title)
                top = min(panel_h - py - 5 * scale, panel_h - 2 - (title[3] - title[2]) - 3)
                add_label(plotter.renderer, "point light", (float(np.clip(px, 3 * text, panel_w - 3 * text)), top),
                          font_size=text, color=(0, 0, 0), justify="center", valign="top",
                          background=(1.0, 0.9, 0.0), background_opacity=0.85)
        if len(self.scene.lights) > 1:  # which shadow is whose
            plotter.subplot(0, 0)
            truth = self.masks["raycast"] & self.coverage[None]
            for index, light in enumerate(self.scene.lights):
                own = truth[index] & ~np.delete(truth, index, axis=0).any(axis=0)
                if not own.any():
                    continue
                r, c = np.nonzero(own)
                px, py = to_panel(np.median(c) + 0.5, np.median(r) + 0.5)
                kind = "point" if isinstance(light, PointLight) else "directional"
                add_label(plotter.renderer, f"shadow of light {index + 1} ({kind})",
                          (float(np.clip(px, 0, panel_w)), panel_h - py + (-1) ** index * 3 * text),
                          font_size=text, justify="center", valign="center", color=(1, 1, 1),
                          background=(0.1, 0.1, 0.1), background_opacity=0.75)
        return plotter

    def table_rows(self) -> list[dict]:
        """One JSON-ready row per method: scene, method, misclassified shares (percent), seconds."""
        rows = []
        for method in ("zpass", "raycast", "vtk"):
            covered = self.misclassified_covered[method]
            rows.append({"scene": self.name, "method": METHOD_LABELS[method],
                         "misclassified_percent": round(100 * self.misclassified[method], 4),
                         "misclassified_covered_percent": None if covered is None else round(100 * covered, 4),
                         "image_seconds": round(self.seconds[method]["image"], 4),
                         "shadow_seconds": round(self.seconds[method]["shadows"], 4),
                         "covered_pixels": int(self.coverage.sum()),
                         "shadowed_percent": round(100 * self.shadowed_share, 2)})
        return rows

    def as_dict(self) -> dict:
        """JSON-ready: the rows, the VTK spot cones, the eye's initial counts, the notes."""
        return {"scene": self.name, "size": list(self.scene.size), "rows": self.table_rows(),
                "vtk_cones": [None if c is None else list(c) for c in self.vtk.cones],
                "viewer_count": self.viewer_count.tolist(), "repeats": self.repeats, "notes": list(self.notes)}


def compare_shadows(scene: Scene, *, name: str = "scene", repeats: int = 3) -> ShadowComparison:
    """Shadow volumes (z-pass), ray-cast ground truth and VTK's shadow maps on ``scene``.

    Parameters
    ----------
    scene : Scene
        With at least one light. Its ``shadows`` option is ignored: each method is run
        explicitly.
    name : str, keyword-only
        Shown in the figure and the table.
    repeats : int, keyword-only
        Timed runs per method after the untimed first one (>= 1); the times are their medians.

    Returns
    -------
    ShadowComparison
        ``.images``, ``.masks``, ``.misclassified``, ``.seconds``, ``.figure()``,
        ``.table_rows()``, ``.as_dict()``.

    Examples
    --------
    >>> from shadekit.shadows.scenes import caster_over_plane
    >>> result = compare_shadows(caster_over_plane(size=(64, 48)), repeats=1)
    >>> sorted(result.images), result.misclassified["raycast"]
    (['raycast', 'unshadowed', 'vtk', 'zpass'], 0.0)
    >>> result.misclassified["zpass"] < result.misclassified["vtk"]
    True
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not scene.lights:
        raise ValueError("scene must have at least one light to compare shadows, got none")
    if not isinstance(name, str):
        raise TypeError(f"name must be a str, got {type(name).__name__}")
    if isinstance(repeats, bool) or not isinstance(repeats, (int, np.integer)) or repeats < 1:
        raise ValueError(f"repeats must be an int >= 1, got {repeats!r}")
    notes: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", VTKFidelityWarning)
        vtk_result = vtk_shadows(scene)
        vtk_runs = [_vtk_times(scene) for _ in range(repeats)]
    for warning in caught:
        if issubclass(warning.category, VTKFidelityWarning):
            if str(warning.message) not in notes:
                notes.append(str(warning.message))
        else:
            warnings.warn_explicit(warning.message, warning.category, warning.filename, warning.lineno)
    zpass = _zpass_image(scene)  # first runs: numba compiles or loads its kernels
    truth = _raycast_image(scene)
    zpass_runs = [_zpass_image(scene)["seconds"] for _ in range(repeats)]
    truth_runs = [_raycast_image(scene)["seconds"] for _ in range(repeats)]
    coverage = zpass["coverage"] & truth["coverage"] & vtk_result.coverage
    decidable = vtk_result.decidable & coverage[None]
    masks = {"raycast": truth["mask"], "zpass": zpass["mask"], "vtk": vtk_result.mask}
    covered = max(int(coverage.sum()), 1)
    misclassified, misclassified_covered = {}, {}
    for method, mask in masks.items():
        wrong = (mask != truth["mask"])
        misclassified[method] = float((wrong & decidable).any(axis=0).sum() / covered)
        misclassified_covered[method] = None if method == "vtk" else float(
            (wrong & coverage[None]).any(axis=0).sum() / covered)
    images = {"raycast": truth["image"], "zpass": zpass["image"], "vtk": vtk_result.image,
              "unshadowed": zpass["frame"].to_uint8()}
    seconds = {"zpass": _median_seconds(zpass_runs), "raycast": _median_seconds(truth_runs),
               "vtk": _median_seconds(vtk_runs)}
    for index, cone in enumerate(vtk_result.cones):
        if cone is not None:
            notes.append(f"VTK light {index}: spot cone of {cone[0]:g} deg half-angle stands in for the point light")
    return ShadowComparison(scene, name, images, masks, coverage, decidable, misclassified, misclassified_covered,
                            seconds, int(repeats), vtk_result, zpass["viewer_count"], notes)


def shadow_scenes(size=(160, 120), *, bunny: pv.DataSet | None = None, hard_cases: bool = True) -> dict:
    """The comparison's scenes: a sphere (and the bunny) over a plane, two lights, and the hard cases.

    Parameters
    ----------
    size : (W, H)
    bunny : pyvista.DataSet, optional, keyword-only
        The Stanford bunny (+y up, as shipped); its scenes are left out without it.
    hard_cases : bool, keyword-only
        Add the viewer inside a shadow volume, a point light inside the view, grazing
        light (3 degrees above the floor), a caster touching its receiver, and a cube
        resting on the floor (its bottom face coplanar with the floor) under two lights.

    Returns
    -------
    dict of str to Scene
        Insertion-ordered: ``"sphere, directional"``, ``"sphere, point"``, the bunny's
        two, then the hard cases.

    Examples
    --------
    >>> list(shadow_scenes((32, 24), hard_cases=False))
    ['sphere, directional', 'sphere, point']
    """
    if not isinstance(hard_cases, bool):
        raise TypeError(f"hard_cases must be a bool, got {hard_cases!r}")
    scenes = {f"sphere, {light}": caster_over_plane(light=light, size=size) for light in ("directional", "point")}
    if bunny is not None:
        for light in ("directional", "point"):
            scenes[f"bunny, {light}"] = caster_over_plane(bunny, light=light, y_up=True, gap=0.0, size=size,
                                                          name="bunny")
    if not hard_cases:
        return scenes
    base = caster_over_plane(size=size)
    # Under the sphere, lit from straight above: the eye is inside the sphere's volume (count 2).
    scenes["viewer in a shadow volume"] = Scene(
        base.surfaces, [DirectionalLight((0.0, 0.0, 1.0))],
        Camera(position=(0.0, 0.0, 0.25), focal_point=(4.0, 0.5, 0.0), view_up=(0, 0, 1), view_angle=70), size=size)
    scenes["light in the view"] = Scene(
        base.surfaces, [PointLight((1.6, 0.6, 1.2), clamp=False)],
        Camera(position=(3.5, -5.0, 3.0), focal_point=(0.5, 0.0, 0.8), view_up=(0, 0, 1), view_angle=45), size=size)
    scenes["grazing light"] = caster_over_plane(light="directional", to_light=(1.0, 0.2, 0.055), gap=0.0, size=size)
    scenes["caster touching"] = caster_over_plane(light="point", gap=0.0, size=size)
    cube = caster_over_plane(pv.Cube().triangulate(), light="point", gap=0.0, size=size, name="cube")
    scenes["coplanar faces, two lights"] = Scene(cube.surfaces, [cube.lights[0], DirectionalLight((-0.5, 0.2, 1.0))],
                                                 cube.camera, size=size)
    return scenes


def shadow_table(comparisons) -> list[dict]:
    """The rows of every comparison (scene x method), for JSON.

    Parameters
    ----------
    comparisons : iterable of ShadowComparison

    Returns
    -------
    list of dict
        See :meth:`ShadowComparison.table_rows`.
    """
    rows = []
    for comparison in comparisons:
        if not isinstance(comparison, ShadowComparison):
            raise TypeError(f"comparisons must hold ShadowComparison records, got {type(comparison).__name__}")
        rows += comparison.table_rows()
    return rows


def format_table(rows: list[dict]) -> str:
    """The rows as a fixed-width text table (Markdown-compatible).

    Examples
    --------
    >>> print(format_table([{"scene": "s", "method": "m", "misclassified_percent": 0.5,
    ...                      "misclassified_covered_percent": None, "image_seconds": 0.01,
    ...                      "shadow_seconds": 0.002}]))
    | scene | method | misclassified % (lit pixels) | misclassified % (all covered) | image s | shadows s |
    |---|---|---:|---:|---:|---:|
    | s | m | 0.500 | - | 0.010 | 0.002 |
    """
    lines = ["| scene | method | misclassified % (lit pixels) | misclassified % (all covered) | image s | shadows s |",
             "|---|---|---:|---:|---:|---:|"]
    for row in rows:
        covered = row["misclassified_covered_percent"]
        lines.append(f"| {row['scene']} | {row['method']} | {row['misclassified_percent']:.3f} | "
                     f"{'-' if covered is None else f'{covered:.3f}'} | {row['image_seconds']:.3f} | "
                     f"{row['shadow_seconds']:.3f} |")
    return "\n".join(lines)
