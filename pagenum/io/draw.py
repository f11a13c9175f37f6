"""Pictures of a PAG (§2.2) and of its dual quad layout, with matplotlib.

Only the Agg canvas is used (no pyplot, so no window is ever opened).

Positions: :func:`pagenum.io.plane_embedding.layout_drawing`, a drawing
without crossings for every PAG: the domain corners on the unit circle,
counter-clockwise (corner ``k-1``, between segments ``k`` and ``k+1``, at
angle ``2 pi (k - 1/2) / b``, so segment ``k`` is centred at angle
``2 pi (k-1) / b``), the interior layout vertices by Tutte's barycentric
embedding where that is proper, and otherwise by Tutte's embedding of a
triangulation of the layout, relaxed (sides may bend at their midpoints, so
that a doubled layout edge gives two quads of positive area).  The PAG is drawn
on top of this: boundary vertex ``k`` at the midpoint of segment ``k``, its
boundary edges outside the circle, patch vertices at the drawing's patch
centres, every edge through the midpoint of the layout side it crosses, so
multi-edges (Fig. 3) stay apart.

Sizes follow the axes: fonts and node circles scale with the axes' size in
points, so one drawing reads in a full figure and in a small inset.  The side
letters S/E/N/W are placed one by one (:func:`place_side_labels`), each on its
own edge as near to its patch as its box clears the node circles and the
letters placed before; letters that do not fit are tried smaller, and left out
(with a note) where the layout crowds nodes together.

``PAG._repr_png_`` (Jupyter) draws through this module, so it takes the side
letters from :data:`SIDE_LETTERS` instead of importing ``pagenum.model.pag``,
which would make an import circle (a test checks that they are ``SIDES``).
"""
from __future__ import annotations

import io
import os

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.patches import Polygon
from matplotlib.textpath import TextToPath

from .files import atomic_output
from .markers import PNG_KEY, PNG_VALUE
from .plane_embedding import (  # noqa: F401  (centroid, corner_angle, layout_positions: this module's API)
    LayoutDrawing, centroid, corner_angle, cycle_edge, layout_drawing, layout_positions, segment_arc, side_ends,
    straight_drawing,
)

SIDE_LETTERS = "SENW"
"""The letters of sides 0..3, as :data:`pagenum.model.pag.SIDES`."""
LIMIT = 1.25
"""The axes show ``[-LIMIT, LIMIT]^2``."""


def quad_outline(pag, layout, xy, j):
    """Outline of patch ``b+1+j`` with straight sides through the positions
    ``xy``: its four corners, segments as arcs (where the sides bend, the
    outline is :meth:`~pagenum.io.plane_embedding.LayoutDrawing.outline`)."""
    pts = []
    for s in range(4):
        u, v = side_ends(layout.quads[j], s)
        k = pag.nbr[j][s]
        pts.extend(segment_arc(pag.b, k)[1:] if k <= pag.b else [xy[v]])
    return np.array(pts)


def _colours(p):
    from matplotlib import colormaps

    cmap = colormaps["tab20" if p <= 20 else "hsv"]
    return [cmap(j % 20 / 20 if p <= 20 else j / p) for j in range(p)]


def points_per_unit(ax):
    """Frame ``ax`` (``[-LIMIT, LIMIT]^2``, equal aspect, no axis) and return
    how many points one data unit spans on it."""
    _frame(ax)
    ax.apply_aspect()
    box = ax.get_window_extent()
    return min(box.width, box.height) * 72 / ax.figure.dpi / (2 * LIMIT)


def _fontsize(pag, unit=120.0):
    """Base font size in points: smaller for bigger PAGs, in proportion to the
    axes (``unit`` points per data unit; 120 is half of a 12 x 6 in figure)."""
    return max(3.0, float(np.clip(60 / np.sqrt(pag.b + pag.p), 4, 10)) * unit / 120)


_TEXT = TextToPath()


def _half_box(text, size):
    """Half width and half height (points, with a margin) of the box matplotlib
    gives a one-line ``text`` of font ``size`` (the line height is that of "lp")."""
    prop = FontProperties(size=size)
    w = _TEXT.get_text_width_height_descent(text, prop, ismath=False)[0]
    h = _TEXT.get_text_width_height_descent("lp", prop, ismath=False)[1]
    return 0.5 * w * 1.06 + 1.0, 0.5 * h * 1.04 + 1.0


