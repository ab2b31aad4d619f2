"""The frozen per-pixel record the rasterizer produces and every shading model reads."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from shadekit._threads import run_chunks
from shadekit._validate import freeze, read_only_view
import shadekit.raster.kernels as kernels

__all__ = ["Fragments", "LayeredFragments", "ScreenTriangles", "resolve", "resolve_barycentric"]


def _read_only(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


#: An empty read-only index array: "none" for the resolve kernel's ``pixel`` argument.
NONE = _read_only(np.zeros(0, np.int64))


def resolve(screen: "ScreenTriangles", primitive, pixel, size, perspective_correct: bool, screen_linear: bool,
            weights: bool = True):
    """The resolve kernel on ``screen``: barycentrics, screen-linear weights, facing, surface and face.

    Inputs are passed read-only so that numba compiles the kernel once.
    """
    width, height = size
    n = len(primitive)
    outputs = (np.empty((n if weights else 0, 3)), np.empty((n if screen_linear else 0, 3)), np.empty(n, np.bool_),
               np.empty(n, np.int64), np.empty(n, np.int64))
    rows = (n + width - 1) // width  # rows of ``width`` fragments: whole image rows in a z-buffer
    run_chunks(kernels.resolve, rows, screen.window_x, screen.window_y, screen.inv_w, screen.triangles,
               screen.clip_slot_array, screen.clip_barycentric, screen.source_face_array, screen.face_offsets,
               read_only_view(np.asarray(primitive, dtype=np.int64)), read_only_view(pixel), width, height,
               perspective_correct, *outputs, grain=16)
    return outputs


def resolve_barycentric(screen: "ScreenTriangles", primitive, size, *, perspective_correct: bool) -> np.ndarray:
    """Barycentrics (in the source faces) of a z-buffer's pixels: (H * W, 3), 0 where ``primitive < 0``."""
    return resolve(screen, np.ravel(primitive), NONE, size, perspective_correct, False)[0]


@dataclass(frozen=True, eq=False)
class ScreenTriangles:
    """The scene's triangles after projection and clipping, as the rasterizer drew them.

    Window frame: x right, y **up**, in units of 1 / ``subpixel`` pixel (integers).
    Vertices 0 .. n-1 are the scene's vertices, every surface's in order; vertices
    appended after them were made by clipping.

    Attributes
    ----------
    window_x, window_y : (v,) int64
        Snapped window coordinates (meaningless for vertices only clipped triangles use).
    depth : (v,) float64
        NDC z in [-1, 1].
    inv_w : (v,) float64
        1 / clip w, the weight of perspective-correct interpolation.
    triangles : (t,) x 3 int64
        Vertex indices, in draw order (source face order).
    source_face_array : (t,) int64, or empty
        Scene-wide index of the face each triangle is (or was clipped from); empty when
        nothing was clipped or dropped (triangle t is face t). ``source_face`` is always full.
    clip_slot_array : (t,) int64, or empty
        -1 for unclipped triangles, else the row of ``clip_barycentric``; empty when
        nothing was clipped. ``clip_slot`` is always full.
    clip_barycentric : (c, 3, 3) float64
        Barycentrics of each corner of a clipped triangle in its source face.
    face_offsets : (n_surfaces + 1,) int64
        Surface s owns scene-wide faces ``face_offsets[s]:face_offsets[s+1]``.
    point_offsets : (n_surfaces + 1,) int64
        Surface s owns scene-wide vertices ``point_offsets[s]:point_offsets[s+1]``.
    faces : (f, 3) int64
        Every surface's triangles with scene-wide vertex indices (what ``source_face`` indexes).
    subpixel : int
        Sub-pixel resolution of the window coordinates.
    """

    window_x: np.ndarray
    window_y: np.ndarray
    depth: np.ndarray
    inv_w: np.ndarray
    triangles: np.ndarray
    source_face_array: np.ndarray
    clip_slot_array: np.ndarray
    clip_barycentric: np.ndarray
    face_offsets: np.ndarray
    point_offsets: np.ndarray
    faces: np.ndarray
    subpixel: int

    def __post_init__(self):
        freeze(self)

    @cached_property
    def source_face(self) -> np.ndarray:
        """(t,) int64, scene-wide index of the face each drawn triangle is (or was clipped from)."""
        if len(self.source_face_array):
            return self.source_face_array
        return _read_only(np.arange(len(self.triangles), dtype=np.int64))

    @cached_property
    def clip_slot(self) -> np.ndarray:
        """(t,) int64, -1 for unclipped triangles, else the row of ``clip_barycentric``."""
        if len(self.clip_slot_array):
            return self.clip_slot_array
        return _read_only(np.full(len(self.triangles), -1, np.int64))

    @property
    def n_clipped(self) -> int:
        """How many triangles clipping produced (0 when nothing crossed a plane)."""
        return int(np.count_nonzero(self.clip_slot_array >= 0))


