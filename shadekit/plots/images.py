"""Show numpy images exactly (one texel per pixel) in pyvista plotters, side by side."""

from __future__ import annotations

import numpy as np
import pyvista as pv

__all__ = ["add_image", "add_signed_colorbar", "difference_heatmap", "image_panels", "signed_colorbar_colors",
           "signed_difference"]


def add_image(plotter: pv.Plotter, image: np.ndarray, title: str | None = None, *, font_size: int = 9) -> None:
    """Draw an image in the plotter's active renderer, pixel for pixel.

    The recipe of ARCHITECTURE.md: a ``pv.ImageData`` with one cell per pixel,
    ``rgb=True``, lighting off, a parallel camera whose scale is H / 2.

    Parameters
    ----------
    plotter : pyvista.Plotter
    image : numpy.ndarray of uint8, shape (H, W, 3)
        Row 0 at the top.
    title : str, optional
        Written at the top edge.
    font_size : int, keyword-only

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
        plotter.add_text(title, position="upper_edge", font_size=font_size, color="white")
    camera = plotter.camera
    camera.ParallelProjectionOn()
    camera.SetFocalPoint(width / 2, height / 2, 0.0)
    camera.SetPosition(width / 2, height / 2, 1.0)
    camera.SetViewUp(0, 1, 0)
    camera.SetParallelScale(height / 2)
    camera.SetClippingRange(0.5, 1.5)
    plotter.renderer.camera_set = True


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
                        size=(0.45, 0.5), font_size: int = 10) -> None:
    """A horizontal colour bar of :func:`signed_difference`'s colours, in signed grey levels.

    Drawn in the plotter's active renderer (normalised viewport coordinates); labels
    at -scale, -scale/2, 0, +scale/2, +scale; differences beyond +-scale have the end colours.

    Parameters
    ----------
    plotter : pyvista.Plotter
    scale : float, keyword-only
        The ``scale`` the difference maps were drawn with.
    title : str, keyword-only
    position, size : (float, float), keyword-only
        Lower-left corner and size of the bar with its labels, in the renderer's viewport.
    font_size : int, keyword-only
        Label size in points (the title is the same size).

    Returns
    -------
    None

    Examples
    --------
    >>> pl = pv.Plotter(off_screen=True, window_size=(200, 60))
    >>> add_signed_colorbar(pl)
    >>> pl.close()
    """
    import vtk

    levels, colors = signed_colorbar_colors(scale)
    table = vtk.vtkLookupTable()
    table.SetNumberOfTableValues(len(levels))
    table.SetTableRange(-scale, scale)
    for index, color in enumerate(colors):
        table.SetTableValue(index, *(color / 255.0), 1.0)
    table.Build()
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(table)
    bar.SetOrientationToHorizontal()
    bar.SetTitle(title)
    bar.SetNumberOfLabels(5)
    bar.SetLabelFormat("%+.0f")
    bar.SetMaximumNumberOfColors(len(levels))
    bar.SetPosition(*position)
    bar.SetPosition2(*size)
    bar.SetBarRatio(0.35)
    bar.UnconstrainedFontSizeOn()
    for text in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        text.SetColor(1.0, 1.0, 1.0)
        text.SetFontSize(font_size)
        text.BoldOff()
        text.ItalicOff()
        text.ShadowOff()
    bar.SetTextPositionToPrecedeScalarBar()
    plotter.add_actor(bar, reset_camera=False, name="signed_colorbar")


def image_panels(panels: list[tuple[str, np.ndarray]], *, columns: int, footer: str | None = None,
                 footer_panel: int = -1, strip: int = 0, off_screen: bool = True) -> pv.Plotter:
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
        add_image(plotter, image, title)
    if strip:
        plotter.subplot(rows, 0)
        plotter.set_background("black")
        if footer:
            plotter.add_text(footer, position=(int(0.55 * columns * width), 4), font_size=8, color="white")
    elif footer:
        index = footer_panel % len(panels)
        plotter.subplot(index // columns, index % columns)
        plotter.add_text(footer, position="lower_left", font_size=8, color="white")
    return plotter
