"""The shade pass compiled: the local model where each shading model evaluates it, then the pixels.

One formula, one place: :func:`_light_weights` is the course's model for one sample
and one light (the same guards as :func:`shadekit.lighting.illuminate`: dot products
clamped to [-1, 1], the ``N·L > 0`` gate on the highlight, ``cos^n`` below
``SPECULAR_CUTOFF`` set to 0, no light where L is undefined, the zero halfway vector
where ``L + V = 0``). It returns the two scalars that multiply the light's colour,
``fat N·L`` and ``fat lum (R·V)^n``; every kernel here sums them over lights.

What each model costs is then its algorithm's cost:

- flat lights the faces that own a pixel, once each (:func:`mark_samples` finds them,
  :func:`light_samples` lights them);
- Gouraud lights the vertices of those faces, once each, and a second time with the
  normal negated only for vertices of faces that show their back;
- Phong lights each covered pixel once, inside :func:`shade_samples`.

:func:`shade_samples` then makes every pixel (or listed fragment) in one pass:
gathers a face's weights (flat), interpolates the vertices' weights (Gouraud) or
evaluates the model (Phong), applies each light's visibility (1 reached, 0 shadowed,
or a transmission in between), and writes ambient, diffuse, specular and their sum.
The per-light weights are stored per sample (2 per light), not colours, so shadows
can drop one light at a pixel whatever the model.

Every kernel and the helpers it calls live in this module (numba's on-disk cache is
keyed on the kernel's own source file).
"""

from __future__ import annotations

import math

import numpy as np

from shadekit._jit import kernel
from shadekit._threads import run_chunks
from shadekit.lighting.model import SPECULAR_CUTOFF

__all__ = ["FLAT", "GOURAUD", "PHONG", "MODEL_CODES", "budget_faces", "illuminate_samples", "light_samples",
           "mark_samples", "pack_lights", "pack_material", "pack_materials", "shade_samples"]

_LOG_CUTOFF = math.log(SPECULAR_CUTOFF)
_DIRECTIONAL, _POINT = 0, 1
#: Model codes of the kernels.
FLAT, GOURAUD, PHONG = 0, 1, 2
MODEL_CODES = {"flat": FLAT, "gouraud": GOURAUD, "phong": PHONG}


def pack_lights(lights) -> tuple[np.ndarray, ...]:
    """Lights as arrays: kind (0 directional, 1 point), vector, radiance, attenuation, clamp.

    Parameters
    ----------
    lights : sequence of DirectionalLight or PointLight

    Returns
    -------
    kind : (n,) int64
    vector : (n, 3) float64, the position (point) or the unit vector toward the light (directional)
    radiance : (n, 3) float64, Il per channel
    coefficients : (n, 3) float64, (c1, c2, c3) of ``fat = 1 / (c1 + c2 d + c3 d^2)``
    clamp : (n,) bool, ``fat = min(fat, 1)``

    Examples
    --------
    >>> from shadekit.scene import DirectionalLight
    >>> kind, vector, radiance, coefficients, clamp = pack_lights([DirectionalLight((0, 0, 1))])
    >>> kind.tolist(), vector.tolist()
    ([0], [[0.0, 0.0, 1.0]])
    """
    n = len(lights)
    kind = np.zeros(n, np.int64)
    vector = np.zeros((n, 3))
    radiance = np.zeros((n, 3))
    coefficients = np.zeros((n, 3))
    clamp = np.zeros(n, np.bool_)
    for i, light in enumerate(lights):
        radiance[i] = light.radiance
        if hasattr(light, "position"):
            kind[i], vector[i], coefficients[i], clamp[i] = _POINT, light.position, light.attenuation, light.clamp
        else:
            kind[i], vector[i], coefficients[i] = _DIRECTIONAL, light.to_light, (1.0, 0.0, 0.0)
    return kind, vector, radiance, coefficients, clamp


