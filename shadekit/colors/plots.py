"""Figures of the colour models: cubes, hexcones, slices, interpolation, spectrum, xy diagram.

Each ``plot_*`` function draws one textbook figure.  The 3-D ones use pyvista
and return the :class:`pyvista.Plotter`; the 2-D ones use matplotlib and
return the :class:`matplotlib.figure.Figure`.  Given ``filename`` they render
off-screen and write a PNG there.  matplotlib and pyvista are imported inside
the functions, so importing this module is cheap.

This module is not re-exported by :mod:`shadekit.colors`; import it as
``from shadekit.colors import plots``.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .conversions import hls_to_rgb, hsv_to_rgb, rgb_to_hls, rgb_to_hsv, wrap_hue
from .hexcone import (
    double_hexcone_mesh,
    double_hexcone_xyz,
    hexagon_hue_chroma,
    hexagon_point,
    hexcone_mesh,
    hexcone_xyz,
)
from .interpolation import INTERPOLATION_SPACES, interpolate
from .spectrum import (
    _construction,
    _tables,
    luminous_efficiency,
    srgb_encode,
    wavelength_to_rgb,
    wavelength_to_xy,
)

__all__ = [
    "plot_chromaticity_diagram",
    "plot_hexcone_slices",
    "plot_hexcones",
    "plot_interpolation_strips",
    "plot_rgb_cmy_cubes",
    "plot_spectrum",
]

_HUE_NAMES = {0: "red", 60: "yellow", 120: "green", 180: "cyan", 240: "blue", 300: "magenta"}

#: The two colours whose RGB and HSV paths :func:`plot_hexcones` draws.
DEFAULT_PATH_COLOURS = ((1.0, 0.55, 0.1), (0.1, 0.35, 0.9))


def _pyvista():
    if os.environ.get("DISPLAY") is None:
        os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")
    import pyvista as pv  # noqa: PLC0415

    return pv


def _pyplot():
    import matplotlib  # noqa: PLC0415

    if matplotlib.get_backend().lower() not in ("agg", "module://matplotlib_inline.backend_inline"):
        if os.environ.get("DISPLAY") is None:
            matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    return plt


def _save_figure(fig, filename):
    if filename is not None:
        Path(filename).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(filename, dpi=fig.dpi)
    return fig


def _show_plotter(plotter, filename):
    if filename is not None:
        Path(filename).parent.mkdir(parents=True, exist_ok=True)
        plotter.screenshot(str(filename))
    return plotter


# ---------------------------------------------------------------- cubes


def _cube_surface(resolution: int):
    pv = _pyvista()
    grid = pv.ImageData(dimensions=(resolution,) * 3, spacing=(1 / (resolution - 1),) * 3)
    surface = grid.extract_surface(algorithm="dataset_surface").triangulate()
    return surface


def plot_rgb_cmy_cubes(filename=None, *, window_size=(1400, 700), resolution: int = 33):
    """The RGB cube beside the CMY cube, each coloured by its own colours.

    Left: axes R, G, B from black (0, 0, 0); right: axes C, M, Y from white
    (C = M = Y = 0), the same solid read the other way round
    (``[C, M, Y] = 1 - [R, G, B]``).  Corners are labelled; the dashed grey
    diagonal runs from black to white.

    Parameters
    ----------
    filename : str or path-like, optional
        Where to write the PNG; renders off-screen if given.
    window_size : (int, int), default (1400, 700)
        Image size in pixels.
    resolution : int, default 33
        Vertices along each cube edge (the colours are interpolated between).

    Returns
    -------
    pyvista.Plotter
        The plotter (already rendered if ``filename`` was given).

    Examples
    --------
    >>> from shadekit.colors.plots import plot_rgb_cmy_cubes
    >>> plotter = plot_rgb_cmy_cubes(filename=None)  # doctest: +SKIP
    >>> plotter.show()  # doctest: +SKIP
    """
    pv = _pyvista()
    plotter = pv.Plotter(shape=(1, 2), off_screen=filename is not None, window_size=window_size,
                         border=False)
    corners = np.array(
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 1], [1, 1, 1]],
        dtype=float,
    )
    names = ["black", "red", "green", "blue", "yellow", "cyan", "magenta", "white"]
    for column, (title, to_rgb, axes) in enumerate(
        [
            ("RGB cube (additive)", lambda p: p, ("R", "G", "B")),
            ("CMY cube (subtractive): C = 1 - R, ...", lambda p: 1 - p, ("C", "M", "Y")),
        ]
    ):
        plotter.subplot(0, column)
        plotter.set_background("white")
        surface = _cube_surface(resolution)
        surface.point_data["rgb"] = to_rgb(surface.points)
        plotter.add_mesh(surface, scalars="rgb", rgb=True, lighting=False, show_edges=False)
        plotter.add_mesh(pv.Box(bounds=(0, 1, 0, 1, 0, 1)).extract_all_edges(), color="black",
                         line_width=2)
        start, end = (np.zeros(3), np.ones(3))
        plotter.add_mesh(pv.Line(start, end), color="grey", line_width=3)
        corner_rgb = to_rgb(corners)
        name_of = {tuple(c): n for c, n in zip(corners.tolist(), names)}
        labels = [
            f"{name_of[tuple(rgb)]} ({', '.join(f'{v:g}' for v in point)})"
            for point, rgb in zip(corners.tolist(), corner_rgb.tolist())
        ]
        camera = np.array([3.2, -2.0, 2.4])
        hidden = int(np.argmax(np.linalg.norm(corners - camera, axis=1)))
        labels[hidden] += " (behind)"
        plotter.add_point_labels(corners, labels, font_size=14, point_size=10,
                                 point_color="black", shape_opacity=0.7, always_visible=True)
        for axis in range(3):
            tip = np.zeros(3)
            tip[axis] = 1.25
            plotter.add_mesh(pv.Arrow(start=np.zeros(3), direction=tip, scale=1.25, tip_length=0.08,
                                      shaft_radius=0.008, tip_radius=0.03), color="black")
            plotter.add_point_labels([tip * 1.04], [axes[axis]], font_size=22, bold=True,
                                     show_points=False, shape=None, always_visible=True)
        plotter.add_text(title, font_size=14, color="black", position="upper_edge")
        plotter.camera_position = [(3.2, -2.0, 2.4), (0.5, 0.5, 0.45), (0, 0, 1)]
        plotter.camera.zoom(0.95)
    return _show_plotter(plotter, filename)


# ------------------------------------------------------------- hexcones


def _tube(pv, points, radius, rgb=None):
    line = pv.lines_from_points(np.asarray(points, dtype=float))
    if rgb is not None:
        line.point_data["rgb"] = np.clip(rgb, 0, 1)
    return line.tube(radius=radius, n_sides=12)


def _add_hexcone_scene(plotter, pv, model: str, path_colours, opacity: float):
    """Draw one solid with its axis, rings, chords and paths; return its labels and the lines to keep clear.

    Labels are (world anchor, text, preferred side); they are placed once the camera is
    final (:func:`shadekit.plots.labels.place_labels`), so that none overlaps another.
    """
    labels, lines = [], []
    to_xyz = hexcone_xyz if model == "hsv" else double_hexcone_xyz
    to_model = rgb_to_hsv if model == "hsv" else rgb_to_hls
    mesh = hexcone_mesh() if model == "hsv" else double_hexcone_mesh()
    plotter.add_mesh(mesh, scalars="rgb", rgb=True, lighting=False, opacity=opacity)

    # The grey axis, black at z = 0 to white at z = 1.
    z = np.linspace(0, 1, 32)
    axis_points = np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=-1)
    plotter.add_mesh(_tube(pv, axis_points, 0.018, np.repeat(z[:, None], 3, axis=1)),
                     scalars="rgb", rgb=True, lighting=False)
    lines.append(axis_points)

    # Rings at several V (or L) levels, on the surface (S = 1).
    hue = np.linspace(0, 360, 361)
    levels = (0.25, 0.5, 0.75, 1.0) if model == "hsv" else (0.25, 0.5, 0.75)
    for level in levels:
        if model == "hsv":
            ring = hexcone_xyz(np.stack([hue, np.ones_like(hue), np.full_like(hue, level)], -1))
        else:
            ring = double_hexcone_xyz(np.stack([hue, np.full_like(hue, level), np.ones_like(hue)],
                                               -1))
        ring[:, :2] *= 1.004
        plotter.add_mesh(_tube(pv, ring, 0.006), color="black")
        # Beside the ring's corner at hue 240 (blue), on the solid's left silhouette: outside the solid.
        labels.append((ring[240], f"{'V' if model == 'hsv' else 'L'} = {level:g}", "left"))

    # Complementary pairs: chords through the axis on the widest hexagon.
    level = 1.0 if model == "hsv" else 0.5
    for h in (0.0, 60.0, 120.0):
        ends_model = np.array([[h, 1.0, level], [h + 180, 1.0, level]])
        if model == "hls":
            ends_model = ends_model[:, [0, 2, 1]]
        ends_model[:, 0] = wrap_hue(ends_model[:, 0])
        ends = to_xyz(ends_model)
        plotter.add_mesh(_tube(pv, ends + [0, 0, 0.003], 0.007), color=(0.25, 0.25, 0.25))
        lines.append(np.linspace(ends[0], ends[1], 9))
        to_rgb = hsv_to_rgb if model == "hsv" else hls_to_rgb
        for point, rgb in zip(ends, to_rgb(ends_model)):
            plotter.add_mesh(pv.Sphere(radius=0.035, center=point), color=tuple(rgb))

    # Corner labels with hue angles.
    corners_model = np.array([[h, 1.0, level] for h in _HUE_NAMES], dtype=float)
    if model == "hls":
        corners_model = corners_model[:, [0, 2, 1]]
    corners = to_xyz(corners_model)
    labels += [(corner, f"{n} {h}\N{DEGREE SIGN}", "out") for corner, (h, n) in zip(corners, _HUE_NAMES.items())]
    labels += [((0.0, 0.0, 0.0), "black", "down"), ((0.0, 0.0, 1.0), "white", "up")]

    # The RGB path (straight in the cube) and the model's path between two colours.
    c1, c2 = (np.asarray(c, dtype=float) for c in path_colours)
    t = np.linspace(0, 1, 65)
    for space, colour, name in (("rgb", "white", "RGB path"), (model, "black", f"{model.upper()} path")):
        rgb = interpolate(c1, c2, t, space=space)
        points = to_xyz(to_model(rgb, undefined_hue=0.0))
        plotter.add_mesh(_tube(pv, points, 0.016), color=colour, label=name)
        lines.append(points)
    for c in (c1, c2):
        plotter.add_mesh(pv.Sphere(radius=0.045, center=to_xyz(to_model(c, undefined_hue=0.0))),
                         color=tuple(c))
    return labels, lines


def _place_hexcone_labels(renderer, labels, lines, *, font_size: int, avoid) -> None:
    """Place the solid's labels on their preferred sides, clear of each other, the tubes and the texts."""
    from shadekit.plots.labels import place_labels, project  # noqa: PLC0415

    centre = project(renderer, [(0.0, 0.0, 0.5)])[0]
    keep_clear = list(avoid)
    for line in lines:  # small boxes along the tubes: no label on a tube
        for x, y in project(renderer, line):
            keep_clear.append((x - 3, y - 3, x + 3, y + 3))
    placed = []
    for xyz, text, side in labels:
        anchor = project(renderer, [xyz])[0]
        if side == "out":
            direction = anchor - centre
            direction = direction / max(np.hypot(*direction), 1e-9)
        else:
            direction = {"left": (-1.0, 0.0), "up": (0.0, 1.0), "down": (0.0, -1.0)}[side]
        placed.append((xyz, text, tuple(direction)))
    place_labels(renderer, placed, font_size=font_size, color=(0.0, 0.0, 0.0), background=(0.86, 0.86, 0.86),
                 avoid=keep_clear)


