"""Run independent tasks (sweep levels, orbit frames) serially, on local Dask workers, or on a cluster.

Dask distributed is the standard engine for embarrassingly parallel Python work that
must scale from a laptop to a cluster with the same code: :func:`task_runner` gives
either a plain loop (no Dask imported), a ``LocalCluster`` of ``workers`` spawned
processes (one thread each, ``NUMBA_NUM_THREADS=1`` and ``SHADEKIT_THREADS=1`` so
the workers do not fight over the cores, EGL for VTK, no dashboard), or a client of an
existing cluster at ``scheduler``. Results always come back in the order of the
tasks, so a parallel sweep writes the same rows as a serial one.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager

__all__ = ["WORKER_ENVIRONMENT", "local_cluster", "task_runner"]

#: Set in every local worker process before it imports anything.
WORKER_ENVIRONMENT = {"NUMBA_NUM_THREADS": "1", "SHADEKIT_THREADS": "1", "OMP_NUM_THREADS": "1",
                      "VTK_DEFAULT_OPENGL_WINDOW": "vtkEGLRenderWindow"}


def _check(workers, scheduler) -> None:
    if workers is not None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be a positive integer, got {workers!r}")
    if scheduler is not None and (not isinstance(scheduler, str) or not scheduler.strip()):
        raise ValueError(f"scheduler must be an address such as 'tcp://host:8786', got {scheduler!r}")
    if workers is not None and scheduler is not None:
        raise ValueError("give workers (a local cluster) or scheduler (an existing one), not both")


def local_cluster(workers: int):
    """A Dask ``LocalCluster`` of ``workers`` spawned processes, one thread each, no dashboard.

    Parameters
    ----------
    workers : int
        Worker processes.

    Returns
    -------
    distributed.LocalCluster
        Close it (or use it as a context manager) when done.
    """
    _check(workers, None)
    import dask
    from distributed import LocalCluster

    with dask.config.set({"distributed.worker.multiprocessing-method": "spawn"}):
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                            worker_dashboard_address=":0",  # a free port: none is fixed
                            env=dict(WORKER_ENVIRONMENT), silence_logs=40)


@contextmanager
def task_runner(workers: int | None = None, scheduler: str | None = None) -> Iterator[Callable]:
    """A function ``run(function, tasks, on_done=None)`` that returns ``[function(*task) for task in tasks]``.

    Parameters
    ----------
    workers : int or None
        Run on a new local cluster of this many worker processes (closed on exit).
    scheduler : str or None
        Run on the existing Dask cluster at this address (``tcp://host:8786``).
        Neither: run in this process, in order.

    Yields
    ------
    callable
        ``run(function, tasks, on_done=None)``: ``function`` must be importable (a
        module-level function) and ``tasks`` a sequence of argument tuples;
        ``on_done(index)`` is called as each task finishes (for a progress bar).
        Results in task order.
    """
    _check(workers, scheduler)
    if workers is None and scheduler is None:
        def run_here(function, tasks: Sequence[tuple], on_done=None):
            results = []
            for index, task in enumerate(tasks):
                results.append(function(*task))
                if on_done is not None:
                    on_done(index)
            return results

        yield run_here
        return
    from distributed import Client, as_completed

    cluster = local_cluster(workers) if workers is not None else None
    try:
        with Client(cluster if cluster is not None else scheduler, set_as_default=False) as client:
            def run_there(function, tasks: Sequence[tuple], on_done=None):
                tasks = _scatter_shared(client, tasks)
                futures = [client.submit(function, *task, pure=False) for task in tasks]
                index_of = {future.key: index for index, future in enumerate(futures)}
                for future in as_completed(futures, loop=client.loop):
                    future.result()  # raise a task's error here, with its traceback
                    if on_done is not None:
                        on_done(index_of[future.key])
                return [future.result() for future in futures]

            yield run_there
    finally:
        if cluster is not None:
            cluster.close()


def _scatter_shared(client, tasks: Sequence[tuple]) -> list[tuple]:
    """Send each argument object that several tasks share (a reference image, a mesh) to the
    workers once, and pass its future instead (scalars and strings go with the task)."""
    simple = (int, float, str, bool, type(None))
    counts: dict[int, int] = {}
    for task in tasks:
        for argument in task:
            if not isinstance(argument, simple) and not _small_tuple(argument):
                counts[id(argument)] = counts.get(id(argument), 0) + 1
    shared = {}
    for task in tasks:
        for argument in task:
            if counts.get(id(argument), 0) > 1 and id(argument) not in shared:
                shared[id(argument)] = client.scatter(argument, broadcast=True, hash=False)
    return [tuple(shared.get(id(argument), argument) for argument in task) for task in tasks]


def _small_tuple(value) -> bool:
    return isinstance(value, tuple) and len(value) <= 8 and all(isinstance(v, (int, float, str)) for v in value)


def in_worker() -> bool:
    """True inside a local shadekit worker (its environment pins one thread)."""
    return os.environ.get("SHADEKIT_THREADS") == "1" and os.environ.get("NUMBA_NUM_THREADS") == "1"
