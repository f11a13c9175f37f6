"""paramopt.io.gismo_multipatch / export_vtk / plot: round trips and atomic files.

Synthetic cases need nothing outside the checkout (a b = 4 quadrilateral
with the PAGs of pagenum.iter_pags); the hexagon case uses ../shared.
"""
import os
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest
from matplotlib.figure import Figure

from pagenum import iter_pags
from pagenum.errors import OutputError
from pagenum.io.gismo_xml import read_gismo_catalog
from paramopt.errors import GismoXMLError
from paramopt.geometry.boundary import Boundary, from_control_points
from paramopt.geometry.multipatch import MultiPatch
from paramopt.geometry.spline import SplineSpace
from paramopt.io.gismo_multipatch import (
    coefs_to_net,
    interface_maps,
    net_to_coefs,
    read_multipatch_xml,
    write_multipatch_xml,
)
from paramopt.io.vtk import write_vtu
from paramopt.pictures.plot import save_layout_png
from paramopt.solver.solve import solve

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def quad_domain(space):
    """Four straight segments (CCW) of a convex quadrilateral, in ``space``."""
    corners = np.array([[0.0, 0.0], [1.0, 0.0], [1.2, 1.0], [0.0, 0.8]])
    t = np.linspace(0.0, 1.0, space.n + 1)[:, None]  # collinear control points: straight segments
    return [(1 - t) * corners[k] + t * corners[(k + 1) % 4] for k in range(4)]


@pytest.fixture(scope="module", params=[(4, 1), (4, 5)], ids=["b4p1", "b4p5"])
def synthetic(request):
    b, p = request.param
    space = SplineSpace.uniform(2, 4)
    pag = next(iter(iter_pags(b, p)))
    return solve(from_control_points(quad_domain(space), degree=space.degree, knots=space.knots), pag), pag


@pytest.fixture(scope="module")
def hexagon(shared_dir, reference_catalogs):
    g = Boundary.from_file(shared_dir / "geometries" / "hexagon.json")
    pag = read_gismo_catalog(reference_catalogs / "Top6.xml")[(6, 6)][15]
    return solve(g, pag, weights=g.meta["weights"]), pag


def _evaluate_all(mp, t):
    return np.array([mp.evaluate(j, t, t) for j in range(mp.n_patches)])


def _check_round_trip(solution, path):
    write_multipatch_xml(path, solution)
    back = read_multipatch_xml(path)
    mp = solution.multipatch
    assert back.space == mp.space
    assert np.array_equal(back.nets, mp.nets)  # repr() floats: exact
    assert back.interfaces == sorted(mp.interfaces)
    assert back.boundary_sides == mp.boundary_sides
    t = np.linspace(0, 1, 13)
    assert np.array_equal(_evaluate_all(back, t), _evaluate_all(mp, t))
    return back


def test_xml_round_trip_synthetic(synthetic, tmp_path):
    s, pag = synthetic
    back = _check_round_trip(s, tmp_path / "mp.xml")
    assert back.n_patches == pag.p
    root = ET.parse(tmp_path / "mp.xml").getroot()
    mp = root.find("MultiPatch")
    assert mp.get("parDim") == "2" and mp.find("patches").text == f"0 {pag.p - 1}"
    assert [g.get("type") for g in root.findall("Geometry")] == ["TensorBSpline2"] * pag.p
    assert [b.get("name") for b in mp.findall("boundary")] == [f"segment{k + 1}" for k in range(pag.b)]
    assert (mp.find("interfaces") is None) == (not s.multipatch.interfaces)


def test_xml_round_trip_hexagon(hexagon, tmp_path):
    _check_round_trip(hexagon[0], tmp_path / "hexagon.xml")


def test_coefficient_order_is_u_fastest():
    C = np.arange(3 * 4 * 2, dtype=float).reshape(3, 4, 2)  # 3 along u, 4 along v
    rows = net_to_coefs(C)
    assert rows.shape == (12, 2)
    assert np.array_equal(rows[1], C[1, 0]) and np.array_equal(rows[3], C[0, 1])
    assert np.array_equal(coefs_to_net(rows, 3, 4), C)