#: Directions from each solid toward the eye in :func:`plot_hexcones`: a side elevation,
#: low enough that both solids read as cones, high enough to see into the top hexagon.
HEXCONE_VIEW = {"hsv": (0.62, -0.78, 0.3), "hls": (0.62, -0.78, 0.33)}


def _label_anchors(model: str) -> np.ndarray:
    """Every point :func:`_add_hexcone_scene` labels or draws, to frame the camera on."""
    to_xyz = hexcone_xyz if model == "hsv" else double_hexcone_xyz
    level = 1.0 if model == "hsv" else 0.5
    corners = np.array([[h, 1.0, level] for h in range(0, 360, 30)], dtype=float)
    if model == "hls":
        corners = corners[:, [0, 2, 1]]
    rim = to_xyz(corners) * [1.26, 1.26, 1]  # the hue labels' text reaches past their anchors
    return np.vstack([rim, [[0, 0, -0.1], [0, 0, 1.12]]])


def plot_hexcones(filename=None, *, path_colours=DEFAULT_PATH_COLOURS, opacity: float = 0.45,
                  window_size=(1600, 500)):
    """The HSV hexcone and the HLS double hexcone, side by side.

    Each solid is coloured by its own colours and drawn translucent so that
    what is inside shows: the grey axis (black to white), rings at several
    V (HSV) or L (HLS) levels, the complementary pairs red-cyan,
    yellow-blue and green-magenta as chords through the axis (hues 180
    degrees apart), and two paths between the same two colours: the RGB
    interpolation (white tube, a straight line in the cube, which cuts
    through the inside of the cone) and the HSV / HLS interpolation (black
    tube, which keeps S, V or L linear and turns round the axis on the
    shorter arc).

    Parameters
    ----------
    filename : str or path-like, optional
        Where to write the PNG; renders off-screen if given.
    path_colours : pair of RGB triples, default orange and blue
        The endpoints of the two interpolation paths.
    opacity : float, default 0.45
        Opacity of the solids.
    window_size : (int, int), default (1600, 500)
        Image size in pixels. Each solid is seen from a side elevation
        (:data:`HEXCONE_VIEW`) and framed so that it, its apexes and its labels
        fill its half of the image between the title and the footer
        (:func:`shadekit.scenes.fit_camera`); the labels are placed from the boxes
        VTK reports so that none overlaps another, a tube or the frame
        (:func:`shadekit.plots.labels.place_labels`).

    Returns
    -------
    pyvista.Plotter
        The plotter (already rendered if ``filename`` was given).

    Examples
    --------
    >>> from shadekit.colors.plots import plot_hexcones
    >>> plot_hexcones("hexcones.png")  # doctest: +SKIP
    """
    from shadekit.plots.labels import add_label, fit_font_size  # noqa: PLC0415
    from shadekit.scenes import fit_camera  # noqa: PLC0415

    pv = _pyvista()
    plotter = pv.Plotter(shape=(1, 2), off_screen=filename is not None, window_size=window_size,
                         border=False)
    c1, c2 = (tuple(float(v) for v in c) for c in path_colours)
    width, height = window_size[0] // 2, window_size[1]
    scale = min(width / 800, height / 500)  # text in proportion to the panel (1600 x 500 window: 1)
    for column, (model, title) in enumerate(
        [("hsv", "HSV hexcone: 0 <= V <= 1, 0 <= S <= 1, 0 <= H < 360"),
         ("hls", "HLS double hexcone: pure hues at L = 0.5, S = 1")]
    ):
        plotter.subplot(0, column)
        plotter.set_background("white")
        renderer = plotter.renderer
        labels, lines = _add_hexcone_scene(plotter, pv, model, (c1, c2), opacity)
        title_size = fit_font_size(renderer, title, max(8, round(26 * scale)), width - 8)
        title_actor = add_label(renderer, title, (width / 2, height - 3), font_size=title_size, color=(0, 0, 0),
                                justify="center", valign="top")
        footer = (f"white tube: RGB path, black tube: {model.upper()} path\n"
                  f"from ({c1[0]:g}, {c1[1]:g}, {c1[2]:g}) to ({c2[0]:g}, {c2[1]:g}, {c2[2]:g});"
                  " grey chords: complements")
        footer_size = fit_font_size(renderer, footer.split("\n")[1], max(7, round(15 * scale)), width - 8)
        footer_actor = add_label(renderer, footer, (4, 3), font_size=footer_size, color=(0, 0, 0))
        boxes = []
        for actor in (title_actor, footer_actor):
            box = [0.0] * 4
            actor.GetBoundingBox(renderer, box)
            px, py = actor.GetPosition()
            boxes.append((px + box[0], py + box[2], px + box[1], py + box[3]))
        # Frame the solid between the title and the footer.
        top, bottom = boxes[0][1] - 4, boxes[1][3] + 4
        band = (top - bottom) / height
        camera = fit_camera(_label_anchors(model), direction=HEXCONE_VIEW[model], view_up=(0, 0, 1),
                            size=(width, round(band * height)), fill=0.86, view_angle=20.0)
        plotter.camera_position = [camera.position, camera.focal_point, camera.view_up]
        plotter.camera.view_angle = 2 * np.degrees(np.arctan(np.tan(np.radians(camera.view_angle / 2)) / band))
        # Centre the band between title and footer: shift the view window vertically.
        plotter.camera.SetWindowCenter(0.0, (top + bottom) / height - 1.0)
        plotter.camera.reset_clipping_range()
        _place_hexcone_labels(renderer, labels, lines, font_size=max(7, round(15 * scale)), avoid=boxes)
    return _show_plotter(plotter, filename)


