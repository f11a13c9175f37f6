"""The layout picture (paramopt.pictures.plot), its redrawing from a result folder (paramopt.pictures.redraw)
and the pictures Jupyter shows (Solution._repr_png_).

Synthetic cases need nothing outside the checkout (a b = 4 quadrilateral); the hexagon case uses ../shared.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.collections import QuadMesh
from matplotlib.contour import ContourSet
from matplotlib.path import Path as MplPath
from matplotlib.text import Annotation, Text

from pagenum.errors import OutputError
from pagenum.io.catalog import pag_from_record, record
from paramopt.errors import GismoXMLError, ResultError, UsageError
from paramopt.geometry.boundary import Boundary, from_control_points
from paramopt.geometry.multipatch import MultiPatch
from paramopt.geometry.spline import SplineSpace
from paramopt.io.gismo_multipatch import read_multipatch_xml, write_multipatch_xml
from paramopt.pictures.plot import (
    jacobian_scale,
    layout_figure,
    png_bytes,
    save_layout_png,
)
from paramopt.pictures.redraw import redraw
from paramopt.solver.solve import solve
from tests.helpers import nth_pag  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
HEXAGON_BEST = (6, 6, 5)  # (b|p|id) of the hexagon's best layout (paramopt solve hexagon)


_pag = nth_pag


def quad_domain(space):
    corners = np.array([[0.0, 0.0], [1.0, 0.0], [1.2, 1.0], [0.0, 0.8]])
    t = np.linspace(0.0, 1.0, space.n + 1)[:, None]
    return [(1 - t) * corners[k] + t * corners[(k + 1) % 4] for k in range(4)]


@pytest.fixture(scope="module")
def synthetic():
    """A quadrilateral with the first PAG (4|5|1)."""
    space = SplineSpace.uniform(2, 4)
    pag = _pag(4, 5, 1)
    return solve(from_control_points(quad_domain(space), degree=space.degree, knots=space.knots), pag), (4, 5, 1)


@pytest.fixture(scope="module")
def hexagon(shared_dir):
    g = Boundary.from_file(shared_dir / "geometries" / "hexagon.json")
    return solve(g, _pag(*HEXAGON_BEST), weights=g.meta["weights"])


@pytest.fixture(scope="module")
def hexagon_figure(hexagon):
    fig = layout_figure(hexagon, title="hexagon")
    fig.canvas.draw()
    return fig


def folded():
    """One patch pulled out past its west side: det J < 0 on a part that lies under the rest."""
    space = SplineSpace.uniform(2, 3)
    g = np.linspace(0, 1, 3)
    C = np.stack(np.meshgrid(g, g, indexing="ij"), -1)
    C[1, 1] = [-1.5, 0.5]
    return MultiPatch(space, C[None], [], [(0, s, s) for s in range(4)])


def _outline(mp, j, n=201):
    t = np.linspace(0, 1, n)
    return np.vstack([mp.evaluate(j, t, [0.0])[:, 0], mp.evaluate(j, [1.0], t)[0],
                      mp.evaluate(j, t[::-1], [1.0])[:, 0], mp.evaluate(j, [0.0], t[::-1])[0]])


def _plain_texts(ax):
    return [t for t in ax.texts if type(t) is Text and t.get_text()]


# ------------------------------------------------------------------ patch numbers = multipatch.xml ids
def test_patch_labels_are_the_xml_ids(hexagon, hexagon_figure, tmp_path):
    """Each patch number in the picture is the id, in multipatch.xml, of the patch whose region holds it."""
    write_multipatch_xml(tmp_path / "multipatch.xml", hexagon)
    mp = read_multipatch_xml(tmp_path / "multipatch.xml")
    regions = [MplPath(_outline(mp, j)) for j in range(mp.n_patches)]
    labels = _plain_texts(hexagon_figure.axes[0])
    assert sorted(int(t.get_text()) for t in labels) == list(range(mp.n_patches))
    for t in labels:
        holding = [j for j, region in enumerate(regions) if region.contains_point(t.get_position())]
        assert holding == [int(t.get_text())]


def test_the_pag_inset_numbers_patches_as_the_xml(hexagon_figure):
    inset = hexagon_figure.axes[-1]
    assert "PAG" in inset.get_title()
    numbers = sorted(int(t.get_text()) for t in _plain_texts(inset) if t.get_text().isdigit())
    assert numbers == sorted(list(range(6)) + list(range(1, 7)))  # patches 0..5, segments 1..6


# ------------------------------------------------------------------ the colour scale
def _meshes(ax):
    return [c for c in ax.collections if isinstance(c, QuadMesh)]


def test_scaled_jacobian_scale_is_fixed_and_labelled(hexagon_figure):
    right, bar = hexagon_figure.axes[1], hexagon_figure.axes[2]
    meshes = _meshes(right)
    assert len(meshes) == 6
    assert all((m.norm.vmin, m.norm.vmax) == (-1.0, 1.0) for m in meshes)
    assert "scaled Jacobian" in bar.get_ylabel() and "scaled Jacobian" in right.get_title()
    cmap, norm = meshes[0].cmap, meshes[0].norm
    red, pale, blue = cmap(norm(-0.6)), cmap(norm(0.0)), cmap(norm(0.9))
    assert red[0] > red[2] + 0.4 and blue[2] > blue[0] + 0.4  # folded red, good blue
    assert min(pale[:3]) > 0.7  # singular: pale, between them


def test_colours_are_not_swamped_by_corner_peaks(hexagon_figure, hexagon):
    """The hexagon's det J runs from 7 to 36 with the peaks at a few corners: on a min..max scale 80 % of
    the domain would get the darkest fifth of the colours.  The picture's colours spread."""
    meshes = _meshes(hexagon_figure.axes[1])
    values = np.concatenate([np.ma.getdata(m.norm(m.get_array())).ravel() for m in meshes])
    lo, hi = np.percentile(values, [10, 90])
    assert hi - lo > 0.15
    det = hexagon.multipatch.sample(61).det
    naive = (det - det.min()) / (det.max() - det.min())
    assert np.subtract(*np.percentile(naive, [90, 10])) < 0.1  # what the old picture did


