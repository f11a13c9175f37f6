"""Pictures: layout positions, the two drawings and the PNG file."""
import os
import struct
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from pagenum import iter_pags
from pagenum.io.draw import (
    corner_angle, draw_layout, draw_pag, layout_drawing, layout_positions, quad_outline, save_png, segment_arc,
    side_ends,
)
from pagenum.theory.lemma1 import lemma1
from tests.helpers import slow_params

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _area(pts):
    x, y = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def _disc_area(b):
    return _area(np.vstack([segment_arc(b, k)[1:] for k in range(1, b + 1)]))


@pytest.mark.parametrize("b,p", slow_params([(2, 6), (2, 8), (4, 5), (4, 7), (6, 4), (6, 6), (8, 6), (10, 5)],
                                             [(2, 8), (10, 5)]))
def test_quads_tile_the_disc_without_folds(b, p):
    """Signed quad areas add up to the domain and every one is positive, so every
    quad is drawn counter-clockwise, matching the corner order of the layout.
    The outlines are the drawing's own (its sides bend where a layout is not
    3-connected; straight sides through ``layout_positions`` would fold there,
    and zero areas were once let through here)."""
    for pag in iter_pags(b, p):
        drawing = layout_drawing(pag)
        areas = [_area(drawing.outline(j)) for j in range(p)]
        assert sum(areas) == pytest.approx(_disc_area(b))
        assert min(areas) > 1e-4
        assert np.all(np.hypot(*drawing.xy[b:].T) < 1)
        if drawing.method == "tutte":  # straight sides: the outline through the positions is the same
            layout, xy = layout_positions(pag)
            assert [_area(quad_outline(pag, layout, xy, j)) for j in range(p)] == pytest.approx(areas)


@pytest.mark.parametrize("b", [2, 4, 6, 10, 30])
def test_lemma1_layout_quads_are_proper(b):
    pag = lemma1(b)
    layout, xy = layout_positions(pag)
    assert min(_area(quad_outline(pag, layout, xy, j)) for j in range(pag.p)) > 1e-4


def test_corners_on_the_circle_counter_clockwise_and_tutte_balance():
    pag = lemma1(8)
    layout, xy = layout_positions(pag)
    b = pag.b
    angles = np.unwrap(np.arctan2(xy[:b, 1], xy[:b, 0]))
    assert np.allclose(angles, [corner_angle(b, c) for c in range(b)])
    assert np.all(np.diff(angles) > 0)
    # each interior layout vertex is the mean of its layout neighbours
    nbrs = {v: [] for v in range(b, layout.vertices)}
    for quad in layout.quads:
        for s in range(4):
            u, v = side_ends(quad, s)
            for x, y in ((u, v), (v, u)):
                if x >= b:
                    nbrs[x].append(y)
    for v, ws in nbrs.items():  # every interior edge is seen from both quads
        assert np.allclose(xy[v], xy[ws].mean(axis=0))
    # segment k runs from corner k-2 to corner k-1
    assert np.allclose(segment_arc(b, 1)[0], xy[b - 1]) and np.allclose(segment_arc(b, 1)[-1], xy[0])


def test_drawings_put_the_labels_on_the_axes():
    pag = next(iter(iter_pags(6, 4)))
    fig = Figure()
    FigureCanvasAgg(fig)
    left, right = fig.subplots(1, 2)
    draw_pag(pag, left)
    draw_layout(pag, right)
    left_text = [t.get_text() for t in left.texts]
    right_text = [t.get_text() for t in right.texts]
    assert sorted(right_text) == sorted(str(v) for v in range(1, pag.b + pag.p + 1))
    for side in "SENW":
        assert left_text.count(side) == pag.p
    assert len(right.patches) == pag.p


def _png_size(path):
    with open(path, "rb") as fh:
        head = fh.read(24)
    assert head[:8] == PNG_MAGIC and head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


