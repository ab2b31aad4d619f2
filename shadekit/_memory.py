"""Keep freed frame buffers in the process, so the next frame reuses them instead of faulting in new pages.

Every render allocates its frame buffers afresh (the Frame owns them). glibc hands
blocks above its mmap threshold (128 KiB to 32 MiB, adapting) straight back to the
kernel when they are freed, so the next frame of the same size faults every page in
again and the kernel zeroes it. On this project's machines (2-core VMs) that costs
more than the shading: writing four fresh 1024 x 1024 x 3 float64 buffers took
0.14 s, the same writes into reused memory 0.02-0.04 s (benchmarks/bench_raster.py,
docs/accuracy.md). VTK re-renders into buffers it keeps, so without this the
comparison would time the allocator, not the algorithms.

:func:`keep_freed_memory` raises glibc's mmap and trim thresholds (``mallopt``) so
that large blocks come from the heap and stay there when freed. The cost: the
process keeps up to ``TRIM_THRESHOLD`` bytes of freed memory instead of returning
it. Set ``SHADEKIT_MALLOC_TUNING=0`` before importing shadekit to leave the
allocator alone. Other C libraries (musl, macOS, Windows) are left as they are.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os

__all__ = ["keep_freed_memory", "MMAP_THRESHOLD", "TRIM_THRESHOLD"]

#: Blocks below this many bytes come from the heap (a 2048 x 2048 x 3 float64 frame is 96 MiB).
MMAP_THRESHOLD = 256 * 2**20
#: Freed memory at the top of the heap kept for reuse, at most.
TRIM_THRESHOLD = 1024 * 2**20
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3


def keep_freed_memory() -> bool:
    """Tune glibc's malloc to reuse freed frame buffers; True if it was done.

    Returns False (and changes nothing) where ``SHADEKIT_MALLOC_TUNING=0`` or the C
    library is not glibc.

    Examples
    --------
    >>> isinstance(keep_freed_memory(), bool)
    True
    """
    if os.environ.get("SHADEKIT_MALLOC_TUNING", "1") == "0":
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = [ctypes.c_int, ctypes.c_int], ctypes.c_int
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))