def pack_material(material, ambient, terms) -> tuple[np.ndarray, ...]:
    """One material and the terms that run, as :func:`illuminate_samples`' arguments.

    Parameters
    ----------
    material : Material
    ambient : (3,) array_like, the scene's Ia
    terms : set of str or None
        Of ``{"ambient", "diffuse", "specular", "attenuation"}`` (None: all).

    Returns
    -------
    ambient_rgb : (3,) float64, ``Ia * ka * color`` (0 if the ambient term is skipped)
    kd, ks : (3,) float64
    shininess : float
    blinn : bool
    flags : (3,) bool, (diffuse runs, specular runs, attenuation runs)

    Examples
    --------
    >>> from shadekit.scene import Material
    >>> ambient_rgb, kd, ks, shininess, blinn, flags = pack_material(Material(ka=0.5), (1, 1, 1), {"ambient"})
    >>> flags.tolist()
    [False, False, False]
    """
    terms = {"ambient", "diffuse", "specular", "attenuation"} if terms is None else set(terms)
    kd, ks = np.asarray(material.kd_rgb, float), np.asarray(material.ks_rgb, float)
    ambient_rgb = np.multiply(ambient, material.ka_rgb) if "ambient" in terms else np.zeros(3)
    flags = np.array(["diffuse" in terms and kd.any(), "specular" in terms and ks.any(), "attenuation" in terms])
    return (np.asarray(ambient_rgb, float), kd, ks, float(material.shininess), material.specular == "blinn", flags)


def pack_materials(materials, ambient, terms) -> tuple[np.ndarray, ...]:
    """:func:`pack_material` of every surface, stacked: the (S, ...) arrays the pixel kernels index by surface.

    Parameters
    ----------
    materials : sequence of Material, one per surface
    ambient : (3,) array_like
    terms : sequence of (set of str or None), one per surface

    Returns
    -------
    ambient_rgb, kd, ks : (S, 3) float64; shininess : (S,) float64; blinn : (S,) bool; flags : (S, 3) bool

    Examples
    --------
    >>> from shadekit.scene import Material
    >>> packed = pack_materials([Material(ks=0.3), Material(ks=0.0)], (1, 1, 1), [None, None])
    >>> packed[5][:, 1].tolist()  # the specular term runs for the first only
    [True, False]
    """
    packed = [pack_material(material, ambient, surface_terms) for material, surface_terms in zip(materials, terms)]
    ambient_rgb, kd, ks, shininess, blinn, flags = zip(*packed)
    return (np.array(ambient_rgb, float).reshape(-1, 3), np.array(kd, float).reshape(-1, 3),
            np.array(ks, float).reshape(-1, 3), np.array(shininess, float), np.array(blinn, np.bool_),
            np.array(flags, np.bool_).reshape(-1, 3))


@kernel(inline=True)
def _clamped_dot(ax, ay, az, bx, by, bz):
    d = ax * bx + ay * by + az * bz
    return min(max(d, -1.0), 1.0)


@kernel(inline=True)
def _power(cosine, shininess):
    """``cosine ** shininess`` for cosine in [0, 1] with the cutoff; ``0 ** 0 = 1``."""
    if shininess == 0.0:
        return 1.0
    if cosine <= 0.0:
        return 0.0
    exponent = shininess * math.log(cosine)
    return math.exp(exponent) if exponent > _LOG_CUTOFF else 0.0


@kernel(inline=True)
def _view(px, py, pz, view, view_from_eye):
    """V at a point: ``normalize(eye - P)``, or the constant V of a viewer at infinity; 0 where undefined."""
    if not view_from_eye:
        return view[0], view[1], view[2]
    vx, vy, vz = view[0] - px, view[1] - py, view[2] - pz
    length = math.sqrt(vx * vx + vy * vy + vz * vz)
    if 0.0 < length < math.inf:
        inverse = 1.0 / length  # one division, three products
        return vx * inverse, vy * inverse, vz * inverse
    return 0.0, 0.0, 0.0