@pytest.mark.parametrize("pag", [lemma1(2), lemma1(6), next(iter(iter_pags(8, 6)))], ids=["b2", "b6", "b8p6"])
def test_save_png_writes_a_real_picture(tmp_path, pag):
    path = tmp_path / "pag.png"
    assert save_png(pag, path, title="test", dpi=50) == str(path)
    assert path.stat().st_size > 5000
    assert _png_size(path) == (600, 300)
    from matplotlib.image import imread

    pixels = imread(path)
    assert len(np.unique(pixels.reshape(-1, pixels.shape[-1]), axis=0)) > 20  # not blank
    assert os.listdir(tmp_path) == ["pag.png"]  # no temporary file left behind


def test_save_png_replaces_atomically_and_cleans_up_on_error(tmp_path, monkeypatch):
    path = tmp_path / "pag.png"
    path.write_bytes(b"old")
    save_png(lemma1(4), path, dpi=40)
    good = path.read_bytes()
    assert good[:8] == PNG_MAGIC

    def broken_savefig(self, fh, **kwargs):
        fh.write(b"half a picture")
        raise RuntimeError("disk full")

    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(RuntimeError, match="disk full"):
        save_png(lemma1(4), path, dpi=40)
    assert path.read_bytes() == good
    assert os.listdir(tmp_path) == ["pag.png"]