def _candidates(start, end, half, start_radius):
    """Centres (points) to try for a label on the edge ``start -> end``, best
    first: along the edge outwards from the node, then turned by up to 45°."""
    vec = end - start
    length = float(np.hypot(*vec))
    e = vec / length if length > 0 else np.array([1.0, 0.0])
    step = 0.25 * min(half)
    d = np.arange(start_radius, max(start_radius, 0.85 * length) + step, step)
    out = []
    for turn in (0, 15, -15, 30, -30, 45, -45):
        a = np.radians(turn)
        r = np.array([e[0] * np.cos(a) - e[1] * np.sin(a), e[0] * np.sin(a) + e[1] * np.cos(a)])
        cost = d + abs(turn) / 15 * 2 * half[1]
        out.append((cost, start + d[:, None] * r))
    cost = np.concatenate([c for c, _ in out])
    return np.concatenate([pts for _, pts in out])[np.argsort(cost, kind="stable")]


def _clear(cands, half, boxes, circles):
    """Which candidate centres give a box that meets no placed box and no circle."""
    ok = np.ones(len(cands), dtype=bool)
    if len(boxes):
        b = np.asarray(boxes)  # (n, 4): x0, y0, x1, y1
        x0, x1 = cands[:, :1] - half[0], cands[:, :1] + half[0]
        y0, y1 = cands[:, 1:] - half[1], cands[:, 1:] + half[1]
        hit = (x0 < b[:, 2]) & (b[:, 0] < x1) & (y0 < b[:, 3]) & (b[:, 1] < y1)
        ok &= ~hit.any(axis=1)
    if len(circles[0]):
        centres, radii = circles
        dx = np.maximum(np.abs(cands[:, None, 0] - centres[:, 0]) - half[0], 0.0)
        dy = np.maximum(np.abs(cands[:, None, 1] - centres[:, 1]) - half[1], 0.0)
        ok &= ~(np.hypot(dx, dy) < radii).any(axis=1)
    return ok


def place_side_labels(starts, ends, letters, size, circles, radii, unit, start_radius=0.0,
                      shrink=0.85, min_size=3.5):
    """``(positions, sizes)`` of labels that overlap neither each other nor the circles.

    Label ``i`` (text ``letters[i]``) goes on the edge from ``starts[i]``
    towards ``ends[i]`` (data coordinates), at the first candidate of
    :func:`_candidates` whose box clears every circle (``circles`` centres,
    ``radii`` in points) and every label placed before it; ``unit`` is points
    per data unit.  All labels are tried at font ``size`` first; those that
    find no place are tried again ``shrink`` times smaller, down to
    ``min_size`` points, and a label that finds none even then is left out
    (its row of ``positions`` and its size are NaN): where the layout crowds
    nodes together, a missing letter reads better than letters on top of
    each other."""
    starts, ends = np.asarray(starts, float) * unit, np.asarray(ends, float) * unit
    circles = (np.asarray(circles, float).reshape(-1, 2) * unit, np.asarray(radii, float))
    where, sizes = np.full((len(letters), 2), np.nan), np.full(len(letters), np.nan)
    boxes, pending, size = [], list(range(len(letters))), float(size)
    while pending:
        missed = []
        for i in pending:
            half = _half_box(letters[i], size)
            cands = _candidates(starts[i], ends[i], half, start_radius)
            ok = np.flatnonzero(_clear(cands, half, boxes, circles))
            if not len(ok):
                missed.append(i)
                continue
            c = cands[ok[0]]
            boxes.append((c[0] - half[0], c[1] - half[1], c[0] + half[0], c[1] + half[1]))
            where[i], sizes[i] = c / unit, size
        if size * shrink < min_size:
            break
        pending, size = missed, size * shrink
    return where, sizes


def _labeller(pag, patch_label):
    return patch_label if patch_label is not None else (lambda j: str(pag.b + 1 + j))


def _drawing(pag, positions):
    """A :class:`~pagenum.io.plane_embedding.LayoutDrawing`: ``positions`` itself,
    straight sides through a ``(layout, xy)`` pair, or :func:`layout_drawing`."""
    if positions is None:
        return layout_drawing(pag)
    if isinstance(positions, LayoutDrawing):
        return positions
    layout, xy = positions
    return straight_drawing(pag, layout, np.asarray(xy, dtype=float))


def draw_layout(pag, ax, positions=None, patch_label=None):
    """The quad layout on ``ax``: quads filled in distinct colours with the
    patch number at the centroid (``patch_label(j)`` for patch ``b+1+j``,
    by default ``b+1+j``), segments labelled ``1..b``.  ``positions``: a
    :class:`~pagenum.io.plane_embedding.LayoutDrawing` or a ``(layout, xy)``
    pair (straight sides), by default :func:`layout_drawing`."""
    drawing = _drawing(pag, positions)
    xy = drawing.xy
    b, fs, label = pag.b, _fontsize(pag, points_per_unit(ax)), _labeller(pag, patch_label)
    for j, colour in enumerate(_colours(pag.p)):
        pts = drawing.outline(j)
        ax.add_patch(Polygon(pts, closed=True, facecolor=colour, edgecolor="black", lw=0.8, alpha=0.75))
        ax.text(*drawing.centres[j], label(j), ha="center", va="center", fontsize=fs, weight="bold")
    ax.plot(*xy[:b].T, "ko", ms=3)
    for k in range(1, b + 1):
        ax.text(*(1.09 * segment_arc(b, k, 3)[1]), str(k), ha="center", va="center", fontsize=fs,
                color="tab:blue")