@dataclass(frozen=True, eq=False)
class Fragments:
    """What the z-buffer kept at each pixel: which face, where on it, how deep.

    Images are (H, W, ...), row 0 at the top, like VTK's screenshots. All arrays are
    read-only; shading reads them with array code.

    Attributes
    ----------
    surface_id : (H, W) int64
        Index into ``scene.surfaces``, -1 where uncovered.
    face_id : (H, W) int64
        Index into that surface's ``prepared.triangles``, -1 where uncovered.
    barycentric : (H, W, 3) float64
        Weights of the face's three vertices at the pixel centre, >= 0, summing to 1
        (resolved on first use when the rasterizer was not asked for them, as for flat shading);
        perspective-correct (OpenGL's interpolation of vertex attributes) or
        screen-linear (the course's scanline), see ``perspective_correct``; 0 where
        uncovered.
    depth : (H, W) float64
        NDC z in [-1, 1] of the kept fragment (OpenGL's depth before the [0, 1]
        window mapping), +inf where uncovered.
    coverage : (H, W) bool
        ``face_id >= 0``.
    front_facing : (H, W) bool
        The face is counter-clockwise on screen (OpenGL's ``gl_FrontFacing``).
    primitive_id : (H, W) int64
        Row of ``screen.triangles`` that drew the pixel (differs from the face where
        clipping split a face), -1 where uncovered.
    perspective_correct : bool
    screen : ScreenTriangles
        The projected and clipped triangles, for interpolators that walk them (the scanline).
    """

    surface_id: np.ndarray
    face_id: np.ndarray
    resolved_barycentric: np.ndarray | None
    depth: np.ndarray
    coverage: np.ndarray
    front_facing: np.ndarray
    primitive_id: np.ndarray
    perspective_correct: bool
    screen: ScreenTriangles

    def __post_init__(self):
        freeze(self)

    @cached_property
    def barycentric(self) -> np.ndarray:
        """(H, W, 3) float64, see the class docstring (resolved here if the rasterizer left it)."""
        if self.resolved_barycentric is not None:
            return self.resolved_barycentric
        height, width = self.face_id.shape
        weights = resolve_barycentric(self.screen, self.primitive_id, self.size,
                                      perspective_correct=self.perspective_correct)
        return _read_only(weights.reshape(height, width, 3))

    @property
    def size(self) -> tuple[int, int]:
        """(W, H) in pixels."""
        height, width = self.face_id.shape
        return width, height

    def pixels_of(self, surface: int) -> tuple[np.ndarray, np.ndarray]:
        """Flat pixel indices (into an (H * W,) view) covered by ``surface`` and their face ids.

        Examples
        --------
        >>> from shadekit.raster import rasterize
        >>> from shadekit.scenes import default_scene
        >>> fragments = rasterize(default_scene((40, 30)))
        >>> pixels, faces = fragments.pixels_of(0)
        >>> bool((fragments.face_id.ravel()[pixels] == faces).all())
        True
        """
        pixels = np.flatnonzero(self.surface_id.ravel() == surface)
        return pixels, self.face_id.ravel()[pixels]


