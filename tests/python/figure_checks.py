"""What an engineer objects to in a figure, checked on the matplotlib objects after a draw at the
size written: text cut off at the figure's edge, a legend or a text over the curves, an event
name over a title. Each returns a list of what is wrong, empty when nothing is."""
from __future__ import annotations

import numpy as np


def _renderer(fig):
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _texts(fig):
    """Every visible, non-empty text of the figure but the tick labels: titles, axis labels,
    annotations, legend texts, the suptitle (tick labels are checked through their axes)."""
    ticks = {id(lab) for ax in fig.axes for axis in (ax.xaxis, ax.yaxis)
             for tick in axis.get_major_ticks() + axis.get_minor_ticks()
             for lab in (tick.label1, tick.label2)}
    return [t for t in fig.findobj(lambda a: hasattr(a, "get_text")
                                   and hasattr(a, "get_window_extent"))
            if t.get_visible() and t.get_text().strip() and id(t) not in ticks
            and t.get_figure(root=True) is fig]


def clipped_texts(fig) -> list[str]:
    """The texts that reach outside the figure (cut off in the PNG); an axes whose drawn tick
    labels do is named by its title."""
    r = _renderer(fig)
    W, H = fig.bbox.width, fig.bbox.height

    def out(b):
        return b.x0 < -0.5 or b.y0 < -0.5 or b.x1 > W + 0.5 or b.y1 > H + 0.5

    bad = [t.get_text() for t in _texts(fig) if out(t.get_window_extent(r))]
    bad += [f"ticks of {ax.get_title()!r}" for ax in fig.axes if out(ax.get_tightbbox(r))]
    return bad


def _data_points(ax, r):
    """Display coordinates of every curve of `ax` (horizontal lines included, vertical event
    lines excluded), the segments of lines with few points filled in."""
    pts = []
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        xy = line.get_transform().transform(np.column_stack(line.get_data(orig=False)).astype(float))
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if len(xy) < 2 or np.ptp(xy[:, 0]) < 1.0:  # a vertical line: an event marker
            continue
        if len(xy) < 200:
            s = np.linspace(0.0, 1.0, 50)
            xy = np.concatenate([a + (b - a) * s[:, None] for a, b in zip(xy[:-1], xy[1:])])
        pts.append(xy)
    return np.concatenate(pts) if pts else np.zeros((0, 2))


def _inside(pts, b, pad=0.0):
    return np.any((pts[:, 0] > b.x0 - pad) & (pts[:, 0] < b.x1 + pad)
                  & (pts[:, 1] > b.y0 - pad) & (pts[:, 1] < b.y1 + pad))


def legends_over_data(fig) -> list[str]:
    """Axes whose legend covers a point of one of their curves (by the legend's first text)."""
    r = _renderer(fig)
    bad = []
    for ax in fig.axes:
        leg = ax.get_legend()
        if leg is None:
            continue
        pts = _data_points(ax, r)
        if len(pts) and _inside(pts, leg.get_window_extent(r)):
            bad.append(leg.get_texts()[0].get_text())
    return bad


def texts_over_data(fig) -> list[str]:
    """Texts placed in an axes (ax.texts, annotations) that cover a point of its curves."""
    r = _renderer(fig)
    bad = []
    for ax in fig.axes:
        pts = _data_points(ax, r)
        for t in ax.texts:
            if t.get_visible() and len(pts) and _inside(pts, t.get_window_extent(r)):
                bad.append(t.get_text())
    return bad


def texts_over_titles(fig) -> list[str]:
    """Annotations of an axes (the event names) that overlap a title of the figure."""
    r = _renderer(fig)
    titles = [t for ax in fig.axes for t in (ax.title, ax._left_title, ax._right_title)
              if t.get_text()]
    if fig._suptitle is not None:
        titles.append(fig._suptitle)
    bad = []
    for ax in fig.axes:
        for t in ax.texts:
            b = t.get_window_extent(r)
            if any(b.overlaps(s.get_window_extent(r)) for s in titles):
                bad.append(t.get_text())
    return bad


def titles_over_titles(fig) -> list[str]:
    """Pairs of titles (an axes' left, centre and right ones, the suptitle) that overlap."""
    r = _renderer(fig)
    titles = [t for ax in fig.axes for t in (ax.title, ax._left_title, ax._right_title)
              if t.get_text().strip()]
    if fig._suptitle is not None:
        titles.append(fig._suptitle)
    boxes = [t.get_window_extent(r) for t in titles]
    return [f"{titles[i].get_text()!r} / {titles[j].get_text()!r}"
            for i in range(len(titles)) for j in range(i + 1, len(titles))
            if boxes[i].overlaps(boxes[j])]


def problems(fig) -> list[str]:
    """Every objection of this module, named."""
    return ([f"clipped: {t!r}" for t in clipped_texts(fig)]
            + [f"legend over the data: {t!r}" for t in legends_over_data(fig)]
            + [f"text over the data: {t!r}" for t in texts_over_data(fig)]
            + [f"text over a title: {t!r}" for t in texts_over_titles(fig)]
            + [f"titles over each other: {t}" for t in titles_over_titles(fig)])
