"""The memory budget: a frame that would not fit is refused before any buffer is allocated.

Every entry that allocates frame buffers (:func:`shadekit.raster.rasterize.rasterize_with_weights`,
:func:`shadekit.raster.rasterize.rasterize_layers`, VTK's reference window in
:mod:`shadekit.vtkref`, :func:`shadekit.compare.compare`) first estimates the bytes the
frame needs and raises :class:`MemoryBudgetError` (a ValueError) when the estimate
is above the budget, with the size, the estimate and the budget in the message. A
request for a 20000 x 20000 frame is refused at once instead of being killed by the
kernel's out-of-memory killer half way through. A whole :class:`~shadekit.shading.fragment.Frame`
above the budget is refused; :mod:`shadekit.tiles` renders such a frame in tiles
(pixel-identical) into a PNG with bounded memory, and ``shadekit render`` does so;
VTK's reference window and the comparison figure cannot be tiled and are refused.

The budget is, in this order: the value given to :func:`set_memory_budget`; the
environment variable ``SHADEKIT_MEMORY_BUDGET`` (bytes, or a number with a binary
suffix ``K``, ``M``, ``G``, ``T``: ``2G`` is 2 GiB); half of the memory available
now (``MemAvailable`` in ``/proc/meminfo``, else the physical memory from
``os.sysconf``). This module imports nothing heavy, so the command line can check a
size before it loads VTK.
"""

from __future__ import annotations

import math
import os
import re

__all__ = ["MemoryBudgetError", "available_memory", "check_frame", "check_scene", "frame_bytes",
           "memory_budget", "parse_bytes", "set_memory_budget"]

#: shadekit's frame, per pixel: z-buffer (float64 depth + int64 primitive, 16), the resolve
#: (perspective and screen-linear barycentrics 2 x 24, face and surface ids 16, flags 2) and the
#: four (H, W, 3) float64 outputs (ambient, diffuse, specular, colour: 96).
BYTES_PER_PIXEL = 16 + 48 + 16 + 2 + 96
#: Extra per pixel in list mode (:func:`rasterize_layers`): count and offsets (int64 each); the
#: per-fragment lists (16 bytes per fragment) come on top and are not known before counting.
LAYER_BYTES_PER_PIXEL = 16
#: VTK's off-screen window per pixel: RGBA colour front and back, float depth, llvmpipe's copies,
#: the screenshot as uint8 and float arrays (generous: Mesa's internals are not visible).
VTK_BYTES_PER_PIXEL = 32
#: :func:`shadekit.compare.compare` and its figure: a 3 x 3 panel window of VTK (9 frames' pixels)
#: while about twelve uint8 RGB images of the frame are held.
COMPARE_BYTES_PER_PIXEL = 9 * VTK_BYTES_PER_PIXEL + 12 * 3
#: Per point and per triangle of the scene, the per-frame screen arrays (window x, y, depth,
#: 1/w, clip codes; triangle bands, kinds, clipped copies).
BYTES_PER_POINT, BYTES_PER_TRIANGLE = 48, 96

_SUFFIXES = {"": 1, "B": 1, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}
_override: int | None = None


class MemoryBudgetError(ValueError):
    """A frame whose estimated memory is above the budget (refused before allocation)."""


def parse_bytes(text) -> int:
    """A byte count from an int or a string such as ``"1500000"``, ``"512M"``, ``"2G"``, ``"1.5GiB"``.

    Parameters
    ----------
    text : int or str
        Bytes, or a positive number with a binary suffix K, M, G or T (optionally
        followed by ``B`` or ``iB``).

    Returns
    -------
    int
        Positive.

    Examples
    --------
    >>> parse_bytes("2G"), parse_bytes("512m"), parse_bytes(4096)
    (2147483648, 536870912, 4096)
    """
    if isinstance(text, bool):
        raise TypeError(f"a memory budget must be bytes or a string like '2G', got {text!r}")
    if isinstance(text, (int, float)):
        value = float(text)
    elif isinstance(text, str):
        match = re.fullmatch(r"\s*([0-9]*\.?[0-9]+(?:[eE][0-9]+)?)\s*([KMGT]?)(?:I?B)?\s*", text.upper())
        if not match:
            raise ValueError(f"a memory budget must be bytes or a number with K, M, G or T, got {text!r}")
        value = float(match.group(1)) * _SUFFIXES[match.group(2)]
    else:
        raise TypeError(f"a memory budget must be bytes or a string like '2G', got {type(text).__name__}")
    if not math.isfinite(value) or value < 1:
        raise ValueError(f"a memory budget must be a positive finite number of bytes, got {text!r}")
    return int(value)


def available_memory() -> int:
    """Bytes of memory available to new allocations now: ``MemAvailable``, else physical memory.

    Returns
    -------
    int
        0 if the system says nothing (then no default budget applies).

    Examples
    --------
    >>> available_memory() > 0
    True
    """
    try:
        with open("/proc/meminfo") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 0


def set_memory_budget(budget=None) -> None:
    """Set the memory budget for this process, or (None) go back to the environment or the default.

    Parameters
    ----------
    budget : int, str or None
        Bytes or a string such as ``"2G"`` (see :func:`parse_bytes`); None clears the setting.

    Examples
    --------
    >>> set_memory_budget("1G"); memory_budget()
    1073741824
    >>> set_memory_budget(None)
    """
    global _override
    _override = None if budget is None else parse_bytes(budget)


