"""Show numpy images exactly (one texel per pixel) in pyvista plotters, side by side."""

from __future__ import annotations

import numpy as np
import pyvista as pv

from shadekit.plots.labels import _viewport_pixels, add_label, fit_font_size, text_size

__all__ = ["add_image", "add_signed_colorbar", "add_title", "difference_heatmap", "image_panels", "signed_colorbar_colors",
           "signed_difference"]


def add_image(plotter: pv.Plotter, image: np.ndarray, title: str | None = None, *, font_size: int = 18) -> None:
    """Draw an image in the plotter's active renderer, pixel for pixel.

    The recipe of ARCHITECTURE.md: a ``pv.ImageData`` with one cell per pixel,
    ``rgb=True``, lighting off, a parallel camera whose scale is H / 2.

    Parameters
    ----------
    plotter : pyvista.Plotter
    image : numpy.ndarray of uint8, shape (H, W, 3)
        Row 0 at the top.
    title : str, optional
        Written centred at the top edge, on a dark band, shrunk until it fits the panel's width.
    font_size : int, keyword-only
        Title size in pixels (the largest used).

    Returns
    -------
    None

    Examples
    --------
    >>> pl = pv.Plotter(off_screen=True, window_size=(8, 6))
    >>> add_image(pl, np.zeros((6, 8, 3), np.uint8))
    >>> pl.close()
    """
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"image must be (H, W, 3) uint8, got shape {image.shape} and dtype {image.dtype}")
    height, width = image.shape[:2]
    grid = pv.ImageData(dimensions=(width + 1, height + 1, 1))
    grid.cell_data["pixels"] = np.flipud(image).reshape(-1, 3)
    plotter.add_mesh(grid, scalars="pixels", rgb=True, lighting=False, show_scalar_bar=False)
    if title:
        add_title(plotter.renderer, title, font_size=font_size)
    camera = plotter.camera
    camera.ParallelProjectionOn()
    camera.SetFocalPoint(width / 2, height / 2, 0.0)
    camera.SetPosition(width / 2, height / 2, 1.0)
    camera.SetViewUp(0, 1, 0)
    camera.SetParallelScale(height / 2)
    camera.SetClippingRange(0.5, 1.5)
    plotter.renderer.camera_set = True


def add_title(renderer, title: str, *, font_size: int = 18, color=(1.0, 1.0, 1.0), background=(0.0, 0.0, 0.0)):
    """A title centred at the top of the renderer's viewport, shrunk to fit its width.

    Parameters
    ----------
    renderer : pyvista.Renderer
    title : str
        May hold several lines; each is fitted.
    font_size : int, keyword-only
        The largest size (pixels).
    color, background : RGB triples, keyword-only
        Text colour and the translucent band behind it.

    Returns
    -------
    vtkTextActor
    """
    x0, y0, x1, y1 = _viewport_pixels(renderer)
    width, height = x1 - x0, y1 - y0
    longest = max(title.split("\n"), key=len)
    size = fit_font_size(renderer, longest, font_size, width - 8)
    return add_label(renderer, title, (width / 2, height - 2), font_size=size, color=color, justify="center",
                     valign="top", background=background, background_opacity=0.55)


def difference_heatmap(a: np.ndarray, b: np.ndarray, *, scale: float = 16.0, mask=None) -> np.ndarray:
    """``|a - b|`` (max over channels, grey levels) as a black -> red -> yellow image.

    Parameters
    ----------
    a, b : numpy.ndarray of uint8, shape (H, W, 3)
    scale : float, keyword-only
        Grey levels that map to full yellow.
    mask : array_like of bool, shape (H, W), optional
        Pixels outside it are dark blue.

    Returns
    -------
    numpy.ndarray of uint8, shape (H, W, 3)

    Examples
    --------
    >>> a = np.zeros((2, 2, 3), np.uint8); b = a.copy(); b[0, 0] = 16
    >>> difference_heatmap(a, b)[0, 0].tolist(), difference_heatmap(a, b)[1, 1].tolist()
    ([255, 255, 0], [0, 0, 0])
    """
    difference = np.abs(a.astype(int) - b.astype(int)).max(axis=-1) / scale
    t = np.clip(difference, 0.0, 1.0)
    red = np.clip(2 * t, 0, 1)
    green = np.clip(2 * t - 1, 0, 1)
    out = (np.stack([red, green, np.zeros_like(t)], axis=-1) * 255).round().astype(np.uint8)
    if mask is not None:
        out[~np.asarray(mask)] = (10, 10, 40)
    return out


