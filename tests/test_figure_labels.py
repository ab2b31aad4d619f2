"""Labels of the figures: measured from the boxes VTK and matplotlib report, none overlaps another
and none is cut by its frame (its panel, or the figure)."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.plots.labels import add_label, label_collisions, text_boxes


def matplotlib_text_boxes(figure):
    """(text, box, frame) of every visible, non-empty text of a drawn matplotlib figure, in pixels."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = figure.canvas if isinstance(figure.canvas, FigureCanvasAgg) else FigureCanvasAgg(figure)
    canvas.draw()
    renderer = canvas.get_renderer()
    frame = (0.0, 0.0, figure.bbox.width, figure.bbox.height)
    boxes = []
    for text in figure.findobj(lambda artist: hasattr(artist, "get_window_extent") and hasattr(artist, "get_text")):
        if not text.get_visible() or not text.get_text().strip() or text.axes is not None and not text.axes.get_visible():
            continue
        extent = text.get_window_extent(renderer)
        boxes.append((text.get_text(), (extent.x0, extent.y0, extent.x1, extent.y1), frame))
    return boxes


@pytest.fixture(scope="module")
def comparisons():
    from shadekit.compare import compare
    from shadekit.scenes import default_scene

    return {size: compare(default_scene(size)) for size in ((160, 120), (400, 300))}


@pytest.mark.parametrize("size", [(160, 120), (400, 300)], ids=["regression-size", "readme-size"])
def test_compare_figure_labels_do_not_overlap(comparisons, size):
    plotter = comparisons[size].figure()
    try:
        boxes = text_boxes(plotter)
        assert len(boxes) >= 9 + 5 + 2  # 9 titles, 5 colour-bar labels, its title, the note
        assert label_collisions(boxes) == []
        titles = [text for text, _, _ in boxes]
        assert any("signed grey levels" in text for text in titles)  # the colour bar says its unit
        assert any("no visible difference" in text for text in titles)  # the all-zero Phong map says so
    finally:
        plotter.close()


@pytest.mark.parametrize("window_size", [(1600, 500), (1200, 600), (960, 300)])
def test_hexcone_figure_labels_do_not_overlap(window_size):
    from shadekit.colors.plots import plot_hexcones

    plotter = plot_hexcones(window_size=window_size)
    try:
        boxes = text_boxes(plotter)
        texts = [text for text, _, _ in boxes]
        assert sum("\N{DEGREE SIGN}" in text for text in texts) == 12  # six hues on each solid
        assert {"V = 0.5", "L = 0.5", "black", "white"} <= set(texts)
        assert label_collisions(boxes) == []
    finally:
        plotter.close()


def test_the_check_fails_on_an_overlapping_layout():
    """The measure can fail: two labels drawn on top of each other, and one past the frame."""
    plotter = pv.Plotter(off_screen=True, window_size=(200, 100))
    try:
        add_label(plotter.renderer, "magenta 300\N{DEGREE SIGN}", (60, 50), font_size=14)
        add_label(plotter.renderer, "black", (70, 52), font_size=14)
        add_label(plotter.renderer, "cut by the edge", (180, 10), font_size=14)
        problems = label_collisions(text_boxes(plotter))
        assert "'magenta 300\N{DEGREE SIGN}' overlaps 'black'" in problems
        assert "'cut by the edge' is cut by its frame" in problems
    finally:
        plotter.close()


def test_matplotlib_boxes_catch_an_overlap():
    from matplotlib.figure import Figure

    figure = Figure(figsize=(3, 2), dpi=100)
    axes = figure.add_subplot()
    axes.text(0.5, 0.5, "first label")
    axes.text(0.52, 0.5, "second label")
    problems = label_collisions(matplotlib_text_boxes(figure))
    assert "'first label' overlaps 'second label'" in problems
    assert np.isfinite(figure.bbox.width)
