"""Text in VTK figures as plain 2D text actors whose boxes are known, placed so they do not collide.

Every label of shadekit's pyvista figures (panel titles, notes, colour-bar labels, the
hexcone's hue and level labels) is a ``vtkTextActor`` positioned in its renderer's
viewport pixels. VTK reports each actor's box (``vtkTextActor.GetBoundingBox``, from
its text renderer, before anything is drawn), so a figure can be laid out from the
boxes (:func:`place_labels`, :func:`fit_font_size`) and checked from them
(:func:`text_boxes`, :func:`label_collisions`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["add_label", "fit_font_size", "label_collisions", "place_labels", "text_boxes"]

_JUSTIFY = {"left": 0, "center": 1, "right": 2}
_VALIGN = {"bottom": 0, "center": 1, "top": 2}


def _viewport_pixels(renderer) -> tuple[float, float, float, float]:
    """The renderer's viewport in window pixels: x0, y0, x1, y1."""
    width, height = renderer.GetRenderWindow().GetSize()
    x0, y0, x1, y1 = renderer.GetViewport()
    return x0 * width, y0 * height, x1 * width, y1 * height


def add_label(renderer, text: str, position, *, font_size: int = 12, color=(1.0, 1.0, 1.0), justify: str = "left",
              valign: str = "bottom", background=None, background_opacity: float = 0.7, bold: bool = False):
    """Add a 2D text actor at ``position`` (pixels from the viewport's lower-left corner).

    Parameters
    ----------
    renderer : pyvista.Renderer
    text : str
    position : (float, float)
        Anchor in viewport pixels; ``justify`` and ``valign`` say which point of the box it is.
    font_size : int, keyword-only
    color : RGB triple, keyword-only
    justify : {"left", "center", "right"}, keyword-only
    valign : {"bottom", "center", "top"}, keyword-only
    background : RGB triple, optional, keyword-only
        A box behind the text (``background_opacity``).
    background_opacity : float, keyword-only
    bold : bool, keyword-only

    Returns
    -------
    vtkTextActor

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True, window_size=(200, 100))
    >>> actor = add_label(pl.renderer, "hello", (100, 50), justify="center")
    >>> [box for _, box, _ in text_boxes(pl)][0][0] < 100
    True
    >>> pl.close()
    """
    import vtk  # noqa: PLC0415

    actor = vtk.vtkTextActor()
    actor.SetInput(text)
    prop = actor.GetTextProperty()
    prop.SetFontSize(int(font_size))
    prop.SetColor(*color)
    prop.SetJustification(_JUSTIFY[justify])
    prop.SetVerticalJustification(_VALIGN[valign])
    prop.SetBold(bool(bold))
    prop.ItalicOff()
    prop.ShadowOff()
    if background is not None:
        prop.SetBackgroundColor(*background)
        prop.SetBackgroundOpacity(background_opacity)
    actor.SetTextScaleModeToNone()
    actor.SetPosition(float(position[0]), float(position[1]))
    renderer.AddActor(actor)
    return actor


def project(renderer, xyz) -> np.ndarray:
    """World points -> viewport pixels (x right, y up) through the renderer's current camera.

    Parameters
    ----------
    renderer : pyvista.Renderer
    xyz : array_like, shape (n, 3)

    Returns
    -------
    numpy.ndarray, shape (n, 2)
    """
    x0, y0, _, _ = _viewport_pixels(renderer)
    out = []
    for point in np.atleast_2d(np.asarray(xyz, float)):
        renderer.SetWorldPoint(*point, 1.0)
        renderer.WorldToDisplay()
        x, y, _ = renderer.GetDisplayPoint()
        out.append((x - x0, y - y0))
    return np.array(out).reshape(-1, 2)