def signed_difference(ours: np.ndarray, reference: np.ndarray, *, scale: float = 16.0, mask=None) -> np.ndarray:
    """``ours - reference`` as an image: red where ours is brighter, blue where darker.

    Parameters
    ----------
    ours, reference : numpy.ndarray of uint8, shape (H, W, 3)
    scale : float, keyword-only
        Grey levels that give full intensity (0 is black).
    mask : array_like of bool, shape (H, W), optional
        Pixels outside it are dark grey.

    Returns
    -------
    numpy.ndarray of uint8, shape (H, W, 3)
        The channel of largest magnitude decides each pixel.

    Examples
    --------
    >>> a = np.zeros((1, 3, 3), np.uint8); b = a.copy(); a[0, 0] = 8; b[0, 1] = 16
    >>> signed_difference(a, b)[0].tolist()
    [[128, 0, 0], [0, 64, 255], [0, 0, 0]]
    """
    difference = ours.astype(int) - reference.astype(int)
    index = np.abs(difference).argmax(axis=-1)
    signed = np.take_along_axis(difference, index[..., None], axis=-1)[..., 0] / scale
    t = np.clip(np.abs(signed), 0.0, 1.0)
    out = np.zeros(ours.shape[:2] + (3,))
    brighter, darker = signed > 0, signed < 0
    out[brighter, 0] = t[brighter]
    out[darker, 1] = 0.25 * t[darker]
    out[darker, 2] = t[darker]
    out = (out * 255).round().astype(np.uint8)
    if mask is not None:
        out[~np.asarray(mask)] = (40, 40, 40)
    return out


def signed_colorbar_colors(scale: float = 16.0) -> tuple[np.ndarray, np.ndarray]:
    """The colours :func:`signed_difference` gives to each signed difference from -scale to +scale.

    Computed by :func:`signed_difference` itself, so a colour bar made from them is the map's.

    Parameters
    ----------
    scale : float
        Grey levels of full intensity (rounded to an integer number of levels, at most 127).

    Returns
    -------
    levels : numpy.ndarray of int, shape (2 n + 1,)
        Signed grey levels -n .. n, n = round(scale).
    colors : numpy.ndarray of uint8, shape (2 n + 1, 3)

    Examples
    --------
    >>> levels, colors = signed_colorbar_colors(2)
    >>> levels.tolist(), colors.tolist()
    ([-2, -1, 0, 1, 2], [[0, 64, 255], [0, 32, 128], [0, 0, 0], [128, 0, 0], [255, 0, 0]])
    """
    n = int(round(scale))
    if not 1 <= n <= 127:
        raise ValueError(f"scale must be between 1 and 127 grey levels, got {scale!r}")
    levels = np.arange(-n, n + 1)
    ours = np.repeat((128 + levels).astype(np.uint8)[None, :, None], 3, axis=2)
    reference = np.full_like(ours, 128)
    return levels, signed_difference(ours, reference, scale=scale)[0]


