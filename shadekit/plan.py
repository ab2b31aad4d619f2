"""The effect planner: which terms and passes a scene calls for, and why.

Nothing the plan leaves out is computed. The plan is derived from the scene alone,
so it can be printed before any work is done (``print(shadekit.plan(scene))``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from shadekit.geometry.occlusion import can_cast_shadows
from shadekit.scene import DirectionalLight, PointLight, Scene

__all__ = ["Decision", "SurfacePlan", "Plan", "plan", "TERMS"]

#: The local model's terms and the passes, in the order they are reported.
TERMS = ("ambient", "diffuse", "specular", "attenuation", "constant_halfway", "transparency", "refraction")
#: Passes decided for the whole scene.
PASSES = ("shadows",)


@dataclass(frozen=True)
class Decision:
    """Whether one term or pass runs, and the reason in words."""

    runs: bool
    reason: str


@dataclass(frozen=True)
class SurfacePlan:
    """The decisions for one surface."""

    name: str
    decisions: dict[str, Decision]

    @property
    def terms(self) -> frozenset[str]:
        """Names of the terms that run (what :func:`shadekit.lighting.illuminate` takes)."""
        return frozenset(name for name, decision in self.decisions.items() if decision.runs)


@dataclass(frozen=True)
class Plan:
    """Per-surface decisions plus the scene-level summary.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, Material, Scene, Surface
    >>> scene = Scene([Surface(pv.Sphere(), Material(ks=0))], [], Camera((0, 0, 3)))
    >>> plan(scene).runs("specular")
    False
    """

    surfaces: tuple[SurfacePlan, ...]
    notes: tuple[str, ...] = field(default=())
    passes: dict[str, Decision] = field(default_factory=dict)

    def runs(self, term: str) -> bool:
        """True if ``term`` runs on any surface, or the scene-level pass ``term`` runs.

        Parameters
        ----------
        term : str
            One of :data:`TERMS` or a pass name (``"shadows"``, ...).

        Returns
        -------
        bool
        """
        if term in PASSES:
            return self.passes[term].runs
        if term not in TERMS:
            raise ValueError(f"term must be one of {TERMS + PASSES}, got {term!r}")
        return any(surface.decisions[term].runs for surface in self.surfaces)

    def as_dict(self) -> dict:
        """JSON-ready form: ``{"surfaces": {surface: {term: {"runs", "reason"}}}, "passes": ..., "notes": ...}``."""
        return {
            "surfaces": {
                s.name: {t: {"runs": d.runs, "reason": d.reason} for t, d in s.decisions.items()}
                for s in self.surfaces
            },
            "passes": {name: {"runs": d.runs, "reason": d.reason} for name, d in self.passes.items()},
            "notes": list(self.notes),
        }

    def __str__(self) -> str:
        lines = [f"scene {name:<13} {'runs' if d.runs else 'skipped':<8} {d.reason}" for name, d in self.passes.items()]
        for surface in self.surfaces:
            lines.append(f"surface {surface.name!r}:")
            for term, decision in surface.decisions.items():
                lines.append(f"  {term:<17} {'runs' if decision.runs else 'skipped':<8} {decision.reason}")
        lines += [f"note: {note}" for note in self.notes]
        return "\n".join(lines)


def _in_view(surface, scene: Scene) -> bool:
    """False when the surface's bounding box lies wholly outside one plane of the view volume."""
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


def plan(scene: Scene) -> Plan:
    """Decide which terms of the local model run for each surface of ``scene``.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    Plan
        Printable; ``plan.runs(term)``; ``plan.surfaces[i].terms`` is what the
        illumination functions compute.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
    >>> scene = Scene([Surface(pv.Sphere(), Material(ks=0.5))], [DirectionalLight((0, 0, 1))],
    ...               Camera((0, 0, 3)))
    >>> sorted(plan(scene).surfaces[0].terms)
    ['ambient', 'diffuse', 'specular']
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    names = _surface_names(scene)
    surfaces = tuple(_surface_plan(name, s.material, scene, _in_view(s, scene) if s.material.transparent else True)
                     for name, s in zip(names, scene.surfaces))
    notes = []
    if scene.camera.parallel:
        notes.append("parallel camera: V is constant (viewer at infinity); VTK still uses eye - P")
    return Plan(surfaces, tuple(notes), {"shadows": _shadow_decision(scene, surfaces)})


def _shadow_decision(scene: Scene, surfaces) -> Decision:
    if scene.shadows is False:
        return Decision(False, "the scene does not ask for shadows (Scene(shadows=False))")
    if any(s.decisions["transparency"].runs for s in surfaces):
        return Decision(False, "asked for, but transparent surfaces are composited without shadows "
                               "(shadows through transmitting surfaces are not modelled)")
    if not any(s.decisions["diffuse"].runs or s.decisions["specular"].runs for s in surfaces):
        return Decision(False, "no diffuse or specular term runs, so nothing a shadow removes")
    can_cast, reason = can_cast_shadows(scene)
    return Decision(can_cast, f"{scene.shadows}: {reason}" if can_cast else reason)


def _surface_names(scene: Scene) -> list[str]:
    """Unique names, suffixing repeats with their index."""
    names, seen = [], {}
    for i, surface in enumerate(scene.surfaces):
        name = surface.name
        if name in seen:
            name = f"{name}_{i}"
        seen[name] = True
        names.append(name)
    return names
