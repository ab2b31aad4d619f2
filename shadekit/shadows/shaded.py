"""Shadows in the per-fragment picture: each light's diffuse and specular terms are
dropped where the counting algorithm (or a shadow ray) says that light is blocked.

Ambient light stays everywhere (the course's model: a shadow removes the direct
light only). The counts come from :func:`shadekit.shadows.pixel_shadows` on the
rasterizer's own visible positions.
"""

from __future__ import annotations

import numpy as np

from shadekit.raster import rasterize
from shadekit.scene import Scene
from shadekit.shading.fragment import Frame, fragment_positions, shade_fragments
from shadekit.shadows.masks import pixel_shadows
from shadekit.shadows.stencil import stencil_shadows

__all__ = ["render_shadowed"]


def _with_lights(scene: Scene, lights, ambient) -> Scene:
    """The same surfaces (prepared once, shared) under other lights and ambient, no shadows."""
    return Scene(scene.surfaces, lights, scene.camera, ambient=ambient, size=scene.size,
                 background=scene.background)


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
    fragments = rasterize(scene, perspective_correct=True)
    screen_linear = None if perspective_correct else rasterize(scene, perspective_correct=False).barycentric
    if method.startswith("stencil-"):
        shadows = stencil_shadows(scene, method=method.removeprefix("stencil-"))
    else:
        shadows = pixel_shadows(scene, fragment_positions(scene, fragments), fragments.coverage, method=method)
    ambient_only = shade_fragments(_with_lights(scene, [], scene.ambient), fragments, model,
                                   screen_barycentric=screen_linear)
    diffuse = np.zeros_like(ambient_only.ambient)
    specular = np.zeros_like(ambient_only.ambient)
    for index, light in enumerate(scene.lights):
        direct = shade_fragments(_with_lights(scene, [light], (0.0, 0.0, 0.0)), fragments, model,
                                 screen_barycentric=screen_linear)
        reached = ~shadows.mask[index][..., None]
        diffuse += np.where(reached, direct.diffuse, 0.0)
        specular += np.where(reached, direct.specular, 0.0)
    ambient = ambient_only.ambient
    rgb = ambient + diffuse + specular
    rgb[~fragments.coverage] = scene.background
    return Frame(model=model, rgb=rgb, ambient=ambient, diffuse=diffuse, specular=specular, fragments=fragments,
                 shadow_mask=shadows.any_light, shadow_count=shadows.count)