# --------------------------------------------------------------- slices


def _slice_image(model: str, level: float, size: int):
    x = np.linspace(-1.05, 1.05, size)
    xx, yy = np.meshgrid(x, x)
    hue, chroma = hexagon_hue_chroma(np.stack([xx, yy], axis=-1))
    scale = level if model == "hsv" else 1 - abs(2 * level - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        saturation = chroma / scale
    inside = saturation <= 1 + 1e-9
    saturation = np.where(inside, saturation, 0.0)
    hue = np.where(np.isnan(hue), 0.0, hue)
    if model == "hsv":
        rgb = hsv_to_rgb(np.stack([hue, saturation, np.full_like(hue, level)], -1))
    else:
        rgb = hls_to_rgb(np.stack([hue, np.full_like(hue, level), saturation], -1))
    rgba = np.concatenate([np.clip(rgb, 0, 1), inside[..., None].astype(float)], axis=-1)
    return rgba, scale


def plot_hexcone_slices(filename=None, *, hsv_levels=(0.25, 0.5, 0.75, 1.0),
                        hls_levels=(0.2, 0.35, 0.5, 0.65, 0.8), size: int = 301):
    """Horizontal slices of the hexcone (fixed V) and the double hexcone (fixed L).

    Each slice is a hexagon drawn at its true size: in HSV it grows with V
    (the brightest colours at V = 1), in HLS it is widest at L = 0.5 and
    shrinks towards black and white.  The centre of each slice is grey;
    saturation grows outwards, hue goes round (red at 0 degrees, right).

    Parameters
    ----------
    filename : str or path-like, optional
        Where to write the PNG.
    hsv_levels, hls_levels : sequence of float
        The V and L values of the slices.
    size : int, default 301
        Pixels across each slice image.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from shadekit.colors.plots import plot_hexcone_slices
    >>> fig = plot_hexcone_slices(size=41)
    >>> len(fig.axes)
    10
    """
    plt = _pyplot()
    columns = max(len(hsv_levels), len(hls_levels))
    fig, axes = plt.subplots(2, columns, figsize=(3.0 * columns, 6.6), dpi=110, squeeze=False)
    for row, (model, levels, letter) in enumerate(
        [("hsv", hsv_levels, "V"), ("hls", hls_levels, "L")]
    ):
        for column in range(columns):
            ax = axes[row, column]
            ax.set_axis_off()
            if column >= len(levels):
                continue
            level = levels[column]
            rgba, scale = _slice_image(model, level, size)
            ax.imshow(rgba, extent=(-1.05, 1.05, -1.05, 1.05), origin="lower",
                      interpolation="bilinear")
            outline = hexagon_point(np.arange(0, 361, 60.0), scale)
            ax.plot(outline[:, 0], outline[:, 1], color="black", lw=0.8)
            for h, name in _HUE_NAMES.items():
                p = hexagon_point(float(h), 1.0) * max(scale, 0.25) + hexagon_point(float(h), 0.16)
                ax.text(p[0], p[1], name if scale > 0.3 else name[0].upper(), ha="center",
                        va="center", fontsize=7)
            ax.set_xlim(-1.3, 1.3)
            ax.set_ylim(-1.2, 1.2)
            ax.set_aspect("equal")
            ax.set_title(f"{model.upper()} slice, {letter} = {level:g}", fontsize=10)
    fig.suptitle("Hexcone (HSV, top) and double hexcone (HLS, bottom) cut at fixed V and L; "
                 "grey at the centre, S = 1 on the rim", fontsize=11)
    fig.tight_layout()
    return _save_figure(fig, filename)


# --------------------------------------------------------- interpolation

#: Colour pairs for :func:`plot_interpolation_strips`: the course's red ->
#: green, a nearly complementary pair, and a colour -> grey pair.
DEFAULT_PAIRS = (
    ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),
    ((1.0, 0.55, 0.1), (0.1, 0.35, 0.9)),
    ((0.9, 0.1, 0.3), (1.0, 1.0, 1.0)),
)