@kernel(inline=True)
def _light_weights(px, py, pz, nx, ny, nz, vx, vy, vz, li, kind, vector, coefficients, clamp, shininess, blinn,
                   want_diffuse, want_specular, want_attenuation):
    """The course's model for one light at one sample: ``(fat max(N·L, 0), fat lum (R·V)^n)``.

    The light's diffuse term is the first times ``Il kd``, its specular term the second
    times ``Il ks`` (per channel). ``(R·V)`` becomes ``(N·H)`` for Blinn.
    """
    if kind[li] == _POINT:
        lx, ly, lz = vector[li, 0] - px, vector[li, 1] - py, vector[li, 2] - pz
        distance = math.sqrt(lx * lx + ly * ly + lz * lz)
        if not 0.0 < distance < math.inf:
            return 0.0, 0.0  # the point is at the light: L undefined, no light (as illuminate)
        inverse = 1.0 / distance
        lx, ly, lz = lx * inverse, ly * inverse, lz * inverse
        denominator = coefficients[li, 0] + coefficients[li, 1] * distance + coefficients[li, 2] * distance * distance
        fat = 1.0 / denominator if denominator != 0.0 else math.inf
        if clamp[li]:
            fat = min(fat, 1.0)
        if not want_attenuation:
            fat = 1.0 if fat > 0 else 0.0
    else:
        lx, ly, lz = vector[li, 0], vector[li, 1], vector[li, 2]
        fat = 1.0
    n_dot_l = _clamped_dot(nx, ny, nz, lx, ly, lz)
    if not n_dot_l > 0.0:
        return 0.0, 0.0  # lum = 0: neither diffuse nor a highlight where the light does not reach
    diffuse = fat * n_dot_l if want_diffuse else 0.0
    specular = 0.0
    if want_specular:
        if blinn:
            hx, hy, hz = lx + vx, ly + vy, lz + vz
            length = math.sqrt(hx * hx + hy * hy + hz * hz)
            if 0.0 < length < math.inf:
                inverse = 1.0 / length
                hx, hy, hz = hx * inverse, hy * inverse, hz * inverse
            else:
                hx, hy, hz = 0.0, 0.0, 0.0
            cosine = _clamped_dot(nx, ny, nz, hx, hy, hz)
        else:
            rx = 2.0 * nx * n_dot_l - lx
            ry = 2.0 * ny * n_dot_l - ly
            rz = 2.0 * nz * n_dot_l - lz
            cosine = _clamped_dot(rx, ry, rz, vx, vy, vz)
        specular = fat * _power(min(max(cosine, 0.0), 1.0), shininess)
    return diffuse, specular


def illuminate_samples(points, normals, view, view_from_eye, kind, vector, radiance, coefficients, clamp,
                       ambient_rgb, kd, ks, shininess, blinn, flags):
    """Ambient, diffuse and specular terms at each sample, summed over lights (one material).

    Parameters
    ----------
    points, normals : (k, 3) float64
        World positions and unit normals (zero normals get ambient only).
    view : (3,) float64
        The eye position when ``view_from_eye`` (V = normalize(eye - P)), else the
        constant unit V of a viewer at infinity.
    kind, vector, radiance, coefficients, clamp : from :func:`pack_lights`
    ambient_rgb, kd, ks, shininess, blinn, flags : from :func:`pack_material`

    Returns
    -------
    ambient, diffuse, specular : (k, 3) float64

    Examples
    --------
    >>> from shadekit.scene import DirectionalLight, Material
    >>> ambient, diffuse, specular = illuminate_samples(
    ...     np.zeros((1, 3)), np.array([[0.0, 0, 1]]), np.array([0.0, 0, 1]), False,
    ...     *pack_lights([DirectionalLight((0, 0, 1))]), *pack_material(Material(ka=0.1, kd=0.5, ks=0.0), (1, 1, 1), None))
    >>> diffuse.tolist()
    [[0.5, 0.5, 0.5]]
    """
    n = len(points)
    outputs = np.empty((n, 3)), np.zeros((n, 3)), np.zeros((n, 3))
    run_chunks(_illuminate_chunk, n, np.ascontiguousarray(points, np.float64), np.ascontiguousarray(normals, np.float64),
               np.ascontiguousarray(view, np.float64), bool(view_from_eye), kind, vector, radiance, coefficients, clamp,
               ambient_rgb, kd, ks, float(shininess), bool(blinn), flags, *outputs, grain=20_000)
    return outputs


