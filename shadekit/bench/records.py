"""What the benchmark sweeps share: the run records' behaviour, the timing loop, the progress bar, JSON.

:mod:`shadekit.bench.accuracy` (flat / Gouraud / Phong against an exact ellipsoid)
and :mod:`shadekit.bench.transparency` (compositing and refraction against exact
references) measure the same things (errors over the compared pixels, ΔE shares,
wall times) and write them the same way (CSV rows, strict JSON with the machine).
Their run records are frozen dataclasses deriving from :class:`SweepRun`, which
gives both the CSV row and the way back from JSON.
"""

from __future__ import annotations

import math
import os
import platform
import sys
import time
from dataclasses import asdict, fields

import numpy as np

__all__ = ["SweepRun", "Progress", "as_count", "time_calls", "runs_from_json", "json_safe", "machine"]


class SweepRun:
    """Base of the sweeps' run records (frozen dataclasses with a ``times_s`` tuple field).

    Examples
    --------
    >>> from dataclasses import dataclass
    >>> @dataclass(frozen=True)
    ... class Run(SweepRun):
    ...     level: int
    ...     times_s: tuple
    >>> Run(8, (0.5, 0.25)).as_row()
    {'level': 8, 'times_s': '0.5;0.25'}
    >>> Run.from_json({"level": 8, "times_s": [0.5, 0.25]})
    Run(level=8, times_s=(0.5, 0.25))
    """

    def as_row(self) -> dict:
        """A flat dict for CSV: ``times_s`` joined with ``;``."""
        row = asdict(self)
        row["times_s"] = ";".join(f"{t:.6g}" for t in self.times_s)
        return row

    @classmethod
    def from_json(cls, entry: dict):
        """The record back from its JSON form (null -> NaN, lists -> tuples).

        Parameters
        ----------
        entry : dict
            One run as written to the sweep's JSON file.

        Returns
        -------
        SweepRun
            An instance of the class it is called on.
        """
        values = {f.name: (math.nan if entry[f.name] is None else entry[f.name]) for f in fields(cls)}
        values["times_s"] = tuple(values["times_s"])
        return cls(**values)


def runs_from_json(entries, run_type) -> tuple:
    """``run_type.from_json`` of every entry, as a tuple."""
    return tuple(run_type.from_json(entry) for entry in entries)


class Progress:
    """A plain text progress bar on a stream (stderr): ``[#####.....] 5/10 label  3.2 s``."""

    def __init__(self, total: int, *, stream=None, enabled: bool = True, width: int = 28, name: str = "accuracy"):
        self.total, self.done, self.width, self.name = total, 0, width, name
        self.stream = sys.stderr if stream is None else stream
        self.enabled = enabled
        self.start = time.perf_counter()
        self._last_length = 0

    def skip(self, steps: int, label: str) -> None:
        """Count ``steps`` steps done at once (a task finished elsewhere) and redraw with ``label``."""
        self.done += steps - 1
        self.update(label)

    def update(self, label: str) -> None:
        """Count one step done and redraw with ``label``."""
        self.done += 1
        if not self.enabled:
            return
        filled = int(round(self.width * self.done / self.total))
        text = (f"{self.name} [{'#' * filled}{'.' * (self.width - filled)}] {self.done}/{self.total} "
                f"{label}  {time.perf_counter() - self.start:.1f} s")
        padding = " " * max(0, self._last_length - len(text))
        self._last_length = len(text)
        self.stream.write("\r" + text + padding)
        if self.done == self.total:
            self.stream.write("\n")
        self.stream.flush()


def as_count(value, name: str, *, minimum: int) -> int:
    """``value`` as an int >= ``minimum``, or a TypeError / ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an int, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value!r}")
    return int(value)


def time_calls(calls: dict, repeats: int, bar: Progress, label: str) -> dict:
    """Per named call: the last result, the first call's duration and ``repeats`` timed calls.

    The first call of each is made (and kept apart, it holds numba's compile) before
    any timed call; the timed calls then go round the names in turn, so a burst of load
    from other processes falls on every contender of the level alike.
    """
    results, first, times = {}, {}, {name: [] for name in calls}
    for name, call in calls.items():
        start = time.perf_counter()
        results[name] = call()
        first[name] = time.perf_counter() - start
        bar.update(f"{label} {name} first call")
    for repeat in range(repeats):
        for name, call in calls.items():
            start = time.perf_counter()
            results[name] = call()
            times[name].append(time.perf_counter() - start)
            bar.update(f"{label} {name} {repeat + 1}/{repeats}")
    return {name: (results[name], first[name], times[name]) for name in calls}


def json_safe(value):
    """NaN (a run with no compared pixels) as JSON null, tuples as lists; strict JSON."""
    if isinstance(value, dict):
        return {key: json_safe(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def machine() -> dict:
    """The machine a sweep ran on (platform, cores, numba threads, load, versions), for its JSON."""
    import numba  # noqa: PLC0415

    return {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
            "cpu_count": os.cpu_count(), "numba_threads": int(numba.get_num_threads()),
            "load_average_1min": os.getloadavg()[0] if hasattr(os, "getloadavg") else None,
            "python": platform.python_version(), "numpy": np.__version__, "numba": numba.__version__}