def plot_interpolation_strips(filename=None, *, pairs=DEFAULT_PAIRS,
                              spaces=("rgb", "cmy", "yiq", "hsv", "hls"), steps: int = 256):
    """Interpolating the same two colours in different models, as colour strips.

    One column per colour pair, one row per model.  The midpoint (t = 0.5)
    is marked and its RGB value printed: RGB, CMY and YIQ give the same
    strip (they are affine maps of each other); HSV and HLS bend round the
    hue circle.

    Parameters
    ----------
    filename : str or path-like, optional
        Where to write the PNG.
    pairs : sequence of (rgb, rgb)
        Endpoint pairs, RGB in [0, 1].
    spaces : sequence of str
        Models, from ``INTERPOLATION_SPACES``.
    steps : int, default 256
        Samples along each strip.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from shadekit.colors.plots import plot_interpolation_strips
    >>> fig = plot_interpolation_strips(steps=16)
    >>> len(fig.axes)
    15
    """
    plt = _pyplot()
    unknown = [s for s in spaces if s not in INTERPOLATION_SPACES]
    if unknown:
        raise ValueError(f"spaces must be among {list(INTERPOLATION_SPACES)}, got {unknown}")
    t = np.linspace(0, 1, steps)
    fig, axes = plt.subplots(len(spaces), len(pairs), figsize=(4.6 * len(pairs), 0.95 * len(spaces) + 1.0),
                             dpi=110, squeeze=False)
    for column, (c1, c2) in enumerate(pairs):
        for row, space in enumerate(spaces):
            ax = axes[row, column]
            strip = np.clip(interpolate(c1, c2, t, space=space), 0, 1)
            ax.imshow(strip[None, :, :], aspect="auto", extent=(0, 1, 0, 1))
            mid = np.clip(interpolate(c1, c2, 0.5, space=space), 0, 1) + 0.0  # no "-0.00"
            ax.axvline(0.5, color="black", lw=0.8)
            ax.set_yticks([])
            ax.set_xticks([0, 0.5, 1] if row == len(spaces) - 1 else [])
            ax.set_ylabel(space.upper(), rotation=0, ha="right", va="center", fontsize=10)
            ax.text(0.51, 0.5, "mid (" + ", ".join(f"{v:.2f}" for v in mid) + ")", fontsize=7,
                    va="center", ha="left",
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.75))
            if row == 0:
                ax.set_title(f"({', '.join(f'{v:g}' for v in c1)}) -> "
                             f"({', '.join(f'{v:g}' for v in c2)})", fontsize=10)
        axes[-1, column].set_xlabel("t")
    fig.suptitle("The same two colours interpolated in five models (RGB = CMY = YIQ: affine)",
                 fontsize=11)
    fig.tight_layout()
    return _save_figure(fig, filename)


