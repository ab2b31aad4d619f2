"""Argument checks shared by every layer: each error names the argument, what was
expected and what came."""

from __future__ import annotations

import numbers
from dataclasses import fields

import numpy as np


def as_vector3(value, name: str, *, nonzero: bool = False, nonnegative: bool = False) -> tuple[float, float, float]:
    """Return ``value`` as a tuple of three finite floats, or raise naming ``name``."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be 3 numbers, got {value!r}") from None
    if array.shape != (3,):
        raise ValueError(f"{name} must have shape (3,), got shape {array.shape} from {value!r}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if nonzero and not np.any(array):
        raise ValueError(f"{name} must not be the zero vector, got {value!r}")
    if nonnegative and np.any(array < 0):
        raise ValueError(f"{name} must be non-negative, got {value!r}")
    return tuple(float(x) for x in array)


def as_channels(value, name: str) -> tuple[float, float, float]:
    """A non-negative coefficient given as a scalar or per RGB channel, as 3 floats."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        value = (value, value, value)
    return as_vector3(value, name, nonnegative=True)


def as_scalar(value, name: str, *, minimum: float | None = None, exclusive: bool = False) -> float:
    """A finite real number, optionally bounded below."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if minimum is not None:
        if exclusive and value <= minimum:
            raise ValueError(f"{name} must be > {minimum}, got {value!r}")
        if not exclusive and value < minimum:
            raise ValueError(f"{name} must be >= {minimum}, got {value!r}")
    return value


def as_choice(value, name: str, choices: tuple[str, ...]) -> str:
    """``value`` if it is one of the strings ``choices``, else a ValueError naming ``name``."""
    if not isinstance(value, str) or value not in choices:
        raise ValueError(f"{name} must be one of {choices}, got {value!r}")
    return value


def as_points(value, name: str) -> np.ndarray:
    """``value`` as a C-contiguous (n, 3) float64 array of finite xyz rows, or raise naming ``name``."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of xyz coordinates, got {type(value).__name__}") from None
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{name} must have shape (n, 3), got shape {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError(f"{name} must be finite; row {int(np.argmax(~np.isfinite(array).all(axis=1)))} is not")
    return np.ascontiguousarray(array)


def read_only_view(array, dtype=None) -> np.ndarray:
    """A read-only C-contiguous view of ``array`` (a copy only where the dtype or layout needs one).

    The array itself stays writable. What the numba kernels are handed: numba compiles
    read-only and writable arrays separately, so passing every input this way keeps one
    compiled specialisation per kernel.

    Examples
    --------
    >>> values = np.arange(3.0)
    >>> view = read_only_view(values)
    >>> view.flags.writeable, values.flags.writeable
    (False, True)
    """
    view = np.ascontiguousarray(array, dtype=dtype).view()
    view.flags.writeable = False
    return view


def freeze(record) -> None:
    """Make every numpy array field of the dataclass instance ``record`` read-only (in place)."""
    for f in fields(record):
        value = getattr(record, f.name)
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
