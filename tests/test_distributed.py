"""Sweeps and orbit frames on Dask workers (issue 13): the same rows and pixels as the serial run."""

from __future__ import annotations

import dataclasses

import imageio.v3 as iio
import numpy as np
import pytest
import pyvista as pv

from shadekit.bench.accuracy import run_accuracy_sweep
from shadekit.bench.transparency import run_transparency_sweep
from shadekit.cli import main
from shadekit.distributed import local_cluster, task_runner

TIMINGS = ("time_s", "time_min_s", "times_s", "first_call_s")


def _rows(sweep):
    return [{k: v for k, v in dataclasses.asdict(run).items() if k not in TIMINGS} for run in sweep.runs]


@pytest.fixture(scope="module")
def scheduler():
    with local_cluster(2) as cluster:  # spawned workers, one thread each, as --workers 2 makes
        yield cluster.scheduler_address


def test_accuracy_rows_equal_the_serial_run(scheduler):
    options = dict(levels=(4, 6, 8), size=(32, 24), repeats=1, progress=False)
    serial = run_accuracy_sweep(None, **options)
    parallel = run_accuracy_sweep(None, scheduler=scheduler, **options)
    assert len(serial.runs) == 9 and _rows(parallel) == _rows(serial)


def test_transparency_rows_equal_the_serial_run(scheduler):
    options = dict(levels=(8, 12), plane_levels=(1,), size=(32, 32), repeats=1, progress=False)
    serial = run_transparency_sweep(None, **options)
    parallel = run_transparency_sweep(None, scheduler=scheduler, **options)
    assert _rows(parallel) == _rows(serial)


def test_orbit_frames_are_the_serial_frames(scheduler, tmp_path):
    mesh = tmp_path / "sphere.vtp"
    pv.Sphere(theta_resolution=12, phi_resolution=8).save(mesh)
    common = ["render", str(mesh), "--model", "gouraud", "--size", "32", "24", "--orbit", "3", "--no-progress"]
    assert main(common + ["--out", str(tmp_path / "serial")]) == 0
    assert main(common + ["--out", str(tmp_path / "dask"), "--scheduler", scheduler]) == 0
    for index in range(3):
        name = f"frame_{index:03d}.png"
        assert (iio.imread(tmp_path / "serial" / name) == iio.imread(tmp_path / "dask" / name)).all()
    assert iio.imread(tmp_path / "dask" / "orbit.gif").shape == (3, 24, 32, 3)
    assert not (iio.imread(tmp_path / "serial" / "frame_000.png") == iio.imread(tmp_path / "serial" / "frame_001.png")).all()


def test_render_one_picture(tmp_path):
    mesh = tmp_path / "sphere.vtp"
    pv.Sphere(theta_resolution=12, phi_resolution=8).save(mesh)
    assert main(["render", str(mesh), "--out", str(tmp_path / "one.png"), "--size", "32", "24"]) == 0
    assert iio.imread(tmp_path / "one.png").shape == (24, 32, 3)


def test_runner_arguments_are_checked():
    for bad in (dict(workers=0), dict(workers=True), dict(scheduler=""), dict(workers=2, scheduler="tcp://x:1")):
        with pytest.raises(ValueError):
            with task_runner(**bad):
                pass
    with task_runner() as run:  # serial: in order, no Dask
        assert run(np.add, [(1, 2), (3, 4)]) == [3, 7]


def test_workers_and_scheduler_are_exclusive(capsys):
    with pytest.raises(SystemExit) as raised:
        main(["bench", "accuracy", "--workers", "2", "--scheduler", "tcp://localhost:8786"])
    assert raised.value.code == 2
    assert "not allowed with argument" in capsys.readouterr().err
