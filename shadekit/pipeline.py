"""render(): the one room above the passes. It decides nothing itself: the plan says which
passes run, and each pass (rasterize, visibility, shade, composite) is a function from
arrays to arrays in a lower module that never calls back up here (no import cycle).
"""

from __future__ import annotations

from shadekit._validate import as_choice
from shadekit.plan import plan as make_plan
from shadekit.raster.rasterize import rasterize_with_weights
from shadekit.scene import Scene
from shadekit.shading.fragment import MODELS, Frame, scanline_gouraud, shade_fragments
from shadekit.shadows.shaded import render_shadowed
from shadekit.transparency.composite import render_transparent

__all__ = ["render"]


def render(scene: Scene, model: str = "phong", *, perspective_correct: bool = True,
           scanline: bool = False) -> Frame:
    """Shade every pixel of ``scene`` with the flat, Gouraud or Phong model.

    Parameters
    ----------
    scene : Scene
    model : {"flat", "gouraud", "phong"}
        Where the local model is evaluated: per face, per vertex (colours
        interpolated), or per fragment (normals interpolated); see the module docstring.
    perspective_correct : bool, keyword-only
        Interpolate with OpenGL's perspective-correct barycentrics (default), or
        linearly in screen space as the course's scanline does (Gouraud colours and
        Phong normals; world positions are always perspective-correct).
    scanline : bool, keyword-only
        Gouraud only: interpolate the vertex colours with the course's incremental
        scanline (:mod:`shadekit.raster.scanline`, screen-linear, ``I' = I + C``)
        instead of evaluating barycentrics.

    Returns
    -------
    Frame
        ``frame.rgb`` (H, W, 3) float64 linear RGB, row 0 at the top;
        ``frame.to_uint8()`` is comparable with ``vtk_render(scene, "phong")``.
        When the plan runs transparency (some material has kt > 0), every fragment
        of each pixel is shaded and composited back to front with the course's
        ``I = (1 - kt) I1 + kt I2`` (:func:`shadekit.transparency.render_transparent`,
        depth order), and the frame carries ``kt``, ``transmittance`` and
        ``layer_count``; light goes straight through (refraction is the ray-traced
        :func:`shadekit.transparency.trace_refraction`). An opaque scene runs the
        single z-buffer pass only. When the plan runs shadows (``Scene(shadows=...)``
        and something can be shadowed), each light's diffuse and specular terms are
        dropped where it is shadowed (ambient stays) and the frame carries
        ``shadow_mask`` and ``shadow_count`` (:func:`shadekit.shadows.shaded.render_shadowed`).
        Transparent scenes are composited without shadows.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> frame = render(default_scene((80, 60)), "phong")
    >>> frame.rgb.shape, frame.to_uint8().dtype
    ((60, 80, 3), dtype('uint8'))
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(model, str):
        raise TypeError(f"model must be a str, one of {MODELS}, got {model!r}")
    as_choice(model, "model", MODELS)
    if not isinstance(perspective_correct, bool):
        raise TypeError(f"perspective_correct must be a bool, got {perspective_correct!r}")
    if not isinstance(scanline, bool):
        raise TypeError(f"scanline must be a bool, got {scanline!r}")
    if scanline and model != "gouraud":
        raise ValueError(f"scanline=True interpolates vertex colours and needs model='gouraud', got model={model!r}")
    current_plan = make_plan(scene)  # once: it decides the passes and the terms below
    if current_plan.runs("transparency"):
        if scanline:
            raise ValueError("scanline=True cannot composite transparent surfaces (it interpolates one fragment "
                             "per pixel); use scanline=False for a scene with kt > 0")
        return render_transparent(scene, model, perspective_correct=perspective_correct)
    if current_plan.runs("shadows"):
        if scanline:
            raise ValueError("scanline=True is not combined with shadows; use scanline=False for Scene(shadows=...)")
        return render_shadowed(scene, model, perspective_correct=perspective_correct)
    interpolates = model != "flat"  # flat reads no barycentrics: they are resolved only if asked for later
    fragments, screen_linear = rasterize_with_weights(scene, perspective_correct=True,
                                                      screen_linear=interpolates and not perspective_correct,
                                                      weights=interpolates)
    if scanline:
        return scanline_gouraud(scene, fragments, plan=current_plan)
    return shade_fragments(scene, fragments, model, screen_barycentric=screen_linear, plan=current_plan)
