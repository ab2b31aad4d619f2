"""What ordered compositing, the painter's order and refraction cost, against an exact reference.

The transparency companion of :mod:`shadekit.bench.accuracy` (the same error measures,
the same timing rule, CSV / JSON / figure). Two scenes:

**A glass sphere over a checkered floor** (:func:`shadekit.transparency.scenes.glass_sphere`:
radius 0.8 at (0, 0, 0.9), ``kt = 0.85``, refractive index 1.5, an opaque 8 x 8
checkerboard at z = 0), tessellated as a UV sphere of ``resolution`` segments
(``pv.Sphere(theta_resolution=phi_resolution=resolution)``, vertices on the sphere,
exact radial vertex normals), at several levels. Two exact references, both float64
and analytic (:func:`sphere_references`): each pixel centre's ray
(:func:`shadekit.transparency.refraction.primary_rays`) meets the *analytic* sphere
(centre and radius recovered from the mesh, checked to lie on it) and the analytic
floor plane (checker square by position, as :func:`~shadekit.transparency.scenes.checker_floor`
assigns them), every hit is lit with :func:`shadekit.lighting.illuminate` with the
analytic normal turned toward the ray and ``V = -d``, and the colours are composited
with the course's ``I = (1 - kt) I1 + kt I2``:

- *straight through*: the ray goes on unbent (front of the sphere, back of the
  sphere, floor or background): what compositing is meant to compute;
- *refracted*: Snell's law at entry and exit with the analytic normal (a sphere
  entered from outside never totally reflects at its exit: the exit angle equals the
  refracted entry angle), the exiting ray meeting the floor or the background.

Methods, all with Phong's per-fragment model, measured against the reference named:

- ``"ordered"``: ``render_transparent(scene, order="depth")`` against the straight-through
  reference (its error is the tessellation's);
- ``"painter"``: ``render_transparent(scene, order="painter")`` against the straight-through
  reference (the tessellation's error plus that of sorting whole triangles);
- ``"traced"``: ``trace_refraction(scene)`` (float64 BVH ray tracer, interpolated normals)
  against the refracted reference;
- ``"ordered_vs_refracted"``: the *same* ordered frame against the refracted reference:
  what ignoring refraction costs (it does not converge).

**Two transparent planes that cut through each other**
(:func:`~shadekit.transparency.scenes.crossing_planes`), each split into ``resolution``
strips (``4 resolution`` triangles): ``"ordered"`` and ``"painter"`` against the float64
ray tracer straight through the same scene at resolution 1. For planar polygons that
trace is the exact picture: the triangles *are* the surface and their vertex normals
are the exact plane normals; subdividing a plane changes neither.

Errors over the pixels the glass sphere (or the planes) covers in both pictures
(:func:`shadekit.bench.accuracy.measure_errors`): RMS and max of the RGB difference in
8-bit grey levels (linear RGB x 255), and the share of pixels with CIEDE2000
``ΔE > 1``. Floor pixels outside the sphere are exact for every method and left out;
silhouette pixels covered by one picture only are counted apart (``reference_only``,
``mesh_only``). Time: the median of ``repeats`` calls after one untimed first call per
method and level (numba's compile or cache load excluded; a tiny scene is rendered by
every method before anything is timed), ``time.perf_counter``, wall time of the whole
call: for the tracer that includes building its BVH.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

import numpy as np

from shadekit.bench.accuracy import ReferenceImage, measure_errors
from shadekit.bench.records import Progress, SweepRun, as_count, json_safe, machine, runs_from_json, time_calls
from shadekit.distributed import task_runner
from shadekit.lighting import illuminate
from shadekit.limits import check_scene
from shadekit.scene import Scene
from shadekit.transparency import render_transparent
from shadekit.transparency.refraction import primary_rays, refract, trace_refraction
from shadekit.transparency.scenes import crossing_planes, glass_sphere

__all__ = ["DEFAULT_LEVELS", "DEFAULT_PLANE_LEVELS", "DEFAULT_SIZE", "METHODS", "SphereReferences",
           "TransparencyRun", "TransparencySweep", "plot_transparency", "run_transparency_sweep",
           "sphere_references"]

#: Sphere tessellation levels of the default sweep: UV-sphere segments (96 to 130 048 triangles).
DEFAULT_LEVELS = (8, 16, 32, 64, 128, 256)
#: Strips per crossing plane in the default sweep (4 to 128 triangles).
DEFAULT_PLANE_LEVELS = (1, 2, 4, 8, 16, 32)
#: Image size (W, H) of the default sweep (both scenes).
DEFAULT_SIZE = (400, 400)
#: Methods of the sweep, in the order of the table.
METHODS = ("ordered", "painter", "traced", "ordered_vs_refracted")
#: Which reference each method is measured against.
REFERENCE_OF = {"ordered": "straight", "painter": "straight", "traced": "refracted",
                "ordered_vs_refracted": "refracted"}
_CALLS = {  # the timed call behind each method (ordered_vs_refracted reuses ordered's frame and time)
    "ordered": lambda scene: render_transparent(scene, "phong", order="depth"),
    "painter": lambda scene: render_transparent(scene, "phong", order="painter"),
    "traced": lambda scene: trace_refraction(scene, model="phong"),
}


# ----------------------------------------------------------------------------------------------
# The exact references of the glass sphere
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class SphereReferences:
    """The analytic glass sphere's exact pictures, straight through and refracted.

    Attributes
    ----------
    straight, refracted : ReferenceImage
        ``rgb`` (H, W, 3) float64 linear RGB, unclamped (the scene's picture with the
        analytic sphere); ``coverage`` (H, W) bool: the pixel centre's ray meets the
        analytic sphere (the same for both). ``ambient``, ``diffuse``, ``specular`` are
        zero and ``points``, ``normals`` NaN (not used by :func:`~shadekit.bench.accuracy.measure_errors`).
    center : (3,) float64
        World centre of the sphere.
    radius : float
        World units.
    total_internal : int
        Refracted paths that met total internal reflection (0 for a sphere seen from
        outside; kept as a check).
    """

    straight: ReferenceImage
    refracted: ReferenceImage
    center: np.ndarray
    radius: float
    total_internal: int


def _fit_sphere(points) -> tuple[np.ndarray, float]:
    """Centre (bounding-box centre) and radius of a mesh whose vertices lie on a sphere; checked."""
    points = np.asarray(points, dtype=float)
    center = 0.5 * (points.min(axis=0) + points.max(axis=0))
    distance = np.linalg.norm(points - center, axis=1)
    radius = float(distance.mean())
    if np.abs(distance - radius).max() > 1e-5 * radius:
        raise ValueError("the glass surface's vertices do not lie on one sphere")
    return center, radius


def _floor_geometry(scene: Scene):
    """The checker floor's height, half extent and square size, from its two surfaces."""
    names = [surface.name for surface in scene.surfaces]
    if names[1:] != ["floor_light", "floor_dark"]:
        raise ValueError(f"expected a glass surface then the checker floor (floor_light, floor_dark), got {names}")
    points = np.concatenate([s.prepared.points for s in scene.surfaces[1:]])
    z = float(points[:, 2].mean())
    if np.ptp(points[:, 2]) > 1e-9:
        raise ValueError("the checker floor is not horizontal")
    extent = float(points[:, 0].max())
    n_squares = round(math.sqrt(sum(len(s.prepared.triangles) for s in scene.surfaces[1:]) / 2))
    return z, extent, 2 * extent / n_squares