@pytest.mark.slow
def test_drawing_never_loads_pyplot(tmp_path):
    code = ("import sys; from pagenum.io.draw import save_png; from pagenum.theory.lemma1 import lemma1; "
            "save_png(lemma1(6), sys.argv[1], dpi=30); print('matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path / "x.png")], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"
    assert (tmp_path / "x.png").read_bytes()[:8] == PNG_MAGIC


# ----------------------------------------------------------- readable labels
from itertools import combinations  # noqa: E402

from matplotlib.text import Text  # noqa: E402

from pagenum.io.draw import SIDE_LETTERS, pag_figure, png_bytes  # noqa: E402
from pagenum.model.pag import SIDES  # noqa: E402
from tests.helpers import nth_pag  # noqa: E402

HEXAGON_BEST = (6, 6, 5)  # (b|p|id) of the hexagon's best layout (paramopt solve hexagon)


_pag = nth_pag


def _sample_pags():
    """The hexagon's best PAG and, for p = 6..8, the first, a middle and the last PAG of some cells
    (three of them in the fast subset, the others marked slow)."""
    fast = {(4, 7, 10), (2, 8, 15), (6, 8, 121)}
    out = [pytest.param("hexagon", _pag(*HEXAGON_BEST), id="hexagon")]
    for b, p in [(2, 6), (8, 6), (4, 7), (6, 7), (2, 8), (6, 8)]:
        pags = list(iter_pags(b, p))
        for k in sorted({0, len(pags) // 2, len(pags) - 1}):
            marks = () if (b, p, k + 1) in fast else (pytest.mark.slow,)
            out.append(pytest.param(f"({b}|{p}|{k + 1})", pags[k], id=f"{b}-{p}-{k + 1}", marks=marks))
    return out


SAMPLES = _sample_pags()


def _inset_axes(figsize=(16, 6.4), rect=(0.775, 0.04, 0.225, 0.74)):
    """An axes the size of the PAG inset of paramopt's layout picture."""
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig.add_axes(rect)


def _texts(ax):
    r = ax.figure.canvas.get_renderer()
    sides, others = [], []
    for t in ax.texts:
        if type(t) is Text and t.get_text():
            (sides if t.get_text() in SIDE_LETTERS else others).append((t.get_text(), t.get_window_extent(r)))
    return sides, others


def _overlaps(sides, others):
    bad = [(a, b) for (a, A), (b, B) in combinations(sides, 2) if A.overlaps(B)]
    bad += [(a, b) for a, A in sides for b, B in others if A.overlaps(B) and not b.endswith("crowd")]
    return bad


def test_side_letters_are_the_model_sides():
    assert SIDE_LETTERS == SIDES


@pytest.mark.parametrize("name,pag", SAMPLES)
def test_side_labels_do_not_overlap(name, pag):
    """No two S/E/N/W labels' boxes (as the Agg renderer measures them) meet, nor a side label and a
    vertex number: in the full picture, in an inset the size of paramopt's, and in a smaller one (the
    inset paramopt drew before, where the fixed font sizes made the labels run into each other)."""
    fig = pag_figure(pag)
    ax = fig.axes[0]
    for axes in (ax, _inset_axes(), _inset_axes((13.5, 6.2), (0.865, 0.62, 0.13, 0.30))):
        if axes is not ax:
            draw_pag(pag, axes)
        sides, others = _texts(axes)
        assert not _overlaps(sides, others), name
        assert sorted(t for t, _ in others if t.isdigit()) == sorted(str(v) for v in range(1, pag.b + pag.p + 1))
        if name == "hexagon":  # an ordinary layout: nothing is left out
            assert len(sides) == 4 * pag.p
            assert sorted(t for t, _ in sides) == sorted(SIDES * pag.p)


def test_crowded_layout_leaves_labels_out_and_says_so():
    """Where the layout crowds patch nodes together, side labels that cannot be placed are left out (with a
    note) rather than drawn on top of each other."""
    pag = next(iter(iter_pags(4, 7)))
    ax = _inset_axes()
    draw_pag(pag, ax)
    sides, others = _texts(ax)
    assert not _overlaps(sides, others)
    notes = [t for t, _ in others if t.endswith("where nodes crowd")]
    assert len(notes) == 1 and int(notes[0].split()[0]) == 4 * pag.p - len(sides) > 0


def test_each_side_label_sits_on_its_own_edge_near_its_patch():
    """For the hexagon's best PAG every label is nearer to its own patch node than to any other node."""
    pag = _pag(*HEXAGON_BEST)
    ax = _inset_axes()
    layout, xy = layout_positions(pag)
    draw_pag(pag, ax, (layout, xy))
    from pagenum.io.draw import centroid

    centres = np.array([centroid(quad_outline(pag, layout, xy, j)) for j in range(pag.p)])
    letters = [t for t in ax.texts if type(t) is Text and t.get_text() in SIDES]
    assert len(letters) == 4 * pag.p
    for k, t in enumerate(letters):  # drawn patch by patch, S E N W each
        j = k // 4
        assert t.get_text() == SIDES[k % 4]
        d = np.hypot(*(centres - np.array(t.get_position())).T)
        assert int(np.argmin(d)) == j


def test_patch_label_names_the_patches():
    pag = _pag(*HEXAGON_BEST)
    ax = _inset_axes()
    draw_pag(pag, ax, patch_label=str)
    _, others = _texts(ax)
    numbers = sorted(int(t) for t, _ in others if t.isdigit())
    assert numbers == sorted(list(range(pag.p)) + list(range(1, pag.b + 1)))


def test_repr_png_of_a_pag():
    pag = _pag(*HEXAGON_BEST)
    data = pag._repr_png_()
    assert isinstance(data, bytes) and data[:8] == PNG_MAGIC
    assert struct.unpack(">II", data[16:24]) == (900, 450)
    assert png_bytes(pag, dpi=36)[:8] == PNG_MAGIC


def test_import_does_not_load_matplotlib_and_repr_png_never_loads_pyplot():
    code = ("import sys, pagenum, pagenum.model.pag; from pagenum.theory.lemma1 import lemma1; "
            "pag = lemma1(6); assert 'matplotlib' not in sys.modules, 'import'; "
            "data = pag._repr_png_(); assert data[:8] == b'\\x89PNG\\r\\n\\x1a\\n'; "
            "assert 'matplotlib' in sys.modules and 'matplotlib.pyplot' not in sys.modules, 'pyplot'")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