def draw_pag(pag, ax, positions=None, patch_label=None):
    """The PAG on ``ax`` over its faint layout: every edge through the
    midpoint of the layout side it crosses, sides labelled S/E/N/W where
    they do not overlap (:func:`place_side_labels`), patch ``b+1+j`` named
    ``patch_label(j)`` (by default ``b+1+j``); ``positions`` as in
    :func:`draw_layout`.  The boundary edges run outside the circle
    (:func:`~pagenum.io.plane_embedding.cycle_edge`)."""
    drawing = _drawing(pag, positions)
    unit = points_per_unit(ax)
    b, fs, label = pag.b, _fontsize(pag, unit), _labeller(pag, patch_label)
    centre = drawing.centres
    seg_mid = np.array([segment_arc(b, k, 3)[1] for k in range(1, b + 1)])
    for j in range(pag.p):
        ax.add_patch(Polygon(drawing.outline(j), closed=True, fill=False, edgecolor="0.85", lw=0.6))
    for k in range(1, b + 1):  # cycle edge k -> k+1 passes outside corner k-1
        ax.plot(*cycle_edge(b, k).T, color="tab:blue", lw=1)
    starts, ends, letters = [], [], []
    for j in range(pag.p):
        for s in range(4):
            spoke = drawing.spokes[j][s]
            ax.plot(*spoke.T, color="black", lw=0.9)
            starts.append(centre[j])
            ends.append(spoke[1])  # the first leg of the edge
            letters.append(SIDE_LETTERS[s])
    patch_ms, seg_ms = 1.4 * fs, 1.1 * fs
    radii = [patch_ms / 2 + 0.5] * pag.p + [seg_ms / 2 + 0.5] * b  # the marker edge is 1 pt wide
    where, sizes = place_side_labels(starts, ends, letters, 0.85 * fs, np.vstack([centre, seg_mid]), radii, unit,
                                    start_radius=patch_ms / 2 + 0.5)
    for (x, y), letter, size in zip(where, letters, sizes):
        if np.isfinite(size):
            ax.text(x, y, letter, ha="center", va="center", fontsize=size, color="tab:red",
                    bbox=dict(boxstyle="square,pad=0.05", facecolor="white", edgecolor="none", alpha=0.75))
    left_out = int(np.isnan(where[:, 0]).sum())
    if left_out:
        ax.text(0.5, 0.0, f"{left_out} side labels left out where nodes crowd", transform=ax.transAxes,
                ha="center", va="top", fontsize=max(0.6 * fs, 5.0), color="0.4")
    ax.plot(*seg_mid.T, "o", color="tab:blue", ms=seg_ms, mec="black")
    for k in range(b):
        ax.text(*seg_mid[k], str(k + 1), ha="center", va="center", fontsize=0.8 * fs, color="white")
    ax.plot(*centre.T, "o", color="white", ms=patch_ms, mec="black")
    for j in range(pag.p):
        ax.text(*centre[j], label(j), ha="center", va="center", fontsize=0.8 * fs)


def _frame(ax):
    ax.set_aspect("equal")
    ax.set_xlim(-LIMIT, LIMIT)
    ax.set_ylim(-LIMIT, LIMIT)
    ax.set_axis_off()


def pag_figure(pag, title=None, figsize=(12, 6)):
    """A :class:`~matplotlib.figure.Figure` (Agg canvas, no pyplot) of the PAG
    beside its quad layout."""
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    positions = layout_drawing(pag)
    draw_pag(pag, left, positions)
    draw_layout(pag, right, positions)
    left.set_title("PAG", fontsize=10)
    right.set_title("quad layout", fontsize=10)
    fig.suptitle(title if title is not None else f"b = {pag.b}, p = {pag.p}")
    return fig


def save_png(pag, path, title=None, dpi=110):
    """Write the PAG beside its quad layout as a PNG to ``path``, atomically
    (:func:`pagenum.io.files.atomic_output`)."""
    path = os.fspath(path)
    fig = pag_figure(pag, title)
    with atomic_output(path, "wb") as fh:
        fig.savefig(fh, format="png", dpi=dpi, metadata={PNG_KEY: PNG_VALUE})
    return path


def png_bytes(pag, title=None, dpi=90, figsize=(10, 5)):
    """The picture of :func:`pag_figure` as PNG bytes (what ``PAG._repr_png_`` shows in Jupyter)."""
    fig = pag_figure(pag, title, figsize)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    fig.clear()
    return buf.getvalue()
