"""Input checking shared by the colour functions (private)."""

from __future__ import annotations

import numpy as np

__all__ = ["as_channels", "as_float_array", "result_dtype"]


def result_dtype(dtype: np.dtype) -> np.dtype:
    """The floating dtype a computation on ``dtype`` input is done in.

    float32 and float64 are kept; float16 is widened to float32; integers
    and booleans are computed in float64.
    """
    dtype = np.dtype(dtype)
    if dtype == np.float16:
        return np.dtype(np.float32)
    if dtype.kind == "f":
        return dtype
    return np.dtype(np.float64)


def as_float_array(value, name: str) -> np.ndarray:
    """``value`` as a real floating array, or a TypeError naming ``name``."""
    array = np.asarray(value)
    if array.dtype.kind not in "biuf":
        raise TypeError(
            f"{name} must be real numbers (bool, int or float), got an array of "
            f"dtype {array.dtype!s} ({type(value).__name__})"
        )
    return array.astype(result_dtype(array.dtype), copy=False)


def as_channels(value, name: str, channels: int = 3) -> np.ndarray:
    """``value`` as a float array whose last axis has ``channels`` entries.

    Raises
    ------
    TypeError
        If ``value`` is not real-numeric (strings, objects, complex).
    ValueError
        If the last axis is not of length ``channels``.
    """
    array = as_float_array(value, name)
    if array.ndim == 0 or array.shape[-1] != channels:
        raise ValueError(
            f"{name} must have {channels} channels on its last axis, shape (..., "
            f"{channels}); got shape {array.shape}"
        )
    return array