@dataclass(frozen=True, eq=False)
class LayeredFragments:
    """Every fragment of every pixel, front to back: per-pixel fragment lists stored flat.

    Pixel p (row-major, row 0 at the top: ``p = row * W + column``) owns fragments
    ``offsets[p]:offsets[p + 1]`` of the ``fragment_*`` arrays, nearest first (the
    z-buffer's winner, equal-depth ties resolved as ``GL_LEQUAL`` does). Front and back
    faces are both kept (no culling). Memory grows with the number of fragments, not
    with the deepest pixel's count times the frame. All arrays are read-only.

    The z-buffer-with-a-layer-axis view is built on first use: ``surface_id``,
    ``face_id``, ``barycentric``, ``depth``, ``front_facing``, ``primitive_id`` and
    ``coverage`` are (L, H, W[, 3]) arrays, L the largest count of any pixel, layers
    at and beyond a pixel's ``count`` padding (-1, 0, +inf, False); :meth:`layer` builds
    one layer only.

    Attributes
    ----------
    offsets : (H * W + 1,) int64
        Prefix sum of ``count``: where each pixel's list starts (and the previous ends).
    pixel : (n,) int64
        Row-major pixel index of each fragment (non-decreasing).
    fragment_surface_id, fragment_face_id, fragment_primitive_id : (n,) int64
        As in :class:`Fragments`, per fragment.
    fragment_barycentric : (n, 3) float64
    fragment_depth : (n,) float64
        NDC z, non-decreasing within each pixel's list.
    fragment_front_facing : (n,) bool
    count : (H, W) int64
        Fragments per pixel (the layer count); 0 where nothing covers the pixel.
    perspective_correct : bool
    screen : ScreenTriangles
    """

    offsets: np.ndarray
    pixel: np.ndarray
    fragment_surface_id: np.ndarray
    fragment_face_id: np.ndarray
    fragment_barycentric: np.ndarray
    fragment_depth: np.ndarray
    fragment_front_facing: np.ndarray
    fragment_primitive_id: np.ndarray
    count: np.ndarray
    perspective_correct: bool
    screen: ScreenTriangles

    def __post_init__(self):
        freeze(self)

    @property
    def n_layers(self) -> int:
        """L, the largest number of fragments at any pixel (0 for an empty picture)."""
        return int(self.count.max()) if self.count.size else 0

    @property
    def n_fragments(self) -> int:
        """n, the number of fragments of all pixels."""
        return len(self.pixel)

    @property
    def size(self) -> tuple[int, int]:
        """(W, H) in pixels."""
        height, width = self.count.shape
        return width, height

    @cached_property
    def layer_index(self) -> np.ndarray:
        """(n,) int64, each fragment's position in its pixel's list (0 = nearest)."""
        return _read_only(np.arange(len(self.pixel), dtype=np.int64) - self.offsets[self.pixel])

    def to_layers(self, values, fill) -> np.ndarray:
        """Per-fragment ``values`` laid out with a layer axis, ``fill`` in padding.

        Parameters
        ----------
        values : array_like, shape (n, ...)
            One row per fragment, in the lists' order.
        fill : scalar
            The value of padding layers.

        Returns
        -------
        numpy.ndarray, shape (L, H, W, ...)

        Examples
        --------
        >>> import pyvista as pv
        >>> from shadekit.raster import rasterize_layers
        >>> from shadekit.scene import Camera, Scene, Surface
        >>> layers = rasterize_layers(Scene([Surface(pv.Sphere())], [], Camera((0, 0, 3)), size=(32, 32)))
        >>> dense = layers.to_layers(layers.fragment_depth, np.inf)
        >>> dense.shape, bool((dense == layers.depth).all())
        ((2, 32, 32), True)
        """
        values = np.asarray(values)
        if values.shape[:1] != self.pixel.shape:
            raise ValueError(f"values must have one row per fragment ({self.n_fragments}), got shape {values.shape}")
        width, height = self.size
        out = np.full((self.n_layers, height * width, *values.shape[1:]), fill, dtype=values.dtype)
        out[self.layer_index, self.pixel] = values
        return out.reshape(self.n_layers, height, width, *values.shape[1:])

    def from_layers(self, dense) -> np.ndarray:
        """The inverse of :meth:`to_layers`: the (n, ...) rows of an (L, H, W, ...) array at the fragments."""
        dense = np.asarray(dense)
        width, height = self.size
        if dense.shape[:3] != (self.n_layers, height, width):
            raise ValueError(f"dense must have shape ({self.n_layers}, {height}, {width}, ...), got {dense.shape}")
        return dense.reshape(self.n_layers, height * width, *dense.shape[3:])[self.layer_index, self.pixel]

    def _dense(self, values, fill) -> np.ndarray:
        return _read_only(self.to_layers(values, fill))

    @cached_property
    def surface_id(self) -> np.ndarray:
        """(L, H, W) int64, -1 in padding (built on first use)."""
        return self._dense(self.fragment_surface_id, -1)

    @cached_property
    def face_id(self) -> np.ndarray:
        """(L, H, W) int64, -1 in padding (built on first use)."""
        return self._dense(self.fragment_face_id, -1)

    @cached_property
    def primitive_id(self) -> np.ndarray:
        """(L, H, W) int64, -1 in padding (built on first use)."""
        return self._dense(self.fragment_primitive_id, -1)

    @cached_property
    def barycentric(self) -> np.ndarray:
        """(L, H, W, 3) float64, 0 in padding (built on first use)."""
        return self._dense(self.fragment_barycentric, 0.0)

    @cached_property
    def depth(self) -> np.ndarray:
        """(L, H, W) float64, NDC z non-decreasing along the layer axis, +inf in padding (built on first use)."""
        return self._dense(self.fragment_depth, np.inf)

    @cached_property
    def front_facing(self) -> np.ndarray:
        """(L, H, W) bool, False in padding (built on first use)."""
        return self._dense(self.fragment_front_facing, False)

    @property
    def coverage(self) -> np.ndarray:
        """(L, H, W) bool, layers that hold a fragment (``layer < count``)."""
        return self.face_id >= 0

    def layer(self, index: int) -> Fragments:
        """Layer ``index`` as a :class:`Fragments` record (what the shading models read).

        Parameters
        ----------
        index : int
            0 (nearest) .. ``n_layers - 1``.

        Returns
        -------
        Fragments
            Pixels with fewer than ``index + 1`` fragments are uncovered in it.

        Examples
        --------
        >>> from shadekit.raster import rasterize_layers
        >>> from shadekit.scenes import default_scene
        >>> layers = rasterize_layers(default_scene((40, 30)))
        >>> layers.layer(0).face_id.shape, layers.n_layers >= 2
        ((30, 40), True)
        """
        if not isinstance(index, (int, np.integer)) or isinstance(index, bool):
            raise TypeError(f"index must be an int, got {index!r}")
        if not 0 <= index < self.n_layers:
            raise ValueError(f"index must be in [0, {self.n_layers}), got {index}")
        width, height = self.size
        present = np.flatnonzero(self.count.ravel() > index)
        chosen = self.offsets[present] + index

        def image(values, fill):
            out = np.full((height * width, *values.shape[1:]), fill, dtype=values.dtype)
            out[present] = values[chosen]
            return out.reshape(height, width, *values.shape[1:])

        face = image(self.fragment_face_id, -1)
        return Fragments(surface_id=image(self.fragment_surface_id, -1), face_id=face,
                         resolved_barycentric=image(self.fragment_barycentric, 0.0),
                         depth=image(self.fragment_depth, np.inf),
                         coverage=face >= 0, front_facing=image(self.fragment_front_facing, False),
                         primitive_id=image(self.fragment_primitive_id, -1),
                         perspective_correct=self.perspective_correct, screen=self.screen)
