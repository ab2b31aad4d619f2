"""The frozen per-pixel record the rasterizer produces and every shading model reads."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

__all__ = ["Fragments", "LayeredFragments", "ScreenTriangles"]


def _freeze(record) -> None:
    for f in fields(record):
        value = getattr(record, f.name)
        if isinstance(value, np.ndarray):
            value.flags.writeable = False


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
    source_face : (t,) int64
        Scene-wide index of the face each triangle is (or was clipped from).
    clip_slot : (t,) int64
        -1 for unclipped triangles, else the row of ``clip_barycentric``.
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
    source_face: np.ndarray
    clip_slot: np.ndarray
    clip_barycentric: np.ndarray
    face_offsets: np.ndarray
    point_offsets: np.ndarray
    faces: np.ndarray
    subpixel: int

    def __post_init__(self):
        _freeze(self)

    @property
    def n_clipped(self) -> int:
        """How many triangles clipping produced (0 when nothing crossed a plane)."""
        return int(np.count_nonzero(self.clip_slot >= 0))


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
        Weights of the face's three vertices at the pixel centre, >= 0, summing to 1;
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
    barycentric: np.ndarray
    depth: np.ndarray
    coverage: np.ndarray
    front_facing: np.ndarray
    primitive_id: np.ndarray
    perspective_correct: bool
    screen: ScreenTriangles

    def __post_init__(self):
        _freeze(self)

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
    """Every fragment of every pixel, front to back: the z-buffer with a leading layer axis.

    Layer 0 is the nearest fragment of each pixel (the z-buffer's winner, equal-depth
    ties resolved as ``GL_LEQUAL`` does), layer ``count - 1`` the farthest; layers at
    and beyond a pixel's ``count`` are padding (-1, +inf, 0). Front and back faces
    are both kept (no culling). Images are row 0 at the top; arrays are read-only.

    Attributes
    ----------
    surface_id, face_id, primitive_id : (L, H, W) int64
        As in :class:`Fragments`, per layer, -1 in padding.
    barycentric : (L, H, W, 3) float64
    depth : (L, H, W) float64
        NDC z, non-decreasing along the layer axis, +inf in padding.
    front_facing : (L, H, W) bool
    count : (H, W) int64
        Fragments per pixel (the layer count); 0 where nothing covers the pixel.
    perspective_correct : bool
    screen : ScreenTriangles
    """

    surface_id: np.ndarray
    face_id: np.ndarray
    barycentric: np.ndarray
    depth: np.ndarray
    front_facing: np.ndarray
    primitive_id: np.ndarray
    count: np.ndarray
    perspective_correct: bool
    screen: ScreenTriangles

    def __post_init__(self):
        _freeze(self)

    @property
    def n_layers(self) -> int:
        """L, the largest number of fragments at any pixel (0 for an empty picture)."""
        return self.face_id.shape[0]

    @property
    def size(self) -> tuple[int, int]:
        """(W, H) in pixels."""
        height, width = self.count.shape
        return width, height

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
        face = self.face_id[index]
        return Fragments(surface_id=self.surface_id[index], face_id=face, barycentric=self.barycentric[index],
                         depth=self.depth[index], coverage=face >= 0, front_facing=self.front_facing[index],
                         primitive_id=self.primitive_id[index], perspective_correct=self.perspective_correct,
                         screen=self.screen)