@kernel()
def _illuminate_chunk(start, stop, points, normals, view, view_from_eye, kind, vector, radiance, coefficients, clamp,
                      ambient_rgb, kd, ks, shininess, blinn, flags, ambient, diffuse, specular):
    """:func:`illuminate_samples` on samples ``start:stop``."""
    for s in range(start, stop):
        for c in range(3):
            ambient[s, c] = ambient_rgb[c]
        if not (flags[0] or flags[1]):
            continue
        px, py, pz = points[s, 0], points[s, 1], points[s, 2]
        vx, vy, vz = _view(px, py, pz, view, view_from_eye)
        for li in range(kind.shape[0]):
            dw, sw = _light_weights(px, py, pz, normals[s, 0], normals[s, 1], normals[s, 2], vx, vy, vz, li, kind,
                                    vector, coefficients, clamp, shininess, blinn, flags[0], flags[1], flags[2])
            for c in range(3):
                diffuse[s, c] += dw * (radiance[li, c] * kd[c])
                specular[s, c] += sw * (radiance[li, c] * ks[c])


@kernel()
def mark_samples(start, stop, model, surface_id, face_id, front, face_offsets, triangles, need_front, need_back):
    """Which samples the model must light for these fragments: faces (flat) or vertices (Gouraud).

    Parameters
    ----------
    model : FLAT or GOURAUD
    surface_id, face_id : (n,) int64, each fragment's surface and face in it (-1: none)
    front : (n,) bool, front-facing on screen
    face_offsets : (S + 1,) int64; triangles : (m, 3) int64 scene-wide

    Outputs (zeros from the caller)
    -------------------------------
    need_front, need_back : (k,) uint8, k the scene's faces (flat) or vertices (Gouraud)
        1 where the sample is lit as it is / with its normal negated (Gouraud's
        back-facing triangles; empty for flat, whose two-sided rule is decided per
        face at its centroid). Fragments ``start:stop``.
    """
    for f in range(start, stop):
        surface = surface_id[f]
        if surface < 0:
            continue
        face = face_offsets[surface] + face_id[f]
        if model == FLAT:
            need_front[face] = 1  # every writer stores the same 1: the race is benign
        elif front[f]:
            need_front[triangles[face, 0]] = need_front[triangles[face, 1]] = need_front[triangles[face, 2]] = 1
        else:
            need_back[triangles[face, 0]] = need_back[triangles[face, 1]] = need_back[triangles[face, 2]] = 1


@kernel()
def light_samples(start, stop, need_front, need_back, positions, normals, sample_offsets, toward_view, view, view_from_eye,
                  kind, vector, coefficients, clamp, shininess, blinn, flags, front_weights, back_weights):
    """Each light's two weights at the samples that need them (flat: faces, Gouraud: vertices).

    Parameters
    ----------
    need_front, need_back : (k,) / (k,) or (0,) uint8, from :func:`mark_samples`
    positions, normals : (k, 3) float64, face centroids and face normals, or vertices and vertex normals
    sample_offsets : (S + 1,) int64, surface s owns samples ``sample_offsets[s]:sample_offsets[s+1]``
    toward_view : bool, flip a normal facing away from V (flat's two-sided rule at the centroid)
    view, view_from_eye : as :func:`illuminate_samples`
    kind, vector, coefficients, clamp : from :func:`pack_lights`
    shininess, blinn, flags : (S,) / (S,) / (S, 3), from :func:`pack_materials`

    Outputs (allocated by the caller)
    ---------------------------------
    front_weights, back_weights : (k, 2 * n_lights) float64
        ``(fat N·L, fat lum (R·V)^n)`` of light l in columns 2l, 2l + 1; 0 where not
        needed (``back_weights`` has 0 rows when ``need_back`` is empty).
    """
    n_lights = kind.shape[0]
    n_surfaces = sample_offsets.shape[0] - 1
    for surface in range(n_surfaces):
        want_diffuse, want_specular, want_attenuation = flags[surface, 0], flags[surface, 1], flags[surface, 2]
        unlit = not (want_diffuse or want_specular) or n_lights == 0
        for s in range(max(start, sample_offsets[surface]), min(stop, sample_offsets[surface + 1])):
            back = need_back.shape[0] > 0 and need_back[s] != 0
            for column in range(2 * n_lights):
                front_weights[s, column] = 0.0
                if need_back.shape[0] > 0:
                    back_weights[s, column] = 0.0
            if unlit or (need_front[s] == 0 and not back):
                continue
            px, py, pz = positions[s, 0], positions[s, 1], positions[s, 2]
            nx, ny, nz = normals[s, 0], normals[s, 1], normals[s, 2]
            vx, vy, vz = _view(px, py, pz, view, view_from_eye)
            if toward_view and nx * vx + ny * vy + nz * vz < 0:
                nx, ny, nz = -nx, -ny, -nz
            for side in range(2):
                if side == 0 and need_front[s] == 0:
                    continue
                if side == 1:
                    if not back:
                        break
                    nx, ny, nz = -nx, -ny, -nz
                out = front_weights if side == 0 else back_weights
                for li in range(n_lights):
                    dw, sw = _light_weights(px, py, pz, nx, ny, nz, vx, vy, vz, li, kind, vector, coefficients,
                                            clamp, shininess[surface], blinn[surface], want_diffuse, want_specular,
                                            want_attenuation)
                    out[s, 2 * li] = dw
                    out[s, 2 * li + 1] = sw
    return front_weights, back_weights