@pytest.mark.parametrize("sa,sb,same,expected", [
    (1, 3, False, ([0, 1], [0, 0])),   # east - west, along v both: G+Smo writes "0 1 0 1" with same
    (1, 3, True, ([0, 1], [0, 1])),
    (1, 1, False, ([0, 1], [1, 0])),   # east - east (patch turned by 180 degrees)
    (1, 0, False, ([1, 0], [0, 0])),   # east - south
    (1, 2, True, ([1, 0], [1, 1])),    # east - north
    (2, 0, True, ([0, 1], [1, 0])),    # north - south, the same way
])
def test_interface_maps_as_gismo_writes_them(sa, sb, same, expected):
    """Rows that pygismo 26.9's computeTopology writes for these configurations
    (tests/test_interop.py checks whole files against it)."""
    assert interface_maps(sa, sb, same) == expected


def test_reader_rejects_malformed(tmp_path, synthetic):
    s, _ = synthetic
    path = tmp_path / "mp.xml"
    write_multipatch_xml(path, s)
    good = path.read_text()
    cases = {
        "no-multipatch": good.replace("MultiPatch", "Other"),
        "pardim": good.replace('parDim="2"', 'parDim="3"'),
        "type": good.replace('type="TensorBSpline2"', 'type="TensorNurbs2"', 1),
        "not-xml": good[: len(good) // 2],
    }
    for name, text in cases.items():
        bad = tmp_path / f"{name}.xml"
        bad.write_text(text)
        with pytest.raises(GismoXMLError):
            read_multipatch_xml(bad)


def test_vtu_written_and_read_back(synthetic, tmp_path):
    s, pag = synthetic
    mp, samples = s.multipatch, 9
    path = tmp_path / "mp.vtu"
    write_vtu(path, s, samples=samples)
    m = meshio.read(path)
    t = np.linspace(0, 1, samples)
    xy = _evaluate_all(mp, t).reshape(-1, 2)
    assert m.points.shape == (pag.p * samples ** 2, 3)
    assert np.allclose(m.points[:, :2], xy, rtol=0, atol=1e-12) and np.all(m.points[:, 2] == 0)
    gu = np.array([mp.evaluate(j, t, t, du=1) for j in range(pag.p)]).reshape(-1, 2)
    gv = np.array([mp.evaluate(j, t, t, dv=1) for j in range(pag.p)]).reshape(-1, 2)
    det = gu[:, 0] * gv[:, 1] - gu[:, 1] * gv[:, 0]
    assert np.allclose(m.point_data["det_J"], det, rtol=1e-12, atol=1e-12)
    sj = det / (np.linalg.norm(gu, axis=1) * np.linalg.norm(gv, axis=1))
    assert np.allclose(m.point_data["scaled_jacobian"], sj, rtol=1e-12, atol=1e-12)
    assert m.point_data["scaled_jacobian"].max() <= 1 + 1e-12
    (block,) = m.cells
    assert block.type == "quad" and block.data.shape == (pag.p * (samples - 1) ** 2, 4)
    # first cell of patch j: (u0, v0), (u1, v0), (u1, v1), (u0, v1)
    j = pag.p - 1
    first = block.data[j * (samples - 1) ** 2]
    base = j * samples ** 2
    assert first.tolist() == [base, base + samples, base + samples + 1, base + 1]
    patch = m.cell_data["patch"][0]
    assert np.array_equal(patch, np.repeat(np.arange(pag.p), (samples - 1) ** 2))
    # the quads are positively oriented where det J > 0 (all of this regular solution)
    P = m.points[block.data][..., :2]
    area = 0.5 * np.sum(P[:, :, 0] * np.roll(P[:, :, 1], -1, 1) - np.roll(P[:, :, 0], -1, 1) * P[:, :, 1], 1)
    assert s.regular and np.all(area > 0)


@pytest.mark.parametrize("with_pag", [True, False])
def test_png_has_signature(synthetic, tmp_path, with_pag):
    s, pag = synthetic
    path = tmp_path / "layout.png"
    if with_pag:
        save_layout_png(path, s, pag=pag, title="synthetic")
    else:
        save_layout_png(path, s.multipatch)  # a bare MultiPatch: no certificate, no PAG
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC and len(data) > 10_000
    assert os.listdir(tmp_path) == ["layout.png"]


def test_png_of_a_folded_multipatch(tmp_path):
    """det J < 0 somewhere: the diverging colour scale path."""
    space = SplineSpace.uniform(2, 3)
    g = np.linspace(0, 1, 3)
    C = np.stack(np.meshgrid(g, g, indexing="ij"), -1)
    C[1, 1] = [-1.5, 0.5]  # pulls the middle out past the west side: det J < 0 there
    mp = MultiPatch(space, C[None], [], [(0, s, s) for s in range(4)])
    save_layout_png(tmp_path / "folded.png", mp)
    assert (tmp_path / "folded.png").read_bytes()[:8] == PNG_MAGIC


def test_missing_directory_raises_and_leaves_nothing(synthetic, tmp_path):
    s, _ = synthetic
    missing = tmp_path / "missing"
    for writer, name in [(write_multipatch_xml, "mp.xml"), (write_vtu, "mp.vtu"), (save_layout_png, "mp.png")]:
        with pytest.raises(OutputError, match=f"missing/{name}: cannot write: No such file"):
            writer(missing / name, s)
    assert not missing.exists() and os.listdir(tmp_path) == []


def test_errors_leave_no_partial_files(synthetic, tmp_path, monkeypatch):
    s, _ = synthetic
    mp = s.multipatch
    bad = MultiPatch(mp.space, np.where(np.ones_like(mp.nets, bool), np.nan, 0.0), mp.interfaces,
                     mp.boundary_sides)
    with pytest.raises(ValueError):
        write_multipatch_xml(tmp_path / "bad.xml", bad)
    with pytest.raises(ValueError):
        write_vtu(tmp_path / "bad.vtu", s, samples=1)

    def broken_savefig(self, fh, **kw):
        fh.write(PNG_MAGIC + b"half a picture")
        raise RuntimeError("disk full")

    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(RuntimeError):
        save_layout_png(tmp_path / "bad.png", s)
    assert os.listdir(tmp_path) == []
    # an existing file is left as it was when a rewrite fails
    target = tmp_path / "keep.png"
    target.write_bytes(b"old")
    with pytest.raises(RuntimeError):
        save_layout_png(target, s)
    assert target.read_bytes() == b"old" and os.listdir(tmp_path) == ["keep.png"]


def test_nurbs_patches_round_trip_and_bad_weights(tmp_path):
    """A NURBS multipatch (weights) is written as TensorNurbs2 and read back exactly; damaged weights are refused."""
    space = SplineSpace.uniform(2, 3)
    net = np.stack(np.meshgrid(np.linspace(0, 1, 3), np.linspace(0, 1, 3), indexing="ij"), axis=-1)
    w = np.array([[1.0, 0.7, 1.0], [1.0, 1.3, 1.0], [1.0, 1.0, 1.0]])
    mp = MultiPatch(space, net[None], [], [(0, s, s) for s in range(4)], w[None])
    path = tmp_path / "nurbs.xml"
    write_multipatch_xml(path, mp)
    back = read_multipatch_xml(path)
    assert back.rational and np.array_equal(back.weights, mp.weights) and np.array_equal(back.nets, mp.nets)
    t = np.linspace(0, 1, 5)
    assert np.allclose(back.evaluate(0, t, t), mp.evaluate(0, t, t), rtol=0, atol=0)
    good = path.read_text()
    weights = good[good.index("<weights>"):good.index("</weights>")]
    for name, text in {"negative": good.replace(weights, weights.replace("0.7", "-0.7")),
                       "count": good.replace(weights, weights.replace("0.7\n", "")),
                       "no-weights": good.replace(weights + "</weights>", "")}.items():
        bad = tmp_path / f"{name}.xml"
        bad.write_text(text)
        with pytest.raises(GismoXMLError, match="weights"):
            read_multipatch_xml(bad)
