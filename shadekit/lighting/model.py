"""The course's local illumination model as pure array functions.

Per RGB channel λ, at a point with unit normal N, unit L toward the light and unit V
toward the viewer::

    I_λ = Ia_λ ka_λ + Σ_i fat_i Il_λi [ kd_λ max(N·L_i, 0) + lum_i ks_λ max(R_i·V, 0)^n ]

with ``R = 2N(N·L) - L`` (Phong) or ``(N·H)^n``, ``H = (L+V)/|L+V|`` (Blinn), and
``lum_i = 1`` where ``N·L_i > 0``. Every function broadcasts over leading axes; xyz
and RGB are on the last axis; all arithmetic is float64.

Numerical guards (see ARCHITECTURE.md, "Numerical hard cases"):

- dot products are clamped to [-1, 1] before use, and to >= 0 before ``pow``;
- the specular term is gated by ``N·L > 0`` (the lum gate), so ``0**0 = 1`` cannot
  leak light onto unlit points;
- ``cos^n`` below :data:`SPECULAR_CUTOFF` is set to exactly 0 instead of being
  computed (avoids the denormal range); the error this causes is below
  ``SPECULAR_CUTOFF * ks * Il``, about 4e-10 of a grey level;
- where ``L`` or ``H`` is undefined (a point exactly at a point light; ``L + V = 0``)
  the direction is the zero vector and that light contributes nothing there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shadekit.geometry.normals import normalize

__all__ = [
    "SPECULAR_CUTOFF", "Illumination", "attenuation", "light_vectors", "lambert",
    "phong_specular", "blinn_specular", "halfway", "view_vectors", "illuminate",
]

#: Values of ``cos^n`` below this are set to 0 (see the module docstring).
SPECULAR_CUTOFF = 1e-12
_LOG_CUTOFF = np.log(SPECULAR_CUTOFF)


def _dot(a, b) -> np.ndarray:
    return np.clip(np.sum(np.multiply(a, b), axis=-1), -1.0, 1.0)


def attenuation(distance, coefficients, *, clamp: bool = True) -> np.ndarray:
    """Light attenuation ``fat = 1 / (c1 + c2 d + c3 d^2)``, optionally ``min(fat, 1)``.

    Parameters
    ----------
    distance : array_like, shape (...)
        Distances from the light, world units, >= 0.
    coefficients : array_like, shape (3,)
        ``(c1, c2, c3)``, non-negative, not all zero.
    clamp : bool, keyword-only
        The course's ``min(., 1)``; VTK does not clamp.

    Returns
    -------
    numpy.ndarray, shape (...)
        ``fat``; ``inf`` only where the denominator is 0 and ``clamp`` is False.

    Examples
    --------
    >>> attenuation([0.5, 1.0, 2.0], (0, 0, 1)).tolist()
    [1.0, 1.0, 0.25]
    >>> attenuation([0.5], (0, 0, 1), clamp=False).tolist()
    [4.0]
    """
    c1, c2, c3 = np.asarray(coefficients, dtype=float)
    d = np.asarray(distance, dtype=float)
    denominator = c1 + c2 * d + c3 * d * d
    with np.errstate(divide="ignore", over="ignore"):  # a zero or subnormal denominator gives inf
        fat = 1.0 / denominator
    return np.minimum(fat, 1.0) if clamp else fat


def light_vectors(points, light, *, attenuate: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors toward a light and its attenuation at each point.

    Parameters
    ----------
    points : array_like, shape (..., 3)
        World positions.
    light : DirectionalLight or PointLight
    attenuate : bool, keyword-only
        If False, distances and ``fat`` are not computed: fat is 1 (0 only where L
        is undefined). Exact when the light's attenuation is (1, 0, 0).

    Returns
    -------
    L : numpy.ndarray, shape (..., 3), or shape (3,) for a directional light
        Zero vector where the point coincides with a point light.
    fat : numpy.ndarray, shape (...), or a 0-d array for a directional light (1)

    Examples
    --------
    >>> from shadekit.scene import PointLight
    >>> L, fat = light_vectors([[0, 0, 0]], PointLight((0, 0, 2), attenuation=(0, 0, 1)))
    >>> L.tolist(), fat.tolist()
    ([[0.0, 0.0, 1.0]], [0.25])
    """
    if not hasattr(light, "position"):
        return np.asarray(light.to_light, dtype=float), np.asarray(1.0)
    offset = np.asarray(light.position, dtype=float) - np.asarray(points, dtype=float)
    L, at_light = normalize(offset)
    if not attenuate:
        return L, np.where(at_light, 0.0, 1.0)
    distance = np.linalg.norm(offset, axis=-1)
    fat = attenuation(distance, light.attenuation, clamp=light.clamp)
    return L, np.where(at_light, 0.0, fat)


