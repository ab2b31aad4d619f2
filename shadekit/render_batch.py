"""Pictures of a mesh for the command line: one frame, or a light orbiting the mesh (frames and a GIF).

The orbit's frames are independent tasks, run in order here or on Dask workers
(:func:`shadekit.distributed.task_runner`); each task builds its scene from the mesh
and the light's angle alone, so a frame is the same pixels wherever it is rendered.
Images are written with imageio (PNG frames, an animated GIF).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from shadekit.bench.records import Progress
from shadekit.distributed import task_runner
from shadekit.scene import PointLight
from shadekit.scenes import mesh_scene
from shadekit.plan import MODELS
from shadekit.pipeline import render

__all__ = ["orbit_frame", "orbit_scene", "render_orbit", "render_picture"]


def _rotate(vector: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation of ``vector`` about the unit ``axis`` by ``angle`` radians."""
    cos, sin = math.cos(angle), math.sin(angle)
    return vector * cos + np.cross(axis, vector) * sin + axis * float(axis @ vector) * (1 - cos)


def orbit_frame(mesh, size, model: str, weld: bool, index: int, count: int) -> np.ndarray:
    """Frame ``index`` of ``count``: :func:`shadekit.scenes.mesh_scene`'s light turned about the view-up axis.

    Parameters
    ----------
    mesh : pyvista.DataSet
        The mesh (never modified).
    size : (W, H)
        Image size in pixels.
    model : {"flat", "gouraud", "phong", "auto"}
        Shading model (``"auto"``: the accuracy budget's choice, 1 grey level).
    weld : bool
        Merge coincident points first.
    index, count : int
        This frame and the number of frames; the light turns by ``2 pi index / count``
        about the axis through the mesh's centre along the camera's view-up.

    Returns
    -------
    numpy.ndarray, shape (H, W, 3), uint8
    """
    return render(orbit_scene(mesh, size, weld, index, count), model).to_uint8()


def orbit_scene(mesh, size, weld: bool, index: int, count: int):
    """The scene of :func:`orbit_frame`: :func:`shadekit.scenes.mesh_scene` with its light turned.

    Examples
    --------
    >>> import pyvista as pv
    >>> orbit_scene(pv.Sphere(), (32, 24), False, 0, 4).size
    (32, 24)
    """
    scene = mesh_scene(mesh, size=tuple(size), weld=weld)
    light = scene.lights[0]
    centre = np.array(mesh.center, dtype=float)
    up = np.asarray(scene.camera.view_up, dtype=float)
    up = up / np.linalg.norm(up)
    angle = 2 * math.pi * index / count
    if isinstance(light, PointLight):
        position = centre + _rotate(np.asarray(light.position, dtype=float) - centre, up, angle)
        light = replace(light, position=tuple(float(x) for x in position))
    else:
        light = replace(light, to_light=tuple(float(x) for x in _rotate(np.asarray(light.to_light), up, angle)))
    return replace(scene, lights=(light,))


def render_picture(mesh, path, *, model: str = "phong", size=(400, 400), weld: bool = False) -> Path:
    """Render ``mesh`` framed by :func:`shadekit.scenes.mesh_scene` and write a PNG.

    Parameters
    ----------
    mesh : pyvista.DataSet
        The mesh.
    path : str or path-like
        The PNG file (its folder is created).
    model : {"flat", "gouraud", "phong", "auto"}, keyword-only
        Shading model (``"auto"``: the accuracy budget's choice, 1 grey level).
    size : (W, H), keyword-only
        Image size in pixels.
    weld : bool, keyword-only
        Merge coincident points first.

    Returns
    -------
    pathlib.Path

    Notes
    -----
    Rendered in tiles and written a strip at a time (:func:`shadekit.tiles.render_to_png`):
    the pixels of ``render(scene, model).to_uint8()``, in bounded memory at any size.
    """
    from shadekit.tiles import render_to_png

    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return render_to_png(orbit_scene(mesh, size, weld, 0, 1), path, model)


def render_orbit(mesh, folder, count: int, *, model: str = "phong", size=(400, 400), weld: bool = False,
                 workers: int | None = None, scheduler: str | None = None, progress: bool = True,
                 frame_ms: int = 100, stream=None) -> tuple[list[Path], Path]:
    """Render ``count`` frames of the light orbiting ``mesh``; write ``frame_000.png`` ... and ``orbit.gif``.

    Parameters
    ----------
    mesh : pyvista.DataSet
        The mesh.
    folder : str or path-like
        Created if missing.
    count : int
        Number of frames (the light turns a full circle).
    model : {"flat", "gouraud", "phong", "auto"}, keyword-only
        Shading model (``"auto"``: the accuracy budget's choice, 1 grey level).
    size : (W, H), keyword-only
        Image size in pixels.
    weld : bool, keyword-only
        Merge coincident points first.
    workers : int or None, keyword-only
        Render on a new local Dask cluster of this many worker processes.
    scheduler : str or None, keyword-only
        Render on the existing Dask cluster at this address.
    progress : bool, keyword-only
        Draw a progress bar on ``stream``.
    frame_ms : int, keyword-only
        Each GIF frame's duration in milliseconds.
    stream : file-like or None, keyword-only
        Where the progress bar goes; stderr when None.

    Returns
    -------
    frames : list of pathlib.Path
    gif : pathlib.Path
    """
    import imageio.v3 as iio

    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"count must be a positive integer, got {count!r}")
    folder = Path(folder)
    bar = Progress(count, stream=stream, enabled=progress, name="orbit")
    tasks = [(mesh, tuple(size), model, weld, index, count) for index in range(count)]
    with task_runner(workers, scheduler) as run:
        images = run(orbit_frame, tasks, on_done=lambda i: bar.update(f"frame {i}"))
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for index, image in enumerate(images):
        paths.append(folder / f"frame_{index:03d}.png")
        iio.imwrite(paths[-1], image, extension=".png")
    gif = folder / "orbit.gif"
    iio.imwrite(gif, np.stack(images), extension=".gif", duration=frame_ms, loop=0)
    return paths, gif