def _box(renderer, actor) -> tuple[float, float, float, float]:
    """The actor's box in window pixels: x0, y0, x1, y1."""
    bbox = [0.0] * 4
    actor.GetBoundingBox(renderer, bbox)
    vx, vy, _, _ = _viewport_pixels(renderer)
    px, py = actor.GetPosition()
    return vx + px + bbox[0], vy + py + bbox[2], vx + px + bbox[1], vy + py + bbox[3]


def text_size(renderer, text: str, font_size: int) -> tuple[float, float]:
    """Width and height in pixels of ``text`` at ``font_size`` (the text renderer's box)."""
    import vtk  # noqa: PLC0415

    actor = vtk.vtkTextActor()
    actor.SetInput(text)
    actor.GetTextProperty().SetFontSize(int(font_size))
    bbox = [0.0] * 4
    actor.GetBoundingBox(renderer, bbox)
    return bbox[1] - bbox[0], bbox[3] - bbox[2]


def fit_font_size(renderer, text: str, font_size: int, width: float, *, smallest: int = 6) -> int:
    """The largest size up to ``font_size`` at which ``text`` is at most ``width`` pixels wide.

    Parameters
    ----------
    renderer : pyvista.Renderer
    text : str
    font_size : int
        The size wanted.
    width : float
        Pixels available.
    smallest : int, keyword-only
        Never smaller than this.

    Returns
    -------
    int
    """
    size = int(font_size)
    while size > smallest and text_size(renderer, text, size)[0] > width:
        size -= 1
    return size


def text_boxes(plotter) -> list[tuple[str, tuple[float, float, float, float], tuple[float, float, float, float]]]:
    """Every visible text actor of the plotter: (text, its box, its renderer's viewport), window pixels.

    Parameters
    ----------
    plotter : pyvista.Plotter

    Returns
    -------
    list of (str, (x0, y0, x1, y1), (x0, y0, x1, y1))
    """
    import vtk  # noqa: PLC0415

    boxes = []
    for renderer in plotter.renderers:
        props = renderer.GetViewProps()
        for index in range(props.GetNumberOfItems()):
            actor = props.GetItemAsObject(index)
            if isinstance(actor, vtk.vtkTextActor) and actor.GetVisibility() and actor.GetInput():
                boxes.append((actor.GetInput(), _box(renderer, actor), _viewport_pixels(renderer)))
    return boxes


def label_collisions(boxes, *, margin: float = 0.0) -> list[str]:
    """What is wrong with a set of label boxes: pairs that overlap, labels cut by their frame.

    Parameters
    ----------
    boxes : list of (text, (x0, y0, x1, y1), (fx0, fy0, fx1, fy1))
        Each label's box and the frame it must stay inside (e.g. from :func:`text_boxes`).
    margin : float, keyword-only
        Boxes closer than this count as overlapping.

    Returns
    -------
    list of str
        One message per problem; empty when every label is readable.

    Examples
    --------
    >>> frame = (0, 0, 100, 100)
    >>> label_collisions([("a", (0, 0, 10, 10), frame), ("b", (5, 5, 20, 20), frame)])
    ["'a' overlaps 'b'"]
    >>> label_collisions([("c", (95, 0, 105, 10), frame)])
    ["'c' is cut by its frame"]
    """
    problems = []
    for text, (x0, y0, x1, y1), (fx0, fy0, fx1, fy1) in boxes:
        if x0 < fx0 - 0.5 or y0 < fy0 - 0.5 or x1 > fx1 + 0.5 or y1 > fy1 + 0.5:
            problems.append(f"{text!r} is cut by its frame")
    for i, (text_a, a, _) in enumerate(boxes):
        for text_b, b, _ in boxes[i + 1:]:
            if a[0] < b[2] + margin and b[0] < a[2] + margin and a[1] < b[3] + margin and b[1] < a[3] + margin:
                problems.append(f"{text_a!r} overlaps {text_b!r}")
    return problems


