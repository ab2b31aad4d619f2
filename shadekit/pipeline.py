"""render(): the one room above the passes. It decides nothing itself: :func:`shadekit.plan`
lists the passes (rasterize or rasterize every layer, visibility, shade, composite,
refraction) and each surface's model, and render runs exactly those, in that order.
Each pass is a function from arrays to arrays in a lower module that never calls back
up here (no import cycle).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shadekit._validate import as_choice
from shadekit.plan import MODELS as PLAN_MODELS
from shadekit.plan import plan as make_plan
from shadekit.raster.rasterize import list_barycentric, rasterize_layers, rasterize_with_weights
from shadekit.scene import Scene
from shadekit.shading.fragment import Frame, fragment_positions, list_positions, scanline_gouraud, shade_fragments
from shadekit.shadows.visibility import analytic_method
from shadekit.transparency.composite import ORDERS, composite_frame
from shadekit.transparency.refraction import refraction_pass
from shadekit.transparency.transmission import light_visibility

__all__ = ["render", "light_visibility"]  # light_visibility: the visibility pass, re-exported


def render(scene: Scene, model: str = "phong", *, perspective_correct: bool = True, scanline: bool = False,
           tolerance: float | None = None, order: str = "depth") -> Frame:
    """Shade every pixel of ``scene``: the plan's passes, in order.

    Parameters
    ----------
    scene : Scene
    model : {"flat", "gouraud", "phong", "auto"}
        Where the local model is evaluated: per face, per vertex (colours
        interpolated), or per fragment (normals interpolated); ``"auto"``: per surface
        the cheapest of the three that the accuracy budget expects within
        ``tolerance`` of the exact picture (:func:`shadekit.plan`).
    perspective_correct : bool, keyword-only
        Interpolate with OpenGL's perspective-correct barycentrics (default), or
        linearly in screen space as the course's scanline does (Gouraud colours and
        Phong normals; world positions are always perspective-correct).
    scanline : bool, keyword-only
        Gouraud only: interpolate the vertex colours with the course's incremental
        scanline (:mod:`shadekit.raster.scanline`, screen-linear, ``I' = I + C``)
        instead of evaluating barycentrics; shadows apply per fragment as usual.
    tolerance : float, keyword-only
        The budget of ``"auto"`` in 8-bit grey levels, RMS (default 1.0).
    order : {"depth", "painter"}, keyword-only
        How transparent fragments are ordered for compositing (per-pixel depth, or the
        course's painter's order of triangle centres).

    Returns
    -------
    Frame
        ``frame.rgb`` (H, W, 3) float64 linear RGB, row 0 at the top;
        ``frame.to_uint8()`` is comparable with ``vtk_render(scene, "phong")``;
        ``frame.surface_models`` the model of each surface. With transparency (some
        material has kt > 0) every fragment of each pixel is shaded and composited
        back to front with ``I = (1 - kt) I1 + kt I2`` and the frame carries ``kt``,
        ``transmittance``, ``layer_count``; with shadows (``Scene(shadows=...)``)
        each light's diffuse and specular terms are scaled by the share of it that
        reaches the fragment (0 behind an opaque caster, kt per crossing of a
        transparent one) and the frame carries ``light_visibility``, ``shadow_mask``
        and ``shadow_count``; with a refracting surface in view the light behind it is
        ray-traced (Snell's law) for the pixels that see it, marked in ``traced``.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> frame = render(default_scene((80, 60)), "phong")
    >>> frame.rgb.shape, frame.to_uint8().dtype
    ((60, 80, 3), dtype('uint8'))
    >>> render(default_scene((80, 60)), "auto", tolerance=3.0).surface_models  # the floor's highlight needs Phong
    ('gouraud', 'phong')
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(model, str):
        raise TypeError(f"model must be a str, one of {PLAN_MODELS}, got {model!r}")
    as_choice(model, "model", PLAN_MODELS)
    if not isinstance(perspective_correct, bool):
        raise TypeError(f"perspective_correct must be a bool, got {perspective_correct!r}")
    if not isinstance(scanline, bool):
        raise TypeError(f"scanline must be a bool, got {scanline!r}")
    if not isinstance(order, str):
        raise TypeError(f"order must be a str, one of {ORDERS}, got {order!r}")
    as_choice(order, "order", ORDERS)
    if tolerance is not None and model != "auto":
        raise ValueError(f"tolerance is the budget of model='auto'; model={model!r} is fixed")
    current = make_plan(scene, model=model, tolerance=tolerance, scanline=scanline, order=order)
    if current.runs("rasterize_layers"):
        if scanline:
            raise ValueError("scanline=True cannot composite transparent surfaces (it walks one fragment per "
                             "pixel); use scanline=False for a scene with kt > 0")
        return _render_layers(scene, current, model, perspective_correct, order)
    models = current.models
    interpolates = any(m != "flat" for m in models)  # flat reads no barycentrics: resolved only if asked later
    fragments, screen_linear = rasterize_with_weights(scene, perspective_correct=True,
                                                      screen_linear=interpolates and not perspective_correct,
                                                      weights=interpolates)
    share = counts = None
    if current.runs("visibility"):
        share, counts = light_visibility(scene, fragment_positions(scene, fragments), method=current.shadow_method,
                                         model=models, coverage=fragments.coverage)
    if scanline:
        frame = scanline_gouraud(scene, fragments, plan=current, visibility=share)
    else:
        frame = shade_fragments(scene, fragments, model if model != "auto" else models, plan=current,
                                screen_barycentric=screen_linear, visibility=share)
    return _with_visibility(frame, share, counts, fragments.coverage)


def _render_layers(scene: Scene, current, model: str, perspective_correct: bool, order: str) -> Frame:
    """The transparent route: every layer rasterized, refraction (where the lists stop), visibility, shade, composite."""
    models = current.models
    layers = rasterize_layers(scene, perspective_correct=True)
    weights = list_barycentric(layers, perspective_correct=perspective_correct)
    refracted = None
    if current.runs("refraction"):
        shadows = analytic_method(current.shadow_method) if current.runs("visibility") else None
        refracted = refraction_pass(scene, layers, models, shadows=shadows)
    share = counts = None
    if current.runs("visibility"):
        # Only the fragments that are composited: behind a refracting one the light arrives traced.
        kept = np.ones(layers.n_fragments, bool) if refracted is None else refracted.keep
        positions = list_positions(scene, layers.fragment_surface_id[kept], layers.fragment_face_id[kept],
                                   layers.fragment_barycentric[kept])
        share = np.ones((len(scene.lights), layers.n_fragments))
        counts = np.zeros((len(scene.lights), layers.n_fragments), np.int64)
        share[:, kept], counts[:, kept] = light_visibility(scene, positions, method=current.shadow_method,
                                                           model=models)
    frame = composite_frame(scene, layers, weights, model if model != "auto" else models, order=order,
                            visibility=share, plan=current, keep=None if refracted is None else refracted.keep,
                            behind=None if refracted is None else refracted.behind)
    if refracted is not None:
        frame = dataclasses.replace(frame, traced=refracted.traced)
    if share is None:
        return frame
    # The visible (front) fragment's share and count, as images.
    width, height = scene.size
    front = layers.offsets[:-1][layers.count.ravel() > 0]
    covered = layers.count > 0
    image_share = np.ones((len(scene.lights), height, width))
    image_count = np.zeros((len(scene.lights), height, width), np.int64)
    image_share[:, covered], image_count[:, covered] = share[:, front], counts[:, front]
    return _with_visibility(frame, image_share, image_count, covered)


def _with_visibility(frame: Frame, share, counts, coverage) -> Frame:
    if share is None:
        return frame
    share = np.where(coverage[None], share, 1.0)
    return dataclasses.replace(frame, light_visibility=share, shadow_mask=(share < 1.0).any(axis=0) & coverage,
                               shadow_count=np.where(coverage[None], counts, 0))
