"""Refraction: a float64 ray-traced reference with Snell's law and total internal reflection.

VTK cannot refract (no OSPRay in the wheel), and a rasterizer composites what lies on
the incident ray. This module traces rays instead, so what is seen through a glass
sphere is displaced as the course describes (``sin i / sin r = n2 / n1``). Rays are
cast with the shadow package's BVH and watertight ray/triangle test
(:func:`shadekit.shadows.rays.closest_hit`, float64) against the scene's own prepared
triangles, so the geometry is exactly what the rasterizer draws.

At every hit:

- the local colour ``I1`` is the course's model (:func:`shadekit.lighting.illuminate`)
  with ``V = -d`` (toward where the ray came from) and the normal the scene shades
  with (interpolated vertex normals for ``"phong"``, face normals for ``"flat"``),
  flipped to the side the ray arrives from (VTK's two-sided rule); no shadows;
- ``kt`` is the material's (linear), or Kay's from the view-space ``|Nz|`` of that
  normal, exactly as the rasterized compositing computes it;
- the colour is ``I = (1 - kt) I1 + kt I2``, ``I2`` what the continuing ray sees
  (transmission only: no Fresnel split, as in the course's model);
- the continuing ray: unchanged (refractive index 1, or ``refract=False``: the
  straight-through result, equal to the rasterized compositing), refracted by Snell's
  law, or reflected where ``sin t > 1`` (total internal reflection).

Inside / outside: a ray enters a surface when it meets the triangle's front (its
winding normal, outward on closed surfaces prepared by shadekit), so going from
index 1 into the material's ``n``; it leaves through a back face, from ``n`` to 1. The
space outside every surface has index 1; nested refracting objects are not
modelled (a ray inside one glass entering another takes ``n1 = 1``).

Numerics (ARCHITECTURE.md, "Translucency (measured)"): everything is float64 (float32
gives spurious total internal reflection at grazing entry); a continuing ray starts
off the surface by :func:`shadekit.shadows.rays.ray_offset`, on the side it travels
to (without it about half the inner rays re-hit their entry point), and every
segment ignores hits closer than that offset, so a ray given with its origin on a
surface does not hit that surface at ``t = 0``. Where interpolated normals bend a
refracted ray back to the side it came from (grazing rays on a coarse mesh), or a
reflected ray into the surface, the geometric normal is used instead.

Recursion cap: a path that reaches ``max_depth`` hits has its last hit treated as
opaque (its local colour gets the whole remaining weight) and is flagged in
``capped``; rays trapped by repeated total internal reflection end this way.
Measured on UV spheres of 24 to 128 segments (n = 1.5, 200 x 200 pixels, camera on
the axis): with interpolated normals no ray is totally reflected and every path has
at most 2 hits; with face normals the facets tilt exit angles past the critical
angle (900 to 4164 total reflections) and 120 to 492 paths reach a cap of 8.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shadekit._validate import as_choice, freeze
from shadekit.geometry.camera import pixel_ray_ends
from shadekit.lighting import illuminate
from shadekit.scene import Scene
from shadekit.shading.fragment import list_positions, surface_models
from shadekit.shadows.rays import closest_hit, ray_offset, scene_bvh
from shadekit.terms import scene_terms
from shadekit.transparency.kay import material_transmission, view_normal_z
from shadekit.transparency.transmission import light_visibility

__all__ = ["refract", "reflect", "primary_rays", "TracedRays", "TracedImage", "trace_rays", "trace_refraction",
           "RefractedLight", "refraction_pass", "MAX_DEPTH"]

#: Default cap on the number of surface hits along one path.
MAX_DEPTH = 8


def _unit_rows(value, name: str) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of xyz vectors, got {type(value).__name__}") from None
    if array.shape[-1:] != (3,):
        raise ValueError(f"{name} must have shape (..., 3), got {array.shape}")
    return array


def reflect(directions, normals) -> np.ndarray:
    """Mirror directions about normals: ``d - 2 (d · n) n``.

    Parameters
    ----------
    directions : array_like, shape (..., 3)
        Incoming ray directions (unit).
    normals : array_like, shape (..., 3)
        Unit normals (either side).

    Returns
    -------
    numpy.ndarray, shape (..., 3)

    Examples
    --------
    >>> reflect([0.6, 0, -0.8], [0, 0, 1]).tolist()
    [0.6, 0.0, 0.8]
    """
    d = _unit_rows(directions, "directions")
    n = _unit_rows(normals, "normals")
    return d - 2.0 * np.sum(d * n, axis=-1, keepdims=True) * n


def refract(directions, normals, eta) -> tuple[np.ndarray, np.ndarray]:
    """Snell's law: the transmitted direction, and where total internal reflection happens.

    With ``cos i = -d · n`` and ``eta = n1 / n2`` (index of the medium the ray leaves
    over the one it enters), ``sin^2 t = eta^2 (1 - cos^2 i)``; the transmitted unit
    direction is ``eta d + (eta cos i - cos t) n``, so ``sin i / sin t = n2 / n1``.

    Parameters
    ----------
    directions : array_like, shape (..., 3)
        Unit incoming directions.
    normals : array_like, shape (..., 3)
        Unit normals on the side the ray comes from (``d · n <= 0``).
    eta : float or array_like, shape (...)
        ``n1 / n2`` > 0.

    Returns
    -------
    transmitted : numpy.ndarray, shape (..., 3)
        Unit directions; where total internal reflection happens, the mirrored
        direction :func:`reflect` gives (all the light is reflected).
    total_internal : numpy.ndarray of bool, shape (...)
        ``sin^2 t > 1``.

    Examples
    --------
    Into glass (n = 1.5) at 30 degrees: ``sin t = sin 30 / 1.5``.

    >>> d = [np.sin(np.radians(30)), 0, -np.cos(np.radians(30))]
    >>> t, tir = refract(d, [0, 0, 1], 1 / 1.5)
    >>> round(float(t[0]), 6), round(float(np.sin(np.radians(30))) / 1.5, 6), bool(tir)
    (0.333333, 0.333333, False)
    >>> bool(refract([0.8, 0, -0.6], [0, 0, 1], 1.5)[1])  # leaving glass at 53 degrees: reflected
    True
    """
    d = _unit_rows(directions, "directions")
    n = _unit_rows(normals, "normals")
    eta = np.asarray(eta, dtype=np.float64)
    if np.any(~(eta > 0)):
        raise ValueError(f"eta must be > 0 (n1 / n2), got {eta!r}")
    cos_i = np.clip(-np.sum(d * n, axis=-1), -1.0, 1.0)
    sin2_t = eta * eta * np.maximum(0.0, 1.0 - cos_i * cos_i)
    total_internal = sin2_t > 1.0
    cos_t = np.sqrt(np.maximum(0.0, 1.0 - sin2_t))
    transmitted = eta[..., None] * d + (eta * cos_i - cos_t)[..., None] * n
    transmitted = np.where(total_internal[..., None], reflect(d, n), transmitted)
    length = np.linalg.norm(transmitted, axis=-1, keepdims=True)
    return transmitted / np.where(length > 0, length, 1.0), total_internal


def primary_rays(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """One ray per pixel centre, through the scene camera (VTK's matrices).

    Parameters
    ----------
    scene : Scene
        Its camera, size and clipping range.

    Returns
    -------
    origins, directions : numpy.ndarray, shape (H * W, 3)
        World frame, rows in image order (row 0 at the top); origins on the near
        plane, unit directions.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> origins, directions = primary_rays(default_scene((4, 3)))
    >>> origins.shape, bool(np.allclose(np.linalg.norm(directions, axis=1), 1))
    ((12, 3), True)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    camera = scene.camera
    near, far = pixel_ray_ends(camera.view_matrix(), camera.projection_matrix(scene.aspect, scene.clipping_range()),
                               scene.size)
    near, far = near.reshape(-1, 3), far.reshape(-1, 3)  # rows in image order
    directions = far - near
    return near, directions / np.linalg.norm(directions, axis=1, keepdims=True)


@dataclass(frozen=True, eq=False)
class TracedRays:
    """What each traced path saw.

    Attributes
    ----------
    rgb : (n, 3) float64
        Linear colour, unclamped.
    direction : (n, 3) float64
        Unit direction of the path's last segment (the escaping ray, for paths that left the scene).
    hits : (n,) int64
        Surface hits along the path.
    total_internal : (n,) int64
        Total internal reflections along the path.
    capped : (n,) bool
        The path reached ``max_depth`` hits; its last hit was taken as opaque.
    first_t : (n,) float64
        Distance to the first hit (inf where the ray missed everything).
    """

    rgb: np.ndarray
    direction: np.ndarray
    hits: np.ndarray
    total_internal: np.ndarray
    capped: np.ndarray
    first_t: np.ndarray

    def __post_init__(self):
        freeze(self)


def _hit_geometry(scene, bvh, triangle, barycentric, model):
    """Geometric (winding) and shading normals at hits: (k, 3) each, unit (shading 0 where undefined)."""
    geometric = bvh.face_normals[triangle]
    if model == "flat":
        return geometric, geometric.copy()
    corners = bvh.triangles[triangle]
    normals_all = np.concatenate([s.prepared.vertex_normals for s in scene.surfaces])
    shading = np.einsum("pk,pkd->pd", barycentric, normals_all[corners])
    length = np.linalg.norm(shading, axis=1, keepdims=True)
    shading = np.divide(shading, length, out=geometric.copy(), where=length > 0)
    return geometric, shading


def _continue_rays(point, d, shading, toward, entering, refractive_index, scale):
    """The ray that continues from each hit: straight on, refracted (Snell) or totally reflected.

    point, d : (k, 3) the hits and the arriving unit directions; shading : (k, 3) the
    shading normal flipped to the arriving side; toward : (k, 3) the geometric normal
    facing the ray; entering : (k,) bool; refractive_index : (k,) the surface's index
    (1: straight on). Returns the new origins (off the surface, on the side the ray
    travels to), the new unit directions and the (k,) total-internal-reflection flags.
    """
    new_direction = d.copy()
    tir = np.zeros(len(d), bool)
    bends = np.flatnonzero(refractive_index != 1.0)
    if bends.size:
        index_ratio = np.where(entering[bends], 1.0 / refractive_index[bends], refractive_index[bends])
        normal = shading[bends].copy()
        # A shading normal facing away from the ray (grazing, coarse mesh): use the face's.
        wrong_side = np.sum(d[bends] * normal, axis=1) >= 0
        normal[wrong_side] = toward[bends][wrong_side]
        bent, bent_tir = refract(d[bends], normal, index_ratio)
        # The new ray must leave on the side it travels to; else use the geometric normal.
        facing = np.sum(bent * toward[bends], axis=1)
        bad = np.where(bent_tir, facing <= 0, facing >= 0)
        if bad.any():
            bent[bad], bent_tir[bad] = refract(d[bends][bad], toward[bends][bad], index_ratio[bad])
        new_direction[bends] = bent
        tir[bends] = bent_tir
    reflected = np.sum(new_direction * toward, axis=1) > 0
    side = np.where(reflected[:, None], toward, -toward)
    origin = point + ray_offset(point, scale)[:, None] * side
    return origin, new_direction, tir


def _lit(scene, index, terms, point, normal, V, shadows, arriving, scale, model):
    """The local colour at traced hits: every light, or each light scaled by the share of it that arrives."""
    material = scene.surfaces[index].material
    if shadows is None or not scene.lights:
        return illuminate(point, normal, V, scene.lights, material, scene.ambient, terms=terms).rgb
    # Shadow rays start on the side the traced ray arrives from: back along it by far more
    # than the camera-side offset the visibility pass adds.
    seen = point - (1e3 * ray_offset(point, scale))[:, None] * arriving
    share, _ = light_visibility(scene, seen, method=shadows, model=model)
    rgb = illuminate(point, normal, V, [], material, scene.ambient, terms=terms).rgb
    direct = set(terms) - {"ambient"} if terms is not None else {"diffuse", "specular", "attenuation"}
    for row, light in enumerate(scene.lights):
        rgb = rgb + share[row][:, None] * illuminate(point, normal, V, [light], material, scene.ambient,
                                                     terms=direct).rgb
    return rgb


def trace_rays(scene: Scene, origins, directions, *, refraction: bool = True, max_depth: int = MAX_DEPTH,
               model: str = "phong", bvh=None, shadows: str | None = None) -> TracedRays:
    """Trace rays through the scene's transparent surfaces (see the module docstring).

    Parameters
    ----------
    scene : Scene
    origins : array_like, shape (n, 3)
        World frame. An origin on a surface is fine (hits within the start offset are ignored).
    directions : array_like, shape (n, 3)
        Non-zero (normalised here).
    refraction : bool, keyword-only
        Bend rays at surfaces with a refractive index other than 1 (Snell); False
        gives the straight-through result the rasterizer composites.
    max_depth : int, keyword-only
        Cap on surface hits per path, >= 1 (see the module docstring for the fallback).
    model : {"phong", "flat"}, keyword-only
        Normals for shading, Kay's kt and refraction: interpolated vertex normals or face normals.
    bvh : BVH, optional, keyword-only
        ``scene_bvh(scene)`` if the caller has it (built here otherwise).
    shadows : {"zpass", "zfail", "raycast"} or None, keyword-only
        Light the hits with each light scaled by the share of it that reaches them
        (the visibility pass: opaque casters by this method, kt per transparent
        crossing); None lights them unshadowed.

    Returns
    -------
    TracedRays

    Examples
    --------
    A ray through the centre of a glass sphere goes straight on; one off-centre is bent:

    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, Material, Surface
    >>> glass = Material(kt=0.9, refractive_index=1.5)
    >>> scene = Scene([Surface(pv.Sphere(theta_resolution=64, phi_resolution=64), glass)], [],
    ...               Camera((0, 0, 3)), size=(8, 8))
    >>> rays = trace_rays(scene, [[0, 0, 3], [0.2, 0, 3]], [[0, 0, -1], [0, 0, -1]])
    >>> rays.hits.tolist(), (rays.direction[0].round(6) + 0.0).tolist(), bool(rays.direction[1, 0] < -0.1)
    ([2, 2], [0.0, 0.0, -1.0], True)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    if not isinstance(refraction, bool):
        raise TypeError(f"refraction must be a bool, got {refraction!r}")
    if not isinstance(max_depth, (int, np.integer)) or isinstance(max_depth, bool) or max_depth < 1:
        raise ValueError(f"max_depth must be an integer >= 1, got {max_depth!r}")
    as_choice(model, "model", ("phong", "flat"))
    origins = _unit_rows(origins, "origins").reshape(-1, 3)
    directions = _unit_rows(directions, "directions").reshape(-1, 3)
    if origins.shape != directions.shape:
        raise ValueError(f"directions must have the shape of origins {origins.shape}, got {directions.shape}")
    length = np.linalg.norm(directions, axis=1)
    if np.any(~(length > 0)) or not np.isfinite(origins).all():
        raise ValueError("directions must be non-zero and origins finite")
    n = len(origins)
    bvh = scene_bvh(scene) if bvh is None else bvh
    view = scene.camera.view_matrix()
    surface_terms = scene_terms(scene)
    background = np.asarray(scene.background, dtype=np.float64)
    rgb = np.zeros((n, 3))
    weight = np.ones(n)
    position = origins.copy()
    direction = directions / length[:, None]
    hits = np.zeros(n, np.int64)
    total_internal = np.zeros(n, np.int64)
    capped = np.zeros(n, bool)
    first_t = np.full(n, np.inf)
    active = np.arange(n)
    for depth in range(max_depth):
        if active.size == 0:
            break
        o, d = position[active], direction[active]
        # Hits closer than the start offset are the surface the segment starts on.
        result = closest_hit(bvh, o, d, t_min=ray_offset(o, bvh.scale), t_max=np.inf)
        if depth == 0:
            first_t[active] = result.t
        missed = ~result.hit
        rgb[active[missed]] += weight[active[missed], None] * background
        keep = np.flatnonzero(result.hit)
        ray, o, d = active[keep], o[keep], d[keep]
        triangle, bary = result.triangle[keep], result.barycentric[keep]
        point = o + result.t[keep, None] * d
        surface_index, _ = bvh.locate(triangle)
        geometric, shading = _hit_geometry(scene, bvh, triangle, bary, model)
        entering = np.sum(d * geometric, axis=1) < 0
        toward = np.where(entering[:, None], geometric, -geometric)  # geometric normal facing the ray
        shading = np.where(entering[:, None], shading, -shading)  # VTK's two-sided rule
        hits[ray] += 1
        last = depth == max_depth - 1
        continuing = np.zeros(len(ray), bool)
        bend_index = np.ones(len(ray))  # refractive index of the surface hit; 1: straight on
        for index, surface in enumerate(scene.surfaces):
            mine = np.flatnonzero(surface_index == index)
            if mine.size == 0:
                continue
            material = surface.material
            local = _lit(scene, index, surface_terms[index].terms, point[mine], shading[mine], -d[mine], shadows,
                         d[mine], bvh.scale, model)
            kt = np.broadcast_to(material_transmission(material, view_normal_z(shading[mine], view)), mine.shape)
            if last:  # the recursion cap: the last hit is opaque (see the module docstring)
                kt = np.zeros(mine.shape)
                capped[ray[mine]] = material.transparent
            rgb[ray[mine]] += (weight[ray[mine]] * (1.0 - kt))[:, None] * local
            weight[ray[mine]] *= kt
            through = mine[kt > 0]
            continuing[through] = True
            if refraction and material.refracts:
                bend_index[through] = material.refractive_index
        go = np.flatnonzero(continuing)
        if go.size == 0:
            active = np.zeros(0, np.int64)
            break
        origin, new_direction, tir = _continue_rays(point[go], d[go], shading[go], toward[go], entering[go],
                                                    bend_index[go], bvh.scale)
        total_internal[ray[go[tir]]] += 1
        position[ray[go]] = origin
        direction[ray[go]] = new_direction
        active = ray[go]
    return TracedRays(rgb=rgb, direction=direction, hits=hits, total_internal=total_internal, capped=capped,
                      first_t=first_t)


@dataclass(frozen=True, eq=False)
class TracedImage:
    """A ray-traced picture of a transparent scene.

    Attributes
    ----------
    rgb : (H, W, 3) float64
        Linear colour, row 0 at the top, unclamped.
    hits, total_internal : (H, W) int64
        Surface hits and total internal reflections along each pixel's path.
    capped : (H, W) bool
        Paths cut by the recursion cap.
    coverage : (H, W) bool
        The primary ray hit a surface.
    refraction : bool
        Whether rays were bent (False: the straight-through reference).
    """

    rgb: np.ndarray
    hits: np.ndarray
    total_internal: np.ndarray
    capped: np.ndarray
    coverage: np.ndarray
    refraction: bool

    def __post_init__(self):
        freeze(self)

    def to_uint8(self) -> np.ndarray:
        """(H, W, 3) uint8, rounded to nearest and saturated, as OpenGL writes colours."""
        return np.clip(np.rint(self.rgb * 255.0), 0, 255).astype(np.uint8)


def trace_refraction(scene: Scene, *, refraction: bool = True, max_depth: int = MAX_DEPTH,
                     model: str = "phong") -> TracedImage:
    """Ray-trace ``scene`` with refraction at its transparent surfaces: one ray per pixel centre.

    Parameters
    ----------
    scene : Scene
    refraction : bool, keyword-only
        False traces the same rays straight through (what the rasterized compositing
        shows), for a side-by-side view of the distortion.
    max_depth : int, keyword-only
        Cap on surface hits per path (see the module docstring).
    model : {"phong", "flat"}, keyword-only

    Returns
    -------
    TracedImage

    Examples
    --------
    >>> import pyvista as pv
    >>> from shadekit.scene import Camera, DirectionalLight, Material, Surface
    >>> glass = Surface(pv.Sphere(), Material(kt=0.8, refractive_index=1.5))
    >>> scene = Scene([glass], [DirectionalLight((0, 0, 1))], Camera((0, 0, 3)), size=(24, 24))
    >>> image = trace_refraction(scene)
    >>> image.rgb.shape, int(image.hits.max()), bool(image.capped.any())
    ((24, 24, 3), 2, False)
    """
    origins, directions = primary_rays(scene)
    traced = trace_rays(scene, origins, directions, refraction=refraction, max_depth=max_depth, model=model)
    width, height = scene.size

    def image(values):
        return values.reshape(height, width, *values.shape[1:])

    return TracedImage(rgb=image(traced.rgb), hits=image(traced.hits), total_internal=image(traced.total_internal),
                       capped=image(traced.capped), coverage=image(np.isfinite(traced.first_t)),
                       refraction=refraction)


@dataclass(frozen=True, eq=False)
class RefractedLight:
    """The refraction pass's result: where the rasterized lists stop, and what the traced rays saw behind.

    Attributes
    ----------
    keep : (n,) bool
        Listed fragments still composited: each pixel's fragments up to and including
        its first refracting one (behind it, light arrives bent, not straight).
    behind : (H, W, 3) float64
        The light behind each pixel's last kept fragment: the traced colour where the
        pixel sees a refracting surface, the background elsewhere.
    traced : (H, W) bool
        Pixels whose transmitted ray was traced (only those).
    total_internal : (H, W) int64
        Total internal reflections along each traced path (the first bend included).
    """

    keep: np.ndarray
    behind: np.ndarray
    traced: np.ndarray
    total_internal: np.ndarray

    def __post_init__(self):
        freeze(self)


def refraction_pass(scene: Scene, layers, model="phong", *, max_depth: int = MAX_DEPTH,
                    shadows: str | None = None) -> RefractedLight:
    """Trace the light that reaches each pixel through its first refracting surface.

    For every pixel whose fragment list holds a surface with a refractive index other
    than 1, the view ray is bent at the nearest such fragment by Snell's law (or
    totally reflected, as :func:`trace_rays` does) and traced on through every further
    surface with the float64 tracer and BVH; its colour is what the compositing puts
    behind that fragment (``I = (1 - kt) I1 + kt I2`` with the traced ``I2``). Nothing is
    traced for the other pixels. With ``shadows`` the surfaces the traced rays meet are lit
    by the share of each light that reaches them (as the visibility pass lights the
    rasterized fragments), else unshadowed.

    Parameters
    ----------
    scene : Scene
    layers : LayeredFragments
        ``rasterize_layers(scene)``, depth order.
    model : {"flat", "gouraud", "phong"} or sequence of them
        One model or one per surface: face normals (flat) or interpolated vertex
        normals bend the rays at each surface; the traced hits are lit with face
        normals only if every refracting surface is flat.
    max_depth : int, keyword-only
        Cap on the traced hits behind the first bend.
    shadows : {"zpass", "zfail", "raycast"} or None, keyword-only
        The shadow method for the traced hits (None: unshadowed).

    Returns
    -------
    RefractedLight

    Examples
    --------
    >>> from shadekit.raster import rasterize_layers
    >>> from shadekit.transparency.scenes import glass_sphere
    >>> scene = glass_sphere(size=(40, 40))
    >>> light = refraction_pass(scene, rasterize_layers(scene))
    >>> bool(light.traced[20, 20]), bool(light.traced[0, 0]), bool(light.keep.sum() < len(light.keep))
    (True, False, True)
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    models = surface_models(scene, model)
    width, height = scene.size
    n = layers.n_fragments
    index_of_surface = np.array([s.material.refractive_index if s.material.refracts else 1.0 for s in scene.surfaces])
    bends = index_of_surface[layers.fragment_surface_id] != 1.0 if n else np.zeros(0, bool)
    candidates = np.flatnonzero(bends)
    pixels, first = np.unique(layers.pixel[candidates], return_index=True)
    first = candidates[first]  # each pixel's nearest refracting fragment
    first_of_pixel = np.full(width * height, np.iinfo(np.int64).max)
    first_of_pixel[pixels] = first
    keep = np.arange(n) <= first_of_pixel[layers.pixel]
    behind = np.broadcast_to(np.asarray(scene.background, np.float64), (height * width, 3)).copy()
    traced = np.zeros(height * width, bool)
    total_internal = np.zeros(height * width, np.int64)
    if first.size:
        surface, face = layers.fragment_surface_id[first], layers.fragment_face_id[first]
        barycentric = layers.fragment_barycentric[first]
        point = list_positions(scene, surface, face, barycentric)
        camera = scene.camera
        if camera.parallel:
            d = np.broadcast_to(np.asarray(camera.direction, np.float64), point.shape).copy()
        else:
            d = point - np.asarray(camera.position, np.float64)
            d /= np.linalg.norm(d, axis=1, keepdims=True)
        bvh = scene_bvh(scene)
        triangle = bvh.face_offsets[surface] + face
        geometric, shading = _hit_geometry(scene, bvh, triangle, barycentric, "phong")
        flat = np.array([m == "flat" for m in models])[surface]
        shading[flat] = geometric[flat]  # a flat surface bends light at its face normal
        refracting = {models[i] for i in range(len(models)) if index_of_surface[i] != 1.0}
        normals = "flat" if refracting == {"flat"} else "phong"
        entering = np.sum(d * geometric, axis=1) < 0
        toward = np.where(entering[:, None], geometric, -geometric)
        shading = np.where(entering[:, None], shading, -shading)
        origin, direction, tir = _continue_rays(point, d, shading, toward, entering, index_of_surface[surface],
                                                bvh.scale)
        rays = trace_rays(scene, origin, direction, max_depth=max_depth, model=normals, bvh=bvh, shadows=shadows)
        behind[pixels] = rays.rgb
        traced[pixels] = True
        total_internal[pixels] = rays.total_internal + tir
    return RefractedLight(keep=keep, behind=behind.reshape(height, width, 3), traced=traced.reshape(height, width),
                          total_internal=total_internal.reshape(height, width))
