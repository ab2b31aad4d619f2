"""Frames larger than memory: rendered tile by tile, written as a PNG a strip at a time.

A frame above the memory budget (:mod:`shadekit.limits`) cannot be held as a
:class:`~shadekit.shading.fragment.Frame` (float64 arrays of the whole frame); it is
rendered in tiles instead. Each tile is rasterized from the whole frame's snapped
window coordinates shifted by its integer pixel offset
(:func:`shadekit.raster.rasterize_window`), so its fragments are bit-identical to the
whole frame's, then runs the plan's passes on its own arrays (visibility, shade):
the tiled picture is pixel-identical to ``render(scene, model).to_uint8()`` (tested).
Memory: the scene's screen triangles, one tile's buffers and one strip of uint8 rows
(a tile high, the frame wide) for the PNG encoder, whatever the frame's size.

Tiled: opaque scenes, every model (``"auto"`` too), shadows (the stencil methods by
their analytic twins, whose counts are the same). Not tiled: transparent scenes (the
per-pixel fragment lists and the compositing are not split; they are refused with
the reason) and the course's incremental scanline.
"""

from __future__ import annotations

import dataclasses
import struct
import zlib
from pathlib import Path

import numpy as np

from shadekit.limits import check_scene, frame_bytes, memory_budget
from shadekit.transparency.transmission import light_visibility
from shadekit.plan import plan as make_plan
from shadekit.raster.rasterize import rasterize_window, screen_triangles
from shadekit.scene import Scene
from shadekit.shading.fragment import fragment_positions, shade_mixed
from shadekit.shadows.visibility import analytic_method

__all__ = ["DEFAULT_TILE", "render_tiles", "render_to_png", "tile_size_for"]

#: Tile edge in pixels when none is given and the budget allows it.
DEFAULT_TILE = 1024


def tile_size_for(scene: Scene) -> int:
    """The largest power-of-two tile edge (<= :data:`DEFAULT_TILE`) whose buffers fit in the budget.

    Examples
    --------
    >>> from shadekit.scenes import default_scene
    >>> tile_size_for(default_scene((4000, 3000)))
    1024
    """
    geometry = scene.surfaces
    n_points = sum(len(s.prepared.points) for s in geometry)
    n_triangles = sum(len(s.prepared.triangles) for s in geometry)
    edge = DEFAULT_TILE
    width, _ = scene.size
    while edge > 16 and frame_bytes(edge, edge, n_points=n_points, n_triangles=n_triangles) + 3 * width * edge \
            > memory_budget():
        edge //= 2
    return edge


