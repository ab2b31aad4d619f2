"""How the shadow kernels are compiled and cached (the same rule as ``shadekit.raster._jit``).

``cache=True`` writes compiled kernels next to the source (the package's
``__pycache__``), or, where that is read-only, to the user cache; numba reads
``NUMBA_CACHE_DIR`` itself and it overrides both. Where no location is writable numba
refuses the decoration ("no locator available"); the kernels are then compiled
without a disk cache (each process pays the compile time again).

numba keys the cache on the kernel's own source file, so every kernel of this
package sits in one module with the jitted helpers it calls.
"""

from __future__ import annotations

import numba

__all__ = ["kernel"]


def kernel(*, parallel: bool = False):
    """``numba.njit(cache=True, parallel=parallel, nogil=True)``, falling back to no disk cache."""

    def decorate(function):
        try:
            return numba.njit(cache=True, parallel=parallel, nogil=True)(function)
        except RuntimeError as error:  # numba: "cannot cache function ...: no locator available"
            if "locator" not in str(error):
                raise
            return numba.njit(cache=False, parallel=parallel, nogil=True)(function)

    return decorate