@kernel()
def shade_samples(start, stop, model, surface_id, face_id, front, position_weights, weights, visibility, face_offsets,
                  triangles, points, vertex_normals, front_weights, back_weights, view, view_from_eye, kind, vector,
                  radiance, coefficients, clamp, ambient_rgb, kd, ks, shininess, blinn, flags, background,
                  rgb, ambient, diffuse, specular):
    """The shade pass: every fragment's ambient, diffuse and specular terms and colour, in one go.

    Parameters
    ----------
    model : FLAT, GOURAUD or PHONG
    surface_id, face_id : (n,) int64, -1 where no fragment (then the colour is ``background``)
    front : (n,) bool, front-facing on screen (back faces: normal negated, VTK's two-sided rule)
    position_weights : (n, 3) float64, perspective-correct barycentrics (where the fragment is)
    weights : (n, 3) float64, the barycentrics colours (Gouraud) and normals (Phong) interpolate with
    visibility : (n_lights, n) float64, or (0, 0) for 1 everywhere: the share of each light
        reaching the fragment (0 shadowed, 1 lit, kt products in between)
    face_offsets : (S + 1,) int64; triangles : (m, 3) int64, scene-wide
    points, vertex_normals : (v, 3) float64, scene-wide
    front_weights, back_weights : from :func:`light_samples` (flat: per face; Gouraud: per vertex)
    view, view_from_eye : as :func:`illuminate_samples`
    kind, vector, radiance, coefficients, clamp : from :func:`pack_lights`
    ambient_rgb, kd, ks, shininess, blinn, flags : from :func:`pack_materials`
    background : (3,) float64

    Outputs (allocated by the caller: numpy's allocations are reused, numba's fault in afresh)
    ------------------------------------------------------------------------------------------
    rgb, ambient, diffuse, specular : (n, 3) float64, fragments ``start:stop``
        ``rgb = ambient + diffuse + specular`` where a fragment is, ``background`` (and
        zero terms) elsewhere.
    """
    n_lights = kind.shape[0]
    shadowed = visibility.shape[0] > 0
    for f in range(start, stop):
        surface = surface_id[f]
        if surface < 0:
            for c in range(3):
                rgb[f, c] = background[c]
                ambient[f, c] = diffuse[f, c] = specular[f, c] = 0.0
            continue
        face = face_offsets[surface] + face_id[f]
        a, b, c3 = triangles[face, 0], triangles[face, 1], triangles[face, 2]
        d0 = d1 = d2 = 0.0
        s0 = s1 = s2 = 0.0
        lit = flags[surface, 0] or flags[surface, 1]
        px = py = pz = nx = ny = nz = vx = vy = vz = wa = wb = wc = 0.0
        if model != FLAT:  # flat's weights may be an empty array: never read them
            wa, wb, wc = weights[f, 0], weights[f, 1], weights[f, 2]
        if model == PHONG and lit:
            pa, pb, pc = position_weights[f, 0], position_weights[f, 1], position_weights[f, 2]
            px = pa * points[a, 0] + pb * points[b, 0] + pc * points[c3, 0]
            py = pa * points[a, 1] + pb * points[b, 1] + pc * points[c3, 1]
            pz = pa * points[a, 2] + pb * points[b, 2] + pc * points[c3, 2]
            nx = wa * vertex_normals[a, 0] + wb * vertex_normals[b, 0] + wc * vertex_normals[c3, 0]
            ny = wa * vertex_normals[a, 1] + wb * vertex_normals[b, 1] + wc * vertex_normals[c3, 1]
            nz = wa * vertex_normals[a, 2] + wb * vertex_normals[b, 2] + wc * vertex_normals[c3, 2]
            length = math.sqrt(nx * nx + ny * ny + nz * nz)
            # Renormalised; two-sided; a vanished normal gets ambient light only.
            scale = (1.0 / length if front[f] else -1.0 / length) if 0.0 < length < math.inf else 0.0
            nx, ny, nz = nx * scale, ny * scale, nz * scale
            vx, vy, vz = _view(px, py, pz, view, view_from_eye)
        for li in range(n_lights if lit else 0):
            if model == PHONG:  # the model, here
                dw, sw = _light_weights(px, py, pz, nx, ny, nz, vx, vy, vz, li, kind, vector, coefficients, clamp,
                                        shininess[surface], blinn[surface], flags[surface, 0], flags[surface, 1],
                                        flags[surface, 2])
            elif model == FLAT:  # the face's weights
                dw, sw = front_weights[face, 2 * li], front_weights[face, 2 * li + 1]
            else:  # the vertices' weights, interpolated (negated-normal copies on back faces)
                table = front_weights if front[f] else back_weights
                dw = wa * table[a, 2 * li] + wb * table[b, 2 * li] + wc * table[c3, 2 * li]
                sw = wa * table[a, 2 * li + 1] + wb * table[b, 2 * li + 1] + wc * table[c3, 2 * li + 1]
            if shadowed:
                dw *= visibility[li, f]
                sw *= visibility[li, f]
            d0 += dw * (radiance[li, 0] * kd[surface, 0])
            d1 += dw * (radiance[li, 1] * kd[surface, 1])
            d2 += dw * (radiance[li, 2] * kd[surface, 2])
            s0 += sw * (radiance[li, 0] * ks[surface, 0])
            s1 += sw * (radiance[li, 1] * ks[surface, 1])
            s2 += sw * (radiance[li, 2] * ks[surface, 2])
        ambient[f, 0], ambient[f, 1], ambient[f, 2] = ambient_rgb[surface, 0], ambient_rgb[surface, 1], ambient_rgb[surface, 2]
        diffuse[f, 0], diffuse[f, 1], diffuse[f, 2] = d0, d1, d2
        specular[f, 0], specular[f, 1], specular[f, 2] = s0, s1, s2
        rgb[f, 0] = ambient[f, 0] + d0 + s0
        rgb[f, 1] = ambient[f, 1] + d1 + s1
        rgb[f, 2] = ambient[f, 2] + d2 + s2


