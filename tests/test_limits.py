"""The memory budget (issue 13): frames above it are refused up front, with size, estimate and limit."""

from __future__ import annotations

import pytest

from shadekit import limits
from shadekit.cli import main
from shadekit.compare import compare
from shadekit.raster.rasterize import rasterize, rasterize_layers
from shadekit.scenes import default_scene
from shadekit.pipeline import render
from shadekit.vtkref import vtk_render


@pytest.fixture
def small_budget(monkeypatch):
    monkeypatch.setenv("SHADEKIT_MEMORY_BUDGET", "512K")
    yield
    limits.set_memory_budget(None)


def test_parse_bytes_and_the_budget_sources(monkeypatch):
    assert limits.parse_bytes("2G") == 2**30 * 2 and limits.parse_bytes("1.5k") == 1536
    for bad in ("lots", "-1", "0", "nan", "inf"):
        with pytest.raises(ValueError, match="a memory budget must be"):
            limits.parse_bytes(bad)
    monkeypatch.delenv("SHADEKIT_MEMORY_BUDGET", raising=False)
    assert 0 < limits.memory_budget() <= limits.available_memory()
    monkeypatch.setenv("SHADEKIT_MEMORY_BUDGET", "3M")
    assert limits.memory_budget() == 3 * 2**20
    limits.set_memory_budget(12345)
    try:
        assert limits.memory_budget() == 12345
    finally:
        limits.set_memory_budget(None)
    monkeypatch.setenv("SHADEKIT_MEMORY_BUDGET", "many")
    with pytest.raises(ValueError, match="SHADEKIT_MEMORY_BUDGET"):
        limits.memory_budget()


@pytest.mark.parametrize("call, what", [(lambda s: render(s, "phong"), "frame"), (rasterize, "frame"),
                                        (rasterize_layers, "layered frame"), (vtk_render, "VTK window"),
                                        (compare, "comparison")])
def test_every_frame_entry_refuses_above_the_budget(small_budget, call, what):
    scene = default_scene((200, 150))
    with pytest.raises(limits.MemoryBudgetError, match=rf"a 200 x 150 {what} needs about .* MiB "
                                                       r".*above the memory budget of 0.5 MiB \(SHADEKIT_MEMORY_BUDGET\)"):
        call(scene)


def test_within_the_budget_nothing_changes(small_budget):
    assert render(default_scene((24, 18)), "phong").rgb.shape == (18, 24, 3)


def _nothing_may_render(monkeypatch):
    """Make every way to draw a picture raise: a refusal must come before any of them (no timing)."""
    import shadekit.bench.accuracy
    import shadekit.raster.kernels
    import shadekit.transparency.refraction
    import shadekit.vtkref

    def forbidden(*args, **kwargs):
        raise AssertionError("a frame was rendered before the budget refused it")

    monkeypatch.setattr(shadekit.raster.kernels, "raster_bands", forbidden)  # the one raster loop
    monkeypatch.setattr(shadekit.vtkref, "vtk_render", forbidden)
    monkeypatch.setattr(shadekit.bench.accuracy, "pixel_ray_ends", forbidden)  # the exact reference's rays
    monkeypatch.setattr(shadekit.transparency.refraction, "pixel_ray_ends", forbidden)


def test_a_huge_compare_is_refused_at_once(capsys, monkeypatch):
    _nothing_may_render(monkeypatch)
    with pytest.raises(SystemExit, match="a 20000 x 20000 comparison needs about ") as raised:
        main(["compare", "--size", "20000", "20000", "--out", "unused.png"])
    message = raised.value.code
    assert message.startswith("shadekit compare: a 20000 x 20000 comparison needs about ")
    assert "above the memory budget of" in message and "not tiled" in message


@pytest.mark.parametrize("sweep", ["accuracy", "transparency"])
def test_the_sweeps_refuse_a_huge_frame_before_any_work(tmp_path, sweep, monkeypatch):
    _nothing_may_render(monkeypatch)  # the scene is built (triangles counted), nothing rendered
    with pytest.raises(SystemExit, match=f"shadekit bench {sweep}: a 20000 x 20000 ") as raised:
        main(["bench", sweep, "--out", str(tmp_path / "out"), "--size", "20000", "20000", "--no-progress"])
    assert raised.value.code.startswith(f"shadekit bench {sweep}: a 20000 x 20000 ")
    assert not (tmp_path / "out").exists()
