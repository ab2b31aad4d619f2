"""Labels of the figures: measured from the boxes VTK and matplotlib report, none overlaps another
and none is cut by its frame (its panel, or the figure)."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv

from shadekit.plots.labels import add_label, figure_text_boxes, label_collisions, text_boxes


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


def test_compare_figure_at_readme_size_image_regression(comparisons, verify_image_cache):
    """The compare figure at the size the README shows (400 x 300 panels, ``shadekit compare``'s default)."""
    plotter = comparisons[(400, 300)].figure()
    assert plotter.window_size[0] == 1200
    plotter.render_window.SetMultiSamples(0)
    plotter.disable_anti_aliasing()
    plotter.show()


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


def test_shadow_volume_figure_labels_do_not_overlap():
    from shadekit.shadows.figures import shadow_volume_figure
    from shadekit.shadows.scenes import caster_over_plane

    scene = caster_over_plane(gap=1.0, size=(320, 240), camera_position=(7.0, -9.5, 4.0), light="point",
                              light_position=(-2.4, -1.2, 4.8))
    plotter = shadow_volume_figure(scene, name="sphere")
    try:
        boxes = text_boxes(plotter)
        texts = [text for text, _, _ in boxes]
        assert any(text.startswith("Shadow volume of the sphere") for text in texts)
        assert "point light" in texts and any("facing away" in text for text in texts)
        assert label_collisions(boxes) == []
    finally:
        plotter.close()


def _synthetic(cls, **values):
    """A run record with every field filled (the given ones as given): figures without running a sweep."""
    from dataclasses import fields

    filler = {"int": 1, "float": 0.1, "str": "x", "tuple[float, ...]": (0.1,)}
    return cls(**{f.name: values.get(f.name, filler.get(f.type, 0)) for f in fields(cls)})


def _noisy_times(level, model_index):
    """Median and repeats that step back in time between levels, as on a loaded machine."""
    median = 0.02 * (1.6 ** level) * (1 + 0.3 * model_index) * (0.7 if level == 2 else 1.0)
    return median, (0.6 * median, median, 1.9 * median)


def test_sweep_figures_label_every_curve_without_overlap():
    """Accuracy and transparency cost figures: triangle counts on every curve, no two texts colliding."""
    from shadekit.bench.accuracy import AccuracyRun, AccuracySweep, plot_accuracy
    from shadekit.bench.transparency import METHODS, TransparencyRun, TransparencySweep, plot_transparency

    triangles = (120, 528, 2208, 9024, 36480, 146688, 588288)
    runs = []
    for level, n in enumerate(triangles):
        for index, model in enumerate(("flat", "gouraud", "phong")):
            median, repeats = _noisy_times(level, index)
            runs.append(_synthetic(AccuracyRun, model=model, n_lat=6 * 2 ** level, triangles=n,
                                   rms=20 / 255 / (index + 1) / 2 ** level, delta_e_over_1=0.5 / 2 ** level,
                                   time_s=median, time_min_s=min(repeats), times_s=repeats))
    accuracy = plot_accuracy(AccuracySweep(runs=tuple(runs), size=(640, 480), repeats=3))
    runs = []
    for level, n in enumerate((96, 448, 1920, 7936, 32256, 130048)):
        for index, method in enumerate(METHODS):
            median, repeats = _noisy_times(level, index)
            runs.append(_synthetic(TransparencyRun, scene="glass_sphere", method=method, level=8 * 2 ** level,
                                   triangles=n, rms_levels=30 / (index + 1) / 2 ** level,
                                   delta_e_over_1=0.5 / 2 ** level, time_s=median, time_min_s=min(repeats),
                                   times_s=repeats))
    for level, n in enumerate((4, 8, 16, 32, 64, 128)):
        for index, method in enumerate(("painter", "ordered")):
            median, repeats = _noisy_times(level, index)
            runs.append(_synthetic(TransparencyRun, scene="crossing_planes", method=method, level=2 ** level,
                                   triangles=n, rms_levels=4.0 / (level + 1) if method == "painter" else 0.0,
                                   time_s=median, time_min_s=min(repeats), times_s=repeats))
    transparency = plot_transparency(TransparencySweep(runs=tuple(runs), size=(400, 400), repeats=3))
    for figure in (accuracy, transparency):
        boxes = figure_text_boxes(figure, draw=False)  # the layout the figure placed its labels on
        assert label_collisions(boxes) == []
        colours = {str(text.get_color()) for text in figure.axes[0].texts}
        assert len(colours) >= 3  # triangle counts on three curves at least, each in its curve's colour
        assert figure.legends and all(axes.get_legend() is None for axes in figure.axes)  # no legend over a curve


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
    problems = label_collisions(figure_text_boxes(figure))
    assert "'first label' overlaps 'second label'" in problems
    assert np.isfinite(figure.bbox.width)


def test_shadow_comparison_figure_labels_do_not_overlap():
    """A point light at the top of the view: its ring's label goes under the panel titles."""
    from shadekit.shadows.comparison import compare_shadows, shadow_scenes

    scene = shadow_scenes((160, 120), hard_cases=False)["sphere, point"]
    plotter = compare_shadows(scene, name="sphere, point", repeats=1).figure()
    try:
        boxes = text_boxes(plotter)
        assert sum(text == "point light" for text, _, _ in boxes) == 6
        assert label_collisions(boxes) == []
    finally:
        plotter.close()
