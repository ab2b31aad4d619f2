"""The local illumination model compiled for many samples (fragments, vertices).

:func:`illuminate_samples` computes exactly what :func:`shadekit.lighting.illuminate`
computes (the same formula, the same guards: dot products clamped to [-1, 1], the
``N·L > 0`` gate on the highlight, ``cos^n`` below ``SPECULAR_CUTOFF`` set to 0, no
light where L is undefined, the zero halfway vector where ``L + V = 0``), one sample
per loop iteration, in parallel, without the (k, 3) temporaries numpy needs for each
light. ``tests/test_fragment_illumination.py`` checks the two agree to 1e-12.

The kernel and its helpers stay in this one module (numba's cache is per file).
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from shadekit.lighting.model import SPECULAR_CUTOFF
from shadekit._jit import kernel

__all__ = ["illuminate_samples", "pack_lights", "pack_material"]

_LOG_CUTOFF = math.log(SPECULAR_CUTOFF)
_DIRECTIONAL, _POINT = 0, 1


def pack_lights(lights) -> tuple[np.ndarray, ...]:
    """Lights as arrays: kind (0 directional, 1 point), vector, radiance, attenuation, clamp.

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
    """The material and the terms that run, as the kernel's arguments.

    Returns ``(ambient_rgb, kd_rgb, ks_rgb, shininess, blinn, flags)`` where
    ``ambient_rgb = Ia * ka * color`` (0 if the ambient term is skipped) and ``flags``
    is (diffuse runs, specular runs, attenuation runs).
    """
    terms = {"ambient", "diffuse", "specular", "attenuation"} if terms is None else set(terms)
    kd, ks = np.asarray(material.kd_rgb, float), np.asarray(material.ks_rgb, float)
    ambient_rgb = np.multiply(ambient, material.ka_rgb) if "ambient" in terms else np.zeros(3)
    flags = np.array(["diffuse" in terms and kd.any(), "specular" in terms and ks.any(), "attenuation" in terms])
    return (np.asarray(ambient_rgb, float), kd, ks, float(material.shininess), material.specular == "blinn", flags)


@kernel()
def _clamped_dot(ax, ay, az, bx, by, bz):
    d = ax * bx + ay * by + az * bz
    return min(max(d, -1.0), 1.0)


@kernel()
def _power(cosine, shininess):
    """``cosine ** shininess`` for cosine in [0, 1] with the cutoff; ``0 ** 0 = 1``."""
    if shininess == 0.0:
        return 1.0
    if cosine <= 0.0:
        return 0.0
    exponent = shininess * math.log(cosine)
    return math.exp(exponent) if exponent > _LOG_CUTOFF else 0.0


@kernel(parallel=True)
def illuminate_samples(points, normals, view, view_from_eye, kind, vector, radiance, coefficients, clamp,
                       ambient_rgb, kd, ks, shininess, blinn, flags):
    """Ambient, diffuse and specular terms at each sample, summed over lights.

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
    """
    n = points.shape[0]
    ambient = np.empty((n, 3))
    diffuse = np.zeros((n, 3))
    specular = np.zeros((n, 3))
    want_diffuse, want_specular, want_attenuation = flags[0], flags[1], flags[2]
    for s in prange(n):
        for c in range(3):
            ambient[s, c] = ambient_rgb[c]
        px, py, pz = points[s, 0], points[s, 1], points[s, 2]
        nx, ny, nz = normals[s, 0], normals[s, 1], normals[s, 2]
        if view_from_eye:
            vx, vy, vz = view[0] - px, view[1] - py, view[2] - pz
            length = math.sqrt(vx * vx + vy * vy + vz * vz)
            if length > 0.0 and math.isfinite(length):
                vx, vy, vz = vx / length, vy / length, vz / length
            else:
                vx, vy, vz = 0.0, 0.0, 0.0
        else:
            vx, vy, vz = view[0], view[1], view[2]
        for li in range(kind.shape[0]):
            if not (want_diffuse or want_specular):
                break
            if kind[li] == _POINT:
                lx, ly, lz = vector[li, 0] - px, vector[li, 1] - py, vector[li, 2] - pz
                distance = math.sqrt(lx * lx + ly * ly + lz * lz)
                if not (distance > 0.0 and math.isfinite(distance)):
                    continue  # the point is at the light: L undefined, no light (as illuminate)
                lx, ly, lz = lx / distance, ly / distance, lz / distance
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
            if want_diffuse and n_dot_l > 0.0:
                weight = fat * n_dot_l
                for c in range(3):
                    diffuse[s, c] += weight * (radiance[li, c] * kd[c])
            if want_specular and n_dot_l > 0.0:
                if blinn:
                    hx, hy, hz = lx + vx, ly + vy, lz + vz
                    length = math.sqrt(hx * hx + hy * hy + hz * hz)
                    if length > 0.0 and math.isfinite(length):
                        hx, hy, hz = hx / length, hy / length, hz / length
                    else:
                        hx, hy, hz = 0.0, 0.0, 0.0
                    cosine = _clamped_dot(nx, ny, nz, hx, hy, hz)
                else:
                    rx = 2.0 * nx * n_dot_l - lx
                    ry = 2.0 * ny * n_dot_l - ly
                    rz = 2.0 * nz * n_dot_l - lz
                    cosine = _clamped_dot(rx, ry, rz, vx, vy, vz)
                highlight = _power(min(max(cosine, 0.0), 1.0), shininess)
                weight = fat * highlight
                for c in range(3):
                    specular[s, c] += weight * (radiance[li, c] * ks[c])
    return ambient, diffuse, specular


@kernel(parallel=True)
def fragment_geometry(faces, position_weights, normal_weights, front, triangles, points, vertex_normals):
    """World positions and two-sided unit normals of fragments, from their faces' vertices.

    Parameters
    ----------
    faces : (k,) int64, each fragment's face (a row of ``triangles``)
    position_weights, normal_weights : (k, 3) float64, barycentrics for positions / normals
    front : (k,) bool, front-facing on screen; back-facing fragments get the normal negated
    triangles : (m, 3) int64; points, vertex_normals : (n, 3) float64

    Returns
    -------
    positions, normals : (k, 3) float64; normals are unit, or 0 where the
    interpolated normal vanished (then only ambient light reaches the fragment).
    """
    k = faces.shape[0]
    positions = np.empty((k, 3))
    normals = np.empty((k, 3))
    for s in prange(k):
        a, b, c = triangles[faces[s], 0], triangles[faces[s], 1], triangles[faces[s], 2]
        pa, pb, pc = position_weights[s, 0], position_weights[s, 1], position_weights[s, 2]
        na, nb, nc = normal_weights[s, 0], normal_weights[s, 1], normal_weights[s, 2]
        for d in range(3):
            positions[s, d] = pa * points[a, d] + pb * points[b, d] + pc * points[c, d]
            normals[s, d] = na * vertex_normals[a, d] + nb * vertex_normals[b, d] + nc * vertex_normals[c, d]
        length = math.sqrt(normals[s, 0] ** 2 + normals[s, 1] ** 2 + normals[s, 2] ** 2)
        scale = (1.0 / length if front[s] else -1.0 / length) if (length > 0.0 and math.isfinite(length)) else 0.0
        for d in range(3):
            normals[s, d] *= scale
    return positions, normals
