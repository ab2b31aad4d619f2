"""What accuracy each shading model buys for its time, against an exact reference.

The test surface is an ellipsoid, not a sphere: on a sphere with exact vertex normals
the interpolated normal is proportional to the interpolated position, so Phong
shading comes out exact and hides its error (ARCHITECTURE.md). On an ellipsoid
``(x/a)^2 + (y/b)^2 + (z/c)^2 = 1`` the outward normal is known at every point,
``N ∝ (x/a^2, y/b^2, z/c^2)``, and unit normals interpolated across a facet are not.

The experiment, per tessellation level and shading model:

1. :func:`ellipsoid_mesh` tessellates the ellipsoid on a latitude-longitude grid of
   its parameters, vertices exactly on the surface, each with its exact analytic unit
   normal as the mesh's point normals (so Gouraud and Phong start from exact normals
   at the vertices; flat shading uses the face normals shadekit computes);
2. :func:`shadekit.pipeline.render` draws it (``"flat"``, ``"gouraud"``,
   ``"phong"``), timed: the median of a few repeats, the first call excluded (it
   carries numba's compile or cache load; it is recorded separately);
3. :func:`reference_render` computes the exact picture: each pixel's ray, from the
   eye through the pixel centre with the scene camera's own matrices, is
   intersected with the analytic ellipsoid in float64, and
   :func:`shadekit.lighting.illuminate` (the float64 model) is evaluated at the hit
   point with the analytic normal and ``V = normalize(eye - P)``;
4. :func:`measure_errors` compares the two over the pixels both cover: RMS and
   maximum of the RGB difference, and the share of pixels with CIEDE2000
   ``ΔE > 1`` (:func:`delta_e_2000`). Silhouette pixels covered by only one of
   the two pictures are *not* in those statistics (there is no pair of colours to
   compare); they are counted separately (``reference_only``, ``mesh_only``): they
   measure the outline's error, which is the tessellation's, not the shading model's.

:func:`run_accuracy_sweep` runs the whole grid and writes CSV, JSON and the
error-against-time figure (:func:`plot_accuracy`).
"""

from __future__ import annotations

import csv
import functools
import json
import math
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path

import numpy as np
import pyvista as pv

from shadekit.bench.records import Progress, SweepRun, as_count, json_safe, machine, runs_from_json, time_calls
from shadekit.distributed import task_runner
from shadekit.geometry.camera import pixel_ray_ends
from shadekit.lighting import illuminate, view_vectors
from shadekit.limits import check_scene
from shadekit.scene import Camera, Material, PointLight, Scene, Surface
from shadekit.shading.fragment import MODELS
from shadekit.pipeline import render

__all__ = [
    "DEFAULT_LEVELS", "DEFAULT_SIZE", "AccuracyRun", "AccuracySweep", "Ellipsoid", "ReferenceImage",
    "accuracy_scene", "delta_e_2000", "ellipsoid_mesh", "measure_errors", "pixel_rays", "plot_accuracy",
    "reference_render", "run_accuracy_sweep",
]

#: Tessellation levels of the default sweep: latitude bands of :func:`ellipsoid_mesh`
#: (``4 n (n - 1)`` triangles: 120 to about 590 000).
DEFAULT_LEVELS = (6, 12, 24, 48, 96, 192, 384)
#: Image size (W, H) of the default sweep.
DEFAULT_SIZE = (640, 480)
#: The CIEDE2000 threshold of the ``delta_e_over_1`` share: about one just noticeable difference.
DELTA_E_THRESHOLD = 1.0


