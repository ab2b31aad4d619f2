"""Real meshes for the gallery and the docs, wherever they are run from.

The project's own figures use meshes that always come with its dependencies (pyvista's
wheel ships ``airplane``, ``ant`` and ``nut``; nothing is downloaded) and, when the
folder is there, the meshes of ``../shared/meshes`` beside the checkout (the Stanford
bunny, the teapot, ...). :func:`find_mesh` looks for a shared mesh in every likely
place, and when it is not found says so and hands back a bundled substitute (or
nothing), so a gallery script copied anywhere still runs and says what it left out.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pyvista as pv

__all__ = ["BUNDLED_MESHES", "find_mesh", "shared_mesh_dirs"]

#: Meshes pyvista's wheel carries (no download), by name.
BUNDLED_MESHES = ("airplane", "ant", "nut")


def _bundled(name: str) -> pv.PolyData:
    from pyvista import examples  # noqa: PLC0415

    return {"airplane": examples.load_airplane, "ant": examples.load_ant, "nut": examples.load_nut}[name]()


def shared_mesh_dirs(start=None) -> list[Path]:
    """Folders that may hold the shared meshes, most specific first (existing ones only).

    ``$SHADEKIT_SHARED_MESHES``; ``shared/meshes`` beside the checkout this package
    was imported from; and ``shared/meshes`` in the working directory, ``start`` (a
    script's path) and each of their parents.

    Parameters
    ----------
    start : str or path-like, optional
        A file or folder to search upward from (a gallery script's ``__file__``).

    Returns
    -------
    list of pathlib.Path

    Examples
    --------
    >>> all(folder.is_dir() for folder in shared_mesh_dirs())
    True
    """
    candidates = []
    if os.environ.get("SHADEKIT_SHARED_MESHES"):
        candidates.append(Path(os.environ["SHADEKIT_SHARED_MESHES"]))
    candidates.append(Path(__file__).resolve().parents[1].parent / "shared" / "meshes")
    for base in (Path.cwd(), *([Path(start)] if start is not None else [])):
        base = base.resolve()
        candidates += [folder / "shared" / "meshes" for folder in (base, *base.parents)]
    seen, found = set(), []
    for folder in candidates:
        if folder not in seen and folder.is_dir():
            seen.add(folder)
            found.append(folder)
    return found


def find_mesh(name: str, *, substitute: str | None = None, start=None, stream=None):
    """A shared mesh by name, else a bundled substitute, saying which.

    Parameters
    ----------
    name : str
        A mesh of ``shared/meshes`` without its suffix (``"stanford-bunny"``), or one of
        :data:`BUNDLED_MESHES`.
    substitute : str, optional, keyword-only
        A bundled mesh to use when ``name`` is not found (None: nothing).
    start : str or path-like, optional, keyword-only
        Where to search upward from besides the working directory (see :func:`shared_mesh_dirs`).
    stream : file-like, optional, keyword-only
        Where the message about a missing mesh goes (default: standard output).

    Returns
    -------
    (str, pyvista.PolyData) or None
        The name of the mesh used (``name`` or ``substitute``) and the mesh; None when
        ``name`` is missing and there is no substitute.

    Examples
    --------
    >>> import io
    >>> used, mesh = find_mesh("no-such-mesh", substitute="ant", stream=io.StringIO())
    >>> used, mesh.n_cells > 0
    ('ant', True)
    >>> find_mesh("no-such-mesh", stream=io.StringIO()) is None
    True
    """
    if substitute is not None and substitute not in BUNDLED_MESHES:
        raise ValueError(f"substitute must be one of {BUNDLED_MESHES}, got {substitute!r}")
    if name in BUNDLED_MESHES:
        return name, _bundled(name)
    folders = shared_mesh_dirs(start)
    for folder in folders:
        for suffix in (".obj", ".ply", ".stl", ".vtk", ".vtp"):
            path = folder / f"{name}{suffix}"
            if path.is_file():
                return name, pv.read(path)
    where = ", ".join(str(folder) for folder in folders) or "no shared/meshes folder found"
    hint = "set SHADEKIT_SHARED_MESHES=DIR to name the folder"
    stream = sys.stdout if stream is None else stream
    if substitute is None:
        print(f"mesh {name!r} not found ({where}; {hint}): left out", file=stream)
        return None
    print(f"mesh {name!r} not found ({where}; {hint}): using pyvista's bundled {substitute!r} instead",
          file=stream)
    return substitute, _bundled(substitute)