def test_det_quantity_uses_a_robust_range(hexagon):
    det = hexagon.multipatch.sample(61).det
    norm, _, extend = jacobian_scale(det, "det")
    assert norm.vmax < det.max() and extend in ("max", "both")
    assert norm.vmax == pytest.approx(np.percentile(det, 99))
    fig = layout_figure(hexagon, quantity="det")
    assert fig.axes[2].get_ylabel() == "det J"
    with pytest.raises(ValueError, match="quantity"):
        jacobian_scale(det, "area")


def test_det_scale_diverges_at_zero_where_det_is_negative():
    det = folded().sample(41).det
    norm, _, _ = jacobian_scale(det, "det")
    assert norm.vcenter == 0 and norm.vmin < 0 < norm.vmax
    few = np.concatenate([np.full(1000, 5.0), [-0.01]])  # fewer than 1 % negative: still reaches them
    norm, _, _ = jacobian_scale(few, "det")
    assert norm.vmin <= -0.01 and norm(-0.01) == pytest.approx(0.0)


def _rendered(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[..., :3] / 255.0


def _pixel(img, ax, xy):
    """RGB (0..1) of the rendered figure ``img`` at the data point ``xy`` of ``ax``."""
    x, y = ax.transData.transform(xy)
    return img[int(round(img.shape[0] - y)), int(round(x))]


def test_a_fold_is_red_where_it_is_even_under_the_rest_of_the_patch():
    mp = folded()
    cert = mp.certify()
    assert str(cert.status) == "certified-singular"
    fig = layout_figure(mp, certificate=cert)
    right = fig.axes[1]
    s = mp.sample(61)
    neg = np.argwhere(s.scaled[0] < -0.5)
    a, b = neg[len(neg) // 2]
    r, g, bl = _pixel(_rendered(fig), right, s.xy[0, a, b])
    assert r > 0.5 and r > bl + 0.3 and r > g + 0.2, (r, g, bl)
    assert any(isinstance(c, ContourSet) for c in right.collections)  # the zero curve
    stars = [ln for ln in right.lines if ln.get_marker() == "*"]
    assert len(stars) == 1
    witness = mp.evaluate(cert.witness[0], [cert.witness[1]], [cert.witness[2]])[0, 0]
    assert np.allclose(np.ravel(stars[0].get_xydata()), witness)
    notes = [t.get_text() for t in right.texts if isinstance(t, Annotation)]
    assert any(n.startswith("min -") for n in notes) and "det J <= 0 proven" in notes


def test_a_degenerate_corner_is_marked():
    """det J = 0 at one corner only (a control point doubled): the witness and the minimum 0 are marked there."""
    space = SplineSpace.uniform(2, 3)
    g = np.linspace(0, 1, 3)
    C = np.stack(np.meshgrid(g, g, indexing="ij"), -1)
    C[1, 0] = C[0, 0]
    mp = MultiPatch(space, C[None], [], [(0, s, s) for s in range(4)])
    cert = mp.certify()
    fig = layout_figure(mp, certificate=cert)
    right = fig.axes[1]
    notes = {t.get_text(): t.xy for t in right.texts if isinstance(t, Annotation)}
    assert "min 0" in notes and np.allclose(notes["min 0"], [0, 0])
    assert np.allclose(notes["det J <= 0 proven"], [0, 0])


def test_a_regular_layout_has_no_red(hexagon, hexagon_figure):
    right, img = hexagon_figure.axes[1], _rendered(hexagon_figure)
    s = hexagon.multipatch.sample(61)
    for j in range(6):
        for a, b in [(30, 30), (10, 50), (50, 10)]:
            r, _, bl = _pixel(img, right, s.xy[j, a, b])
            assert bl > r, (j, a, b)


# ------------------------------------------------------------------ Jupyter
def test_solution_repr_png(synthetic):
    sol, _ = synthetic
    data = sol._repr_png_()
    assert data[:8] == PNG_MAGIC and len(data) > 10_000
    assert png_bytes(sol.multipatch, dpi=30)[:8] == PNG_MAGIC


def test_imports_do_not_load_matplotlib_and_pictures_never_load_pyplot():
    code = (
        "import sys, numpy as np, pagenum, paramopt, paramopt.solver.solution, pagenum.model.pag\n"
        "from paramopt.pictures import redraw\n"
        "assert 'matplotlib' not in sys.modules, sorted(m for m in sys.modules if 'matplotlib' in m)\n"
        "from paramopt.geometry.spline import SplineSpace\n"
        "from paramopt.geometry.multipatch import MultiPatch\n"
        "from paramopt.solver.solution import Solution\n"
        "space = SplineSpace.uniform(2, 3)\n"
        "g = np.linspace(0, 1, 3)\n"
        "C = np.stack(np.meshgrid(g, g, indexing='ij'), -1)[None]\n"
        "mp = MultiPatch(space, C, [], [(0, s, s) for s in range(4)])\n"
        "sol = Solution(None, mp, {}, 0.0, 0.0, None, None, None, 0)\n"
        "assert sol._repr_png_()[:8] == b'\\x89PNG\\r\\n\\x1a\\n'\n"
        "assert 'matplotlib.pyplot' not in sys.modules\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


# ------------------------------------------------------------------ paramopt plot DIR
def _folder(tmp_path, sol, ident, name="run"):
    """A result folder as 'paramopt solve' writes it: the real writers, for a search result holding ``sol``."""
    from paramopt.io.result_json import write_result_json
    from paramopt.layout_search.candidates import Candidate
    from paramopt.layout_search.search import SearchResult, corner_pattern
    from paramopt.solver.problem import Problem

    b, p, i = ident
    folder = tmp_path / name
    folder.mkdir()
    space = SplineSpace.uniform(2, 4)
    problem = Problem.of(from_control_points(quad_domain(space), degree=space.degree, knots=space.knots,
                                              meta={"name": "quad"}))
    cand = Candidate(0, b, p, i, sol.pag, solution=sol)
    result = SearchResult(cand, [cand], problem, corner_pattern(problem.boundary, "geometry"), p, 0.0)
    write_multipatch_xml(folder / "multipatch.xml", sol)
    write_result_json(folder / "result.json", result, times=False)
    return folder


def _pixels(path):
    from matplotlib.image import imread

    return imread(path)


def test_redraw_draws_what_solve_drew(synthetic, tmp_path):
    sol, ident = synthetic
    folder = _folder(tmp_path, sol, ident)
    before = sorted(os.listdir(folder))
    out = redraw(folder, dpi=40)
    assert out == folder / "layout.png" and out.read_bytes()[:8] == PNG_MAGIC
    assert sorted(os.listdir(folder)) == sorted(before + ["layout.png"])
    direct = tmp_path / "direct.png"
    save_layout_png(direct, sol, certificate=sol.multipatch.certify(), title="quad: best PAG (4|5|1)", dpi=40)
    assert np.array_equal(_pixels(out), _pixels(direct))


def test_redraw_refuses_an_existing_picture_without_force(synthetic, tmp_path):
    sol, ident = synthetic
    folder = _folder(tmp_path, sol, ident)
    (folder / "layout.png").write_bytes(b"old")  # not a picture the tools drew: never replaced
    for force in (False, True):
        with pytest.raises(OutputError, match="layout.png: exists and was not written by pagtoolkit"):
            redraw(folder, force=force)
        assert (folder / "layout.png").read_bytes() == b"old"
    (folder / "layout.png").unlink()
    redraw(folder, dpi=30)
    with pytest.raises(OutputError, match="layout.png: exists; use --force"):
        redraw(folder)
    redraw(folder, force=True, dpi=30)  # its own picture (PNG key Software: pagtoolkit)
    assert (folder / "layout.png").read_bytes()[:8] == PNG_MAGIC
    other = tmp_path / "elsewhere.png"
    assert redraw(folder, out=other, dpi=30) == other and other.read_bytes()[:8] == PNG_MAGIC
    with pytest.raises(OutputError, match="is the input file"):
        redraw(folder, out=folder / "result.json", force=True)
    assert json.loads((folder / "result.json").read_text())["b"] == 4


def test_redraw_of_the_best_uncertified_layout(synthetic, tmp_path):
    sol, ident = synthetic
    folder = _folder(tmp_path, sol, ident)
    res = json.loads((folder / "result.json").read_text())
    res["best"], res["best_uncertified"] = None, res["best"]
    (folder / "result.json").write_text(json.dumps(res))
    redraw(folder, dpi=30)
    assert (folder / "layout.png").is_file()


def _damage(folder, how):
    res_path, xml_path = folder / "result.json", folder / "multipatch.xml"
    res = json.loads(res_path.read_text())
    if how == "no result.json":
        res_path.unlink()
    elif how == "truncated json":
        res_path.write_text(res_path.read_text()[:40])
    elif how == "NaN":
        res_path.write_text(res_path.read_text().replace('"b": 4', '"b": NaN'))
    elif how == "b a string":
        res["b"] = "4"
    elif how == "not an object":
        res = [res]
    elif how == "no best":
        res["best"] = None
    elif how == "pag_id 0":
        res["best"]["pag_id"] = 0
    elif how == "pag_id out of range":
        res["best"]["pag_id"] = 999
    elif how == "bad record":
        res["best"]["pag"]["E"] = [1]
    elif how == "wrong code":
        res["best"]["pag"]["code"][0] += 1
    elif how == "another PAG":  # the same cell, the boundary labels turned: the XML's sides do not fit
        pag = pag_from_record(res["best"]["pag"]).relabel_boundary(1)
        res["best"]["pag"] = record(pag, 1)
    elif how == "no multipatch.xml":
        xml_path.unlink()
    elif how == "truncated xml":
        xml_path.write_text(xml_path.read_text()[:300])
    elif how in ("coefficient 1e300", "coefficient nan"):
        text = xml_path.read_text()
        start = text.index(">", text.index("<coefs")) + 1
        first = text[start:].split()[0]
        xml_path.write_text(text[:start] + text[start:].replace(first, how.split()[1], 1))
    if how not in ("no result.json", "truncated json", "NaN") and res_path.exists():
        res_path.write_text(json.dumps(res))


DAMAGE = {
    "no result.json": (ResultError, "no result.json"), "truncated json": (ResultError, "not valid JSON"),
    "NaN": (ResultError, "NaN is not a JSON number"), "b a string": (ResultError, r"\$\.b: '4' is not of type"),
    "not an object": (ResultError, "is not of type 'object'"), "no best": (ResultError, "no layout to draw"),
    "pag_id 0": (ResultError, r"\$\.best"), "pag_id out of range": (ResultError, "does not fit"),
    "bad record": (ResultError, "cannot be rebuilt"), "wrong code": (ResultError, "does not fit"),
    "another PAG": (ResultError, "not from one run"), "no multipatch.xml": (ResultError, "no multipatch.xml"),
    "truncated xml": (GismoXMLError, "multipatch.xml"),
    "coefficient 1e300": (GismoXMLError, r"<coefs>: coefficient 1 = 1e\+300 is outside"),
    "coefficient nan": (GismoXMLError, "coefficient 1 is not finite"),
}


@pytest.mark.parametrize("how", sorted(DAMAGE))
def test_redraw_of_a_damaged_folder_is_one_line_and_writes_nothing(synthetic, tmp_path, how):
    sol, ident = synthetic
    folder = _folder(tmp_path, sol, ident)
    _damage(folder, how)
    before = sorted(os.listdir(folder))
    kind, text = DAMAGE[how]
    with pytest.raises(kind, match=text) as info:
        redraw(folder)
    assert "\n" not in str(info.value)
    assert sorted(os.listdir(folder)) == before


def test_redraw_of_a_missing_folder_or_a_file(tmp_path):
    with pytest.raises(ResultError, match="no such folder"):
        redraw(tmp_path / "missing")
    (tmp_path / "file").write_text("x")
    with pytest.raises(ResultError, match="is not a folder"):
        redraw(tmp_path / "file")
    assert not (tmp_path / "missing").exists()


def test_redraw_refuses_bad_options(synthetic, tmp_path):
    sol, ident = synthetic
    folder = _folder(tmp_path, sol, ident)
    with pytest.raises(UsageError, match="quantity"):
        redraw(folder, quantity="area")
    with pytest.raises(UsageError, match="dpi"):
        redraw(folder, dpi=0)
    assert not (folder / "layout.png").exists()


@pytest.mark.slow
def test_redraw_of_a_folder_written_by_paramopt_solve(shared_dir, tmp_path):
    """The real writer: `paramopt solve hexagon` then redraw; the patch labels match the XML it wrote."""
    out = subprocess.run([sys.executable, "-m", "paramopt", "solve", str(shared_dir / "geometries" / "hexagon.json"),
                          "-o", str(tmp_path / "hex"), "-q"], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    folder = tmp_path / "hex"
    picture = redraw(folder, out=tmp_path / "again.png", dpi=40)
    assert picture.read_bytes()[:8] == PNG_MAGIC
    res = json.loads((folder / "result.json").read_text())
    best = res["best"]
    assert (res["b"], best["p"], best["pag_id"]) == HEXAGON_BEST
