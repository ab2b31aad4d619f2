"""Which terms of the local model run on each surface, and why (the planner's lower half).

Decided from the scene alone, before any work: a term whose coefficients or lights are
zero is not computed. The shading and ray-tracing passes read these decisions
directly; :mod:`shadekit.plan` adds the passes and the shading model on top.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shadekit.scene import DirectionalLight, PointLight, Scene

__all__ = ["Decision", "SurfacePlan", "TERMS", "scene_terms", "surface_names", "in_view"]

#: The local model's terms and the per-surface effects, in the order they are reported.
TERMS = ("ambient", "diffuse", "specular", "attenuation", "constant_halfway", "transparency", "refraction")


@dataclass(frozen=True)
class Decision:
    """Whether one term or pass runs, and the reason in words."""

    runs: bool
    reason: str


@dataclass(frozen=True)
class SurfacePlan:
    """The decisions for one surface.

    Attributes
    ----------
    name : str
        The surface's (unique) name.
    decisions : dict of str to Decision
        Per term of :data:`TERMS`: whether it runs, and why.
    model : str or None
        The shading model this surface is drawn with (set by :func:`shadekit.plan`).
    model_reason : str
        Why that model.
    estimates : dict
        The accuracy budget's expected errors (8-bit grey levels RMS) and costs, when it chose.
    """

    name: str
    decisions: dict[str, Decision]
    model: str | None = None
    model_reason: str = ""
    estimates: dict = field(default_factory=dict)

    @property
    def terms(self) -> frozenset[str]:
        """Names of the terms that run (what :func:`shadekit.lighting.illuminate` takes)."""
        return frozenset(name for name, decision in self.decisions.items() if decision.runs)


def in_view(surface, scene: Scene) -> bool:
    """False when the surface's bounding box lies wholly outside one plane of the view volume.

    Parameters
    ----------
    surface : Surface
    scene : Scene
        Its camera, aspect and clipping range.

    Returns
    -------
    bool
    """
    x0, x1, y0, y1, z0, z1 = surface.mesh.bounds
    corners = np.array([(x, y, z, 1.0) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)])
    camera = scene.camera
    clip = corners @ (camera.projection_matrix(scene.aspect, scene.clipping_range()) @ camera.view_matrix()).T
    w = clip[:, 3]
    for axis in range(3):
        if np.all(clip[:, axis] > w) or np.all(clip[:, axis] < -w):
            return False
    return True


def _surface_plan(name, material, scene: Scene, visible: bool = True) -> SurfacePlan:
    lights = scene.lights
    ka, kd, ks = (np.asarray(x) for x in (material.ka_rgb, material.kd_rgb, material.ks_rgb))
    lit = [light for light in lights if any(light.radiance)]
    decisions = {}
    if not ka.any():
        decisions["ambient"] = Decision(False, "ka * color is 0 in every channel")
    elif not any(scene.ambient):
        decisions["ambient"] = Decision(False, "the scene's ambient light Ia is 0")
    else:
        decisions["ambient"] = Decision(True, "ka * color and Ia are non-zero")
    if not lit:
        reason = "the scene has no lights" if not lights else "every light has zero intensity"
        decisions["diffuse"] = Decision(False, reason)
        decisions["specular"] = Decision(False, reason)
    else:
        decisions["diffuse"] = (Decision(True, f"{len(lit)} light(s) and kd * color > 0")
                                if kd.any() else Decision(False, "kd * color is 0 in every channel"))
        decisions["specular"] = (Decision(True, f"ks > 0, {material.specular} highlight with n = {material.shininess:g}")
                                 if ks.any() else Decision(False, "ks * specular_color is 0 in every channel"))
    direct = decisions["diffuse"].runs or decisions["specular"].runs
    attenuating = [l for l in lit if isinstance(l, PointLight) and l.attenuates]
    if not direct:
        decisions["attenuation"] = Decision(False, "no diffuse or specular term runs")
    elif attenuating:
        decisions["attenuation"] = Decision(True, f"{len(attenuating)} point light(s) with attenuation other than (1, 0, 0)")
    else:
        decisions["attenuation"] = Decision(
            False, "no point light, or every point light has attenuation (1, 0, 0): fat = 1")
    constant_h = (decisions["specular"].runs and material.specular == "blinn" and scene.camera.parallel
                  and all(isinstance(l, DirectionalLight) for l in lit))
    if constant_h:
        decisions["constant_halfway"] = Decision(True, "Blinn with lights and viewer at infinity: H computed once per light")
    elif not decisions["specular"].runs:
        decisions["constant_halfway"] = Decision(False, "no specular term")
    elif material.specular != "blinn":
        decisions["constant_halfway"] = Decision(False, "Phong's R depends on N; only Blinn's H can be constant")
    else:
        decisions["constant_halfway"] = Decision(
            False, "H varies: a point light or a perspective viewer (V per point)")
    if material.transparent and not visible:
        decisions["transparency"] = Decision(False, "transmits light, but the surface is outside the view")
    elif material.transparent:
        model = (f"Kay's model, kt from {material.kt_min:g} to {material.kt_max:g}, m = {material.kay_exponent:g}"
                 if material.kay else f"linear, kt = {material.kt:g}")
        decisions["transparency"] = Decision(True, f"the material transmits light ({model})")
    else:
        decisions["transparency"] = Decision(False, "opaque material (kt = 0)")
    if material.refracts and visible:
        decisions["refraction"] = Decision(True, f"transparent with refractive index {material.refractive_index:g}")
    elif material.transparent:
        decisions["refraction"] = Decision(False, "refractive index 1: light passes straight through")
    else:
        decisions["refraction"] = Decision(False, "opaque material")
    return SurfacePlan(name, decisions)


def scene_terms(scene: Scene) -> tuple[SurfacePlan, ...]:
    """The term decisions of every surface of ``scene`` (no model chosen).

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    tuple of SurfacePlan
        One per surface, in order; ``.terms`` is what the shading kernels compute.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, Material, Surface
    >>> sorted(scene_terms(Scene([Surface(pv.Sphere(), Material(ks=0))], [], Camera((0, 0, 3))))[0].terms)
    ['ambient']
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    return tuple(_surface_plan(name, s.material, scene, in_view(s, scene) if s.material.transparent else True)
                 for name, s in zip(surface_names(scene), scene.surfaces))


def surface_names(scene: Scene) -> list[str]:
    """The surfaces' names made unique, repeats suffixed with their index.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    list of str
    """
    names, seen = [], {}
    for i, surface in enumerate(scene.surfaces):
        name = surface.name
        if name in seen:
            name = f"{name}_{i}"
        seen[name] = True
        names.append(name)
    return names
