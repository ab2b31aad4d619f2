"""Show numpy images exactly (one texel per pixel) in pyvista plotters, side by side."""

from __future__ import annotations

import numpy as np
import pyvista as pv

__all__ = ["add_image", "difference_heatmap", "signed_difference", "image_panels"]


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
    """|a - b| (max over channels, grey levels) as a black -> red -> yellow image.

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


def image_panels(panels: list[tuple[str, np.ndarray]], *, columns: int, footer: str | None = None,
                 footer_panel: int = -1, off_screen: bool = True) -> pv.Plotter:
    """A plotter with one titled image per subplot, row-major, all the size of the first.

    Parameters
    ----------
    panels : list of (title, image)
        Images (H, W, 3) uint8, all the size of the first.
    columns : int, keyword-only
    footer : str, optional, keyword-only
        Written at the bottom of panel ``footer_panel`` (default: the last).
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
    plotter = pv.Plotter(off_screen=off_screen, shape=(rows, columns), window_size=(columns * width, rows * height),
                         border=False, lighting="none")
    plotter.render_window.SetMultiSamples(0)
    for index, (title, image) in enumerate(panels):
        plotter.subplot(index // columns, index % columns)
        plotter.set_background("black")
        add_image(plotter, image, title)
    if footer:
        index = footer_panel % len(panels)
        plotter.subplot(index // columns, index % columns)
        plotter.add_text(footer, position="lower_left", font_size=8, color="white")
    return plotter
