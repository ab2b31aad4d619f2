"""Side by side: VTK's flat / "Gouraud" / Phong beside shadekit's own shading.

shadekit's flat and Gouraud panels are its per-face and per-vertex fields drawn with
VTK's lighting off: flat cell colours as they are, Gouraud vertex colours
interpolated by the rasteriser (true Gouraud, which VTK's "Gouraud" setting is not:
it lights per fragment). shadekit's Phong panel is its own rasterizer and
per-fragment lighting (:func:`shadekit.pipeline.render`). Under each pair,
the signed difference shadekit minus VTK.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shadekit import fields
from shadekit.limits import BYTES_PER_PIXEL, COMPARE_BYTES_PER_PIXEL, check_scene
from shadekit.plan import plan as make_plan
from shadekit.plots.images import add_signed_colorbar, image_panels, signed_difference
from shadekit.scene import DirectionalLight, Material, PointLight, Scene, Surface
from shadekit.shading import shade
from shadekit.pipeline import render
from shadekit.vtkref import render_fields, vtk_coverage, vtk_render

__all__ = ["Comparison", "compare", "coincident_flat_scene", "difference_stats", "flat_agreement", "interior_mask",
           "scene_description"]

VTK_GOURAUD_NOTE = ("VTK's 'Gouraud' lights each fragment (= its Phong).\n"
                    "True Gouraud interpolates vertex colours:\n"
                    "highlights inside a facet are lost (blue).")
#: Grey levels of full colour in the difference maps (and the ends of their colour bar).
DIFFERENCE_SCALE = 16


def interior_mask(coverage: np.ndarray) -> np.ndarray:
    """Covered pixels whose 4 neighbours are covered too (silhouette pixels removed).

    Parameters
    ----------
    coverage : array_like of bool, shape (H, W)

    Returns
    -------
    numpy.ndarray of bool, shape (H, W)
        False on the image border.

    Examples
    --------
    >>> c = np.zeros((5, 5), bool); c[1:4, 1:4] = True
    >>> int(interior_mask(c).sum())
    1
    """
    c = np.asarray(coverage, bool)
    inner = c.copy()
    inner[1:, :] &= c[:-1, :]
    inner[:-1, :] &= c[1:, :]
    inner[:, 1:] &= c[:, :-1]
    inner[:, :-1] &= c[:, 1:]
    inner[0, :] = inner[-1, :] = False
    inner[:, 0] = inner[:, -1] = False
    return inner


def difference_stats(ours: np.ndarray, reference: np.ndarray, mask: np.ndarray) -> dict:
    """Grey-level differences (max over channels) over ``mask``.

    Parameters
    ----------
    ours, reference : numpy.ndarray of uint8, shape (H, W, 3)
    mask : numpy.ndarray of bool, shape (H, W)
        The pixels that count (usually :func:`interior_mask` of the coverage).

    Returns
    -------
    dict
        ``pixels`` (how many counted), ``max`` and ``mean`` (grey levels of 255),
        ``within_1`` (share of pixels at most one level apart); ``None`` when no pixel counts.

    Examples
    --------
    >>> a = np.zeros((2, 2, 3), np.uint8); b = a.copy(); b[0, 0] = 3
    >>> difference_stats(a, b, np.ones((2, 2), bool))
    {'pixels': 4, 'max': 3, 'mean': 0.75, 'within_1': 0.75}
    """
    difference = np.abs(ours.astype(int) - reference.astype(int)).max(axis=-1)[mask]
    if difference.size == 0:
        return {"pixels": 0, "max": None, "mean": None, "within_1": None}
    return {"pixels": int(difference.size), "max": int(difference.max()), "mean": round(float(difference.mean()), 4),
            "within_1": round(float(np.mean(difference <= 1)), 6)}


def scene_description(scene: Scene) -> dict:
    """A JSON-ready description of the scene.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    dict
        Size, ambient, background, camera (with the clipping range used), lights,
        and per surface its material, triangle count and preparation report.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> scene_description(default_scene((40, 30)))["lights"][0]["type"]
    'point'
    """
    def light(l):
        if isinstance(l, DirectionalLight):
            return {"type": "directional", "to_light": l.to_light, "color": l.color, "intensity": l.intensity}
        return {"type": "point", "position": l.position, "color": l.color, "intensity": l.intensity,
                "attenuation": l.attenuation, "clamp": l.clamp}
    return {
        "size": scene.size, "ambient": scene.ambient, "background": scene.background,
        "camera": {"position": scene.camera.position, "focal_point": scene.camera.focal_point,
                   "view_up": scene.camera.view_up, "view_angle": scene.camera.view_angle,
                   "parallel_scale": scene.camera.parallel_scale, "clipping_range": scene.clipping_range()},
        "lights": [light(l) for l in scene.lights],
        "surfaces": [{"name": s.name, "triangles": int(len(s.prepared.triangles)),
                      "material": {k: getattr(s.material, k) for k in
                                   ("color", "ka", "kd", "ks", "shininess", "specular_color", "specular")},
                      "preparation": s.prepared.report.as_dict()} for s in scene.surfaces],
    }


def coincident_flat_scene(scene: Scene) -> Scene:
    """The same geometry and camera with one directional light and no highlight.

    There the course's flat model (L and V at the centroid) and VTK's flat (L and V
    per fragment, face normal) compute the same colour, so they must agree.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    Scene
        Same surfaces (materials with ks = 0), camera and size; one directional light.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> coincident_flat_scene(default_scene((40, 30))).lights[0].to_light[2] > 0
    True
    """
    surfaces = [Surface(s.mesh, Material(color=s.material.color, ka=s.material.ka, kd=s.material.kd, ks=0),
                        normals=s.normals, weld=s.weld, feature_angle=s.feature_angle, name=s.name)
                for s in scene.surfaces]
    return Scene(surfaces, [DirectionalLight((0.4, -0.6, 1.0), color=(1.0, 0.9, 0.8))], scene.camera,
                 ambient=(0.9, 1.0, 1.0), size=scene.size, background=scene.background)


def flat_agreement(scene: Scene) -> dict:
    """How shadekit's flat colours (drawn unlit) differ from VTK's flat render.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    dict
        :func:`difference_stats` over VTK's interior pixels.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> flat_agreement(coincident_flat_scene(default_scene((80, 60))))["max"]
    0
    """
    ours = render_fields(scene, shade(scene, "flat"), fields.FLAT_RGB)
    return difference_stats(ours, vtk_render(scene, "flat"), interior_mask(vtk_coverage(scene)))


#: The difference record behind each shadekit panel.
PAIRS = {"flat": "shadekit flat vs VTK flat", "gouraud": "shadekit Gouraud vs VTK Gouraud",
         "phong": "shadekit Phong vs VTK Phong"}


@dataclass
class Comparison:
    """Panel images (H, W, 3) uint8, their differences, and the plan."""

    scene: Scene
    images: dict[str, np.ndarray]
    coverage: np.ndarray
    differences: dict[str, dict]
    plan: dict
    notes: list[str] = field(default_factory=list)

    def figure(self, *, off_screen: bool = True):
        """A pyvista plotter, 3 x 3 panels: VTK's row, shadekit's row, their signed differences.

        Under the panels, a strip with the difference maps' colour bar, in signed grey
        levels (red: shadekit brighter, blue: darker, full colour at +-16 levels and
        beyond), and the note on VTK's "Gouraud".

        Parameters
        ----------
        off_screen : bool, keyword-only
            Render off-screen (for ``screenshot``).

        Returns
        -------
        pyvista.Plotter
            Not shown yet.
        """
        from shadekit.plots.labels import add_label, fit_font_size  # noqa: PLC0415

        interior = interior_mask(self.coverage)
        panels = [("VTK flat", self.images["vtk_flat"]), ("VTK 'Gouraud' (per fragment!)", self.images["vtk_gouraud"]),
                  ("VTK Phong", self.images["vtk_phong"])]
        rows, blank = [], []
        for model, label in (("flat", "flat"), ("gouraud", "Gouraud (true)"), ("phong", "Phong")):
            stats = self.differences[PAIRS[model]]
            panels.append((f"shadekit {label}", self.images[f"shadekit_{model}"]))
            rows.append((f"shadekit {label} minus VTK\nmax {stats['max']}, mean {stats['mean']:.2f} levels",
                         signed_difference(self.images[f"shadekit_{model}"], self.images[f"vtk_{model}"],
                                           mask=interior, scale=DIFFERENCE_SCALE)))
            blank.append(stats["max"] is not None and stats["max"] <= 1)
        height, width = self.images["vtk_flat"].shape[:2]
        # Text sizes in pixels, in proportion to the panels (18 px titles on 400 x 300 panels).
        text = max(8, round(18 * min(width / 400, height / 300)))
        strip = max(3 * text + 18, round(0.22 * height))
        plotter = image_panels(panels + rows, columns=3, footer=VTK_GOURAUD_NOTE, strip=strip, off_screen=off_screen,
                               title_size=text, footer_size=max(8, round(0.8 * text)))
        for column, empty in enumerate(blank):
            if empty:  # an all-black map reads as "nothing drawn": say what black means
                plotter.subplot(2, column)
                note = "no visible difference:\nevery interior pixel\nwithin 1 grey level (black = 0)"
                add_label(plotter.renderer, note, (width / 2, 0.42 * height), justify="center", valign="center",
                          font_size=fit_font_size(plotter.renderer, "every interior pixel within 1 gre", text,
                                                  width - 8),
                          color=(1.0, 1.0, 1.0), background=(0.15, 0.15, 0.15), background_opacity=0.8)
        plotter.subplot(3, 0)
        add_signed_colorbar(plotter, scale=DIFFERENCE_SCALE, position=(0.02, 0.06), size=(0.5, 0.9),
                            title="shadekit minus VTK, signed grey levels of 255 (red brighter, blue darker)",
                            font_size=max(8, round(0.8 * text)))
        return plotter

    def as_dict(self) -> dict:
        """JSON-ready form: the scene, the plan, the differences and the notes.

        Returns
        -------
        dict
        """
        return {"scene": scene_description(self.scene), "plan": self.plan, "differences": self.differences,
                "notes": self.notes}


def compare(scene: Scene) -> Comparison:
    """Render every panel of the comparison and measure each shadekit panel against VTK.

    Differences are over interior pixels (covered, not on a silhouette), in grey
    levels of 255, the maximum over the three channels.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    Comparison
        ``.images``, ``.differences``, ``.figure()``, ``.as_dict()`` for JSON.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> result = compare(default_scene((120, 90)))
    >>> sorted(result.images)[:2]
    ['shadekit_flat', 'shadekit_gouraud']
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    # The memory budget, before any window or buffer: the largest stage (shadekit's frame, or the
    # 3 x 3 figure's window) while the panels are held.
    check_scene(scene, bytes_per_pixel=max(BYTES_PER_PIXEL, COMPARE_BYTES_PER_PIXEL), what="comparison")
    images = {f"vtk_{m}": vtk_render(scene, m) for m in ("flat", "gouraud", "phong")}
    current_plan = make_plan(scene)
    images["shadekit_flat"] = render_fields(scene, shade(scene, "flat", plan=current_plan), fields.FLAT_RGB)
    images["shadekit_gouraud"] = render_fields(scene, shade(scene, "gouraud", plan=current_plan), fields.GOURAUD_RGB)
    images["shadekit_phong"] = render(scene, "phong").to_uint8()
    own_gouraud = render(scene, "gouraud").to_uint8()
    coverage = vtk_coverage(scene)
    interior = interior_mask(coverage)
    differences = {
        PAIRS["flat"]: difference_stats(images["shadekit_flat"], images["vtk_flat"], interior),
        PAIRS["gouraud"]: difference_stats(images["shadekit_gouraud"], images["vtk_gouraud"], interior),
        PAIRS["phong"]: difference_stats(images["shadekit_phong"], images["vtk_phong"], interior),
        "shadekit's rasterizer Gouraud vs shadekit Gouraud fields drawn by VTK":
            difference_stats(own_gouraud, images["shadekit_gouraud"], interior),
        "VTK Gouraud vs VTK Phong": difference_stats(images["vtk_gouraud"], images["vtk_phong"], interior),
        "shadekit flat vs VTK flat, directional light and ks = 0 (the models coincide)":
            flat_agreement(coincident_flat_scene(scene)),
    }
    notes = [VTK_GOURAUD_NOTE.replace("\n", " ")]
    if any(isinstance(l, PointLight) for l in scene.lights) or any(any(s.material.ks) for s in scene.surfaces):
        notes.append("flat differs from VTK's flat here by design: shadekit takes L and V at the face centroid "
                     "(the course's rule), VTK per fragment")
    return Comparison(scene, images, coverage, differences, current_plan.as_dict(), notes)