def _sphere_roots(origins, directions, center, radius):
    """Both ray parameters on the sphere (unit directions), cancellation-free; NaN where missed."""
    oc = origins - center
    b = np.sum(oc * directions, axis=-1)
    c = np.sum(oc * oc, axis=-1) - radius * radius
    discriminant = b * b - c
    hit = discriminant >= 0
    root = np.sqrt(np.where(hit, discriminant, 0.0))
    q = -(b + np.copysign(root, b))
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = q, c / q
    near, far = np.minimum(t1, t2), np.maximum(t1, t2)
    return np.where(hit, near, np.nan), np.where(hit, far, np.nan)


def _shade(points, normals, directions, lights, material, ambient):
    """The local model with the normal turned toward the ray (two-sided) and V = -d."""
    facing = np.sum(normals * directions, axis=-1) > 0
    normals = np.where(facing[:, None], -normals, normals)
    return illuminate(points, normals, -directions, lights, material, ambient).rgb


def _beyond(scene, origins, directions, floor):
    """What an escaping ray sees: the floor's checker square it meets (lit), or the background."""
    z, extent, square = floor
    rgb = np.broadcast_to(np.asarray(scene.background, float), origins.shape).copy()
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (z - origins[:, 2]) / directions[:, 2]
    points = origins + t[:, None] * directions
    on_floor = (t > 0) & (np.abs(points[:, 0]) <= extent) & (np.abs(points[:, 1]) <= extent)
    parity = (np.floor((points[:, 0] + extent) / square) + np.floor((points[:, 1] + extent) / square)) % 2
    up = np.array([0.0, 0.0, 1.0])
    for surface, which in ((scene.surfaces[1], 0), (scene.surfaces[2], 1)):
        mine = on_floor & (parity == which)
        if mine.any():
            rgb[mine] = _shade(points[mine], np.broadcast_to(up, (int(mine.sum()), 3)), directions[mine],
                               scene.lights, surface.material, scene.ambient)
    return rgb


