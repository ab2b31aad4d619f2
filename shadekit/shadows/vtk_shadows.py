"""VTK's own shadows (``Plotter.enable_shadows()``) for a scene, and which pixels they darken.

VTK draws shadows with shadow maps only (vtkShadowMapBakerPass + vtkShadowMapPass): one
1024 x 1024 depth map per shadow-casting light, read with *exponential* shadow mapping.
Per fragment and light the shader multiplies the light's diffuse and specular terms
(ambient stays) by ::

    factor = min(1, blurred(exp(c z_occluder)) * exp(-c z_receiver)),   c = 11,

where ``z`` is the depth in the light's camera, normalised to its near-far range (the
bounding box of every prop along the light). So a receiver at a depth ``dz`` (in that
normalised range) behind its occluder keeps ``exp(-11 dz)`` of the light: shadows
fade toward their caster (light leaks where a caster touches its receiver), edges are
blurred over a few map texels, and a receiver well behind is nearly black. Only
non-headlight *directional* lights and *spot* lights (positional, cone half-angle
below 90 degrees; measured here on VTK 9.7: 89.9 still casts, 90 and the point light's
180 cast nothing) get a map.

So a point light cannot cast shadows in VTK. :func:`vtk_shadow_render` replaces each
:class:`~shadekit.scene.PointLight` with a spot light at the same place, exponent 0
(uniform inside the cone), aimed along the axis of the narrowest cone that holds
every point of the scene (:func:`spot_cone`), half-angle that cone's plus
:data:`CONE_MARGIN` degrees, at most :data:`MAX_CONE_ANGLE`. Inside the cone it lights
exactly like the point light (checked: the unshadowed pictures are identical); a scene
that no cone below 90 degrees can hold (a light inside the view, among the surfaces)
gets a :class:`~shadekit.vtkref.VTKFidelityWarning` and is lit only inside the cone. A
narrower cone also gives the map more texels per surface, so the cone is never wider
than it must be.

Which pixels VTK shadows (:func:`vtk_shadows`): VTK's picture has no mask, so it is
read from the pixels. For each light alone, the picture with shadows ``S`` is compared
with the same light drawn without shadows and without a spot cone ``U`` (the light as
:func:`~shadekit.vtkref.vtk_render` draws it), and with the ambient term alone ``A``
(every light's diffuse and specular coefficients set to 0). Summed over R, G and B,
in grey levels::

    light    = U - A        # the light's unshadowed diffuse + specular
    ratio    = (U - S) / light
    shadowed = ratio > SHADOW_THRESHOLD (0.5)   where light >= MIN_LIGHT_LEVELS (12)

Why these numbers:

- ``0.5`` is the midpoint between "lit" (factor 1, ratio 0) and "shadowed" (factor 0,
  ratio 1), the usual iso-line of a soft shadow. It decides a pixel by what VTK shows:
  a pixel VTK darkened by more than half is drawn as shadow, one darkened less reads
  as lit. Measured on the sphere over the plane: pixels the ground truth shadows have a
  median ratio of 0.95; lit ones 0 to 0.4 (VTK darkens lit floor by up to 40 % with
  the exponential map, more near the far end of the light's depth range), so 0.5
  separates VTK's shadows from its lit surfaces where VTK itself separates them; what
  it still gets wrong is VTK's error, not the threshold's.
- ``12`` grey levels (of 3 x 255): where the light adds less, shadow or not changes the
  picture by less than about 4 levels per channel and the 8-bit rounding of the two
  pictures (up to 3 levels in the sum) could move the ratio by a quarter. Such pixels
  (faces turned from the light, ``N·L <= 0``, where every method's picture is the
  same) are *undecidable*: :attr:`VTKShadows.decidable` is False there and the
  comparison (:mod:`shadekit.shadows.comparison`) counts no error on them, for any
  method.
- A point light's spot cone: outside it VTK's shadowed picture loses the whole light,
  so ``ratio`` is 1 and the pixel counts as shadowed (it is drawn unlit).
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np
import vtk

from shadekit.scene import PointLight, Scene
from shadekit.vtkref import (VTKFidelityWarning, fidelity_warnings, scene_plotter, screenshot, surface_actor,
                             vtk_coverage, vtk_light)

__all__ = ["VTKShadows", "vtk_shadow_render", "vtk_shadows", "spot_cone", "SHADOW_THRESHOLD", "MIN_LIGHT_LEVELS",
           "MAX_CONE_ANGLE", "CONE_MARGIN"]

#: A pixel counts as shadowed from a light where VTK removed more than this share of
#: the light's unshadowed diffuse + specular (see the module docstring).
SHADOW_THRESHOLD = 0.5
#: Below this unshadowed diffuse + specular (grey levels summed over R, G, B) a pixel
#: is undecidable: a shadow would change it by less than ~4 levels per channel.
MIN_LIGHT_LEVELS = 12.0
#: Widest spot cone (half-angle, degrees) used for a point light; VTK casts no
#: shadow from a cone of 90 degrees or more (measured on VTK 9.7).
MAX_CONE_ANGLE = 89.0
#: Degrees added to the narrowest cone holding the scene, so no point sits on its hard edge.
CONE_MARGIN = 1.0


def spot_cone(position, points) -> tuple[np.ndarray, float]:
    """The narrowest cone from ``position`` holding every point (approximately): axis and half-angle.

    Badoiu and Clarkson's core-set iteration for the smallest enclosing ball, run on
    the unit directions: the axis moves toward the farthest direction by ``1 / (k + 1)``
    at step ``k`` (200 steps), then the half-angle is the largest angle to the axis,
    so every point is inside whatever the iteration's accuracy. Within a degree or so
    of the optimum for cones below 90 degrees.

    Parameters
    ----------
    position : array_like, shape (3,)
        The apex (a point light's position), world units.
    points : array_like, shape (n, 3)
        World points the cone must hold; points at the apex are ignored.

    Returns
    -------
    axis : numpy.ndarray, shape (3,)
        Unit vector from the apex.
    half_angle : float
        Degrees; may exceed 90 when no narrower cone holds the points.

    Examples
    --------
    >>> axis, angle = spot_cone((0, 0, 1), [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0)])
    >>> np.round(axis, 3).tolist(), round(angle, 1)
    ([0.0, 0.0, -1.0], 45.0)
    """
    position = np.asarray(position, dtype=float)
    if position.shape != (3,) or not np.isfinite(position).all():
        raise ValueError(f"position must be a finite 3-vector, got {position!r}")
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3 or len(points) == 0:
        raise ValueError(f"points must have shape (n, 3) with n >= 1, got {points.shape}")
    directions = points - position
    length = np.linalg.norm(directions, axis=1)
    directions = directions[length > 0] / length[length > 0, None]
    if len(directions) == 0:
        raise ValueError("points must not all coincide with position")
    axis = directions.mean(axis=0)
    if np.linalg.norm(axis) < 1e-9:
        axis = directions[0].copy()
    axis /= np.linalg.norm(axis)
    for step in range(1, 201):
        farthest = directions[np.argmin(directions @ axis)]
        candidate = axis + (farthest - axis) / (step + 1)
        norm = np.linalg.norm(candidate)
        if norm > 1e-12:
            axis = candidate / norm
    half_angle = float(np.degrees(np.arccos(np.clip((directions @ axis).min(), -1.0, 1.0))))
    return axis, half_angle


def _spot_light(light: PointLight, scene: Scene) -> tuple[vtk.vtkLight, float, float, str | None]:
    """A VTK spot light standing in for ``light``: the light, its half-angle, the needed one, a warning or None."""
    points = np.concatenate([s.prepared.points for s in scene.surfaces])
    axis, needed = spot_cone(light.position, points)
    note = None
    if needed + CONE_MARGIN > MAX_CONE_ANGLE:
        note = (f"point light at {light.position}: the scene needs a spot cone of {needed:.1f} deg half-angle, "
                f"VTK casts shadows only below 90; VTK's light is a {MAX_CONE_ANGLE:g} deg spot, the surfaces "
                "outside it are unlit (and count as shadowed by VTK)")
    cone = min(needed + CONE_MARGIN, MAX_CONE_ANGLE)
    spot = vtk_light(light)
    spot.SetFocalPoint(*(np.asarray(light.position) + axis))
    spot.SetConeAngle(cone)
    spot.SetExponent(0.0)  # uniform inside the cone, like the point light
    return spot, cone, needed, note


def _add_surfaces(plotter, scene: Scene, *, lit_terms: bool = True) -> None:
    """vtk_render's actors with Phong interpolation; ``lit_terms=False`` zeroes kd and ks (ambient alone)."""
    for surface in scene.surfaces:
        actor = surface_actor(surface, scene.ambient, "phong")
        if not lit_terms:
            actor.GetProperty().SetDiffuse(0.0)
            actor.GetProperty().SetSpecular(0.0)
        plotter.renderer.AddActor(actor)


