"""The effect planner: the passes a scene calls for, in order, each surface's terms and model, and why.

Nothing the plan leaves out is computed, and :func:`shadekit.render` runs exactly the
passes it lists (``print(shadekit.plan(scene))`` shows them before any work):

1. ``rasterize`` (one z-buffer) or ``rasterize_layers`` (every fragment of each pixel,
   when some surface transmits light);
2. ``visibility``: per light, the share reaching each fragment: 0 where an opaque
   surface blocks it (the scene's shadow method), times kt at each transparent
   surface the light crosses;
3. ``shade``: the local model where each surface's model evaluates it, the
   visibility applied;
4. ``composite``: the fragments of each pixel, back to front, ``I = (1 - kt) I1 + kt I2``;
5. ``refraction``: transmitted rays traced, only from the pixels that see a surface
   with a refractive index other than 1.

The shading model of each surface is fixed (``render(scene, "phong")``) or chosen by
an accuracy budget (``plan(scene, tolerance=1.0)``, ``render(scene, "auto")``): the
cheapest model expected to stay within ``tolerance`` 8-bit grey levels (RMS over the
surface's pixels) of the exact picture, from the estimates of
:mod:`shadekit.shading.budget`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from shadekit.geometry.occlusion import can_cast_shadows
from shadekit.scene import Scene
from shadekit.shading.budget import MODEL_ORDER, estimate_models
from shadekit.terms import TERMS, Decision, SurfacePlan, scene_terms

__all__ = ["Decision", "SurfacePlan", "Step", "Plan", "plan", "TERMS", "STEPS", "MODELS", "DEFAULT_TOLERANCE"]

#: Passes decided for the whole scene (``plan.passes``).
PASSES = ("shadows",)
#: The passes a plan can list, in the order they run.
STEPS = ("rasterize", "rasterize_layers", "visibility", "shade", "composite", "refraction")
#: What ``model`` may be: a fixed model, or ``"auto"`` (the accuracy budget chooses per surface).
MODELS = MODEL_ORDER + ("auto",)
#: The budget of ``model="auto"`` when no tolerance is given: 8-bit grey levels, RMS.
DEFAULT_TOLERANCE = 1.0


@dataclass(frozen=True)
class Step:
    """One pass the render runs, and why."""

    name: str
    reason: str


@dataclass(frozen=True)
class Plan:
    """The passes in order, per-surface decisions (terms and model), and the scene-level summary.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, Material, Scene, Surface
    >>> scene = Scene([Surface(pv.Sphere(), Material(ks=0))], [], Camera((0, 0, 3)))
    >>> plan(scene).runs("specular"), [step.name for step in plan(scene).steps]
    (False, ['rasterize', 'shade'])
    """

    surfaces: tuple[SurfacePlan, ...]
    notes: tuple[str, ...] = field(default=())
    passes: dict[str, Decision] = field(default_factory=dict)
    steps: tuple[Step, ...] = field(default=())
    model: str = "phong"
    tolerance: float | None = None
    shadow_method: str | None = None

    @property
    def models(self) -> tuple[str, ...]:
        """The shading model of each surface, in scene order."""
        return tuple(surface.model for surface in self.surfaces)

    @property
    def step_names(self) -> tuple[str, ...]:
        """Names of the passes that run, in order."""
        return tuple(step.name for step in self.steps)

    def runs(self, term: str) -> bool:
        """True if ``term`` runs on any surface, the pass ``term`` is listed, or the scene-level ``term`` runs.

        Parameters
        ----------
        term : str
            One of :data:`TERMS`, :data:`STEPS` or ``"shadows"``.

        Returns
        -------
        bool
        """
        if term in PASSES:
            return self.passes[term].runs
        if term in STEPS:
            return term in self.step_names
        if term not in TERMS:
            raise ValueError(f"term must be one of {TERMS + STEPS + PASSES}, got {term!r}")
        return any(surface.decisions[term].runs for surface in self.surfaces)

    def as_dict(self) -> dict:
        """JSON-ready form: passes, per-surface models (with estimates) and terms, notes.

        ``{"steps": [{"name", "reason"}], "model", "tolerance", "models": {surface: {"model",
        "reason", "estimates"}}, "surfaces": {surface: {term: {"runs", "reason"}}}, "passes": ...,
        "notes": [...]}``.
        """
        return {
            "steps": [{"name": s.name, "reason": s.reason} for s in self.steps],
            "model": self.model,
            "tolerance": self.tolerance,
            "models": {s.name: {"model": s.model, "reason": s.model_reason, "estimates": s.estimates}
                       for s in self.surfaces},
            "surfaces": {
                s.name: {t: {"runs": d.runs, "reason": d.reason} for t, d in s.decisions.items()}
                for s in self.surfaces
            },
            "passes": {name: {"runs": d.runs, "reason": d.reason} for name, d in self.passes.items()},
            "notes": list(self.notes),
        }

    def __str__(self) -> str:
        lines = ["passes:"]
        lines += [f"  {i}. {step.name:<17} {step.reason}" for i, step in enumerate(self.steps, 1)]
        lines += [f"scene {name:<13} {'runs' if d.runs else 'skipped':<8} {d.reason}" for name, d in self.passes.items()]
        for surface in self.surfaces:
            lines.append(f"surface {surface.name!r}: model {surface.model} ({surface.model_reason})")
            for term, decision in surface.decisions.items():
                lines.append(f"  {term:<17} {'runs' if decision.runs else 'skipped':<8} {decision.reason}")
        lines += [f"note: {note}" for note in self.notes]
        return "\n".join(lines)


def _check_tolerance(tolerance) -> float:
    if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)):
        raise TypeError(f"tolerance must be a number of 8-bit grey levels, got {tolerance!r}")
    if not (math.isfinite(tolerance) and tolerance > 0):
        raise ValueError(f"tolerance must be a finite number of grey levels > 0, got {tolerance!r}")
    return float(tolerance)


def _choose(scene: Scene, index: int, surface: SurfacePlan, tolerance: float) -> SurfacePlan:
    """The cheapest model expected to meet ``tolerance`` on one surface (Phong when none is)."""
    estimate = estimate_models(scene, index, surface.terms)
    errors, costs = estimate.errors, estimate.costs
    meeting = [m for m in ("flat", "gouraud") if errors[m] <= tolerance]
    # Phong is never less accurate than Gouraud: it meets whenever a cheaper model does,
    # and it is the fallback when none does.
    candidates = meeting + ["phong"]
    chosen = min(candidates, key=lambda m: (costs[m], MODEL_ORDER.index(m))) if meeting else "phong"
    expected = ", ".join(f"{m} {errors[m]:.2f}" for m in ("flat", "gouraud"))
    cost = ", ".join(f"{m} {costs[m]:,.0f}" for m in MODEL_ORDER)
    if meeting:
        why = f"{chosen}, the cheapest expected within {tolerance:g} (cost in model evaluations: {cost})"
    else:
        why = f"neither is expected within {tolerance:g}, so phong, the most accurate model"
    reason = f"budget: expected RMS error {expected} grey levels; {why}"
    estimates = {"errors": dict(errors), "costs": dict(costs), "sampled_faces": estimate.sampled_faces}
    return replace(surface, model=chosen, model_reason=reason, estimates=estimates)


def plan(scene: Scene, *, model: str | None = None, tolerance: float | None = None, scanline: bool = False,
         order: str = "depth") -> Plan:
    """Decide the passes, the terms and the shading model of each surface of ``scene``.

    Parameters
    ----------
    scene : Scene
    model : {"flat", "gouraud", "phong", "auto"} or None, keyword-only
        The model every surface is shaded with, or ``"auto"``: per surface the cheapest
        expected to meet ``tolerance``. None: ``"auto"`` when a tolerance is given,
        else ``"phong"`` (:func:`shadekit.render`'s default).
    tolerance : float or None, keyword-only
        The accuracy budget of ``"auto"``: 8-bit grey levels, RMS over a surface's
        pixels and channels, against the exact picture (default
        :data:`DEFAULT_TOLERANCE`). Only with ``model="auto"`` or None.
    scanline : bool, keyword-only
        Gouraud by the course's incremental scanline (``render(..., scanline=True)``).
    order : {"depth", "painter"}, keyword-only
        Compositing order of transparent fragments.

    Returns
    -------
    Plan
        ``plan.steps`` the passes in order; ``plan.surfaces[i].terms`` what the
        shading kernels compute, ``.model`` and ``.model_reason`` the model and why.

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Material, Scene, Surface
    >>> scene = Scene([Surface(pv.Sphere(), Material(ks=0.5))], [DirectionalLight((0, 0, 1))],
    ...               Camera((0, 0, 3)))
    >>> sorted(plan(scene).surfaces[0].terms)
    ['ambient', 'diffuse', 'specular']
    >>> plan(scene, tolerance=1.0).surfaces[0].model in ("flat", "gouraud", "phong")
    True
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if model is not None and not isinstance(model, str):
        raise TypeError(f"model must be a str, one of {MODELS}, got {model!r}")
    if model is not None and model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if tolerance is not None:
        tolerance = _check_tolerance(tolerance)
        if model not in (None, "auto"):
            raise ValueError(f"tolerance is the budget of model='auto'; model={model!r} is fixed")
        model = "auto"
    model = model or "phong"
    if model == "auto" and tolerance is None:
        tolerance = DEFAULT_TOLERANCE
    if not isinstance(scanline, bool):
        raise TypeError(f"scanline must be a bool, got {scanline!r}")
    if scanline and model != "gouraud":
        raise ValueError(f"scanline=True interpolates vertex colours and needs model='gouraud', got model={model!r}")
    surfaces = scene_terms(scene)
    if model == "auto":
        surfaces = tuple(_choose(scene, i, s, tolerance) for i, s in enumerate(surfaces))
    else:
        how = "; by the incremental scanline (I' = I + C along each span)" if scanline else ""
        surfaces = tuple(replace(s, model=model, model_reason=f"fixed: render(scene, {model!r}){how}")
                         for s in surfaces)
    notes = []
    if scene.camera.parallel:
        notes.append("parallel camera: V is constant (viewer at infinity); VTK still uses eye - P")
    shadows = _shadow_decision(scene, surfaces)
    steps = _steps(scene, surfaces, shadows, scanline, order)
    return Plan(surfaces, tuple(notes), {"shadows": shadows}, steps, model, tolerance,
                scene.shadows if shadows.runs else None)


def _steps(scene: Scene, surfaces, shadows: Decision, scanline: bool, order: str) -> tuple[Step, ...]:
    transparent = [s.name for s in surfaces if s.decisions["transparency"].runs]
    refracting = [s.name for s in surfaces if s.decisions["refraction"].runs]
    steps = []
    if transparent:
        steps.append(Step("rasterize_layers", f"{_names(transparent)} transmit(s) light: every fragment of each "
                                              "pixel is kept, in per-pixel lists"))
    else:
        steps.append(Step("rasterize", "every surface is opaque: one z-buffer, the nearest fragment per pixel"))
    if shadows.runs:
        method = scene.shadows
        how = {"zpass": "z-pass shadow volumes counted from the eye", "zfail": "z-fail shadow volumes counted "
               "behind each point", "raycast": "shadow rays", "stencil-zpass": "z-pass shadow polygons on the "
               "stencil", "stencil-zfail": "z-fail shadow polygons on the stencil"}[method]
        reason = f"per light, 0 where an opaque surface blocks it ({how})"
        if transparent:
            kay = [s.name for s in surfaces if s.decisions["transparency"].runs and "Kay" in s.decisions["transparency"].reason]
            reason += (f"; times kt at each crossing of {_names(transparent)}"
                       f"{f' (Kay on {_names(kay)}: kt from |N.L|)' if kay else ''}, at every fragment of every layer")
            if method.startswith("stencil-"):
                reason += f"; the layers are counted by {method.removeprefix('stencil-')}'s analytic twin"
        steps.append(Step("visibility", reason))
    models = {}
    for s in surfaces:
        models.setdefault(s.model, []).append(s.name)
    shading = "; ".join(f"{model} on {_names(names) if len(models) > 1 else 'every surface'}"
                        for model, names in models.items())
    where = {"flat": "visible faces", "gouraud": "visible vertices", "phong": "covered pixels"}
    evaluated = ", ".join(f"{model} lights {where[model]}" for model in models)
    steps.append(Step("shade", f"{shading} ({evaluated}{'; scanline walk' if scanline else ''}"
                               f"{'; visibility applied per light' if shadows.runs else ''})"))
    if transparent:
        steps.append(Step("composite", f"I = (1 - kt) I1 + kt I2, back to front in {order} order"))
    if refracting:
        steps.append(Step("refraction", f"{_names(refracting)} bend(s) light (refractive index != 1): transmitted "
                                        "rays are traced from the pixels that see it, and only there"))
    return tuple(steps)


def _names(names) -> str:
    return ", ".join(repr(n) for n in names)


def _shadow_decision(scene: Scene, surfaces) -> Decision:
    if scene.shadows is False:
        return Decision(False, "the scene does not ask for shadows (Scene(shadows=False))")
    if not any(s.decisions["diffuse"].runs or s.decisions["specular"].runs for s in surfaces):
        return Decision(False, "no diffuse or specular term runs, so nothing a shadow removes")
    transparent = [s.name for s in surfaces if s.decisions["transparency"].runs]
    if transparent and any(any(light.radiance) for light in scene.lights):
        return Decision(True, f"{scene.shadows}: light crosses the transparent {_names(transparent)} "
                              "(kt per crossing) and reaches the fragments behind")
    can_cast, reason = can_cast_shadows(scene)
    return Decision(can_cast, f"{scene.shadows}: {reason}" if can_cast else reason)