#: Offsets tried by :func:`place_labels`, in units of the label's half size, nearest first.
_OFFSETS = [(dx, dy) for radius in (1.15, 1.6, 2.2, 3.0) for dx, dy in
            ((radius, 0), (-radius, 0), (0, radius), (0, -radius), (radius, radius), (-radius, radius),
             (radius, -radius), (-radius, -radius))]


def place_labels(renderer, labels, *, font_size: int = 12, color=(0.0, 0.0, 0.0), background=(1.0, 1.0, 1.0),
                 avoid=(), margin: float = 2.0):
    """Place labels next to their anchors so that no two overlap and none leaves the viewport.

    Each label goes to the first position (its preferred side first, then the
    others, further out) where its box stays inside the viewport and clear of the
    boxes already placed and of ``avoid``.

    Parameters
    ----------
    renderer : pyvista.Renderer
        Its camera must be final (anchors are projected with it).
    labels : list of (xyz, text, (dx, dy))
        World anchor, text and preferred side (unit-ish direction in the picture).
    font_size : int, keyword-only
    color, background : RGB triples, keyword-only
    avoid : list of (x0, y0, x1, y1), keyword-only
        Viewport-pixel boxes to keep clear (titles, notes).
    margin : float, keyword-only
        Pixels kept between boxes.

    Returns
    -------
    list of vtkTextActor
    """
    x0, y0, x1, y1 = _viewport_pixels(renderer)
    width, height = x1 - x0, y1 - y0
    taken = [tuple(b) for b in avoid]
    actors = []
    for xyz, text, preferred in labels:
        ax, ay = project(renderer, [xyz])[0]
        w, h = text_size(renderer, text, font_size)
        w, h = w + 4, h + 2  # the background box's padding
        px, py = preferred
        order = sorted(_OFFSETS, key=lambda o: (abs(o[0]) + abs(o[1]), -(o[0] * px + o[1] * py)))
        chosen = None
        for dx, dy in order:
            cx, cy = ax + dx * w / 2, ay + dy * h / 2
            box = (cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
            inside = box[0] >= margin and box[1] >= margin and box[2] <= width - margin and box[3] <= height - margin
            clear = all(box[2] + margin <= t[0] or t[2] + margin <= box[0] or box[3] + margin <= t[1]
                        or t[3] + margin <= box[1] for t in taken)
            if inside and clear:
                chosen = (cx, cy, box)
                break
        if chosen is None:  # no free place: keep it inside the frame at least (the test will say so)
            cx = float(np.clip(ax + px * w / 2, w / 2 + margin, width - w / 2 - margin))
            cy = float(np.clip(ay + py * h / 2, h / 2 + margin, height - h / 2 - margin))
            chosen = (cx, cy, (cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2))
        cx, cy, box = chosen
        taken.append(box)
        actors.append(add_label(renderer, text, (cx, cy), font_size=font_size, color=color, justify="center",
                                valign="center", background=background))
    return actors


# ------------------------------------------------------------------ matplotlib

#: Offsets (points) and alignments tried by :func:`annotate_points`, nearest first.
_MPL_OFFSETS = [(dx * r, dy * r, ha, va) for r in (1.0, 1.8, 2.8)
                for dx, dy, ha, va in ((5, 3, "left", "bottom"), (5, -3, "left", "top"), (-5, 3, "right", "bottom"),
                                       (-5, -3, "right", "top"), (0, 6, "center", "bottom"),
                                       (0, -6, "center", "top"))]


def agg_renderer(figure):
    """The figure laid out and drawn once on an Agg canvas; its renderer (for text boxes)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415

    canvas = figure.canvas if isinstance(figure.canvas, FigureCanvasAgg) else FigureCanvasAgg(figure)
    canvas.draw()
    return canvas.get_renderer()


def annotate_points(axes, xs, ys, texts, *, renderer, taken: list, obstacles=(), color="0.3", fontsize: float = 7):
    """Label data points of a drawn matplotlib axes where no label overlaps another or a marker.

    Each label goes to the first of a few positions round its point (right above first)
    whose box stays inside the axes and clear of ``taken`` (boxes already placed, which
    it extends) and of ``obstacles`` (display points, such as every marker of the axes);
    a label with no free place is left out.

    Parameters
    ----------
    axes : matplotlib.axes.Axes
        Already laid out (see :func:`agg_renderer`).
    xs, ys : sequence of float
        Data coordinates.
    texts : sequence of str
    renderer : matplotlib renderer, keyword-only
    taken : list of matplotlib.transforms.Bbox, keyword-only
        Shared by every call on the same axes.
    obstacles : array_like, shape (n, 2), keyword-only
        Display points to keep clear (3 pixels round each).
    color, fontsize : keyword-only

    Returns
    -------
    int
        How many labels were left out.
    """
    obstacles = np.asarray(obstacles, float).reshape(-1, 2)
    frame = axes.get_window_extent(renderer)
    skipped = 0
    for x, y, text in zip(xs, ys, texts):
        placed = False
        for dx, dy, ha, va in _MPL_OFFSETS:
            note = axes.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points", ha=ha, va=va,
                                 fontsize=fontsize, color=color, annotation_clip=False)
            note.set_in_layout(False)
            box = note.get_window_extent(renderer).padded(1)
            inside = frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1
            clear = not any(box.overlaps(other) for other in taken) and not np.any(
                (obstacles[:, 0] > box.x0 - 3) & (obstacles[:, 0] < box.x1 + 3)
                & (obstacles[:, 1] > box.y0 - 3) & (obstacles[:, 1] < box.y1 + 3))
            if inside and clear:
                taken.append(box)
                placed = True
                break
            note.remove()
        skipped += not placed
    return skipped


def figure_text_boxes(figure, *, draw: bool = True) -> list[tuple[str, tuple[float, float, float, float],
                                                                    tuple[float, float, float, float]]]:
    """Every text a matplotlib figure draws, with its box and the figure's frame, in pixels.

    Titles, axis labels, the tick labels inside each axis's view, annotations, legend
    entries and titles, figure texts; invisible or empty ones left out. The figure is
    drawn first (:func:`agg_renderer`).

    Parameters
    ----------
    figure : matplotlib.figure.Figure
    draw : bool, keyword-only
        False: measure the layout of the figure's last draw on its Agg canvas (the
        shadekit figures draw once to place their labels, outside the layout).

    Returns
    -------
    list of (str, (x0, y0, x1, y1), (0, 0, width, height))
        Ready for :func:`label_collisions`.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: PLC0415

    drawn = not draw and isinstance(figure.canvas, FigureCanvasAgg)
    renderer = figure.canvas.get_renderer() if drawn else agg_renderer(figure)
    frame = (0.0, 0.0, figure.bbox.width, figure.bbox.height)
    texts = list(figure.texts)
    if getattr(figure, "_suptitle", None) is not None:
        texts.append(figure._suptitle)
    legends = list(figure.legends)
    for axes in figure.axes:
        if not axes.get_visible():
            continue
        texts += [axes.title, axes._left_title, axes._right_title, axes.xaxis.label, axes.yaxis.label, *axes.texts]
        for axis in (axes.xaxis, axes.yaxis):
            low, high = sorted(axis.get_view_interval())
            span = max(high - low, 1e-300)
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if low - 1e-9 * span <= tick.get_loc() <= high + 1e-9 * span:
                    texts += [tick.label1, tick.label2]
        if axes.get_legend() is not None:
            legends.append(axes.get_legend())
    for legend in legends:
        texts += [*legend.get_texts(), legend.get_title()]
    boxes, seen = [], set()
    for text in texts:
        if id(text) in seen or not text.get_visible() or not text.get_text().strip():
            continue
        seen.add(id(text))
        extent = text.get_window_extent(renderer)
        boxes.append((text.get_text(), (extent.x0, extent.y0, extent.x1, extent.y1), frame))
    return boxes