def sphere_references(scene: Scene) -> SphereReferences:
    """The exact straight-through and refracted pictures of a :func:`~shadekit.transparency.scenes.glass_sphere` scene.

    Per pixel centre (the rays of :func:`~shadekit.transparency.refraction.primary_rays`,
    float64): the analytic sphere (centre and radius of the scene's glass mesh, whose
    vertices lie on it) is intersected in closed form; at the entry point ``P0`` and the
    exit point ``P1`` the local model is evaluated with the analytic normal turned
    toward the ray and ``V = -d``; the ray leaving the sphere meets the analytic floor
    plane (its checker square by position) or the background ``B``. The colour is
    ``(1 - kt) I(P0) + kt ((1 - kt) I(P1) + kt I(floor or B))``. Straight through, the
    ray is not bent; refracted, it is bent by Snell's law at ``P0`` (``n1/n2 = 1/n``)
    and at ``P1`` (``n/1``), :func:`~shadekit.transparency.refraction.refract`.

    Parameters
    ----------
    scene : Scene
        A glass sphere (constant ``kt``, any refractive index) followed by the two
        surfaces of :func:`~shadekit.transparency.scenes.checker_floor`; its meshes
        only give the sphere's centre and radius and the floor's placement.

    Returns
    -------
    SphereReferences

    Examples
    --------
    >>> from shadekit.transparency.scenes import glass_sphere
    >>> refs = sphere_references(glass_sphere(size=(40, 40), resolution=16))
    >>> refs.straight.rgb.shape, round(refs.radius, 6), refs.total_internal
    ((40, 40, 3), 0.8, 0)
    >>> bool(refs.straight.coverage[20, 20]), bool((refs.straight.coverage == refs.refracted.coverage).all())
    (True, True)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    glass = scene.surfaces[0]
    material = glass.material
    if material.kay:
        raise ValueError("sphere_references handles a constant kt only (not Kay's model)")
    center, radius = _fit_sphere(glass.prepared.points)
    floor = _floor_geometry(scene)
    width, height = scene.size
    origins, directions = primary_rays(scene)
    t_near, t_far = _sphere_roots(origins, directions, center, radius)
    covered = t_near > 0
    o, d = origins[covered], directions[covered]
    kt = material.kt
    lights, ambient = scene.lights, scene.ambient

    def picture(rgb_covered):
        rgb = np.broadcast_to(np.asarray(scene.background, float), (height * width, 3)).copy()
        rgb[~covered] = _beyond(scene, origins[~covered], directions[~covered], floor)
        rgb[covered] = rgb_covered
        nan = np.full((height, width, 3), np.nan)
        zero = np.zeros((height, width, 3))
        return ReferenceImage(rgb=rgb.reshape(height, width, 3), ambient=zero, diffuse=zero, specular=zero,
                              coverage=covered.reshape(height, width), points=nan, normals=nan)

    # Straight through: front, back, then what lies beyond on the same line.
    p0 = o + t_near[covered, None] * d
    p1 = o + t_far[covered, None] * d
    front = _shade(p0, (p0 - center) / radius, d, lights, material, ambient)
    back = _shade(p1, (p1 - center) / radius, d, lights, material, ambient)
    straight = (1 - kt) * front + kt * ((1 - kt) * back + kt * _beyond(scene, p1, d, floor))

    # Refracted: bent at entry (1 -> n) and at exit (n -> 1).
    n0 = (p0 - center) / radius
    d1, tir_in = refract(d, n0, 1.0 / material.refractive_index)
    _, t_exit = _sphere_roots(p0, d1, center, radius)  # the far root; the near one is P0 itself (t ~ 0)
    q1 = p0 + t_exit[:, None] * d1
    n1 = (q1 - center) / radius
    d2, tir_out = refract(d1, -n1, material.refractive_index)
    inner = _shade(q1, n1, d1, lights, material, ambient)
    refracted = (1 - kt) * front + kt * ((1 - kt) * inner + kt * _beyond(scene, q1, d2, floor))
    return SphereReferences(straight=picture(straight), refracted=picture(refracted), center=center,
                            radius=radius, total_internal=int(tir_in.sum() + tir_out.sum()))


def _traced_reference(scene: Scene) -> ReferenceImage:
    """The float64 tracer's straight-through picture as a ReferenceImage (exact for planar polygons)."""
    traced = trace_refraction(scene, refraction=False)
    height, width = traced.coverage.shape
    nan = np.full((height, width, 3), np.nan)
    zero = np.zeros((height, width, 3))
    return ReferenceImage(rgb=np.array(traced.rgb), ambient=zero, diffuse=zero, specular=zero,
                          coverage=np.array(traced.coverage), points=nan, normals=nan)


def _traced_sphere_coverage(scene: Scene) -> np.ndarray:
    """Pixels whose primary ray meets the tessellated glass (the first surface), with the tracer's BVH."""
    from shadekit.shadows.rays import closest_hit, scene_bvh  # noqa: PLC0415 - as refraction imports it

    only_glass = Scene([scene.surfaces[0]], [], scene.camera, size=scene.size)
    origins, directions = primary_rays(scene)
    hits = closest_hit(scene_bvh(only_glass), origins, directions)
    width, height = scene.size
    return np.asarray(hits.hit).reshape(height, width)