def add_signed_colorbar(plotter: pv.Plotter, *, scale: float = 16.0,
                        title: str = "shadekit minus VTK (grey levels of 255)", position=(0.04, 0.2),
                        size=(0.45, 0.5), font_size: int = 14) -> None:
    """A horizontal colour bar of :func:`signed_difference`'s colours, in signed grey levels.

    Drawn in the plotter's active renderer, which it fills with one image (the bar on
    black, pixel for pixel); the title above the bar and the labels under it
    (-scale, -scale/2, 0, +scale/2, +scale) are text actors whose boxes do not overlap.
    Differences beyond +-scale have the end colours.

    Parameters
    ----------
    plotter : pyvista.Plotter
    scale : float, keyword-only
        The ``scale`` the difference maps were drawn with.
    title : str, keyword-only
    position, size : (float, float), keyword-only
        Lower-left corner and size of the bar with its title and labels, in the renderer's viewport.
    font_size : int, keyword-only
        Label size in pixels (the title is fitted to the bar's width, at most this size).

    Returns
    -------
    None

    Examples
    --------
    >>> pl = pv.Plotter(off_screen=True, window_size=(200, 60))
    >>> add_signed_colorbar(pl)
    >>> pl.close()
    """
    levels, colors = signed_colorbar_colors(scale)
    renderer = plotter.renderer
    vx0, vy0, vx1, vy1 = _viewport_pixels(renderer)
    width, height = int(round(vx1 - vx0)), int(round(vy1 - vy0))
    left, bottom = position[0] * width, position[1] * height
    bar_width, box_height = size[0] * width, size[1] * height
    label_height = text_size(renderer, "+16", font_size)[1]
    bar_bottom = bottom + label_height + 3
    bar_top = max(bar_bottom + 4, bottom + box_height - label_height - 4)
    image = np.zeros((height, width, 3), np.uint8)
    columns = np.arange(int(np.ceil(left)), int(np.floor(left + bar_width)))
    index = np.clip(((columns + 0.5 - left) / bar_width * len(levels)).astype(int), 0, len(levels) - 1)
    rows = slice(height - int(round(bar_top)), height - int(round(bar_bottom)))  # row 0 at the top
    image[rows, columns] = colors[index][None]
    add_image(plotter, image)
    n = int(levels[-1])
    for value in sorted({-n, -(n // 2), 0, n // 2, n}):
        x = left + (value + n + 0.5) / len(levels) * bar_width
        add_label(renderer, f"{value:+d}", (x, bottom), font_size=font_size, justify="center", valign="bottom")
    add_label(renderer, title, (left + bar_width / 2, bar_top + 3),
              font_size=fit_font_size(renderer, title, font_size, bar_width), justify="center", valign="bottom")


def image_panels(panels: list[tuple[str, np.ndarray]], *, columns: int, footer: str | None = None,
                 footer_panel: int = -1, strip: int = 0, off_screen: bool = True, title_size: int = 18,
                 footer_size: int = 14) -> pv.Plotter:
    """A plotter with one titled image per subplot, row-major, all the size of the first.

    Parameters
    ----------
    panels : list of (title, image)
        Images (H, W, 3) uint8, all the size of the first.
    columns : int, keyword-only
    footer : str, optional, keyword-only
        Written at the bottom of panel ``footer_panel``, or in the strip if there is one.
    footer_panel : int, keyword-only
        Index of the panel that carries the footer (default -1, the last).
    strip : int, keyword-only
        Height in pixels of a strip under the panels, across the whole width (0: none);
        it is the active renderer of the returned plotter, for a colour bar or notes.
    off_screen : bool, keyword-only
    title_size, footer_size : int, keyword-only
        The largest font sizes (pixels) of the titles and the footer; each is shrunk to fit.

    Returns
    -------
    pyvista.Plotter
        Not shown, so callers can ``screenshot`` it or hand it to pytest-pyvista.

    Examples
    --------
    >>> black = np.zeros((6, 8, 3), np.uint8)
    >>> plotter = image_panels([("a", black), ("b", black)], columns=2)
    >>> plotter.window_size
    [16, 6]
    >>> plotter.close()
    """
    rows = -(-len(panels) // columns)
    height, width = panels[0][1].shape[:2]
    strip = int(strip)
    if strip < 0:
        raise ValueError(f"strip must be a height in pixels >= 0, got {strip}")
    if strip:
        plotter = pv.Plotter(off_screen=off_screen, shape=(rows + 1, columns), row_weights=[height] * rows + [strip],
                             groups=[(rows, np.s_[:])], window_size=(columns * width, rows * height + strip),
                             border=False, lighting="none")
    else:
        plotter = pv.Plotter(off_screen=off_screen, shape=(rows, columns),
                             window_size=(columns * width, rows * height), border=False, lighting="none")
    plotter.render_window.SetMultiSamples(0)
    for index, (title, image) in enumerate(panels):
        plotter.subplot(index // columns, index % columns)
        plotter.set_background("black")
        add_image(plotter, image, title, font_size=title_size)
    if strip:
        plotter.subplot(rows, 0)
        plotter.set_background("black")
        if footer:
            longest = max(footer.split("\n"), key=len)
            add_label(plotter.renderer, footer, (int(0.55 * columns * width), strip / 2), valign="center",
                      font_size=fit_font_size(plotter.renderer, longest, footer_size, 0.44 * columns * width))
    elif footer:
        index = footer_panel % len(panels)
        plotter.subplot(index // columns, index % columns)
        longest = max(footer.split("\n"), key=len)
        add_label(plotter.renderer, footer, (4, 4), font_size=fit_font_size(plotter.renderer, longest, footer_size,
                                                                            width - 8),
                  background=(0.0, 0.0, 0.0), background_opacity=0.55)
    return plotter
