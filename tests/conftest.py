"""Shared fixtures: off-screen pyvista, and the real meshes the tests run on.

Every real-mesh test runs on meshes that come with the project or its dependencies
(pyvista's wheel ships airplane, ant and nut; tests/data has spot), and also on the
meshes of ``../shared/meshes`` when that folder is there (``SHADEKIT_SHARED_MESHES``
names another folder; point it at a missing one to run as a fresh clone does). Tests
ask for meshes by what makes them hard (``OPEN_MESHES``, ``SCANNED_MESHES``, ...), so
a fresh clone runs each of them on a real mesh with the same property.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
import pyvista as pv
from pyvista import examples

pv.OFF_SCREEN = True
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")

DATA_DIR = Path(__file__).resolve().parent / "data"
MESH_DIR = Path(os.environ.get("SHADEKIT_SHARED_MESHES",
                               Path(__file__).resolve().parents[1].parent / "shared" / "meshes"))

#: Real meshes that come with the project (tests/data) or pyvista's wheel: always there.
BUNDLED_MESHES = {
    "airplane": Path(examples.planefile),  # open (223 boundary edges), 7 shells, a non-manifold edge
    "ant": Path(examples.antfile),  # closed, 15 shells
    "nut": Path(examples.nutfile),  # closed CAD part, sharp creases
    "spot": DATA_DIR / "spot.obj",  # vertices split at texture seams (CC0, tests/data/README.md)
    # The airplane's largest shell, its fuselage: one open shell with holes (28 boundary edges).
    "airplane-fuselage": lambda: examples.load_airplane().connectivity("largest").extract_surface(algorithm=None),
}
#: Meshes of ../shared/meshes, used as well when the folder is there.
SHARED_MESH_NAMES = tuple(name for name in ("stanford-bunny", "teapot", "spot", "fandisk", "suzanne")
                          if name not in BUNDLED_MESHES and (MESH_DIR / f"{name}.obj").is_file())
#: Every real mesh available: the bundled ones first.
MESH_NAMES = tuple(BUNDLED_MESHES) + SHARED_MESH_NAMES


def _with_shared(bundled: tuple[str, ...], shared: tuple[str, ...]) -> tuple[str, ...]:
    return bundled + tuple(name for name in shared if name in SHARED_MESH_NAMES)


#: One real shell with holes (open boundaries), as a scan is.
SCANNED_MESHES = _with_shared(("airplane-fuselage",), ("stanford-bunny",))
#: Real meshes of thousands of small triangles that fill a picture (image agreement tests).
DETAILED_MESHES = _with_shared(("spot",), ("stanford-bunny",))
#: Open surfaces made of separate shells.
OPEN_MESHES = _with_shared(("airplane",), ("teapot",))
#: Meshes with non-manifold edges.
NON_MANIFOLD_MESHES = _with_shared(("airplane",), ("suzanne",))
#: The mesh's up axis is +y (else +z), for scenes that stand a mesh on a floor.
Y_UP = {"airplane": False, "airplane-fuselage": False, "ant": True, "nut": False, "spot": True, "stanford-bunny": True, "teapot": True,
        "fandisk": True, "suzanne": True}


def mesh_path(name: str) -> Path:
    """Path of a real test mesh (bundled, or in ../shared/meshes)."""
    if name in BUNDLED_MESHES:
        source = BUNDLED_MESHES[name]
        if callable(source):  # derived from a bundled mesh: written once per machine
            path = Path(tempfile.gettempdir()) / f"shadekit-test-meshes-{os.getuid()}" / f"{name}.vtk"
            if not path.is_file():
                path.parent.mkdir(parents=True, exist_ok=True)
                partial = path.with_suffix(f".{os.getpid()}.vtk")
                source().save(partial)
                os.replace(partial, path)
            return path
        return source
    path = MESH_DIR / f"{name}.obj"
    if not path.is_file():
        # Not a skip: a test that needs ../shared would skip on every fresh clone.
        pytest.fail(f"real test mesh {name}.obj not found in {MESH_DIR}: tests must ask for meshes through "
                    "MESH_NAMES, SCANNED_MESHES, DETAILED_MESHES, OPEN_MESHES or NON_MANIFOLD_MESHES (tests/conftest.py)")
    return path


def shared_mesh(name: str) -> pv.PolyData:
    """A real test mesh as pyvista reads it."""
    return pv.read(mesh_path(name))


@pytest.fixture(scope="session", params=DETAILED_MESHES)
def detailed(request) -> pv.PolyData:
    """Each real mesh of DETAILED_MESHES (spot, and the bunny when ../shared is there)."""
    return shared_mesh(request.param)


def interior(coverage: np.ndarray) -> np.ndarray:
    from shadekit.compare import interior_mask

    return interior_mask(coverage)
