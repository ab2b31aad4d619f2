"""One place that decides how shadekit's numba kernels are compiled and cached.

``cache=True`` makes numba write compiled kernels next to the source (the package's
``__pycache__``), or, where that is read-only, to the user cache; ``NUMBA_CACHE_DIR``
overrides both (numba reads it itself). Where no location is writable numba refuses
the decoration ("no locator available") and the import would fail; shadekit then
compiles without a disk cache instead (every process pays the compile time again,
see ``benchmarks/bench_raster.py`` for how long that is).

numba keys the cache on the kernel's own source file, so every kernel sits in one
module with the jitted helpers it calls (``raster/kernels.py``, ``shadows/rays.py``, ...).
"""

from __future__ import annotations

import numba

__all__ = ["kernel"]


def kernel(*, parallel: bool = False, inline: bool = False):
    """``numba.njit(cache=True, parallel=parallel, nogil=True)``, falling back to no disk cache."""

    # "always": numba inlines the helper's IR into its callers (small helpers inside hot loops).
    mode = "always" if inline else "never"

    def decorate(function):
        try:
            return numba.njit(cache=True, parallel=parallel, nogil=True, inline=mode)(function)
        except RuntimeError as error:  # numba: "cannot cache function ...: no locator available"
            if "locator" not in str(error):
                raise
            return numba.njit(cache=False, parallel=parallel, nogil=True, inline=mode)(function)

    return decorate