# ----------------------------------------------------------------------------------------------
# The analytic surface
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Ellipsoid:
    """An axis-aligned ellipsoid ``sum(((p - center) / semi_axes)^2) = 1``, world frame.

    Parameters
    ----------
    semi_axes : array_like, shape (3,)
        ``(a, b, c)`` along world x, y, z, world units, each > 0.
    center : array_like, shape (3,)
        World position of the centre.

    Examples
    --------
    >>> e = Ellipsoid((2.0, 1.0, 0.5))
    >>> e.normals([[2.0, 0, 0], [0, 0, -0.5]]).tolist()
    [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]
    >>> e.intersect([[5.0, 0, 0]], [[-1.0, 0, 0]]).tolist()  # ray from x = 5 toward the centre
    [3.0]
    """

    semi_axes: tuple[float, float, float] = (1.5, 1.0, 0.7)
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def __post_init__(self):
        axes = np.asarray(self.semi_axes, dtype=float)
        if axes.shape != (3,) or not np.all(np.isfinite(axes)) or not np.all(axes > 0):
            raise ValueError(f"semi_axes must be three finite values > 0, got {self.semi_axes!r}")
        center = np.asarray(self.center, dtype=float)
        if center.shape != (3,) or not np.all(np.isfinite(center)):
            raise ValueError(f"center must be three finite values, got {self.center!r}")
        object.__setattr__(self, "semi_axes", tuple(float(x) for x in axes))
        object.__setattr__(self, "center", tuple(float(x) for x in center))

    def point(self, polar, azimuth) -> np.ndarray:
        """Surface points of parameters ``polar`` in [0, pi] (from +z) and ``azimuth`` (radians).

        Parameters
        ----------
        polar, azimuth : array_like
            Radians; broadcast together.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            ``p = center + (a sin(polar) cos(azimuth), b sin(polar) sin(azimuth), c cos(polar))``;
            shape: the broadcast of the two arguments, plus (3,).
        """
        polar, azimuth = np.broadcast_arrays(np.asarray(polar, float), np.asarray(azimuth, float))
        unit = np.stack([np.sin(polar) * np.cos(azimuth), np.sin(polar) * np.sin(azimuth), np.cos(polar)], axis=-1)
        return np.asarray(self.center) + unit * np.asarray(self.semi_axes)

    def normals(self, points) -> np.ndarray:
        """Outward unit normals ``normalize((p - center) / semi_axes^2)`` at ``points``.

        Parameters
        ----------
        points : array_like, shape (..., 3)
            World frame.

        Returns
        -------
        numpy.ndarray, shape (..., 3)
            Exact for points on the surface; for other points, the normal of the
            concentric, similar ellipsoid through them.
        """
        gradient = (np.asarray(points, dtype=float) - np.asarray(self.center)) / np.square(self.semi_axes)
        return gradient / np.linalg.norm(gradient, axis=-1, keepdims=True)

    def roots(self, origins, directions) -> tuple[np.ndarray, np.ndarray]:
        """Both ray parameters where ``origin + t * direction`` meets the surface, smaller first.

        Parameters
        ----------
        origins, directions : array_like, shape (..., 3)
            World frame, float64; directions need not be unit (t is in their units).

        Returns
        -------
        t_near, t_far : numpy.ndarray, shape (...)
            The roots of the ray's quadratic ``A t^2 + 2 B t + C = 0`` in the
            ellipsoid's scaled frame, computed in the cancellation-free form
            ``q = -(B + sign(B) sqrt(B^2 - AC))``, ``t = q / A, C / q``; NaN where
            the line misses the surface. Negative roots are behind the origin.
        """
        axes = np.asarray(self.semi_axes)
        o = (np.asarray(origins, dtype=float) - np.asarray(self.center)) / axes
        d = np.asarray(directions, dtype=float) / axes
        A = np.sum(d * d, axis=-1)
        B = np.sum(o * d, axis=-1)
        C = np.sum(o * o, axis=-1) - 1.0
        discriminant = B * B - A * C
        hit = (discriminant >= 0) & (A > 0)
        root = np.sqrt(np.where(hit, discriminant, 0.0))
        q = -(B + np.copysign(root, B))
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = q / A, C / q
        near, far = np.minimum(t1, t2), np.maximum(t1, t2)
        return np.where(hit, near, np.nan), np.where(hit, far, np.nan)

    def first_visible(self, origins, directions, depth0, slope, near: float, far: float) -> np.ndarray:
        """Ray parameter of the first hit in front of the eye and inside the clipping range, NaN if none.

        Parameters
        ----------
        origins, directions : array_like, shape (..., 3)
            As for :meth:`roots`.
        depth0, slope : array_like, shape (...)
            Depth along the view direction is ``depth0 + t * slope``.
        near, far : float
            The clipping range (depths).

        Returns
        -------
        numpy.ndarray, shape (...)
        """
        t_near, t_far = self.roots(origins, directions)
        # A root is seen if in front of the eye and inside the clipping range (NaN compares False).
        near_visible, far_visible = ((t >= 0) & (depth0 + t * slope >= near) & (depth0 + t * slope <= far)
                                     for t in (t_near, t_far))
        return np.where(near_visible, t_near, np.where(far_visible, t_far, np.nan))

    def intersect(self, origins, directions) -> np.ndarray:
        """Ray parameter ``t >= 0`` of the first hit, NaN where the ray misses (see :meth:`roots`).

        Parameters
        ----------
        origins, directions : array_like, shape (..., 3)
            World frame, as for :meth:`roots`.

        Returns
        -------
        numpy.ndarray, shape (...)
            The smaller root, or the larger one from an origin inside.
        """
        near, far = self.roots(origins, directions)
        t = np.where(near >= 0, near, far)
        return np.where(t >= 0, t, np.nan)


def ellipsoid_mesh(n_lat: int, ellipsoid: Ellipsoid = Ellipsoid(), *, n_lon: int | None = None) -> pv.PolyData:
    """Tessellate an ellipsoid on its parameter grid, with exact analytic vertex normals.

    Vertices at polar angles ``pi k / n_lat`` (k = 0 .. n_lat, one vertex at each
    pole) and azimuths ``2 pi j / n_lon``, exactly on the surface. Quads are split
    along one diagonal; the pole caps are fans. Triangles are wound outward
    (counter-clockwise seen from outside): ``2 n_lon (n_lat - 1)`` of them.

    Parameters
    ----------
    n_lat : int
        Latitude bands, >= 2.
    ellipsoid : Ellipsoid
    n_lon : int or None, keyword-only
        Longitude segments, >= 3; ``2 * n_lat`` when None (near-square facets at the equator).

    Returns
    -------
    pyvista.PolyData
        float64 points; point data ``"Normals"`` (active normals): the exact outward unit normals.

    Examples
    --------
    >>> mesh = ellipsoid_mesh(4)
    >>> mesh.n_points, mesh.n_cells
    (26, 48)
    >>> e = Ellipsoid()
    >>> bool(np.allclose(((mesh.points / e.semi_axes) ** 2).sum(axis=1), 1))
    True
    """
    n_lat = as_count(n_lat, "n_lat", minimum=2)
    n_lon = 2 * n_lat if n_lon is None else as_count(n_lon, "n_lon", minimum=3)
    if not isinstance(ellipsoid, Ellipsoid):
        raise TypeError(f"ellipsoid must be an Ellipsoid, got {type(ellipsoid).__name__}")
    polar = np.pi * np.arange(1, n_lat) / n_lat
    azimuth = 2 * np.pi * np.arange(n_lon) / n_lon
    rings = ellipsoid.point(polar[:, None], azimuth[None, :]).reshape(-1, 3)
    north, south = ellipsoid.point(0.0, 0.0), ellipsoid.point(np.pi, 0.0)
    points = np.vstack([north, rings, south])
    south_index = len(points) - 1

    def ring(k, j):  # vertex index of ring k (0-based, polar[k]) and azimuth j (wraps)
        return 1 + k * n_lon + np.mod(j, n_lon)

    j = np.arange(n_lon)
    triangles = [np.stack([np.zeros(n_lon, int), ring(0, j), ring(0, j + 1)], axis=1)]
    for k in range(n_lat - 2):
        a, b, c, d = ring(k, j), ring(k + 1, j), ring(k + 1, j + 1), ring(k, j + 1)
        triangles += [np.stack([a, b, c], axis=1), np.stack([a, c, d], axis=1)]
    last = n_lat - 2
    triangles.append(np.stack([np.full(n_lon, south_index), ring(last, j + 1), ring(last, j)], axis=1))
    triangles = np.vstack(triangles)
    faces = np.hstack([np.full((len(triangles), 1), 3), triangles]).ravel()
    mesh = pv.PolyData(points, faces=faces)
    mesh.point_data["Normals"] = ellipsoid.normals(points)
    mesh.point_data.active_normals_name = "Normals"
    return mesh


