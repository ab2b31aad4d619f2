"""Does the accuracy budget choose well? ``render(scene, "auto", tolerance=...)`` against every fixed model.

Two analytic surfaces, each tessellated at several levels with exact vertex normals,
each rendered with flat, Gouraud, Phong and ``"auto"`` and compared with its exact
ray-cast picture (:func:`shadekit.bench.accuracy.reference_render`):

- the ellipsoid of ``shadekit bench accuracy`` (:func:`~shadekit.bench.accuracy.accuracy_scene`);
- a torus (:class:`Torus`): saddle regions of negative curvature beside convex ones, the
  classic test surface the sphere and the ellipsoid lack.

For each level: the RMS error of each model (8-bit grey levels), its median time, the
budget's choice and estimates, and two checks: ``auto`` meets the tolerance wherever
some fixed model does, and its time is within a factor of the cheapest fixed model
that meets it (the render and the planning both timed).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pyvista as pv

from shadekit.bench.accuracy import ACCURACY_CAMERA, ACCURACY_LIGHT, ACCURACY_MATERIAL, accuracy_scene, \
    measure_errors, reference_render
from shadekit.bench.records import Progress, as_count, time_calls
from shadekit.pipeline import render
from shadekit.plan import plan as make_plan
from shadekit.scene import Scene, Surface

__all__ = ["Torus", "torus_mesh", "torus_scene", "BudgetRun", "budget_level", "run_budget_study",
           "DEFAULT_ELLIPSOID_LEVELS", "DEFAULT_TORUS_LEVELS", "FIXED_MODELS"]

#: Latitude bands of the ellipsoid levels (120 to about 590 000 triangles).
DEFAULT_ELLIPSOID_LEVELS = (6, 12, 24, 48, 96, 192, 384)
#: Tube segments of the torus levels (``4 n^2`` triangles: 256 to about 590 000).
DEFAULT_TORUS_LEVELS = (8, 16, 32, 64, 128, 192, 384)
FIXED_MODELS = ("flat", "gouraud", "phong")
_MARCH_STEPS = 256
_BISECTIONS = 80


@dataclass(frozen=True)
class Torus:
    """A torus about the z axis: ``(sqrt(x^2 + y^2) - R)^2 + z^2 = r^2``, world frame.

    Parameters
    ----------
    major : float
        R, the distance from the axis to the tube's centre, > minor.
    minor : float
        r, the tube's radius, > 0.

    Examples
    --------
    >>> torus = Torus(1.0, 0.4)
    >>> torus.normals([[1.4, 0.0, 0.0], [1.0, 0.0, 0.4]]).round(12).tolist()
    [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    >>> t = torus.first_visible(np.array([[3.0, 0, 0]]), np.array([[-1.0, 0, 0]]), np.zeros(1), np.ones(1), 0.0, 10.0)
    >>> round(float(t[0]), 12)
    1.6
    """

    major: float = 1.0
    minor: float = 0.45

    def __post_init__(self):
        if not (math.isfinite(self.major) and math.isfinite(self.minor) and 0 < self.minor < self.major):
            raise ValueError(f"need 0 < minor < major (finite), got major={self.major!r}, minor={self.minor!r}")

    def point(self, u, v) -> np.ndarray:
        """Surface points at the angles ``u`` and ``v``.

        Parameters
        ----------
        u, v : array_like
            Radians about the z axis and about the tube; broadcast together.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
        """
        u, v = np.broadcast_arrays(np.asarray(u, float), np.asarray(v, float))
        ring = self.major + self.minor * np.cos(v)
        return np.stack([ring * np.cos(u), ring * np.sin(u), self.minor * np.sin(v)], axis=-1)

    def implicit(self, points) -> np.ndarray:
        """``(|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + y^2)``: negative inside the tube, 0 on the surface.

        Parameters
        ----------
        points : array_like, shape (..., 3)
            World frame.

        Returns
        -------
        numpy.ndarray, shape (...)
        """
        p = np.asarray(points, dtype=float)
        squared = np.sum(p * p, axis=-1)
        return (squared + self.major ** 2 - self.minor ** 2) ** 2 - 4 * self.major ** 2 * (p[..., 0] ** 2 + p[..., 1] ** 2)

    def normals(self, points) -> np.ndarray:
        """Outward unit normals: the implicit function's normalised gradient.

        Parameters
        ----------
        points : array_like, shape (..., 3)
            World frame, on the surface.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
        """
        p = np.asarray(points, dtype=float)
        squared = np.sum(p * p, axis=-1, keepdims=True)
        gradient = 4 * (squared + self.major ** 2 - self.minor ** 2) * p
        gradient[..., :2] -= 8 * self.major ** 2 * p[..., :2]
        return gradient / np.linalg.norm(gradient, axis=-1, keepdims=True)

    def first_visible(self, origins, directions, depth0, slope, near: float, far: float) -> np.ndarray:
        """Ray parameter of the first hit in front of the eye and inside the clipping range, NaN if none.

        The ray is marched through the torus's bounding sphere in 256 equal steps of the
        implicit function (a quartic in t), and the first sign change is bisected to
        float64 precision. A sliver thinner than a step at a grazing silhouette can be
        missed; those pixels lie on the outline, outside the error statistics.

        Parameters
        ----------
        origins, directions : array_like, shape (..., 3)
        depth0, slope : array_like, shape (...)
            Depth along the view direction is ``depth0 + t * slope``.
        near, far : float

        Returns
        -------
        numpy.ndarray, shape (...)
        """
        o = np.asarray(origins, dtype=float)
        d = np.asarray(directions, dtype=float)
        shape = o.shape[:-1]
        o, d = o.reshape(-1, 3), d.reshape(-1, 3)
        depth0, slope = np.broadcast_to(depth0, shape).ravel(), np.broadcast_to(slope, shape).ravel()
        radius = self.major + self.minor
        a = np.sum(d * d, axis=1)
        b = np.sum(o * d, axis=1)
        c = np.sum(o * o, axis=1) - radius ** 2
        disc = b * b - a * c
        meets = disc > 0
        root = np.sqrt(np.where(meets, disc, 0.0))
        t_lo, t_hi = (-b - root) / a, (-b + root) / a
        with np.errstate(divide="ignore", invalid="ignore"):
            clip_lo = np.where(slope > 0, (near - depth0) / slope, -np.inf)
            clip_hi = np.where(slope > 0, (far - depth0) / slope, np.inf)
        t_lo, t_hi = np.maximum(np.maximum(t_lo, clip_lo), 0.0), np.minimum(t_hi, clip_hi)
        t = np.full(len(o), np.nan)
        rays = np.flatnonzero(meets & (t_hi > t_lo))
        if rays.size == 0:
            return t.reshape(shape)
        steps = np.linspace(0.0, 1.0, _MARCH_STEPS + 1)
        for chunk in np.array_split(rays, max(1, rays.size // 4096)):
            ts = t_lo[chunk, None] + (t_hi - t_lo)[chunk, None] * steps[None, :]
            values = self.implicit(o[chunk, None, :] + ts[..., None] * d[chunk, None, :])
            inside = values <= 0
            found = inside.any(axis=1)
            first = np.argmax(inside, axis=1)
            mine = chunk[found]
            k = first[found]
            hi = ts[found, k]
            lo = ts[found, np.maximum(k - 1, 0)]
            for _ in range(_BISECTIONS):  # f(lo) > 0 >= f(hi)
                mid = 0.5 * (lo + hi)
                inner = self.implicit(o[mine] + mid[:, None] * d[mine]) <= 0
                hi, lo = np.where(inner, mid, hi), np.where(inner, lo, mid)
            t[mine] = hi
        return t.reshape(shape)


def torus_mesh(n: int, torus: Torus = Torus()) -> pv.PolyData:
    """Tessellate a torus on its (u, v) grid: ``2 n`` segments about the axis, ``n`` about the tube.

    Parameters
    ----------
    n : int
        Tube segments, >= 3; ``4 n^2`` triangles.
    torus : Torus

    Returns
    -------
    pyvista.PolyData
        Vertices exactly on the surface, point data ``"Normals"``: the exact outward unit normals.

    Examples
    --------
    >>> mesh = torus_mesh(4)
    >>> mesh.n_points, mesh.n_cells
    (32, 64)
    """
    n = as_count(n, "n", minimum=3)
    if not isinstance(torus, Torus):
        raise TypeError(f"torus must be a Torus, got {type(torus).__name__}")
    n_u, n_v = 2 * n, n
    u = 2 * np.pi * np.arange(n_u) / n_u
    v = 2 * np.pi * np.arange(n_v) / n_v
    points = torus.point(u[:, None], v[None, :]).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n_u), np.arange(n_v), indexing="ij")
    a = i * n_v + j
    b = ((i + 1) % n_u) * n_v + j
    c = ((i + 1) % n_u) * n_v + (j + 1) % n_v
    d = i * n_v + (j + 1) % n_v
    triangles = np.vstack([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    mesh = pv.PolyData(points, faces=np.hstack([np.full((len(triangles), 1), 3), triangles]).ravel())
    mesh.point_data["Normals"] = torus.normals(points)
    mesh.point_data.active_normals_name = "Normals"
    return mesh


def torus_scene(n: int, *, size=(640, 480), torus: Torus = Torus()) -> Scene:
    """The accuracy sweep's light, camera and material on a tessellated torus.

    Parameters
    ----------
    n : int
        Tube segments of :func:`torus_mesh`.
    size : (W, H), keyword-only
    torus : Torus, keyword-only

    Returns
    -------
    Scene

    Examples
    --------
    >>> torus_scene(8, size=(64, 48)).surfaces[0].prepared.report.normals_source
    'given'
    """
    surface = Surface(torus_mesh(n, torus), ACCURACY_MATERIAL, name=f"torus n={n}")
    return Scene([surface], [ACCURACY_LIGHT], ACCURACY_CAMERA, ambient=(1.0, 1.0, 1.0), size=size)


@dataclass(frozen=True)
class BudgetRun:
    """One surface at one tessellation level: every model's error and time, and the budget's choice.

    ``errors`` / ``times_s`` are keyed by ``"flat"``, ``"gouraud"``, ``"phong"`` and ``"auto"``
    (RMS 8-bit grey levels; median seconds, planning included for ``"auto"``).
    """

    surface: str
    level: int
    triangles: int
    tolerance: float
    chosen: str
    estimates: dict
    errors: dict
    times_s: dict

    @property
    def meeting(self) -> tuple[str, ...]:
        """The fixed models whose measured error is within the tolerance."""
        return tuple(m for m in FIXED_MODELS if self.errors[m] <= self.tolerance)

    @property
    def auto_meets(self) -> bool:
        """``auto``'s measured error is within the tolerance."""
        return self.errors["auto"] <= self.tolerance

    @property
    def cost_ratio(self) -> float:
        """auto's time over the cheapest fixed model that meets the tolerance (NaN if none does)."""
        if not self.meeting:
            return math.nan
        return self.times_s["auto"] / min(self.times_s[m] for m in self.meeting)

    def as_dict(self) -> dict:
        """JSON-ready form, with ``meeting``, ``auto_meets`` and ``cost_ratio``."""
        return asdict(self) | {"meeting": list(self.meeting), "auto_meets": self.auto_meets,
                               "cost_ratio": self.cost_ratio}


def budget_level(surface: str, level: int, *, size=(640, 480), tolerance: float = 1.0, repeats: int = 5,
                 bar: Progress | None = None) -> BudgetRun:
    """Render one level with every fixed model and ``"auto"``, measure errors and median times.

    Parameters
    ----------
    surface : {"ellipsoid", "torus"}
    level : int
        Latitude bands (ellipsoid) or tube segments (torus).
    size : (W, H), keyword-only
    tolerance : float, keyword-only
        The budget, 8-bit grey levels RMS.
    repeats : int, keyword-only
        Timed calls per model (after one untimed call), alternating between the models.
    bar : Progress, optional, keyword-only
        A progress bar to advance.

    Returns
    -------
    BudgetRun

    Examples
    --------
    >>> run = budget_level("ellipsoid", 24, size=(160, 120), repeats=1)
    >>> run.chosen, run.auto_meets
    ('phong', True)
    """
    if surface == "ellipsoid":
        scene, analytic = accuracy_scene(level, size=size), None
    elif surface == "torus":
        scene, analytic = torus_scene(level, size=size), Torus()
    else:
        raise ValueError(f"surface must be 'ellipsoid' or 'torus', got {surface!r}")
    reference = reference_render(scene) if analytic is None else reference_render(scene, analytic)
    calls = {m: (lambda m=m: render(scene, m)) for m in FIXED_MODELS}
    calls["auto"] = lambda: render(scene, "auto", tolerance=tolerance)
    timed = time_calls(calls, repeats, bar or Progress(1, enabled=False), f"{surface} {level}")
    errors, times = {}, {}
    for name, (frame, _, samples) in timed.items():
        errors[name] = measure_errors(frame.rgb, frame.coverage, reference)["rms"] * 255.0
        times[name] = float(np.median(samples))
    chosen = make_plan(scene, tolerance=tolerance).surfaces[0]
    return BudgetRun(surface, int(level), len(scene.surfaces[0].prepared.triangles), float(tolerance), chosen.model,
                     chosen.estimates["errors"], errors, times)


def run_budget_study(*, ellipsoid_levels=DEFAULT_ELLIPSOID_LEVELS, torus_levels=DEFAULT_TORUS_LEVELS,
                     size=(640, 480), tolerance: float = 1.0, repeats: int = 5, progress: bool = False
                     ) -> list[BudgetRun]:
    """:func:`budget_level` over both surfaces' levels (finest last).

    Parameters
    ----------
    ellipsoid_levels, torus_levels : sequence of int, keyword-only
        Latitude bands of the ellipsoid, tube segments of the torus.
    size : (W, H), keyword-only
    tolerance : float, keyword-only
    repeats : int, keyword-only
    progress : bool, keyword-only
        A progress bar on stderr.

    Returns
    -------
    list of BudgetRun

    Examples
    --------
    >>> runs = run_budget_study(ellipsoid_levels=(12,), torus_levels=(8,), size=(96, 72), repeats=1)
    >>> [run.surface for run in runs]
    ['ellipsoid', 'torus']
    """
    jobs = [("ellipsoid", n) for n in ellipsoid_levels] + [("torus", n) for n in torus_levels]
    bar = Progress(len(jobs) * 4 * (1 + repeats), enabled=progress)
    runs = [budget_level(surface, level, size=size, tolerance=tolerance, repeats=repeats, bar=bar)
            for surface, level in jobs]
    return runs