# -------------------------------------------------------------- spectrum


def plot_spectrum(filename=None, *, start: float = 380.0, stop: float = 780.0, steps: int = 801):
    """The visible spectrum strip and the photopic luminous efficiency V(lambda).

    Top: each wavelength's colour by the colorimetric route of
    :func:`~shadekit.colors.wavelength_to_rgb` (brightest displayable colour of
    that chromaticity, brought into gamut by adding white), its seams marked and
    explained; below it the common alternative, clipping, with what it costs.
    Then the add-white colours at the relative luminance of equal-power light,
    V(lambda), showing how dim the ends are.
    Bottom: V(lambda) itself (CIE 1924), peak 1 at 555 nm, filled with the
    spectrum colours.

    Parameters
    ----------
    filename : str or path-like, optional
        Where to write the PNG.
    start, stop : float, default 380, 780
        Wavelength range in nm (within 360-830).
    steps : int, default 801
        Samples.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from shadekit.colors.plots import plot_spectrum
    >>> fig = plot_spectrum(steps=81)
    >>> len(fig.axes)
    4
    """
    plt = _pyplot()
    nm = np.linspace(start, stop, steps)
    rgb = wavelength_to_rgb(nm)
    clipped = wavelength_to_rgb(nm, gamut="clip")
    linear = wavelength_to_rgb(nm, encoded=False)
    luminance = linear @ _tables().rgb_to_xyz[1]
    v = luminous_efficiency(nm)
    equal_power = linear * (v / luminance)[:, None]
    equal_power /= equal_power.max()
    # Where adding white changes which channel is most negative: the add-white strip's seams.
    raw = wavelength_to_rgb(nm, encoded=False, desaturate=False)
    lowest = np.argmin(raw, axis=-1)
    seams = nm[1:][np.diff(lowest) != 0]
    fig, axes = plt.subplots(4, 1, figsize=(10, 7.4), dpi=110, sharex=True,
                             gridspec_kw=dict(height_ratios=(1, 1, 1, 3)), layout="constrained")
    extent = (start, stop, 0, 1)
    axes[0].imshow(rgb[None], aspect="auto", extent=extent)
    axes[0].set_title("add white (default, faithful hue): seams at "
                      + ", ".join(f"{x:.0f}" for x in seams)
                      + " nm where the most negative channel changes; above 611 nm the in-gamut colours\n"
                      "of that dominant wavelength lie between red and magenta, hence the pink-crimson end",
                      fontsize=8.5)
    for seam in seams:
        axes[0].plot([seam], [0.0], marker="^", color="black", ms=6, clip_on=False)
    axes[1].imshow(clipped[None], aspect="auto", extent=extent)
    axes[1].set_title("clip negative channels (the common display choice): a rainbow without the pink end, "
                      "but hues shift (every wavelength above 611 nm becomes pure red)", fontsize=8.5)
    axes[2].imshow(srgb_encode(equal_power)[None], aspect="auto", extent=extent)
    axes[2].set_title("equal-power spectrum (add white): luminance proportional to V(\u03bb)", fontsize=8.5)
    for ax in axes[:3]:
        ax.set_yticks([])
    ax = axes[3]
    under_curve = ax.fill_between(nm, v, color="none", lw=0)
    fill = ax.imshow(rgb[None], aspect="auto", extent=(start, stop, 0, 1.0))
    fill.set_clip_path(under_curve.get_paths()[0], transform=ax.transData)
    ax.plot(nm, v, color="black", lw=1.5, label="V(\u03bb), CIE 1924 photopic")
    peak = nm[np.argmax(v)]
    ax.axvline(peak, color="black", ls="--", lw=0.8)
    ax.annotate(f"peak {peak:.0f} nm (yellow-green)", (peak, 1.0), xytext=(peak + 25, 0.9),
                arrowprops=dict(arrowstyle="->"), fontsize=9)
    ax.set_ylim(0, 1.08)
    ax.set_xlim(start, stop)
    ax.set_xlabel("wavelength (nm)")
    ax.set_ylabel("relative luminous efficiency")
    ax.legend(loc="upper right", fontsize=9)
    ax.grid(alpha=0.3)
    fig.suptitle("CIE 1931 CMFs -> linear sRGB -> into gamut -> max channel 1 -> sRGB encode", fontsize=10)
    return _save_figure(fig, filename)