def _check_scene(scene) -> None:
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")


def _lights_of(scene: Scene, lights) -> list[int]:
    if lights is None:
        return list(range(len(scene.lights)))
    chosen = []
    for index in lights:
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not 0 <= index < len(scene.lights):
            raise ValueError(f"lights must hold indices of scene lights in [0, {len(scene.lights)}), got {lights!r}")
        chosen.append(int(index))
    return chosen


def _render(scene: Scene, lights: list[int], *, shadows: bool, spot: bool, lit_terms: bool = True) -> np.ndarray:
    plotter = scene_plotter(scene)
    _add_surfaces(plotter, scene, lit_terms=lit_terms)
    for index in lights:
        light = scene.lights[index]
        if spot and isinstance(light, PointLight):
            plotter.renderer.AddLight(_spot_light(light, scene)[0])
        else:
            plotter.renderer.AddLight(vtk_light(light))
    if shadows:
        plotter.enable_shadows()
    return screenshot(plotter, scene)


def vtk_shadow_render(scene: Scene, *, shadows: bool = True, lights=None) -> np.ndarray:
    """Draw ``scene`` with VTK's Phong shading and, by default, its shadow maps.

    The camera, materials and lights of :func:`~shadekit.vtkref.vtk_render` (its
    "phong" picture), plus ``Plotter.enable_shadows()``; each point light becomes a
    spot light (see the module docstring). With ``shadows=False`` the point lights
    stay point lights, so the picture equals ``vtk_render(scene, "phong")``.

    Parameters
    ----------
    scene : Scene
    shadows : bool, keyword-only
    lights : sequence of int, optional, keyword-only
        Indices of the scene lights to draw (all by default); an empty sequence draws
        ambient light alone.

    Returns
    -------
    numpy.ndarray, shape (H, W, 3), uint8
        Row 0 at the top, linear values rounded and saturated by OpenGL.

    Warns
    -----
    VTKFidelityWarning
        Where VTK cannot express the scene (see :func:`~shadekit.vtkref.vtk_render`),
        and for a point light no spot cone below 90 degrees can hold.

    Examples
    --------
    >>> from shadekit.shadows.scenes import caster_over_plane
    >>> scene = caster_over_plane(size=(64, 48))
    >>> shadowed = vtk_shadow_render(scene)
    >>> plain = vtk_shadow_render(scene, shadows=False)
    >>> shadowed.shape, bool((shadowed.astype(int).sum() < plain.astype(int).sum()))
    ((48, 64, 3), True)
    """
    _check_scene(scene)
    if not isinstance(shadows, bool):
        raise TypeError(f"shadows must be a bool, got {shadows!r}")
    chosen = _lights_of(scene, lights)
    fidelity_warnings(scene)
    if shadows:
        _warn_cones(scene, chosen)
    if not chosen:
        return _render(scene, list(range(len(scene.lights))), shadows=False, spot=False, lit_terms=False)
    return _render(scene, chosen, shadows=shadows, spot=shadows)


