"""The course's incremental scanline against direct barycentric evaluation: accumulated error bounded."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.raster import rasterize
from shadekit.raster.scanline import scanline_interpolate
from shadekit.scene import Camera, Material, Scene, Surface

# One triangle spanning a 4096-pixel-wide image: spans up to ~4096 additions long.
WIDTH, HEIGHT = 4096, 48
VALUES = np.array([[0.1, 0.9, 0.3], [0.95, 0.05, 0.5], [0.4, 0.6, 0.99]])


@pytest.fixture(scope="module")
def long_spans():
    triangle = pv.PolyData(np.array([[-2048.0, -24, 0], [2048, -15, 0], [-2040, 24, 0]]), faces=[3, 0, 1, 2])
    scene = Scene([Surface(triangle, Material())], [],
                  Camera((0, 0, 10), parallel_scale=HEIGHT / 2, clipping_range=(1, 20)), size=(WIDTH, HEIGHT))
    fragments = rasterize(scene, perspective_correct=False)
    direct = np.einsum("hwk,hwkc->hwc", fragments.barycentric, VALUES[fragments.screen.faces[np.maximum(fragments.face_id, 0)]])
    return fragments, direct


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_incremental_error_is_bounded_on_long_spans(long_spans, dtype):
    fragments, direct = long_spans
    covered = fragments.coverage
    walked = scanline_interpolate(fragments, VALUES, dtype=dtype)
    assert walked.dtype == dtype and not walked[~covered].any()
    error = np.abs(walked.astype(float) - direct)[covered]
    # Each addition rounds by at most eps/2 of the running value (<= 1), and the rounded
    # span constant C is off by eps/2 |C| on each of up to n steps: with n = span + rows
    # additions the error is below n * eps * max|I|.
    steps = WIDTH + HEIGHT
    bound = steps * np.finfo(dtype).eps * np.abs(VALUES).max()
    assert error.max() <= bound
    if dtype == np.float32:
        assert error.max() * 255 < 0.1  # measured 8.1e-5: 0.02 grey levels after 4096 steps
        assert error.max() > 100 * np.finfo(np.float32).eps  # and it does accumulate
    else:
        assert error.max() < 1e-12  # measured 1.5e-13


def test_scanline_covers_exactly_the_rasterized_pixels(long_spans):
    fragments, _ = long_spans
    walked = scanline_interpolate(fragments, VALUES + 1.0)  # all values > 0
    assert np.array_equal(walked.min(axis=-1) > 0, fragments.coverage)


def test_scanline_rejects_bad_arguments(long_spans):
    fragments, _ = long_spans
    with pytest.raises(ValueError, match="dtype"):
        scanline_interpolate(fragments, VALUES, dtype=np.int32)
    with pytest.raises(ValueError, match="values"):
        scanline_interpolate(fragments, VALUES[:2])
    with pytest.raises(TypeError, match="fragments"):
        scanline_interpolate(None, VALUES)