# ----------------------------------------------------------------------------------------------
# The scene and its exact reference
# ----------------------------------------------------------------------------------------------

#: The sweep's material: unsaturated everywhere (ambient + diffuse + specular < 1), with a highlight.
ACCURACY_MATERIAL = Material(color=(0.9, 0.55, 0.3), ka=0.12, kd=0.6, ks=0.45, shininess=40)
#: The sweep's light: a point light, up and to the left of the eye, attenuated, not clamped (VTK's rule).
ACCURACY_LIGHT = PointLight(position=(-1.0, 3.5, 3.0), intensity=1.35, attenuation=(1.0, 0.05, 0.02), clamp=False)
#: The sweep's camera: perspective, oblique, a fixed clipping range (the same projection at every level).
ACCURACY_CAMERA = Camera(position=(2.6, 2.0, 4.4), focal_point=(0.0, 0.0, 0.0), view_up=(0, 1, 0),
                         view_angle=32.0, clipping_range=(1.0, 20.0))


def accuracy_scene(n_lat: int, *, size: tuple[int, int] = DEFAULT_SIZE, ellipsoid: Ellipsoid = Ellipsoid(),
                   n_lon: int | None = None) -> Scene:
    """The sweep's scene: the tessellated ellipsoid, one point light with a highlight, a perspective eye.

    Parameters
    ----------
    n_lat : int
        Tessellation level (latitude bands of :func:`ellipsoid_mesh`), >= 2.
    size : (W, H), keyword-only
        Image size in pixels.
    ellipsoid : Ellipsoid, keyword-only
    n_lon : int or None, keyword-only
        Longitude segments (``2 * n_lat`` when None).

    Returns
    -------
    Scene
        One surface (:data:`ACCURACY_MATERIAL`, the mesh's exact point normals),
        :data:`ACCURACY_LIGHT`, :data:`ACCURACY_CAMERA`, ambient (1, 1, 1), black background.

    Examples
    --------
    >>> scene = accuracy_scene(8, size=(64, 48))
    >>> len(scene.surfaces[0].prepared.triangles), scene.surfaces[0].prepared.report.normals_source
    (224, 'given')
    """
    mesh = ellipsoid_mesh(n_lat, ellipsoid, n_lon=n_lon)
    surface = Surface(mesh, ACCURACY_MATERIAL, name=f"ellipsoid n_lat={n_lat}")
    return Scene([surface], [ACCURACY_LIGHT], ACCURACY_CAMERA, ambient=(1.0, 1.0, 1.0), size=size)


@dataclass(frozen=True, eq=False)
class ReferenceImage:
    """The exact picture of the analytic surface, per pixel (H, W), row 0 at the top.

    Attributes
    ----------
    rgb : (H, W, 3) float64
        Linear RGB, unclamped; the scene's background where uncovered.
    ambient, diffuse, specular : (H, W, 3) float64
        The model's terms, 0 where uncovered.
    coverage : (H, W) bool
        The pixel centre's ray hits the surface within the clipping range.
    points : (H, W, 3) float64
        World hit points, NaN where uncovered.
    normals : (H, W, 3) float64
        Analytic unit normals at the hit points, turned toward the eye (two-sided, as
        :func:`~shadekit.pipeline.render` lights back faces); NaN where uncovered.
    """

    rgb: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    coverage: np.ndarray
    points: np.ndarray
    normals: np.ndarray