# ----------------------------------------------------------------------------------------------
# The sweep
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class TransparencyRun(SweepRun):
    """One method at one tessellation level of one scene: its errors and its time.

    Attributes
    ----------
    scene : {"glass_sphere", "crossing_planes"}
    method : {"ordered", "painter", "traced", "ordered_vs_refracted"}
    reference : {"straight", "refracted", "traced_straight"}
        The exact picture compared with (see the module docstring).
    level : int
        UV-sphere segments (glass sphere) or strips per plane (crossing planes).
    triangles : int
        Of the transparent surface (the floor adds 128).
    pixels_compared, reference_only, mesh_only : int
        See :func:`shadekit.bench.accuracy.measure_errors`.
    rms_levels, max_levels : float
        RMS and largest RGB difference over the compared pixels and channels, 8-bit grey
        levels (linear RGB x 255).
    delta_e_over_1 : float
        Share (0 to 1) of the compared pixels with CIEDE2000 ΔE > 1.
    delta_e_mean, delta_e_max : float
    clipped_pixels : int
        Pixels with a channel outside [0, 1] in either picture (clipped for ΔE only).
    time_s : float
        Median wall time of the method's call, seconds (``ordered_vs_refracted``: the
        ordered render's, the same call).
    time_min_s : float
    times_s : tuple of float
        The timed repeats (the first call is not among them).
    first_call_s : float
    """

    scene: str
    method: str
    reference: str
    level: int
    triangles: int
    pixels_compared: int
    reference_only: int
    mesh_only: int
    rms_levels: float
    max_levels: float
    delta_e_over_1: float
    delta_e_mean: float
    delta_e_max: float
    clipped_pixels: int
    time_s: float
    time_min_s: float
    times_s: tuple[float, ...]
    first_call_s: float


@dataclass(frozen=True, eq=False)
class TransparencySweep:
    """The result of :func:`run_transparency_sweep`.

    Attributes
    ----------
    runs : tuple of TransparencyRun
    size : (W, H)
    repeats : int
    metadata : dict
        Scenes, definitions and machine, as written to the JSON file.
    csv_path, json_path, figure_path : pathlib.Path or None
    """

    runs: tuple[TransparencyRun, ...]
    size: tuple[int, int]
    repeats: int
    metadata: dict = field(default_factory=dict)
    csv_path: Path | None = None
    json_path: Path | None = None
    figure_path: Path | None = None

    @classmethod
    def read_json(cls, path) -> TransparencySweep:
        """The sweep written to ``transparency.json`` (to redraw or compare)."""
        path = Path(path)
        document = json.loads(path.read_text())
        return cls(runs=runs_from_json(document["runs"], TransparencyRun), size=tuple(document["size"]), repeats=int(document["repeats"]),
                   metadata=document, json_path=path)

    def of(self, method: str, scene: str = "glass_sphere") -> list[TransparencyRun]:
        """The runs of one method on one scene, coarsest level first."""
        return sorted((r for r in self.runs if r.method == method and r.scene == scene), key=lambda r: r.level)

    def table(self) -> str:
        """The results as a fixed-width text table (grey levels, %, ms)."""
        header = (f"{'scene':15} {'method':20} {'ref.':9} {'level':>5} {'triangles':>9} {'RMS':>8} {'max':>7} "
                  f"{'dE>1 %':>7} {'time ms':>8} {'silh.':>6}")
        lines = [header, "-" * len(header)]
        for run in sorted(self.runs, key=lambda r: (r.scene != "glass_sphere", r.scene, METHODS.index(r.method),
                                                   r.level)):
            lines.append(f"{run.scene:15} {run.method:20} {run.reference:9} {run.level:5d} {run.triangles:9d} "
                         f"{run.rms_levels:8.3f} {run.max_levels:7.1f} {100 * run.delta_e_over_1:7.2f} "
                         f"{1000 * run.time_s:8.1f} {run.reference_only + run.mesh_only:6d}")
        return "\n".join(lines)


def _time_methods(scene, methods, repeats, bar, label):
    """:func:`shadekit.bench.records.time_calls` of each method on ``scene``."""
    return time_calls({method: (lambda method=method: _CALLS[method](scene)) for method in methods},
                       repeats, bar, label)


def _run(scene_name, method, level, triangles, errors, timing):
    _, first, times = timing
    return TransparencyRun(
        scene=scene_name, method=method, reference=("traced_straight" if scene_name == "crossing_planes"
                                                    else REFERENCE_OF[method]),
        level=level, triangles=triangles, pixels_compared=errors["pixels_compared"],
        reference_only=errors["reference_only"], mesh_only=errors["mesh_only"],
        rms_levels=255 * errors["rms"], max_levels=255 * errors["max"], delta_e_over_1=errors["delta_e_over_1"],
        delta_e_mean=errors["delta_e_mean"], delta_e_max=errors["delta_e_max"],
        clipped_pixels=errors["clipped_pixels"], time_s=float(np.median(times)), time_min_s=float(min(times)),
        times_s=tuple(times), first_call_s=first)


