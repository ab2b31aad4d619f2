"""Run each colour gallery script off-screen and check it writes real pictures."""

import os
import runpy
from pathlib import Path

import numpy as np
import pytest

GALLERY = Path(__file__).resolve().parents[1] / "gallery" / "02_colors"
SCRIPTS = sorted(GALLERY.glob("plot_*.py"))


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda p: p.stem)
def test_gallery_script_writes_png(script, tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pyvista

    monkeypatch.setenv("SHADEKIT_GALLERY_OUT", str(tmp_path))
    monkeypatch.setenv("VTK_DEFAULT_OPENGL_WINDOW", os.environ.get("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow"))
    monkeypatch.setattr(pyvista, "OFF_SCREEN", True)
    try:
        runpy.run_path(str(script), run_name="__main__")
    finally:
        plt.close("all")
        pyvista.close_all()
    pngs = sorted(tmp_path.glob("*.png"))
    assert pngs, f"{script.name} wrote no PNG"
    for png in pngs:
        assert png.stat().st_size > 20_000, f"{png.name} is suspiciously small"
        image = plt.imread(png)
        assert image.shape[0] > 300 and image.shape[1] > 300
        # Not a blank picture: many distinct colours.
        colours = np.unique((image[..., :3] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
        assert len(colours) > 500, f"{png.name} has only {len(colours)} colours"


def test_all_expected_pictures_exist():
    names = {p.stem for p in SCRIPTS}
    assert {"plot_rgb_cmy_cubes", "plot_hexcones", "plot_interpolation", "plot_spectrum"} <= names
