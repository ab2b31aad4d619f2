"""Every gallery script runs off-screen and writes at least one non-trivial picture."""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
import pytest

GALLERY = Path(__file__).resolve().parents[1] / "gallery"
SCRIPTS = sorted(GALLERY.glob("*/plot_*.py"))


def test_there_are_gallery_scripts():
    assert SCRIPTS


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_gallery_script_runs_off_screen(script, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.setenv("SHADEKIT_GALLERY_OUT", str(tmp_path))
    monkeypatch.setenv("SHADEKIT_GALLERY_REPEATS", "1")  # the times are not looked at here; the docs build uses all
    monkeypatch.chdir(tmp_path)
    import matplotlib.pyplot as plt
    import pyvista

    monkeypatch.setattr(pyvista, "OFF_SCREEN", True)
    try:
        runpy.run_path(str(script), run_name="__main__")
    finally:
        plt.close("all")
        pyvista.close_all()
    pictures = list(tmp_path.glob("*.png"))
    assert pictures, f"{script.name} wrote no PNG"
    for picture in pictures:
        image = plt.imread(picture)
        assert image.shape[0] > 50 and image.shape[1] > 50
        assert np.std(image[..., :3]) > 0.02, f"{picture.name} is blank"
        colours = np.unique((image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
        assert len(colours) > 100, f"{picture.name} has only {len(colours)} colours"