@kernel(inline=True)
def _colour_at(px, py, pz, nx, ny, nz, view, view_from_eye, kind, vector, radiance, coefficients, clamp,
               ambient_rgb, kd, ks, shininess, blinn, flags, out, slot):
    """The whole model (ambient + diffuse + specular) at one sample, into ``out[slot, :]``."""
    vx, vy, vz = _view(px, py, pz, view, view_from_eye)
    for c in range(3):
        out[slot, c] = ambient_rgb[c]
    if not (flags[0] or flags[1]):
        return
    for li in range(kind.shape[0]):
        dw, sw = _light_weights(px, py, pz, nx, ny, nz, vx, vy, vz, li, kind, vector, coefficients, clamp,
                                shininess, blinn, flags[0], flags[1], flags[2])
        for c in range(3):
            out[slot, c] += radiance[li, c] * (dw * kd[c] + sw * ks[c])


#: Lattice spacing (pixels, about) at which the budget samples a face larger than a few pixels,
#: and the largest lattice order (points per edge - 1) it uses.
BUDGET_SPACING, BUDGET_MAX_ORDER = 4.0, 8


@kernel()
def budget_faces(start, stop, faces, triangles, points, vertex_normals, face_normals, matrix, width, height, show_back,
                 view, view_from_eye, kind, vector, radiance, coefficients, clamp, ambient_rgb, kd, ks, shininess,
                 blinn, flags, out):
    """The accuracy budget's per-face terms for ``faces[start:stop]`` (see :mod:`shadekit.shading.budget`).

    Per face seen by the camera (all corners in front of the eye, the centroid inside
    the depth range, some of it in the window, counter-clockwise on screen, or
    clockwise too when ``show_back``): its screen area ``w`` in pixels (the part in
    the window, for a large face) and the mean squared errors of
    flat and Gouraud (channels averaged) against the Phong colour, the best stand-in
    for the exact one. A face of a few pixels is judged by the quadratic through its
    corner colours and its centroid's Phong colour (the barycentric moments); a
    larger one by the Phong colour at the centroids of ``order^2`` equal sub-triangles in
    screen space, about :data:`BUDGET_SPACING` pixels apart (the midpoint rule: a
    highlight inside one large face is seen, and the points are spread as the pixels are,
    perspective included).
    Writes ``out[k] = (w, flat, gouraud)``; ``w = 0`` for a face not seen.
    """
    colours = np.empty((5, 3))
    sample = np.empty((1, 3))
    sx = np.empty(3)
    sy = np.empty(3)
    sw = np.empty(3)
    for index in range(start, stop):
        f = faces[index]
        out[index, 0] = out[index, 1] = out[index, 2] = 0.0
        visible = True
        for k in range(3):
            p = points[triangles[f, k]]
            cw = matrix[3, 0] * p[0] + matrix[3, 1] * p[1] + matrix[3, 2] * p[2] + matrix[3, 3]
            if not cw > 0.0:
                visible = False
                break
            cx = matrix[0, 0] * p[0] + matrix[0, 1] * p[1] + matrix[0, 2] * p[2] + matrix[0, 3]
            cy = matrix[1, 0] * p[0] + matrix[1, 1] * p[1] + matrix[1, 2] * p[2] + matrix[1, 3]
            sx[k] = (cx / cw + 1.0) * 0.5 * width
            sy[k] = (cy / cw + 1.0) * 0.5 * height
            sw[k] = cw
        if not visible:
            continue
        if (max(sx[0], sx[1], sx[2]) < 0.0 or min(sx[0], sx[1], sx[2]) > width or max(sy[0], sy[1], sy[2]) < 0.0
                or min(sy[0], sy[1], sy[2]) > height):
            continue  # wholly outside the window
        # The centroid inside the depth range too (a parallel camera has w = 1 everywhere).
        a, b, c = triangles[f, 0], triangles[f, 1], triangles[f, 2]
        gx = (points[a, 0] + points[b, 0] + points[c, 0]) / 3.0
        gy = (points[a, 1] + points[b, 1] + points[c, 1]) / 3.0
        gz = (points[a, 2] + points[b, 2] + points[c, 2]) / 3.0
        cz = matrix[2, 0] * gx + matrix[2, 1] * gy + matrix[2, 2] * gz + matrix[2, 3]
        cw = matrix[3, 0] * gx + matrix[3, 1] * gy + matrix[3, 2] * gz + matrix[3, 3]
        if not -cw <= cz <= cw:
            continue
        area = 0.5 * ((sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]))
        if area > 0.0:
            side = 1.0
        elif area < 0.0 and show_back:
            side = -1.0
        else:
            continue
        for k in range(3):
            v = triangles[f, k]
            _colour_at(points[v, 0], points[v, 1], points[v, 2], side * vertex_normals[v, 0],
                       side * vertex_normals[v, 1], side * vertex_normals[v, 2], view, view_from_eye, kind, vector,
                       radiance, coefficients, clamp, ambient_rgb, kd, ks, shininess, blinn, flags, colours, k)
        _colour_at(gx, gy, gz, side * face_normals[f, 0], side * face_normals[f, 1], side * face_normals[f, 2], view,
                   view_from_eye, kind, vector, radiance, coefficients, clamp, ambient_rgb, kd, ks, shininess, blinn,
                   flags, colours, 3)
        order = min(BUDGET_MAX_ORDER, int(math.ceil(math.sqrt(abs(area)) / BUDGET_SPACING)))
        flat_square, gouraud_square = 0.0, 0.0
        seen = abs(area)
        if order <= 2:
            mx, my = (sx[0] + sx[1] + sx[2]) / 3.0, (sy[0] + sy[1] + sy[2]) / 3.0
            if not (0.0 <= mx <= width and 0.0 <= my <= height):
                continue  # a small face counts when its centroid is in the window
            nx = side * (vertex_normals[a, 0] + vertex_normals[b, 0] + vertex_normals[c, 0])
            ny = side * (vertex_normals[a, 1] + vertex_normals[b, 1] + vertex_normals[c, 1])
            nz = side * (vertex_normals[a, 2] + vertex_normals[b, 2] + vertex_normals[c, 2])
            length = math.sqrt(nx * nx + ny * ny + nz * nz)
            if length > 0.0:
                nx, ny, nz = nx / length, ny / length, nz / length
            _colour_at(gx, gy, gz, nx, ny, nz, view, view_from_eye, kind, vector, radiance, coefficients, clamp,
                       ambient_rgb, kd, ks, shininess, blinn, flags, colours, 4)
            for ch in range(3):
                mean = (colours[0, ch] + colours[1, ch] + colours[2, ch]) / 3.0
                bubble = 3.0 * (colours[4, ch] - mean)
                d0, d1, d2 = (colours[0, ch] - colours[3, ch], colours[1, ch] - colours[3, ch],
                              colours[2, ch] - colours[3, ch])
                total = d0 + d1 + d2
                gouraud = bubble * bubble / 15.0
                gouraud_square += gouraud / 3.0
                flat_square += ((d0 * d0 + d1 * d1 + d2 * d2 + total * total) / 12.0 + bubble * total / 6.0
                                + gouraud) / 3.0
        else:
            # The midpoint rule on the face cut into order^2 equal triangles in screen space (so
            # that the points are spread as the pixels are): each small triangle's centroid,
            # taken to perspective-correct weights. Up triangles: i + j + k = order - 1, centroid
            # (i + 1/3, j + 1/3, k + 1/3) / order; down triangles: i + j + k = order - 2, (+ 2/3).
            count, inside = 0, 0
            for shift in range(2):
                offset = (1.0 + shift) / 3.0
                for i in range(order - shift):
                    for j in range(order - shift - i):
                        count += 1
                        s0, s1 = (i + offset) / order, (j + offset) / order
                        s2 = 1.0 - s0 - s1
                        lx = s0 * sx[0] + s1 * sx[1] + s2 * sx[2]
                        ly = s0 * sy[0] + s1 * sy[1] + s2 * sy[2]
                        if not (0.0 <= lx <= width and 0.0 <= ly <= height):
                            continue  # off the window: its pixels are not drawn
                        inside += 1
                        q0, q1, q2 = s0 / sw[0], s1 / sw[1], s2 / sw[2]
                        total_q = q0 + q1 + q2
                        w0, w1, w2 = q0 / total_q, q1 / total_q, q2 / total_q
                        px = w0 * points[a, 0] + w1 * points[b, 0] + w2 * points[c, 0]
                        py = w0 * points[a, 1] + w1 * points[b, 1] + w2 * points[c, 1]
                        pz = w0 * points[a, 2] + w1 * points[b, 2] + w2 * points[c, 2]
                        nx = side * (w0 * vertex_normals[a, 0] + w1 * vertex_normals[b, 0] + w2 * vertex_normals[c, 0])
                        ny = side * (w0 * vertex_normals[a, 1] + w1 * vertex_normals[b, 1] + w2 * vertex_normals[c, 1])
                        nz = side * (w0 * vertex_normals[a, 2] + w1 * vertex_normals[b, 2] + w2 * vertex_normals[c, 2])
                        length = math.sqrt(nx * nx + ny * ny + nz * nz)
                        if length > 0.0:
                            nx, ny, nz = nx / length, ny / length, nz / length
                        _colour_at(px, py, pz, nx, ny, nz, view, view_from_eye, kind, vector, radiance, coefficients,
                                   clamp, ambient_rgb, kd, ks, shininess, blinn, flags, sample, 0)
                        for ch in range(3):
                            gouraud = w0 * colours[0, ch] + w1 * colours[1, ch] + w2 * colours[2, ch]
                            flat_square += (sample[0, ch] - colours[3, ch]) ** 2 / 3.0
                            gouraud_square += (sample[0, ch] - gouraud) ** 2 / 3.0
            if inside == 0:
                continue
            flat_square /= inside
            gouraud_square /= inside
            seen = abs(area) * inside / count  # the share of the face in the window
        out[index, 0] = seen
        out[index, 1] = flat_square
        out[index, 2] = gouraud_square