def pixel_rays(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """World rays through every pixel centre, with the scene camera's own matrices.

    Pixel ``(row, col)`` has its centre at window ``x = col + 1/2``, ``y = row + 1/2``
    from the top (OpenGL's half-integer centres), i.e. NDC
    ``(2x / W - 1, 1 - 2y / H)``; the NDC point on the near plane is taken back to
    world coordinates with the inverse of ``projection @ view`` (float64), by
    :func:`shadekit.geometry.camera.pixel_ray_ends`.

    Parameters
    ----------
    scene : Scene
        Its camera and size.

    Returns
    -------
    origins, directions : numpy.ndarray, shape (H, W, 3)
        World frame. Perspective: every origin is the eye, directions end on the
        near plane (not unit). Parallel: origins on the near plane, directions the
        unit view direction.

    Examples
    --------
    >>> from shadekit.scene import Camera, Scene, Surface
    >>> import pyvista as pv
    >>> scene = Scene([Surface(pv.Sphere())], [], Camera((0, 0, 5), clipping_range=(1, 10)), size=(3, 3))
    >>> origins, directions = pixel_rays(scene)
    >>> directions[1, 1].round(12).tolist()  # the centre pixel looks along the view direction
    [0.0, 0.0, -1.0]
    """
    camera = scene.camera
    on_near, _ = pixel_ray_ends(camera.view_matrix(), camera.projection_matrix(scene.aspect, scene.clipping_range()),
                                scene.size)
    if camera.parallel:
        directions = np.broadcast_to(np.asarray(camera.direction), on_near.shape).copy()
        return on_near, directions
    origins = np.broadcast_to(np.asarray(camera.position, dtype=float), on_near.shape).copy()
    return origins, on_near - origins


def reference_render(scene: Scene, ellipsoid: Ellipsoid = Ellipsoid()) -> ReferenceImage:
    """The exact picture of ``ellipsoid`` lit as ``scene``'s first surface, by ray casting in float64.

    Each pixel centre's ray (:func:`pixel_rays`) is intersected with the analytic
    ellipsoid (:meth:`Ellipsoid.roots`); the nearer root in front of the eye and
    within the camera's clipping range is the visible hit, else the farther one. At each hit the float64 reference
    model :func:`shadekit.lighting.illuminate` is evaluated with the analytic unit
    normal (turned toward the eye where it faces away, VTK's two-sided rule, which
    only matters for an eye inside), ``V = normalize(eye - P)`` (constant for a
    parallel camera), the scene's lights, ambient and the first surface's material.
    The scene's meshes themselves are not used.

    Parameters
    ----------
    scene : Scene
        Camera, size, lights, ambient, background and ``surfaces[0].material``.
    ellipsoid : Ellipsoid
        Or any analytic surface with the same ``first_visible`` and ``normals``
        (e.g. :class:`shadekit.bench.budget.Torus`).

    Returns
    -------
    ReferenceImage

    Examples
    --------
    >>> reference = reference_render(accuracy_scene(4, size=(64, 48)))
    >>> reference.rgb.shape, int(reference.coverage.sum()) > 500
    ((48, 64, 3), True)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not (callable(getattr(ellipsoid, "first_visible", None)) and callable(getattr(ellipsoid, "normals", None))):
        raise TypeError(f"ellipsoid must be an Ellipsoid (or an analytic surface with first_visible and normals), "
                        f"got {type(ellipsoid).__name__}")
    width, height = scene.size
    camera = scene.camera
    near, far = scene.clipping_range()
    origins, directions = pixel_rays(scene)
    view_direction = np.asarray(camera.direction)
    # Depth along the view direction is affine in t: depth(t) = depth0 + t * slope.
    depth0 = (origins - np.asarray(camera.position)) @ view_direction
    slope = directions @ view_direction
    t = ellipsoid.first_visible(origins, directions, depth0, slope, near, far)
    coverage = np.isfinite(t)
    points = np.full((height, width, 3), np.nan)
    normals = np.full((height, width, 3), np.nan)
    hit_points = origins[coverage] + t[coverage][:, None] * directions[coverage]
    hit_normals = ellipsoid.normals(hit_points)
    V = view_vectors(hit_points, camera)
    facing = np.sum(hit_normals * V, axis=-1)
    hit_normals = np.where((facing < 0)[:, None], -hit_normals, hit_normals)
    points[coverage], normals[coverage] = hit_points, hit_normals
    material = scene.surfaces[0].material
    lit = illuminate(hit_points, hit_normals, V, scene.lights, material, scene.ambient)
    terms = []
    for term in (lit.ambient, lit.diffuse, lit.specular):
        image = np.zeros((height, width, 3))
        image[coverage] = term
        terms.append(image)
    rgb = terms[0] + terms[1] + terms[2]
    rgb[~coverage] = scene.background
    return ReferenceImage(rgb=rgb, ambient=terms[0], diffuse=terms[1], specular=terms[2], coverage=coverage,
                          points=points, normals=normals)


# ----------------------------------------------------------------------------------------------
# Error measures
# ----------------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=1)
def _colour():
    """colour-science, imported once without its SciPy usage warning or its print options."""
    from shadekit.colors.spectrum import _import_colour  # noqa: PLC0415

    return _import_colour()


def delta_e_2000(rgb_a, rgb_b) -> np.ndarray:
    """CIEDE2000 colour difference of linear sRGB colours, via colour-science.

    Both colours are clipped to [0, 1] (a display cannot show more; values outside
    would leave the sRGB gamut), converted linear sRGB -> CIE XYZ with the sRGB
    primaries and D65 white (``colour.RGB_to_XYZ(..., "sRGB")``, no decoding: the
    input is already linear), XYZ -> CIE L*a*b* relative to D65
    (``colour.XYZ_to_Lab``), and compared with ``colour.delta_E(..., method="CIE 2000")``.

    Parameters
    ----------
    rgb_a, rgb_b : array_like, shape (..., 3)
        Linear RGB, nominally in [0, 1].

    Returns
    -------
    numpy.ndarray, shape (...)
        ΔE00; about 1 is a just noticeable difference.

    Examples
    --------
    >>> float(delta_e_2000([0.5, 0.5, 0.5], [0.5, 0.5, 0.5]))
    0.0
    >>> bool(delta_e_2000([0.18, 0.18, 0.18], [0.19, 0.18, 0.18]) > 1)
    True
    """
    colour = _colour()
    srgb = colour.RGB_COLOURSPACES["sRGB"]
    labs = []
    for rgb in (rgb_a, rgb_b):
        rgb = np.clip(np.asarray(rgb, dtype=float), 0.0, 1.0)
        xyz = colour.RGB_to_XYZ(rgb, srgb, apply_cctf_decoding=False)
        labs.append(colour.XYZ_to_Lab(xyz, srgb.whitepoint))
    return np.asarray(colour.delta_E(labs[0], labs[1], method="CIE 2000"), dtype=float)


def measure_errors(rgb, coverage, reference: ReferenceImage) -> dict:
    """Compare a rendered picture with the exact reference.

    Parameters
    ----------
    rgb : array_like, shape (H, W, 3)
        Linear RGB of the picture under test (e.g. ``Frame.rgb``).
    coverage : array_like, shape (H, W), bool
        Pixels the picture covers.
    reference : ReferenceImage
        Of the same size.

    Returns
    -------
    dict
        ``pixels_compared``: pixels covered by both; ``reference_only`` /
        ``mesh_only``: silhouette pixels covered by one only (left out of every
        other statistic); over the compared pixels, with the difference
        ``e = rgb - reference.rgb`` in linear RGB units (x 255 for 8-bit grey levels):
        ``rms = sqrt(mean(e^2))`` over pixels and channels, ``max = max |e|`` over
        pixels and channels, ``delta_e_over_1`` the share of pixels with CIEDE2000
        ΔE > 1, ``delta_e_mean``, ``delta_e_max``, and ``clipped_pixels``, how many
        pixels had a channel outside [0, 1] in either picture (clipped for ΔE only).

    Examples
    --------
    >>> reference = reference_render(accuracy_scene(4, size=(32, 24)))
    >>> errors = measure_errors(reference.rgb, reference.coverage, reference)
    >>> errors["rms"], errors["delta_e_over_1"], errors["reference_only"]
    (0.0, 0.0, 0)
    """
    rgb = np.asarray(rgb, dtype=float)
    coverage = np.asarray(coverage, dtype=bool)
    if rgb.shape != reference.rgb.shape:
        raise ValueError(f"rgb must have the reference's shape {reference.rgb.shape}, got {rgb.shape}")
    if coverage.shape != reference.coverage.shape:
        raise ValueError(f"coverage must have shape {reference.coverage.shape}, got {coverage.shape}")
    both = coverage & reference.coverage
    ours, exact = rgb[both], reference.rgb[both]
    difference = ours - exact
    result = {
        "pixels_compared": int(both.sum()),
        "reference_only": int(np.sum(reference.coverage & ~coverage)),
        "mesh_only": int(np.sum(coverage & ~reference.coverage)),
    }
    if difference.size == 0:
        return result | {"rms": math.nan, "max": math.nan, "delta_e_over_1": math.nan, "delta_e_mean": math.nan,
                         "delta_e_max": math.nan, "clipped_pixels": 0}
    delta_e = delta_e_2000(ours, exact)
    clipped = np.any((ours < 0) | (ours > 1) | (exact < 0) | (exact > 1), axis=-1)
    return result | {
        "rms": float(np.sqrt(np.mean(difference ** 2))),
        "max": float(np.abs(difference).max()),
        "delta_e_over_1": float(np.mean(delta_e > DELTA_E_THRESHOLD)),
        "delta_e_mean": float(delta_e.mean()),
        "delta_e_max": float(delta_e.max()),
        "clipped_pixels": int(clipped.sum()),
    }


# ----------------------------------------------------------------------------------------------
# The sweep
# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class AccuracyRun(SweepRun):
    """One tessellation level rendered with one model: its errors and its time.

    Attributes
    ----------
    model : {"flat", "gouraud", "phong"}
    n_lat, n_lon : int
        Tessellation (latitude bands, longitude segments).
    triangles, vertices : int
    pixels_compared, reference_only, mesh_only : int
        See :func:`measure_errors`.
    rms, max : float
        RGB difference to the reference over the compared pixels, linear RGB units.
    delta_e_over_1 : float
        Share (0 to 1) of the compared pixels with CIEDE2000 ΔE > 1.
    delta_e_mean, delta_e_max : float
    clipped_pixels : int
    time_s : float
        Median wall time of ``render(scene, model)``, seconds, over ``times_s``.
    time_min_s : float
        The fastest of ``times_s`` (less sensitive to load from other processes).
    times_s : tuple of float
        The timed repeats (the first call is not among them).
    first_call_s : float
        The first, untimed-for-the-median call: includes numba's compile or cache load
        for the first run of a process.
    """

    model: str
    n_lat: int
    n_lon: int
    triangles: int
    vertices: int
    pixels_compared: int
    reference_only: int
    mesh_only: int
    rms: float
    max: float
    delta_e_over_1: float
    delta_e_mean: float
    delta_e_max: float
    clipped_pixels: int
    time_s: float
    time_min_s: float
    times_s: tuple[float, ...]
    first_call_s: float


@dataclass(frozen=True, eq=False)
class AccuracySweep:
    """The result of :func:`run_accuracy_sweep`.

    Attributes
    ----------
    runs : tuple of AccuracyRun
        Level-major, models in the order given.
    size : (W, H)
    repeats : int
    metadata : dict
        Scene, definitions and machine, as written to the JSON file.
    csv_path, json_path, figure_path : pathlib.Path or None
        Where the results were written (None when not written).
    """

    runs: tuple[AccuracyRun, ...]
    size: tuple[int, int]
    repeats: int
    metadata: dict = field(default_factory=dict)
    csv_path: Path | None = None
    json_path: Path | None = None
    figure_path: Path | None = None

    @classmethod
    def read_json(cls, path) -> AccuracySweep:
        """The sweep written to ``accuracy.json`` by :func:`run_accuracy_sweep` (to redraw or compare).

        Parameters
        ----------
        path : str or path-like
            The JSON file.

        Returns
        -------
        AccuracySweep

        Examples
        --------
        >>> import tempfile
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     sweep = run_accuracy_sweep(folder, levels=(3,), size=(24, 18), repeats=1, progress=False,
        ...                                figure=False)
        ...     again = AccuracySweep.read_json(sweep.json_path)
        >>> again.runs == sweep.runs
        True
        """
        path = Path(path)
        document = json.loads(path.read_text())
        return cls(runs=runs_from_json(document["runs"], AccuracyRun), size=tuple(document["scene"]["size"]), repeats=int(document["repeats"]),
                   metadata=document, json_path=path)

    def of(self, model: str) -> list[AccuracyRun]:
        """The runs of one model, coarsest level first.

        Parameters
        ----------
        model : {"flat", "gouraud", "phong"}

        Returns
        -------
        list of AccuracyRun
        """
        return sorted((run for run in self.runs if run.model == model), key=lambda run: run.triangles)

    def table(self) -> str:
        """The results as a fixed-width text table (RMS and max x 255 = 8-bit grey levels)."""
        header = (f"{'model':8} {'n_lat':>5} {'triangles':>9} {'RMS':>8} {'max':>8} {'RMS/255':>8} "
                  f"{'max/255':>8} {'dE>1 %':>7} {'time ms':>8} {'silh.':>6}")
        lines = [header, "-" * len(header)]
        for run in sorted(self.runs, key=lambda r: (MODELS.index(r.model), r.triangles)):
            lines.append(
                f"{run.model:8} {run.n_lat:5d} {run.triangles:9d} {run.rms:8.5f} {run.max:8.5f} "
                f"{run.rms * 255:8.3f} {run.max * 255:8.2f} {100 * run.delta_e_over_1:7.2f} "
                f"{1000 * run.time_s:8.2f} {run.reference_only + run.mesh_only:6d}")
        return "\n".join(lines)


def _time_renders(scene: Scene, models, repeats: int, bar: Progress, label: str) -> dict:
    """:func:`time_calls` of ``render(scene, model)`` for each model."""
    return time_calls({model: (lambda model=model: render(scene, model)) for model in models}, repeats, bar, label)


def _accuracy_level(n_lat, size, ellipsoid, models, repeats, reference, bar=None) -> list:
    """The runs of one tessellation level (a task: here, or on a Dask worker)."""
    if bar is None:  # on a worker: compile or load the kernels before anything is timed (once per process)
        _warm_up(ellipsoid, models)
        bar = Progress(1, enabled=False)
    scene = accuracy_scene(n_lat, size=size, ellipsoid=ellipsoid)
    prepared = scene.surfaces[0].prepared
    timed = _time_renders(scene, models, repeats, bar, f"n_lat={n_lat}")
    runs = []
    for model in models:
        frame, first, times = timed[model]
        errors = measure_errors(frame.rgb, frame.coverage, reference)
        runs.append(AccuracyRun(
            model=model, n_lat=n_lat, n_lon=2 * n_lat, triangles=len(prepared.triangles),
            vertices=len(prepared.points), time_s=float(np.median(times)), time_min_s=float(min(times)),
            times_s=tuple(times),
            first_call_s=first, **errors))
    return runs


_WARM: set = set()


def _warm_up(ellipsoid, models) -> None:
    """numba's compile or cache load for ``models``, once per process."""
    for model in models:
        if model not in _WARM:
            render(accuracy_scene(4, size=(32, 24), ellipsoid=ellipsoid), model)
            _WARM.add(model)


def run_accuracy_sweep(out_dir, *, levels=DEFAULT_LEVELS, size: tuple[int, int] = DEFAULT_SIZE,
                       models=MODELS, repeats: int = 5, ellipsoid: Ellipsoid = Ellipsoid(),
                       progress: bool = True, figure: bool = True, stream=None, workers: int | None = None,
                       scheduler: str | None = None) -> AccuracySweep:
    """Sweep tessellation levels x shading models against the exact reference; write CSV, JSON, figure.

    Every model first renders a tiny scene once (numba's compile, or its load from
    the on-disk cache, happens there). Then for each level of :func:`ellipsoid_mesh`
    (its :func:`accuracy_scene`) and each model, ``render(scene, model)`` is called once untimed (numba's compile or cache
    load stays out of the timing; the duration is kept as ``first_call_s``), then
    ``repeats`` times, timed with ``time.perf_counter``; the median is ``time_s``.
    The timed calls of one level alternate between the models, so load from other
    processes during the sweep is shared fairly among them.
    The time is the whole render (rasterization and shading) of an already prepared
    mesh; tessellation and mesh preparation are not timed. The last frame is
    compared with one :func:`reference_render` of the analytic ellipsoid
    (:func:`measure_errors`).

    Parameters
    ----------
    out_dir : str, os.PathLike or None
        Directory for ``accuracy.csv``, ``accuracy.json`` and ``accuracy_vs_time.png``
        (created if missing); None writes nothing.
    levels : sequence of int, keyword-only
        Latitude bands per level, each >= 2 (``4 n (n - 1)`` triangles); default
        :data:`DEFAULT_LEVELS` (7 levels, 120 to 589 056 triangles).
    size : (W, H), keyword-only
        Image size in pixels; default :data:`DEFAULT_SIZE`.
    models : sequence of {"flat", "gouraud", "phong"}, keyword-only
    repeats : int, keyword-only
        Timed calls per run, >= 1.
    ellipsoid : Ellipsoid, keyword-only
    progress : bool, keyword-only
        Draw a text progress bar on ``stream``.
    figure : bool, keyword-only
        Write the figure (:func:`plot_accuracy`) when ``out_dir`` is given.
    stream : file-like or None, keyword-only
        Where the progress bar goes; ``sys.stderr`` when None.
    workers : int or None, keyword-only
        Run on a new local Dask cluster of this many single-threaded worker processes
        (:func:`shadekit.distributed.task_runner`), one task per level and model, the
        finest levels first; the rows are the serial run's (timings aside; a task times
        its one model, so the models of a level no longer alternate).
    scheduler : str or None, keyword-only
        Run the levels on the existing Dask cluster at this address instead.

    Returns
    -------
    AccuracySweep
        ``runs`` (one :class:`AccuracyRun` per level and model), the written paths,
        and ``table()`` for a text summary.

    Examples
    --------
    >>> sweep = run_accuracy_sweep(None, levels=(4, 8), size=(48, 36), repeats=1, progress=False)
    >>> [(run.model, run.triangles) for run in sweep.runs[:3]]
    [('flat', 48), ('gouraud', 48), ('phong', 48)]
    >>> sweep.of("phong")[1].rms < sweep.of("phong")[0].rms
    True
    """
    if isinstance(levels, (int, np.integer)):
        raise TypeError(f"levels must be a sequence of ints, got {levels!r}")
    levels = tuple(as_count(level, "levels[...]", minimum=2) for level in levels)
    if not levels:
        raise ValueError("levels must hold at least one tessellation level, got none")
    models = (models,) if isinstance(models, str) else tuple(models)
    if not models:
        raise ValueError(f"models must hold at least one of {MODELS}, got none")
    for model in models:
        if model not in MODELS:
            raise ValueError(f"models must be among {MODELS}, got {model!r}")
    repeats = as_count(repeats, "repeats", minimum=1)
    for name, flag in (("progress", progress), ("figure", figure)):
        if not isinstance(flag, bool):
            raise TypeError(f"{name} must be a bool, got {flag!r}")
    out = None if out_dir is None else Path(out_dir)
    if out is not None and out.exists() and not out.is_dir():
        raise ValueError(f"out_dir must be a directory, got the file {str(out)!r}")

    bar = Progress(1 + len(levels) * len(models) * (1 + repeats), stream=stream, enabled=progress)
    reference_scene = accuracy_scene(levels[0], size=size, ellipsoid=ellipsoid)  # validates size
    check_scene(reference_scene)  # the memory budget, before the reference's rays (shadekit.limits)
    if workers is None and scheduler is None:
        _warm_up(ellipsoid, models)  # numba's compile or cache load, before anything is timed
    reference = reference_render(reference_scene, ellipsoid)
    bar.update("reference")
    runs = []
    if workers is None and scheduler is None:
        for n_lat in levels:
            runs += _accuracy_level(n_lat, size, ellipsoid, models, repeats, reference, bar)
    else:  # one task per level and model on Dask workers, the finest levels first; rows in the serial order
        pairs = sorted(((n_lat, model) for n_lat in levels for model in models), key=lambda pair: -pair[0])
        with task_runner(workers, scheduler) as run:
            tasks = [(n_lat, size, ellipsoid, (model,), repeats, reference) for n_lat, model in pairs]
            results = run(_accuracy_level, tasks,
                          on_done=lambda i: bar.skip(1 + repeats, f"n_lat={pairs[i][0]} {pairs[i][1]}"))
        by_pair = {pair: result for pair, result in zip(pairs, results)}
        for n_lat in levels:
            for model in models:
                runs += by_pair[n_lat, model]

    metadata = {
        "experiment": "shading accuracy against time on an analytic ellipsoid (shadekit.bench.accuracy)",
        "surface": {"kind": "ellipsoid", "semi_axes": ellipsoid.semi_axes, "center": ellipsoid.center,
                    "tessellation": "latitude-longitude grid of the parameters, n_lon = 2 n_lat, "
                                    "exact analytic unit normals at the vertices"},
        "scene": {"size": list(reference_scene.size), "material": asdict(ACCURACY_MATERIAL),
                  "light": asdict(ACCURACY_LIGHT), "camera": asdict(ACCURACY_CAMERA),
                  "ambient": list(reference_scene.ambient)},
        "definitions": {
            "reference": "per pixel centre, the eye ray intersected with the analytic ellipsoid in float64; "
                         "illuminate() there with the analytic normal and V = normalize(eye - P)",
            "pixels_compared": "pixels covered by both the render and the reference",
            "reference_only, mesh_only": "silhouette pixels covered by one only; excluded from every error",
            "rms": "sqrt(mean((rgb - reference)^2)) over compared pixels and channels, linear RGB",
            "max": "max |rgb - reference| over compared pixels and channels, linear RGB",
            "delta_e_over_1": "share of compared pixels with CIEDE2000 > 1 (colour-science), after clipping "
                              "linear RGB to [0, 1], linear sRGB -> XYZ -> Lab (D65)",
            "time_s": f"median of {repeats} timed render() calls after one untimed first call",
        },
        "reference_pixels": int(reference.coverage.sum()),
        "repeats": repeats,
        "machine": machine(),
        "runs": [asdict(run) for run in runs],
    }
    csv_path = json_path = figure_path = None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        csv_path, json_path = out / "accuracy.csv", out / "accuracy.json"
        with csv_path.open("w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=[f.name for f in fields(AccuracyRun)])
            writer.writeheader()
            for run in runs:
                writer.writerow(run.as_row())
        json_path.write_text(json.dumps(json_safe(metadata), indent=2, allow_nan=False) + "\n")
    sweep = AccuracySweep(runs=tuple(runs), size=reference_scene.size, repeats=repeats, metadata=metadata,
                          csv_path=csv_path, json_path=json_path)
    if out is not None and figure:
        figure_path = out / "accuracy_vs_time.png"
        plot_accuracy(sweep, figure_path)
        sweep = replace(sweep, figure_path=figure_path)
    return sweep


# ----------------------------------------------------------------------------------------------
# The figure
# ----------------------------------------------------------------------------------------------

#: One colour and marker per model in every figure.
MODEL_STYLE = {"flat": ("#1f77b4", "s"), "gouraud": ("#ff7f0e", "o"), "phong": ("#2ca02c", "^")}


def plot_accuracy(sweep: AccuracySweep, path=None, *, dpi: int = 100):
    """Error against time, one curve per model: RMS (log-log), ΔE > 1 share, and RMS against triangles.

    Parameters
    ----------
    sweep : AccuracySweep
    path : str, os.PathLike or None
        Write a PNG there if given.
    dpi : int, keyword-only

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: RMS RGB error against median render time (log-log; the
        points of every curve labelled with their triangle counts where the
        labels do not collide; horizontal bars from the fastest to the slowest
        timed repeat); the share of pixels with
        ΔE00 > 1 against time (log time; the share on a symmetric log scale,
        linear below 0.01 %, so that 0 shows); RMS against triangle count (log-log)
        with the slopes of first- and second-order convergence (error ∝ h and
        ∝ h^2, h ∝ triangles^-1/2) for reference.

    Examples
    --------
    >>> sweep = run_accuracy_sweep(None, levels=(4, 8), size=(48, 36), repeats=1, progress=False)
    >>> len(plot_accuracy(sweep).axes)
    3
    """
    from matplotlib.figure import Figure  # noqa: PLC0415 - no pyplot: no backend state, no GUI
    from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullFormatter  # noqa: PLC0415

    if not isinstance(sweep, AccuracySweep):
        raise TypeError(f"sweep must be an AccuracySweep, got {type(sweep).__name__}")
    from shadekit.plots.labels import agg_renderer, annotate_points  # noqa: PLC0415

    figure = Figure(figsize=(14, 5.2), dpi=dpi, layout="constrained")
    by_time, share, by_size = figure.subplots(1, 3)
    by_time.set(xscale="log", yscale="log")
    share.set_xscale("log")
    models = [m for m in MODELS if sweep.of(m)]
    labelled = []
    for model in models:
        runs = sweep.of(model)
        colour, marker = MODEL_STYLE[model]
        times = np.array([r.time_s for r in runs]) * 1000
        # The spread of the timed repeats (fastest to slowest) as horizontal bars round the median.
        spread = np.array([[r.time_s - min(r.times_s or (r.time_s,)), max(r.times_s or (r.time_s,)) - r.time_s]
                           for r in runs]).T * 1000
        rms = np.array([r.rms for r in runs]) * 255
        triangles = np.array([r.triangles for r in runs])
        label = {"flat": "flat", "gouraud": "Gouraud", "phong": "Phong"}[model]
        by_time.errorbar(times, rms, xerr=spread, marker=marker, color=colour, label=label, capsize=2, lw=1.4,
                         elinewidth=0.8)
        share.errorbar(times, [100 * r.delta_e_over_1 for r in runs], xerr=spread, marker=marker, color=colour,
                       label=label, capsize=2, lw=1.4, elinewidth=0.8)
        by_size.loglog(triangles, rms, marker=marker, color=colour, label=label)
        labelled.append((times, rms, triangles, colour))
    all_triangles = np.array(sorted({r.triangles for r in sweep.runs}), dtype=float)
    if len(all_triangles) > 1:
        anchor = max(r.rms for r in sweep.runs if r.triangles == all_triangles[0]) * 255
        for order, style in ((1, ":"), (2, "--")):
            by_size.loglog(all_triangles, anchor * (all_triangles / all_triangles[0]) ** (-order / 2), style,
                           color="0.5", lw=1, label=f"∝ h{'²' if order == 2 else ''}")
    width, height = sweep.size
    by_time.set(xlabel="median render time (ms)", ylabel="RMS RGB error (8-bit grey levels)",
                title="RMS error against time")
    share.set(xlabel="median render time (ms)", ylabel="pixels with CIEDE2000 ΔE > 1 (%)",
              title="visible differences against time")
    by_size.set(xlabel="triangles", ylabel="RMS RGB error (8-bit grey levels)",
                title="convergence with tessellation")
    for axes in (by_time, share):  # readable time ticks: 20, 50, 100, 200 ... ms
        axes.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 3.0, 5.0)))
        axes.xaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
        axes.xaxis.set_minor_formatter(NullFormatter())
    for axes in (by_time, share, by_size):
        axes.grid(True, which="both", alpha=0.3)
    # One legend for the three panels, below them: no legend over a curve.
    handles, names = by_size.get_legend_handles_labels()
    figure.legend(handles, names, loc="outside lower center", ncols=len(names), fontsize=9,
                  title="horizontal bars: fastest to slowest of the timed repeats; labels: triangles",
                  title_fontsize=9)
    # Shares reach exactly 0 at fine levels: a symmetric log scale, linear below 0.01 %, shows them.
    share.set_yscale("symlog", linthresh=0.01, linscale=0.5)
    share.set_ylim(bottom=0, top=100)
    share.yaxis.set_major_locator(FixedLocator([0, 0.01, 0.1, 1, 10, 100]))
    share.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    share.yaxis.set_minor_formatter(NullFormatter())
    semi_axes = tuple(sweep.metadata.get("surface", {}).get("semi_axes", ()))
    figure.suptitle(f"Ellipsoid, semi-axes {semi_axes}, {width}x{height} px, "
                    f"exact per-pixel reference; time = median of {sweep.repeats} renders (first call excluded); "
                    "silhouette pixels excluded", fontsize=10)
    # Every curve's points labelled with their triangle counts, where no label overlaps another or a marker.
    renderer = agg_renderer(figure)
    markers = np.vstack([by_time.transData.transform(np.c_[t, e]) for t, e, _, _ in labelled])
    taken = []
    for times, rms, triangles, colour in labelled:
        annotate_points(by_time, times, rms, [f"{n:,}" for n in triangles], renderer=renderer, taken=taken,
                        obstacles=markers, color=colour)
    if path is not None:
        figure.savefig(path, dpi=dpi)
    return figure
