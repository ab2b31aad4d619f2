"""Shadows in the per-fragment picture: each light's diffuse and specular terms are
dropped where the counting algorithm (or a shadow ray) says that light is blocked.

Ambient light stays everywhere (the course's model: a shadow removes the direct
light only). The counts come from :func:`shadekit.shadows.pixel_shadows` on the
rasterizer's own visible positions.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from shadekit.raster.rasterize import rasterize_with_weights
from shadekit.scene import Scene
from shadekit.shading.fragment import Frame, fragment_positions, shade_fragments
from shadekit.shadows.masks import pixel_shadows
from shadekit.shadows.stencil import stencil_shadows

__all__ = ["render_shadowed"]


def render_shadowed(scene: Scene, model: str = "phong", *, perspective_correct: bool = True) -> Frame:
    """Render ``scene`` per fragment with shadows by ``scene.shadows``' method.

    Parameters
    ----------
    scene : Scene
        ``scene.shadows`` picks the method: ``"zpass"`` (shadow volumes counted from
        the eye, started at the number of volumes containing it), ``"zfail"`` or
        ``"raycast"`` (exact shadow rays), ``"stencil-zpass"`` / ``"stencil-zfail"``
        (shadow polygons rasterized and counted per pixel); ``False`` is treated as
        ``"zpass"`` here.
    model : {"flat", "gouraud", "phong"}
    perspective_correct : bool, keyword-only
        As :func:`shadekit.render`.

    Returns
    -------
    Frame
        With ``shadow_mask`` (H, W) and ``shadow_count`` (n_lights, H, W). The
        shadows are per fragment whatever the model: Gouraud's interpolated colours
        lose a light's direct terms exactly where that light is blocked.

    Examples
    --------
    >>> from shadekit.shadows import caster_over_plane
    >>> frame = render_shadowed(caster_over_plane(light="directional", size=(64, 48)))
    >>> frame.shadow_mask.shape, bool(frame.shadow_mask.any())
    ((48, 64), True)
    """
    method = scene.shadows or "zpass"
    fragments, screen_linear = rasterize_with_weights(scene, perspective_correct=True,
                                                      screen_linear=model != "flat" and not perspective_correct)
    if method.startswith("stencil-"):
        shadows = stencil_shadows(scene, method=method.removeprefix("stencil-"))
    else:
        shadows = pixel_shadows(scene, fragment_positions(scene, fragments), fragments.coverage, method=method)
    # One shade pass: each light's weights are multiplied by its visibility where they are summed.
    frame = shade_fragments(scene, fragments, model, screen_barycentric=screen_linear,
                            visibility=~np.asarray(shadows.mask, bool))
    return dataclasses.replace(frame, shadow_mask=shadows.any_light, shadow_count=shadows.count)
