"""Shared fixtures: off-screen pyvista, the real meshes in ../shared/meshes."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv

pv.OFF_SCREEN = True
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

MESH_DIR = Path(__file__).resolve().parents[1].parent / "shared" / "meshes"
MESH_NAMES = ("stanford-bunny", "teapot", "spot", "fandisk", "suzanne")


def mesh_path(name: str) -> Path:
    """Path of a shared mesh, or skip the test with a clear message when it is absent."""
    path = MESH_DIR / f"{name}.obj"
    if not path.is_file():
        pytest.skip(f"real test mesh {name}.obj not found in {MESH_DIR} (the ../shared/meshes folder is absent)")
    return path


@pytest.fixture(scope="session")
def bunny() -> pv.PolyData:
    return pv.read(mesh_path("stanford-bunny"))


def interior(coverage: np.ndarray) -> np.ndarray:
    from shadekit.compare import interior_mask

    return interior_mask(coverage)