def _levels(values, name, minimum):
    if isinstance(values, (int, np.integer)):
        raise TypeError(f"{name} must be a sequence of ints, got {values!r}")
    values = tuple(as_count(v, f"{name}[...]", minimum=minimum) for v in values)
    if not values:
        raise ValueError(f"{name} must hold at least one level, got none")
    return values


SPHERE_METHODS, PLANE_METHODS = ("ordered", "painter", "traced"), ("ordered", "painter")
_WARM: list = []


def _warm_up() -> None:
    """numba's compile or cache load for every method, once per process."""
    if not _WARM:
        warm_up = glass_sphere(size=(24, 24), resolution=8)
        for method in SPHERE_METHODS:
            _CALLS[method](warm_up)
        _WARM.append(True)


def _task(function, arguments):
    """One sweep task on a Dask worker: warm up there first, no progress bar."""
    _warm_up()
    return function(*arguments, Progress(1, enabled=False))


def _sphere_level(level, size, references, repeats, bar) -> list:
    """The runs of one glass-sphere tessellation level."""
    scene = glass_sphere(size=size, resolution=level)
    bar.update(f"sphere {level} setup")
    triangles = len(scene.surfaces[0].prepared.triangles)
    timed = _time_methods(scene, SPHERE_METHODS, repeats, bar, f"sphere {level}")
    ordered = timed["ordered"][0]
    glass_covered = (np.asarray(ordered.layers.surface_id) == 0).any(axis=0)
    painter_covered = (np.asarray(timed["painter"][0].layers.surface_id) == 0).any(axis=0)
    traced_covered = _traced_sphere_coverage(scene)
    comparisons = {
        "ordered": (ordered.rgb, glass_covered, references.straight),
        "painter": (timed["painter"][0].rgb, painter_covered, references.straight),
        "traced": (timed["traced"][0].rgb, traced_covered, references.refracted),
        "ordered_vs_refracted": (ordered.rgb, glass_covered, references.refracted),
    }
    runs = []
    for method in METHODS:
        rgb, covered, reference = comparisons[method]
        errors = measure_errors(rgb, covered, reference)
        runs.append(_run("glass_sphere", method, level, triangles, errors,
                         timed["ordered" if method == "ordered_vs_refracted" else method]))
    return runs


def _plane_level(level, size, plane_reference, repeats, bar) -> list:
    """The runs of one crossing-planes tessellation level."""
    scene = crossing_planes(size=size, resolution=level)
    triangles = len(scene.surfaces[0].prepared.triangles)
    timed = _time_methods(scene, PLANE_METHODS, repeats, bar, f"planes {level}")
    runs = []
    for method in PLANE_METHODS:
        frame = timed[method][0]
        errors = measure_errors(frame.rgb, np.asarray(frame.layer_count) > 0, plane_reference)
        runs.append(_run("crossing_planes", method, level, triangles, errors, timed[method]))
    return runs