def render_tiles(scene: Scene, model: str = "phong", *, tile: int | None = None, tolerance: float | None = None,
                 perspective_correct: bool = True):
    """Render ``scene`` tile by tile: yields ``(row0, col0, rgb)`` with each tile's (h, w, 3) float64 colour.

    Parameters
    ----------
    scene : Scene
        Opaque (transparent scenes are refused: their layers are not split into tiles).
    model : {"flat", "gouraud", "phong", "auto"}
    tile : int, optional, keyword-only
        Tile edge in pixels (:func:`tile_size_for` by default); the last row and column
        of tiles are cut to the frame.
    tolerance : float, optional, keyword-only
        The budget of ``"auto"``.
    perspective_correct : bool, keyword-only
        As :func:`shadekit.render`.

    Yields
    ------
    row0, col0 : int
        The tile's first row (0 at the top) and column.
    rgb : numpy.ndarray, shape (h, w, 3)
        Linear RGB, exactly ``render(scene, model).rgb[row0:row0 + h, col0:col0 + w]``.

    Examples
    --------
    >>> from shadekit import render
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((50, 40))
    >>> whole = render(scene, "phong").rgb
    >>> all((rgb == whole[r:r + rgb.shape[0], c:c + rgb.shape[1]]).all() for r, c, rgb in render_tiles(scene, tile=16))
    True
    """
    current = make_plan(scene, model=model, tolerance=tolerance)
    if current.runs("rasterize_layers"):
        raise ValueError("render_tiles: transparent scenes are not tiled (their per-pixel fragment lists and "
                         "compositing need the whole frame); render them at a size within the memory budget")
    if tile is None:
        tile = tile_size_for(scene)
    if isinstance(tile, bool) or not isinstance(tile, (int, np.integer)) or tile < 1:
        raise ValueError(f"tile must be a positive number of pixels, got {tile!r}")
    width, height = scene.size
    screen = screen_triangles(scene)
    models = current.models
    interpolates = any(m != "flat" for m in models)
    method = current.shadow_method
    if method is not None:
        method = analytic_method(method)  # the stencil counts need the whole depth buffer
    for row0 in range(0, height, tile):
        for col0 in range(0, width, tile):
            window = (col0, row0, min(tile, width - col0), min(tile, height - row0))
            fragments, linear = rasterize_window(scene, screen, window, screen_linear=interpolates and not
                                                 perspective_correct, weights=interpolates)
            tile_height, tile_width = fragments.face_id.shape
            n = tile_height * tile_width
            share = None
            if method is not None:
                share, _ = light_visibility(scene, fragment_positions(scene, fragments), method=method, model=models,
                                            coverage=fragments.coverage)
                share = np.where(fragments.coverage[None], share, 1.0).reshape(len(scene.lights), n)
            barycentric = fragments.barycentric.reshape(n, 3) if interpolates else np.zeros((0, 3))
            rgb = shade_mixed(scene, models, fragments.surface_id.reshape(n), fragments.face_id.reshape(n),
                              fragments.front_facing.reshape(n), barycentric,
                              None if linear is None else linear.reshape(n, 3), share, plan=current)[0]
            yield row0, col0, rgb.reshape(tile_height, tile_width, 3)
            # Drop this tile's buffers before the next one is allocated: one tile in memory at a time.
            del fragments, linear, share, barycentric, rgb


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def render_to_png(scene: Scene, path, model: str = "phong", *, tile: int | None = None,
                  tolerance: float | None = None) -> Path:
    """Render ``scene`` in tiles into an 8-bit RGB PNG, one strip of rows at a time (bounded memory).

    The pixels are ``render(scene, model).to_uint8()``'s (rounded to nearest,
    saturated). The PNG is written by a streaming encoder (zlib, filter 0), so
    neither the frame nor its encoding is held whole.

    Parameters
    ----------
    scene : Scene
    path : str or Path
        The PNG file (its folder must exist).
    model, tile, tolerance
        As :func:`render_tiles`.

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, imageio.v3 as iio
    >>> from shadekit import render
    >>> from shadekit.scenes import default_scene
    >>> scene = default_scene((50, 40))
    >>> path = render_to_png(scene, tempfile.mkdtemp() + "/frame.png", tile=16)
    >>> bool((iio.imread(path) == render(scene).to_uint8()).all())
    True
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"scene must be a Scene, got {type(scene).__name__}")
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"path must be a PNG file, got the folder {str(path)!r}")
    if not path.parent.is_dir():
        raise ValueError(f"path's folder {str(path.parent)!r} does not exist")
    width, height = scene.size
    tile = tile_size_for(scene) if tile is None else tile
    check_scene(dataclasses.replace(scene, size=(min(tile, width), min(tile, height))), what="tile")
    tiles = render_tiles(scene, model, tile=tile, tolerance=tolerance)
    compressor = zlib.compressobj(6)
    with open(path, "wb") as stream:
        stream.write(b"\x89PNG\r\n\x1a\n")
        stream.write(_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)))
        strip = None
        for row0, col0, rgb in tiles:
            if col0 == 0:
                strip = np.empty((rgb.shape[0], width, 3), np.uint8)
            # In place: the tile's colour is ours, and temporaries of its size would double the peak.
            np.multiply(rgb, 255.0, out=rgb)
            np.rint(rgb, out=rgb)
            np.clip(rgb, 0, 255, out=rgb)
            strip[:, col0:col0 + rgb.shape[1]] = rgb
            if col0 + rgb.shape[1] == width:  # the strip is complete: filter byte 0, then the row's bytes
                rows = np.concatenate([np.zeros((strip.shape[0], 1), np.uint8), strip.reshape(strip.shape[0], -1)],
                                      axis=1)
                data = compressor.compress(rows.tobytes())
                if data:
                    stream.write(_chunk(b"IDAT", data))
                del rows, data
            del rgb  # before the generator computes the next tile
        stream.write(_chunk(b"IDAT", compressor.flush()))
        stream.write(_chunk(b"IEND", b""))
    return path
