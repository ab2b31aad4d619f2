"""Transmission coefficients: the course's constant kt and Kay's normal-dependent model.

Kay and Greenberg's model makes a curved transparent surface (a vase, a bottle)
less transparent near its silhouette, where the light crosses more material::

    kt = kt_min + (kt_max - kt_min) * (1 - (1 - |Nz|)^m)

with ``Nz`` the z component of the unit normal in view coordinates (the camera looks
down -z): ``kt_max`` where the surface faces the viewer (``|Nz| = 1``), ``kt_min`` at
the silhouette (``Nz = 0``). Back faces have ``Nz < 0`` and unit normals in floating
point can have ``|Nz|`` slightly above 1, where ``1 - Nz`` leaves [0, 1] and a
fractional power gives NaN: the formula takes ``|Nz|`` clamped to [0, 1]
(ARCHITECTURE.md, "Numerical hard cases"). NaN stays NaN (it is never clamped away).
"""

from __future__ import annotations

import numpy as np

from shadekit.scene import Material

__all__ = ["kay_transmission", "material_transmission", "view_normal_z"]


def _unit_interval(value, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number in [0, 1], got {value!r}") from None
    if not 0.0 <= number <= 1.0:
        raise ValueError(f"{name} must be in [0, 1], got {value!r}")
    return number


def kay_transmission(normal_z, kt_min: float, kt_max: float, exponent: float = 2.0) -> np.ndarray:
    """Kay's transmission ``kt_min + (kt_max - kt_min)(1 - (1 - |Nz|)^m)``.

    Parameters
    ----------
    normal_z : array_like, any shape
        z component of the unit normal in view coordinates (dimensionless). Any sign:
        ``|Nz|`` is used, clamped to [0, 1].
    kt_min, kt_max : float
        Transmission at the silhouette and facing the viewer, each in [0, 1]
        (``kt_min > kt_max`` is allowed: more transparent at the rim).
    exponent : float
        m > 0 (2 or 3 in the course).

    Returns
    -------
    numpy.ndarray, shape of ``normal_z``, float64
        kt in [min(kt_min, kt_max), max(kt_min, kt_max)]; NaN where ``normal_z`` is NaN.

    Examples
    --------
    >>> kay_transmission([1.0, 0.0, -1.0, 1.0000001, 0.5], 0.2, 0.9).round(6).tolist()
    [0.9, 0.2, 0.9, 0.9, 0.725]
    """
    kt_min = _unit_interval(kt_min, "kt_min")
    kt_max = _unit_interval(kt_max, "kt_max")
    try:
        m = float(exponent)
    except (TypeError, ValueError):
        raise TypeError(f"exponent must be a positive number, got {exponent!r}") from None
    if not (np.isfinite(m) and m > 0):
        raise ValueError(f"exponent must be a positive finite number, got {exponent!r}")
    try:
        nz = np.asarray(normal_z, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"normal_z must be an array of numbers, got {type(normal_z).__name__}") from None
    # |Nz| in [0, 1]: back faces (Nz < 0) and rounding (|Nz| = 1 + 4e-7) keep the base in [0, 1].
    base = 1.0 - np.clip(np.abs(nz), 0.0, 1.0)
    return kt_min + (kt_max - kt_min) * (1.0 - base ** m)


def material_transmission(material: Material, normal_z=None) -> np.ndarray | float:
    """kt of ``material``: its constant ``kt`` (linear model) or Kay's from ``normal_z``.

    Parameters
    ----------
    material : Material
    normal_z : array_like or None
        View-space z of the unit normals where kt is wanted; needed for Kay's model,
        ignored (the result broadcast to its shape) for the linear one.

    Returns
    -------
    float or numpy.ndarray (shape of ``normal_z``)

    Examples
    --------
    >>> material_transmission(Material(kt=0.4), [0.1, 0.9]).tolist()
    [0.4, 0.4]
    >>> material_transmission(Material(kt_min=0.1, kt_max=0.8), [0.0, 1.0]).round(6).tolist()
    [0.1, 0.8]
    """
    if not isinstance(material, Material):
        raise TypeError(f"material must be a Material, got {type(material).__name__}")
    if not material.kay:
        return material.kt if normal_z is None else np.full(np.shape(normal_z), material.kt)
    if normal_z is None:
        raise ValueError("normal_z is needed for a material with Kay's model (kt_min and kt_max given)")
    return kay_transmission(normal_z, material.kt_min, material.kt_max, material.kay_exponent)


def view_normal_z(normals, view_matrix) -> np.ndarray:
    """z of world-frame unit normals in view coordinates (the camera looks down -z).

    Parameters
    ----------
    normals : array_like, shape (..., 3)
        World frame, unit (or 0).
    view_matrix : array_like, shape (4, 4)
        World -> view (``Camera.view_matrix()``); only its rotation is used.

    Returns
    -------
    numpy.ndarray, shape (...)
        ``Nz``, +1 for a normal pointing at the camera.

    Examples
    --------
    >>> from shadekit.scene import Camera
    >>> view_normal_z([[0, 0, 1.0], [1.0, 0, 0]], Camera((0, 0, 5)).view_matrix()).tolist()
    [1.0, 0.0]
    """
    normals = np.asarray(normals, dtype=np.float64)
    if normals.shape[-1:] != (3,):
        raise ValueError(f"normals must have shape (..., 3), got {normals.shape}")
    matrix = np.asarray(view_matrix, dtype=np.float64)
    if matrix.shape != (4, 4):
        raise ValueError(f"view_matrix must have shape (4, 4), got {matrix.shape}")
    return normals @ matrix[2, :3]
