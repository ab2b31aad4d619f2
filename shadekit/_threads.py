"""Run a compiled kernel over index ranges on every core, from a small pool of Python threads.

The kernels are plain ``numba.njit(nogil=True)`` functions that take ``(start, stop,
...)`` and work on ``range(start, stop)``: they release the GIL, so threads run them
truly in parallel, and they compile several times faster than ``parallel=True``
kernels (numba's parfors pass and its threading layer cost about a second per kernel
on first use here; the engine has eight). Chunks are handed out dynamically, so
uneven work (a band of rows full of triangles beside an empty one) balances.

``SHADEKIT_THREADS`` sets the number of threads (default: the CPUs this process may use).
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

__all__ = ["n_threads", "run_chunks"]

_pool: ThreadPoolExecutor | None = None
_pool_pid = 0  # a forked child inherits the pool object but not its threads: it makes its own


def n_threads() -> int:
    """Threads the kernels run on: ``SHADEKIT_THREADS``, else the CPUs available to this process."""
    configured = os.environ.get("SHADEKIT_THREADS")
    if configured:
        try:
            return max(1, int(configured))
        except ValueError:
            raise ValueError(f"SHADEKIT_THREADS must be a positive integer, got {configured!r}") from None
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def run_chunks(kernel, n: int, *args, grain: int = 1, chunks_per_thread: int = 4) -> None:
    """``kernel(start, stop, *args)`` over ``[0, n)`` cut into chunks, on all threads.

    Parameters
    ----------
    kernel : callable
        A nogil compiled function of ``(start, stop, *args)``; its results must go to
        arrays among ``args`` (chunks write disjoint parts, or benign equal values).
    n : int
        Size of the index range.
    grain : int
        Run in one call when ``n`` is below this (small work is not worth the hand-off).
    chunks_per_thread : int
        Chunks per thread, for balance.

    Examples
    --------
    >>> import numpy as np
    >>> from shadekit._jit import kernel
    >>> @kernel()
    ... def double(start, stop, values):
    ...     for i in range(start, stop):
    ...         values[i] *= 2
    >>> values = np.arange(10.0)
    >>> run_chunks(double, len(values), values)
    >>> values.tolist()[:4]
    [0.0, 2.0, 4.0, 6.0]
    """
    global _pool, _pool_pid
    threads = n_threads()
    if threads == 1 or n < max(grain, 2):
        kernel(0, n, *args)
        return
    if _pool is None or _pool._max_workers != threads or _pool_pid != os.getpid():
        _pool = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="shadekit")
        _pool_pid = os.getpid()
    n_chunks = min(n, threads * chunks_per_thread)
    bounds = [n * k // n_chunks for k in range(n_chunks + 1)]
    futures = [_pool.submit(kernel, bounds[k], bounds[k + 1], *args) for k in range(n_chunks)]
    for future in futures:
        future.result()