def run_transparency_sweep(out_dir, *, levels=DEFAULT_LEVELS, plane_levels=DEFAULT_PLANE_LEVELS,
                           size: tuple[int, int] = DEFAULT_SIZE, repeats: int = 5, progress: bool = True,
                           figure: bool = True, stream=None, workers: int | None = None,
                           scheduler: str | None = None) -> TransparencySweep:
    """Time ordered compositing, the painter's order and the refraction tracer against exact references.

    For each glass-sphere level (:func:`~shadekit.transparency.scenes.glass_sphere` with
    ``resolution=level``) the methods ``"ordered"``, ``"painter"`` and ``"traced"`` are
    each called once untimed, then ``repeats`` times, timed, round-robin; the last
    result is compared with :func:`sphere_references` (``"ordered"`` and
    ``"painter"`` with the straight-through picture, ``"traced"`` with the refracted
    one, and ``"ordered_vs_refracted"``: the ordered frame with the refracted one).
    For each crossing-planes level (``crossing_planes(resolution=level)``) ``"ordered"``
    and ``"painter"`` are timed the same way and compared with the float64 tracer
    straight through the planes (exact for planar polygons). Every method first runs
    once on a tiny scene, so numba's compile (or cache load) is never timed. Errors
    over the pixels the transparent surface covers in both pictures (see the module
    docstring).

    Parameters
    ----------
    out_dir : str, os.PathLike or None
        Directory for ``transparency.csv``, ``transparency.json`` and
        ``transparency_cost.png`` (created if missing); None writes nothing.
    levels : sequence of int, keyword-only
        UV-sphere segments per level, each >= 8 (``2 r (r - 2) + 2 r`` triangles:
        default 96 to 130 048).
    plane_levels : sequence of int, keyword-only
        Strips per crossing plane, each >= 1 (``4 r`` triangles); empty is not allowed.
    size : (W, H), keyword-only
        Image size in pixels (both scenes).
    repeats : int, keyword-only
        Timed calls per method and level, >= 1.
    progress : bool, keyword-only
        Draw a text progress bar on ``stream`` (stderr when None).
    figure : bool, keyword-only
        Write the figure (:func:`plot_transparency`) when ``out_dir`` is given.
    stream : file-like or None, keyword-only
    workers : int or None, keyword-only
        Run the levels on a new local Dask cluster of this many single-threaded worker
        processes (:func:`shadekit.distributed.task_runner`); the rows are the serial
        run's (timings aside).
    scheduler : str or None, keyword-only
        Run the levels on the existing Dask cluster at this address instead.

    Returns
    -------
    TransparencySweep
        ``runs`` (one :class:`TransparencyRun` per scene, level and method), ``table()``,
        ``of(method, scene)`` and the written paths.

    Examples
    --------
    >>> sweep = run_transparency_sweep(None, levels=(8, 32), plane_levels=(1,), size=(48, 48), repeats=1,
    ...                                progress=False)
    >>> [run.method for run in sweep.runs[:4]]
    ['ordered', 'painter', 'traced', 'ordered_vs_refracted']
    >>> traced = sweep.of("traced")
    >>> bool(traced[1].rms_levels < traced[0].rms_levels)
    True
    >>> planes = {run.method: run.rms_levels for run in sweep.runs if run.scene == "crossing_planes"}
    >>> bool(planes["ordered"] < 0.1 < planes["painter"])
    True
    """
    levels = _levels(levels, "levels", 8)
    plane_levels = _levels(plane_levels, "plane_levels", 1)
    repeats = as_count(repeats, "repeats", minimum=1)
    for name, flag in (("progress", progress), ("figure", figure)):
        if not isinstance(flag, bool):
            raise TypeError(f"{name} must be a bool, got {flag!r}")
    out = None if out_dir is None else Path(out_dir)
    if out is not None and out.exists() and not out.is_dir():
        raise ValueError(f"out_dir must be a directory, got the file {str(out)!r}")

    sphere_methods, plane_methods = SPHERE_METHODS, PLANE_METHODS
    steps = 1 + len(levels) * (1 + len(sphere_methods) * (1 + repeats)) + len(plane_methods) * len(plane_levels) * (
        1 + repeats)
    bar = Progress(steps, stream=stream, enabled=progress)
    first_scene = glass_sphere(size=size, resolution=levels[0])  # validates size
    check_scene(first_scene, layers=True)  # the memory budget, before any layer list (shadekit.limits)
    serial = workers is None and scheduler is None
    if serial:
        _warm_up()  # numba's compile or cache load, before anything is timed
    bar.update("warm-up")

    # The analytic sphere is the same at every level (checked by _fit_sphere).
    references = sphere_references(first_scene)
    plane_reference = _traced_reference(crossing_planes(size=size, resolution=1))
    tasks = [(_sphere_level, (level, size, references, repeats)) for level in levels]
    tasks += [(_plane_level, (level, size, plane_reference, repeats)) for level in plane_levels]
    runs = []
    if serial:
        for function, arguments in tasks:
            runs += function(*arguments, bar)
    else:  # one task per level on Dask workers; rows in the serial order
        sphere_steps, plane_steps = 1 + len(sphere_methods) * (1 + repeats), len(plane_methods) * (1 + repeats)
        with task_runner(workers, scheduler) as run:
            def done(i):
                bar.skip(sphere_steps if i < len(levels) else plane_steps, f"task {i + 1}/{len(tasks)}")

            for task_runs in run(_task, tasks, on_done=done):
                runs += task_runs

    sphere_scene = first_scene
    metadata = {
        "experiment": "transparency accuracy against time (shadekit.bench.transparency)",
        "size": list(sphere_scene.size),
        "repeats": repeats,
        "scenes": {
            "glass_sphere": {
                "builder": "shadekit.transparency.scenes.glass_sphere(size, resolution=level)",
                "sphere": {"center": references.center.tolist(), "radius": references.radius,
                           "material": asdict(sphere_scene.surfaces[0].material)},
                "floor": "checker_floor(z=0, extent=2.5, squares=8), opaque",
                "camera": asdict(sphere_scene.camera), "lights": [asdict(light) for light in sphere_scene.lights],
                "background": list(sphere_scene.background),
                "reference_pixels": int(references.straight.coverage.sum()),
                "reference_total_internal": references.total_internal,
            },
            "crossing_planes": {
                "builder": "shadekit.transparency.scenes.crossing_planes(size=size, resolution=level)",
                "reference_pixels": int(plane_reference.coverage.sum()),
            },
        },
        "definitions": {
            "straight": "analytic sphere and floor, float64, rays unbent: (1-kt) I(front) + kt ((1-kt) I(back) "
                        "+ kt I(floor or background)), illuminate() with the analytic normal toward the ray, V = -d",
            "refracted": "the same with Snell's law at entry (1 -> n) and exit (n -> 1) with the analytic normal",
            "traced_straight": "trace_refraction(crossing_planes(resolution=1), refraction=False): float64 ray "
                               "tracer through the planar triangles, exact for planes",
            "ordered": "render_transparent(scene, 'phong', order='depth')",
            "painter": "render_transparent(scene, 'phong', order='painter')",
            "traced": "trace_refraction(scene, model='phong'): BVH build included in its time",
            "ordered_vs_refracted": "the ordered frame against the refracted reference (time: the ordered render)",
            "pixels_compared": "pixels the transparent surface covers in both the result and the reference",
            "rms_levels, max_levels": "RMS / max |result - reference| over compared pixels and channels, "
                                      "linear RGB x 255 (8-bit grey levels)",
            "delta_e_over_1": "share of compared pixels with CIEDE2000 > 1 (shadekit.bench.accuracy.delta_e_2000)",
            "time_s": f"median of {repeats} timed calls after one untimed first call; numba compile excluded",
        },
        "machine": machine(),
        "runs": [asdict(run) for run in runs],
    }
    csv_path = json_path = figure_path = None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        csv_path, json_path = out / "transparency.csv", out / "transparency.json"
        with csv_path.open("w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=[f.name for f in fields(TransparencyRun)])
            writer.writeheader()
            for run in runs:
                writer.writerow(run.as_row())
        json_path.write_text(json.dumps(json_safe(metadata), indent=2, allow_nan=False) + "\n")
    sweep = TransparencySweep(runs=tuple(runs), size=sphere_scene.size, repeats=repeats, metadata=metadata,
                              csv_path=csv_path, json_path=json_path)
    if out is not None and figure:
        figure_path = out / "transparency_cost.png"
        plot_transparency(sweep, figure_path)
        sweep = replace(sweep, figure_path=figure_path)
    return sweep


# ----------------------------------------------------------------------------------------------
# The figure
# ----------------------------------------------------------------------------------------------

#: Colour, marker, line style and label of each method in the figure.
METHOD_STYLE = {
    "ordered": ("#1f77b4", "o", "-", "ordered (depth) compositing vs straight-through exact"),
    "painter": ("#d62728", "s", "-", "painter's order vs straight-through exact"),
    "traced": ("#2ca02c", "^", "-", "refraction ray tracer vs refracted exact"),
    "ordered_vs_refracted": ("#1f77b4", "o", "--", "ordered compositing vs refracted exact (ignores refraction)"),
}
#: Errors below this (grey levels) are drawn at it on the log axes (exact up to float32 rounding).
_FLOOR = 1e-3


def plot_transparency(sweep: TransparencySweep, path=None, *, dpi: int = 80):
    """Error against time, log-log, one curve per method, and the convergence with tessellation.

    Parameters
    ----------
    sweep : TransparencySweep
    path : str, os.PathLike or None
        Write a PNG there if given.
    dpi : int, keyword-only

    Returns
    -------
    matplotlib.figure.Figure
        Four panels: glass sphere RMS error (grey levels) against median time
        (log-log, every curve's points labelled with triangle counts where the
        labels do not collide, horizontal bars from the fastest to the slowest timed
        repeat); the share of
        its pixels with ΔE00 > 1 against time (log time, symmetric log share, so that
        0 shows); its RMS error against the sphere's triangle count (log-log); the
        crossing planes' RMS error against time, ordered and painter's, labelled
        the same way (errors below 1e-3 grey levels, i.e. exact up to float32
        rounding, drawn at 1e-3). One legend under the panels.

    Examples
    --------
    >>> sweep = run_transparency_sweep(None, levels=(8, 16), plane_levels=(1, 2), size=(32, 32), repeats=1,
    ...                                progress=False)
    >>> len(plot_transparency(sweep).axes)
    4
    """
    from matplotlib.figure import Figure  # noqa: PLC0415
    from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullFormatter  # noqa: PLC0415

    if not isinstance(sweep, TransparencySweep):
        raise TypeError(f"sweep must be a TransparencySweep, got {type(sweep).__name__}")
    from shadekit.plots.labels import agg_renderer, annotate_points  # noqa: PLC0415

    figure = Figure(figsize=(13, 10), dpi=dpi, layout="constrained")
    (rms_axes, share_axes), (size_axes, planes_axes) = figure.subplots(2, 2)
    rms_axes.set(xscale="log", yscale="log")
    planes_axes.set(xscale="log", yscale="log")
    share_axes.set_xscale("log")

    def spread(runs):  # fastest to slowest timed repeat, round the median, ms
        return np.array([[r.time_s - min(r.times_s or (r.time_s,)), max(r.times_s or (r.time_s,)) - r.time_s]
                         for r in runs]).T * 1000

    bars = dict(capsize=2, elinewidth=0.8)
    labelled = {"rms": [], "planes": []}
    for method in METHODS:
        runs = sweep.of(method)
        if not runs:
            continue
        colour, marker, style, label = METHOD_STYLE[method]
        times = np.array([r.time_s for r in runs]) * 1000
        rms = np.maximum([r.rms_levels for r in runs], _FLOOR)
        triangles = [r.triangles for r in runs]
        face = "white" if style == "--" else colour
        rms_axes.errorbar(times, rms, xerr=spread(runs), marker=marker, ls=style, color=colour, mfc=face, label=label,
                          **bars)
        share_axes.errorbar(times, [100 * r.delta_e_over_1 for r in runs], xerr=spread(runs), marker=marker, ls=style,
                            color=colour, mfc=face, label=label, **bars)
        size_axes.loglog(triangles, rms, marker=marker, ls=style, color=colour, mfc=face, label=label)
        labelled["rms"].append((times, rms, triangles, colour))
    for method in ("painter", "ordered"):
        runs = sweep.of(method, "crossing_planes")
        if not runs:
            continue
        colour, marker, _, _ = METHOD_STYLE[method]
        times = np.array([r.time_s for r in runs]) * 1000
        rms = np.maximum([r.rms_levels for r in runs], _FLOOR)
        label = {"ordered": "crossing planes: ordered (depth) compositing",
                 "painter": "crossing planes: painter's order"}[method]
        planes_axes.errorbar(times, rms, xerr=spread(runs), marker=marker, color=colour, label=label, **bars)
        labelled["planes"].append((times, rms, [r.triangles for r in runs], colour))
    triangles = np.array(sorted({r.triangles for r in sweep.runs if r.scene == "glass_sphere"}), dtype=float)
    if len(triangles) > 1:
        for order, style, method in ((1, ":", "traced"), (2, "-.", "ordered")):
            first = sweep.of(method)[:1]
            if not first or not first[0].triangles == triangles[0]:
                continue
            size_axes.loglog(triangles, first[0].rms_levels * (triangles / triangles[0]) ** (-order / 2), style,
                             color="0.5", lw=1, label=f"∝ h{'²' if order == 2 else ''} (h ∝ triangles^-1/2)")
    rms_axes.set(xlabel="median time (ms)", ylabel="RMS RGB error (8-bit grey levels)",
                 title="glass sphere over a checker floor: RMS error against time")
    share_axes.set(xlabel="median time (ms)", ylabel="pixels with CIEDE2000 ΔE > 1 (%)",
                   title="glass sphere: visibly wrong pixels against time")
    size_axes.set(xlabel="sphere triangles", ylabel="RMS RGB error (8-bit grey levels)",
                  title="glass sphere: convergence with tessellation")
    planes_axes.set(xlabel="median time (ms)", ylabel="RMS RGB error (8-bit grey levels)",
                    title="interpenetrating planes: RMS error against time")
    share_axes.set_yscale("symlog", linthresh=0.01, linscale=0.5)
    share_axes.set_ylim(bottom=0, top=100)
    share_axes.yaxis.set_major_locator(FixedLocator([0, 0.01, 0.1, 1, 10, 100]))
    share_axes.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    share_axes.yaxis.set_minor_formatter(NullFormatter())
    for axes in (rms_axes, share_axes, planes_axes):  # readable time ticks: 70, 100, 150, 200, 300 ... ms
        axes.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 1.5, 2.0, 3.0, 5.0, 7.0)))
        axes.xaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
        axes.xaxis.set_minor_formatter(NullFormatter())
    for axes in (rms_axes, share_axes, size_axes, planes_axes):
        axes.grid(True, which="both", alpha=0.3)
    # One legend below the panels (no legend over a curve): the sphere's methods, slopes, the planes' two.
    handles, names = size_axes.get_legend_handles_labels()
    more, more_names = planes_axes.get_legend_handles_labels()
    figure.legend(handles + more, names + more_names, loc="outside lower center", ncols=3, fontsize=9,
                  title=f"horizontal bars: fastest to slowest of the timed repeats; labels: triangles; "
                        f"errors < {_FLOOR:g} grey levels drawn at {_FLOOR:g}", title_fontsize=9)
    width, height = sweep.size
    calls = f"{sweep.repeats} call{'s' if sweep.repeats != 1 else ''}"
    figure.suptitle(f"Transparency: accuracy against time, {width}x{height} px, Phong per fragment; time = median "
                    f"of {calls}, first call (numba compile) excluded;\nerrors over the pixels the "
                    "transparent surface covers in both pictures (silhouette pixels excluded)", fontsize=10)
    # Every curve's points labelled with their triangle counts, where no label overlaps another or a marker.
    renderer = agg_renderer(figure)
    for axes, curves in ((rms_axes, labelled["rms"]), (planes_axes, labelled["planes"])):
        if not curves:
            continue
        markers = np.vstack([axes.transData.transform(np.c_[t, e]) for t, e, _, _ in curves])
        taken = []
        for times, rms, triangles, colour in curves:
            annotate_points(axes, times, rms, [f"{n:,}" for n in triangles], renderer=renderer, taken=taken,
                            obstacles=markers, color=colour)
    if path is not None:
        figure.savefig(path, dpi=dpi)
    return figure