def _warn_cones(scene: Scene, chosen: list[int]) -> list[str]:
    notes = []
    for index in chosen:
        light = scene.lights[index]
        if isinstance(light, PointLight):
            note = _spot_light(light, scene)[3]
            if note:
                warnings.warn(note, VTKFidelityWarning, stacklevel=4)
                notes.append(note)
    return notes


@dataclass(frozen=True, eq=False)
class VTKShadows:
    """VTK's shadow-map picture of a scene and the pixels it shadows, one layer per light.

    Images are (H, W, ...), row 0 at the top. Levels are grey levels summed over R, G
    and B (0 to 765).

    Attributes
    ----------
    image : (H, W, 3) uint8
        Every light, with shadows (:func:`vtk_shadow_render`).
    unshadowed : (H, W, 3) uint8
        Every light, without shadows (= ``vtk_render(scene, "phong")``).
    ambient : (H, W, 3) uint8
        The ambient term alone.
    light_levels : (n_lights, H, W) float64
        Each light's unshadowed diffuse + specular: its picture without shadows minus ``ambient``.
    ratio : (n_lights, H, W) float64
        Share of ``light_levels`` VTK's shadowed picture of that light removed; NaN
        where not :attr:`decidable`.
    decidable : (n_lights, H, W) bool
        Covered and ``light_levels >= min_levels``.
    mask : (n_lights, H, W) bool
        ``ratio > threshold`` where decidable: VTK draws the pixel in this light's shadow.
    coverage : (H, W) bool
        Pixels VTK covers (:func:`~shadekit.vtkref.vtk_coverage`).
    cones : tuple
        Per light: None (directional) or ``(half_angle, needed_half_angle)`` in degrees
        of the spot light standing in for a point light.
    threshold, min_levels : float
    seconds : dict
        ``"shadowed"``: one call of :func:`vtk_shadow_render` for :attr:`image` (plotter,
        shadow-map baking, render, read-back); ``"unshadowed"``: the same without shadows.
    notes : tuple of str
    """

    image: np.ndarray
    unshadowed: np.ndarray
    ambient: np.ndarray
    light_levels: np.ndarray
    ratio: np.ndarray
    decidable: np.ndarray
    mask: np.ndarray
    coverage: np.ndarray
    cones: tuple
    threshold: float
    min_levels: float
    seconds: dict
    notes: tuple[str, ...] = field(default=())

    @property
    def any_light(self) -> np.ndarray:
        """(H, W) bool: shadowed from at least one light."""
        return self.mask.any(axis=0)