def memory_budget() -> int:
    """The budget in bytes: :func:`set_memory_budget`, else ``SHADEKIT_MEMORY_BUDGET``, else half the available memory.

    Returns
    -------
    int
        0 means no limit (the system reported no memory figure).

    Examples
    --------
    >>> memory_budget() > 0
    True
    """
    if _override is not None:
        return _override
    configured = os.environ.get("SHADEKIT_MEMORY_BUDGET")
    if configured:
        try:
            return parse_bytes(configured)
        except (TypeError, ValueError) as error:
            raise ValueError(f"SHADEKIT_MEMORY_BUDGET: {error}") from None
    return available_memory() // 2


def _describe_budget() -> str:
    if _override is not None:
        return "set by shadekit.limits.set_memory_budget"
    if os.environ.get("SHADEKIT_MEMORY_BUDGET"):
        return "SHADEKIT_MEMORY_BUDGET"
    return f"half of the {_gib(available_memory())} available; set SHADEKIT_MEMORY_BUDGET to change it"


def _gib(n: float) -> str:
    return f"{n / 2**30:.2f} GiB" if n >= 2**28 else f"{n / 2**20:.1f} MiB"


def frame_bytes(width: int, height: int, *, n_points: int = 0, n_triangles: int = 0,
                bytes_per_pixel: int = BYTES_PER_PIXEL) -> int:
    """Estimated bytes one frame needs: pixels times ``bytes_per_pixel``, plus the per-frame triangle arrays.

    Parameters
    ----------
    width, height : int
        Frame size in pixels.
    n_points, n_triangles : int, keyword-only
        The scene's prepared points and triangles.
    bytes_per_pixel : int, keyword-only
        :data:`BYTES_PER_PIXEL` (shadekit's frame), :data:`VTK_BYTES_PER_PIXEL`, :data:`COMPARE_BYTES_PER_PIXEL`.

    Returns
    -------
    int

    Examples
    --------
    >>> frame_bytes(1024, 1024) // 2**20
    178
    """
    return (int(width) * int(height) * int(bytes_per_pixel) + int(n_points) * BYTES_PER_POINT
            + int(n_triangles) * BYTES_PER_TRIANGLE)


def check_frame(width: int, height: int, *, n_points: int = 0, n_triangles: int = 0,
                bytes_per_pixel: int = BYTES_PER_PIXEL, what: str = "frame") -> int:
    """Raise :class:`MemoryBudgetError` if the frame's estimate is above :func:`memory_budget`.

    Parameters
    ----------
    width, height : int
        Frame size in pixels.
    n_points, n_triangles : int, keyword-only
        The scene's prepared points and triangles.
    bytes_per_pixel : int, keyword-only
        See :func:`frame_bytes`.
    what : str, keyword-only
        What is being allocated, for the message.

    Returns
    -------
    int
        The estimate in bytes (when within the budget).

    Examples
    --------
    >>> set_memory_budget("64M")
    >>> check_frame(20000, 20000)
    Traceback (most recent call last):
    ...
    shadekit.limits.MemoryBudgetError: a 20000 x 20000 frame needs about 66.31 GiB (178 bytes per pixel...
    >>> set_memory_budget(None)
    """
    estimate = frame_bytes(width, height, n_points=n_points, n_triangles=n_triangles,
                           bytes_per_pixel=bytes_per_pixel)
    budget = memory_budget()
    if budget and estimate > budget:
        raise MemoryBudgetError(
            f"a {int(width)} x {int(height)} {what} needs about {_gib(estimate)} ({bytes_per_pixel} bytes per pixel"
            f"{f' and {n_triangles} triangles' if n_triangles else ''}), above the memory budget of "
            f"{_gib(budget)} ({_describe_budget()}); "
            + ("a whole frame is not held above the budget: render it in tiles with shadekit.tiles.render_to_png "
               "(what `shadekit render` does), or use a smaller size" if what == "frame" else
               f"a {what} is not tiled: use a smaller size"))
    return estimate


def check_scene(scene, *, layers: bool = False, bytes_per_pixel: int = BYTES_PER_PIXEL, what: str = "frame") -> int:
    """:func:`check_frame` for a :class:`shadekit.scene.Scene`: its size and its prepared triangles.

    Parameters
    ----------
    scene : Scene
        Any object with ``size`` (W, H) and ``surfaces`` (each with ``prepared``).
    layers : bool, keyword-only
        List mode (:func:`shadekit.raster.rasterize.rasterize_layers`): adds
        :data:`LAYER_BYTES_PER_PIXEL` (the per-fragment lists are not counted: unknown yet).
    bytes_per_pixel : int, keyword-only
        See :func:`frame_bytes`.
    what : str, keyword-only
        For the message.

    Returns
    -------
    int
        The estimate in bytes.
    """
    width, height = scene.size
    if layers:
        bytes_per_pixel, what = bytes_per_pixel + LAYER_BYTES_PER_PIXEL, "layered frame"
    n_points = sum(len(surface.prepared.points) for surface in scene.surfaces)
    n_triangles = sum(len(surface.prepared.triangles) for surface in scene.surfaces)
    return check_frame(width, height, n_points=n_points, n_triangles=n_triangles,
                       bytes_per_pixel=bytes_per_pixel, what=what)
