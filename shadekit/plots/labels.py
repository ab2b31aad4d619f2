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
        renderer.SetWorldPoint(*np.asarray(xyz, float), 1.0)
        renderer.WorldToDisplay()
        ax, ay, _ = renderer.GetDisplayPoint()
        ax, ay = ax - x0, ay - y0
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