def _levels(image: np.ndarray) -> np.ndarray:
    return image.astype(np.float64).sum(axis=-1)


def vtk_shadows(scene: Scene, *, threshold: float = SHADOW_THRESHOLD,
                min_levels: float = MIN_LIGHT_LEVELS) -> VTKShadows:
    """VTK's shadow-map render of ``scene`` and a per-light classification of its shadowed pixels.

    Each light is drawn alone with and without shadows, and the ambient term alone;
    a pixel is shadowed from a light where the shadowed picture lost more than
    ``threshold`` of the light's unshadowed diffuse + specular (module docstring: why
    0.5, why 12 levels). ``2 n + 2`` VTK renders for ``n`` lights (``4`` for one).

    Parameters
    ----------
    scene : Scene
    threshold : float, keyword-only
        In (0, 1).
    min_levels : float, keyword-only
        Grey levels summed over R, G, B; >= 0.

    Returns
    -------
    VTKShadows

    Warns
    -----
    VTKFidelityWarning
        As :func:`vtk_shadow_render`.

    Examples
    --------
    >>> from shadekit.shadows.scenes import caster_over_plane
    >>> result = vtk_shadows(caster_over_plane(size=(64, 48)))
    >>> result.mask.shape, bool(result.mask.any()), bool((result.mask <= result.decidable).all())
    ((1, 48, 64), True, True)
    """
    _check_scene(scene)
    if isinstance(threshold, bool) or not isinstance(threshold, (int, float, np.floating)) or not 0 < threshold < 1:
        raise ValueError(f"threshold must be a number in (0, 1), got {threshold!r}")
    if isinstance(min_levels, bool) or not isinstance(min_levels, (int, float, np.floating)) or not min_levels >= 0:
        raise ValueError(f"min_levels must be a number >= 0, got {min_levels!r}")
    fidelity_warnings(scene)
    notes = _warn_cones(scene, list(range(len(scene.lights))))
    everything = list(range(len(scene.lights)))
    start = time.perf_counter()
    image = _render(scene, everything, shadows=True, spot=True)
    shadowed_seconds = time.perf_counter() - start
    start = time.perf_counter()
    unshadowed = _render(scene, everything, shadows=False, spot=False)
    unshadowed_seconds = time.perf_counter() - start
    ambient = _render(scene, everything, shadows=False, spot=False, lit_terms=False)
    coverage = vtk_coverage(scene)
    height, width = coverage.shape
    n = len(scene.lights)
    light_levels = np.zeros((n, height, width))
    ratio = np.full((n, height, width), np.nan)
    decidable = np.zeros((n, height, width), bool)
    mask = np.zeros((n, height, width), bool)
    cones = []
    base = _levels(ambient)
    for index, light in enumerate(scene.lights):
        if n == 1:
            plain, dark = unshadowed, image
        else:
            plain = _render(scene, [index], shadows=False, spot=False)
            dark = _render(scene, [index], shadows=True, spot=True)
        light_levels[index] = _levels(plain) - base
        decidable[index] = coverage & (light_levels[index] >= min_levels)
        lost = (_levels(plain) - _levels(dark)) / np.maximum(light_levels[index], 1e-300)
        ratio[index][decidable[index]] = lost[decidable[index]]
        mask[index] = decidable[index] & (lost > threshold)
        if isinstance(light, PointLight):
            _, cone, needed, _ = _spot_light(light, scene)
            cones.append((round(cone, 3), round(needed, 3)))
        else:
            cones.append(None)
    seconds = {"shadowed": shadowed_seconds, "unshadowed": unshadowed_seconds}
    return VTKShadows(image, unshadowed, ambient, light_levels, ratio, decidable, mask, coverage, tuple(cones),
                      float(threshold), float(min_levels), seconds, tuple(notes))