def lambert(N, L) -> np.ndarray:
    """Lambert's cosine ``max(N·L, 0)``.

    Parameters
    ----------
    N, L : array_like, shape (..., 3)
        Unit normal and unit vector toward the light (broadcast against each other).

    Returns
    -------
    numpy.ndarray, shape (...)
        In [0, 1]; the dot product is clamped to [-1, 1] first.

    Examples
    --------
    >>> lambert([0, 0, 1], [[0, 0, 1], [0, 0.6, 0.8], [0, 0, -1]]).tolist()
    [1.0, 0.8, 0.0]
    """
    return np.maximum(_dot(N, L), 0.0)


def _power(cosine: np.ndarray, shininess: float) -> np.ndarray:
    """``cosine ** shininess`` for cosine in [0, 1], with the cutoff; ``0**0 = 1``."""
    if shininess == 0:
        return np.ones_like(cosine)
    with np.errstate(divide="ignore"):
        exponent = shininess * np.log(cosine)
    return np.where(exponent > _LOG_CUTOFF, np.exp(np.maximum(exponent, _LOG_CUTOFF)), 0.0)


def phong_specular(N, L, V, shininess: float) -> np.ndarray:
    """Phong's highlight ``lum * max(R·V, 0)^n`` with ``R = 2N(N·L) - L``.

    Parameters
    ----------
    N, L, V : array_like, shape (..., 3)
        Unit normal, unit vector to the light, unit vector to the viewer.
    shininess : float
        n >= 0.

    Returns
    -------
    numpy.ndarray, shape (...)

    Examples
    --------
    >>> s = np.sqrt(0.5)
    >>> phong_specular([0, 0, 1], [0, s, s], [[0, -s, s], [0, 0, 1]], 2).round(12).tolist()
    [1.0, 0.5]
    """
    N = np.asarray(N, dtype=float)
    n_dot_l = _dot(N, L)
    R = 2.0 * N * n_dot_l[..., None] - np.asarray(L, dtype=float)
    cosine = np.clip(_dot(R, V), 0.0, 1.0)
    return np.where(n_dot_l > 0, _power(cosine, shininess), 0.0)


def halfway(L, V) -> np.ndarray:
    """The halfway vector ``H = (L + V) / |L + V|``.

    Parameters
    ----------
    L, V : array_like, shape (..., 3)
        Unit vectors toward the light and the viewer.

    Returns
    -------
    numpy.ndarray, shape broadcast of L and V
        Unit vectors; the zero vector where ``L + V = 0`` (H undefined, no highlight).

    Examples
    --------
    >>> halfway([1.0, 0, 0], [0, 1.0, 0]).round(6).tolist()
    [0.707107, 0.707107, 0.0]
    """
    H, _ = normalize(np.add(L, V))
    return H


def blinn_specular(N, L, V, shininess: float, *, H=None) -> np.ndarray:
    """Blinn's highlight ``lum * max(N·H, 0)^n``.

    Parameters
    ----------
    N, L, V : array_like, shape (..., 3)
        Unit normal, unit vector to the light, unit vector to the viewer.
    shininess : float
        n >= 0.
    H : array_like, shape (..., 3) or (3,), optional, keyword-only
        A precomputed halfway vector (constant when light and viewer are at infinity).

    Returns
    -------
    numpy.ndarray, shape (...)
        In [0, 1]; 0 where ``N·L <= 0`` (the lum gate) or H is undefined.

    Examples
    --------
    >>> blinn_specular([0, 0, 1], [0, 0.6, 0.8], [0, -0.6, 0.8], 10).round(12).tolist()
    1.0
    >>> blinn_specular([0, 0, 1], [1, 0, 0], [-1, 0, 0], 10).tolist()  # L + V = 0
    0.0
    """
    n_dot_l = _dot(N, L)
    H = halfway(L, V) if H is None else H
    cosine = np.clip(_dot(N, H), 0.0, 1.0)
    return np.where(n_dot_l > 0, _power(cosine, shininess), 0.0)