def _chromaticity_background(size: int):
    tables = _tables()
    x = np.linspace(0, 0.8, size)
    y = np.linspace(0.9 / (2 * size), 0.9, size)  # y > 0: Y = 1 needs finite X, Z
    xx, yy = np.meshgrid(x, y)
    xyz = np.stack([xx / yy, np.ones_like(xx), (1 - xx - yy) / yy], axis=-1)
    linear = xyz @ tables.xyz_to_rgb.T
    linear -= np.minimum(linear.min(axis=-1, keepdims=True), 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        linear /= linear.max(axis=-1, keepdims=True)
    from matplotlib.path import Path as MplPath  # noqa: PLC0415

    locus = wavelength_to_xy(np.arange(360.0, 700.0))
    inside = MplPath(np.vstack([locus, locus[:1]])).contains_points(
        np.stack([xx.ravel(), yy.ravel()], -1)
    ).reshape(xx.shape)
    rgba = np.concatenate([np.nan_to_num(srgb_encode(np.clip(linear, 0, 1))),
                           inside[..., None].astype(float)], axis=-1)
    return rgba


def plot_chromaticity_diagram(filename=None, *, colours=((0.95, 0.7, 0.2), (0.75, 0.2, 0.65)),
                              size: int = 500):
    """The CIE 1931 xy chromaticity diagram with the sRGB gamut and dominant wavelengths.

    The horseshoe is the spectral locus (labelled in nm), closed by the
    line of purples; the triangle is the sRGB gamut with the D65 white
    point.  For each colour in ``colours`` the construction is drawn: the
    ray from white through the colour to the locus gives the dominant
    wavelength and the ratio of the two distances the excitation purity;
    for a purple the ray meets the line of purples and the opposite ray
    gives the complementary wavelength (reported negative).

    Parameters
    ----------
    filename : str or path-like, optional
        Where to write the PNG.
    colours : sequence of sRGB-encoded triples
        Colours whose construction is drawn.
    size : int, default 500
        Resolution of the coloured background.

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> from shadekit.colors.plots import plot_chromaticity_diagram
    >>> fig = plot_chromaticity_diagram(size=50)
    >>> len(fig.axes)
    1
    """
    plt = _pyplot()
    tables = _tables()
    fig, ax = plt.subplots(figsize=(7.6, 8.0), dpi=110)
    ax.imshow(_chromaticity_background(size), extent=(0, 0.8, 0, 0.9), origin="lower",
              interpolation="bilinear")
    locus_nm = np.arange(360.0, 700.0)
    locus = wavelength_to_xy(locus_nm)
    ax.plot(locus[:, 0], locus[:, 1], color="black", lw=1.2)
    ax.plot([locus[0, 0], locus[-1, 0]], [locus[0, 1], locus[-1, 1]], color="black", lw=1.0,
            ls=":", label="line of purples")
    white = tables.white_xy
    for mark in [460, 470, 480, 490, 500, 510, 520, 530, 540, 550, 560, 570, 580, 590, 600,
                 620, 700]:
        p = wavelength_to_xy(float(mark))
        direction = (p - white) / np.hypot(*(p - white))
        ax.plot(*np.stack([p, p + 0.012 * direction]).T, color="black", lw=0.8)
        q = p + 0.035 * direction
        ax.text(q[0], q[1], f"{mark}", fontsize=7, ha="center", va="center")
    primaries = _construction(np.eye(3), False).xy
    triangle = np.vstack([primaries, primaries[:1]])
    ax.plot(triangle[:, 0], triangle[:, 1], color="black", lw=1.0, label="sRGB gamut")
    ax.plot(*white, "o", mfc="white", mec="black", ms=6, label="D65 white")
    for rgb in colours:
        c = _construction(np.asarray(rgb, dtype=float), True)
        xy, boundary, locus_point = c.xy, c.boundary_xy, c.locus_xy
        wavelength, purity = float(c.wavelength), float(c.purity)
        ax.plot(*np.stack([white, boundary]).T, color="black", lw=1.0)
        ax.plot(*xy, "o", mfc=tuple(np.clip(rgb, 0, 1)), mec="black", ms=9)
        if bool(c.purple):
            ax.plot(*np.stack([white, locus_point]).T, color="black", lw=1.0, ls="--")
            text = (f"purple ({', '.join(f'{v:g}' for v in rgb)}):\n"
                    f"complementary {-wavelength:.1f} nm -> reported {wavelength:.1f}\n"
                    f"purity {purity:.2f} (to the line of purples)")
            anchor = locus_point
        else:
            text = (f"({', '.join(f'{v:g}' for v in rgb)}):\n"
                    f"dominant {wavelength:.1f} nm, purity {purity:.2f}")
            anchor = boundary
        ax.plot(*anchor, "s", mfc="none", mec="black", ms=7)
        ax.annotate(text, anchor, xytext=(anchor[0] + 0.05, anchor[1] + 0.04), fontsize=8,
                    arrowprops=dict(arrowstyle="->", lw=0.8),
                    bbox=dict(boxstyle="round", fc="white", alpha=0.85))
    ax.set_xlim(0, 0.8)
    ax.set_ylim(0, 0.9)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title("CIE 1931 chromaticity diagram: dominant wavelength and excitation purity\n"
                 "(purity = |white -> colour| / |white -> locus|)", fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.2)
    fig.tight_layout()
    return _save_figure(fig, filename)
