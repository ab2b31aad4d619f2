"""Image regression of the figures the README and the docs show (pytest-pyvista baselines in tests/image_cache).

The compare figure at the README's size is in tests/test_figure_labels.py (it shares that module's comparisons).

Regenerate deliberately, after looking at the new pictures: ``python -m pytest
tests/test_figure_images.py --reset_image_cache`` (``--add_missing_images`` for new ones).
"""

from __future__ import annotations

import runpy
from pathlib import Path

import numpy as np
import pytest

GALLERY = Path(__file__).resolve().parents[1] / "gallery"


def test_shadow_volume_figure_image_regression(verify_image_cache):
    """The sphere's shadow volume, its silhouette, the light and the key (gallery/05_shadows/plot_shadow_volumes.py)."""
    from shadekit.shadows.figures import shadow_volume_figure
    from shadekit.shadows.scenes import caster_over_plane

    scene = caster_over_plane(gap=1.0, size=(320, 240), camera_position=(7.0, -9.5, 4.0), light="point",
                              light_position=(-2.4, -1.2, 4.8))
    plotter = shadow_volume_figure(scene, name="sphere")
    plotter.show()


def test_mach_band_figure_image_regression(verify_image_cache, tmp_path, monkeypatch):
    """The Mach-band figure as the gallery script writes it (matplotlib), shown at half size."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from shadekit.plots.images import image_panels

    monkeypatch.setenv("SHADEKIT_GALLERY_OUT", str(tmp_path))
    try:
        runpy.run_path(str(GALLERY / "01_shading" / "plot_mach_bands.py"), run_name="__main__")
    finally:
        plt.close("all")
    picture = plt.imread(tmp_path / "mach_bands.png")[::2, ::2, :3]
    plotter = image_panels([("", (255 * picture).round().astype(np.uint8))], columns=1)
    plotter.show()


@pytest.fixture(autouse=True)
def _anti_aliasing_off(monkeypatch):
    """Every plotter of these tests without multisampling (pixel-exact baselines)."""
    import pyvista as pv

    show = pv.Plotter.show

    def exact_show(self, *args, **kwargs):
        self.render_window.SetMultiSamples(0)
        self.disable_anti_aliasing()
        return show(self, *args, **kwargs)

    monkeypatch.setattr(pv.Plotter, "show", exact_show)