def view_vectors(points, camera) -> np.ndarray:
    """Unit vectors toward the viewer: ``normalize(eye - P)``, or constant for a parallel camera.

    Parameters
    ----------
    points : array_like, shape (..., 3)
    camera : Camera

    Returns
    -------
    numpy.ndarray, shape (..., 3) for perspective, (3,) for parallel (viewer at infinity).

    Examples
    --------
    >>> from shadekit.scene import Camera
    >>> view_vectors([[0, 0, 0]], Camera((0, 0, 2))).tolist()
    [[0.0, 0.0, 1.0]]
    >>> (view_vectors([[5, 5, 0]], Camera((0, 0, 2), parallel_scale=1)) + 0.0).tolist()  # + 0.0: no -0.0
    [0.0, 0.0, 1.0]
    """
    if camera.parallel:
        return -np.asarray(camera.direction, dtype=float)
    V, _ = normalize(np.asarray(camera.position, dtype=float) - np.asarray(points, dtype=float))
    return V


@dataclass(frozen=True)
class Illumination:
    """The model's terms at each sample point, linear RGB, shape (..., 3), unclamped."""

    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray

    @property
    def rgb(self) -> np.ndarray:
        """``ambient + diffuse + specular``."""
        return self.ambient + self.diffuse + self.specular


def illuminate(points, normals, V, lights, material, ambient, *, terms=None) -> Illumination:
    """Evaluate the local model at sample points, summed over lights, per RGB channel.

    Parameters
    ----------
    points : array_like, shape (..., 3)
        World positions (for point lights).
    normals : array_like, shape (..., 3)
        Unit normals, world frame; zero normals get ambient only.
    V : array_like, shape (..., 3) or (3,)
        Unit vectors toward the viewer (see :func:`view_vectors`).
    lights : sequence of DirectionalLight / PointLight
    material : Material
    ambient : array_like, shape (3,)
        Ia.
    terms : set of str or None, keyword-only
        Terms to compute among ``{"ambient", "diffuse", "specular", "attenuation"}``
        (a Blinn highlight under a directional light and a constant V computes H
        once: the planner's ``constant_halfway``)
        (from :func:`shadekit.plan`, which leaves out what the scene does not call
        for); ``None`` computes all. A term left out is zero; without
        ``"attenuation"`` fat is taken as 1 (exact when every point light's
        attenuation is (1, 0, 0)). What is asked for is computed, even if zero.

    Returns
    -------
    Illumination

    Examples
    --------
    >>> from shadekit.scene import DirectionalLight, Material
    >>> m = Material(color=(1, 1, 1), ka=0.1, kd=0.5, ks=0.0)
    >>> out = illuminate([[0, 0, 0]], [[0, 0, 1]], [0, 0, 1], [DirectionalLight((0, 1, 1))], m, (1, 1, 1))
    >>> out.rgb.round(6).tolist()
    [[0.453553, 0.453553, 0.453553]]
    """
    terms = {"ambient", "diffuse", "specular", "attenuation"} if terms is None else set(terms)
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    shape = np.broadcast_shapes(points.shape, normals.shape)
    zeros = np.zeros(shape)
    ambient_term = zeros + np.multiply(ambient, material.ka_rgb) if "ambient" in terms else zeros
    diffuse_term, specular_term = zeros.copy(), zeros.copy()
    kd, ks = np.asarray(material.kd_rgb), np.asarray(material.ks_rgb)
    want_diffuse, want_specular = "diffuse" in terms, "specular" in terms
    V = np.asarray(V, dtype=float)
    for light in lights:
        if not (want_diffuse or want_specular):
            break
        if not any(light.radiance):
            continue  # a light with no intensity adds nothing
        L, fat = light_vectors(points, light, attenuate="attenuation" in terms)
        Il = np.asarray(light.radiance)
        if want_diffuse:
            diffuse_term += (fat * lambert(normals, L))[..., None] * (Il * kd)
        if want_specular:
            if material.specular == "blinn":
                # Light and viewer at infinity: one halfway vector for the whole surface.
                H = halfway(L, V) if L.shape == (3,) and V.shape == (3,) else None
                highlight = blinn_specular(normals, L, V, material.shininess, H=H)
            else:
                highlight = phong_specular(normals, L, V, material.shininess)
            specular_term += (fat * highlight)[..., None] * (Il * ks)
    return Illumination(ambient_term, diffuse_term, specular_term)
