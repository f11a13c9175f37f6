"""Boundaries from what users have: polygons, point lists, CSV, SVG, G+Smo NURBS.

Oracles: exact geometry (a line, a circle), svgelements' own evaluation of
the path pieces, and the reader's reported errors checked against measured ones.
"""
import math

import numpy as np
import pytest

from paramopt.errors import BoundaryError
from paramopt.geometry.boundary import Boundary, fitted_to_points, polygon
from paramopt.geometry.fitting import fit_points, line_segment, rational_to_bspline
from paramopt.geometry.resolve import load_boundary

L_CORNERS = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]


def test_polygon_sides_are_straight_and_parameterised_by_length():
    B = polygon(L_CORNERS, degree=3, n_ctrl=6)
    assert B.b == 6 and B.area == pytest.approx(3.0, rel=1e-12)
    s = np.linspace(0, 1, 41)
    for k, seg in enumerate(B.segments):
        a, b = np.array(L_CORNERS[k], float), np.array(L_CORNERS[(k + 1) % 6], float)
        assert seg.degree == 3 and len(seg.ctrl) == 6
        assert np.allclose(seg(s), (1 - s)[:, None] * a + s[:, None] * b, atol=1e-13)


def test_polygon_given_clockwise_is_reversed_and_says_so():
    B = polygon(L_CORNERS[::-1])
    assert B.area == pytest.approx(3.0) and "clockwise" in B.meta["orientation"]
    with pytest.raises(BoundaryError, match="at least 3 corners"):
        polygon([(0, 0), (1, 0)])


def test_line_segment_reproduces_the_line_for_any_space():
    seg = line_segment((1, 2), (4, 6), degree=4, n_ctrl=9)
    s = np.linspace(0, 1, 17)
    assert np.allclose(seg(s), np.c_[1 + 3 * s, 2 + 4 * s], atol=1e-13)


def test_fit_points_exact_for_a_curve_in_the_space_and_error_reported():
    # unevenly spaced points on a line: the chord-length parameter is the line's, the fit exact
    x = np.sort(np.random.default_rng(1).random(30)) * 3
    x[0], x[-1] = 0, 3
    seg, err = fit_points(np.c_[x, 2 * x + 1], degree=3, n_ctrl=5)
    assert err < 1e-12 and np.allclose(seg(np.linspace(0, 1, 5)), np.c_[np.linspace(0, 3, 5), np.linspace(1, 7, 5)])
    t = np.linspace(0, np.pi / 2, 60)
    pts = np.c_[np.cos(t), np.sin(t)]
    seg, err = fit_points(pts, degree=3, n_ctrl=6)
    assert np.allclose(seg.ctrl[0], pts[0]) and np.allclose(seg.ctrl[-1], pts[-1])  # end points kept
    dense = seg(np.linspace(0, 1, 400001))
    nearest = np.array([np.min(np.linalg.norm(dense - q, axis=1)) for q in pts])
    assert nearest.max() <= err + 1e-6 and 0 < err < 1e-3  # geometric distance <= the reported (parametric) one
    assert np.abs(np.linalg.norm(dense, axis=1) - 1).max() < 1e-3
    with pytest.raises(BoundaryError, match="cannot determine 6 control points"):
        fit_points(pts[:4], degree=3, n_ctrl=6)


def test_from_points_closes_the_loop_and_reports_errors():
    t = np.linspace(0, 1, 25)
    quarter = lambda a: np.c_[np.cos(a + t * np.pi / 2), np.sin(a + t * np.pi / 2)]  # noqa: E731
    lists = [quarter(k * np.pi / 2)[:-1] for k in range(4)]  # end points not repeated
    B = fitted_to_points(lists, degree=3, n_ctrl=6)
    assert B.b == 4 and B.area == pytest.approx(np.pi, rel=1e-3)
    assert [f["segment"] for f in B.meta["fit"]] == [1, 2, 3, 4] and max(f["max_error"] for f in B.meta["fit"]) < 1e-3
    for k in range(4):
        assert np.allclose(B.segments[k].ctrl[-1], B.segments[(k + 1) % 4].ctrl[0])


def test_csv_polygon_and_points(tmp_path):
    poly = tmp_path / "L.csv"
    poly.write_text("x,y\n" + "\n".join(f"{x},{y}" for x, y in L_CORNERS) + "\n")
    B = load_boundary(poly)
    assert B.b == 6 and B.area == pytest.approx(3.0) and all(s.degree == 1 for s in B.segments)
    pts = tmp_path / "pts.csv"
    t = np.linspace(0, 1, 12)
    rows = ["# a circle in four segments", "segment,x,y"]
    for k in range(4):
        a = k * np.pi / 2 + t * np.pi / 2
        rows += [f"s{k},{math.cos(v)!r},{math.sin(v)!r}" for v in a]
    pts.write_text("\n".join(rows) + "\n")
    C = load_boundary(pts)
    assert C.b == 4 and C.area == pytest.approx(np.pi, rel=1e-3) and len(C.meta["fit"]) == 4


@pytest.mark.parametrize("text,words", [
    ("x,y\n0,0\n1,0\n", "at least 3 corners"),
    ("x,y,z,w\n0,0,0,0\n", "4 columns"),
    ("x,y\n0,0\n1,zero\n0,1\n", "line 3: y 'zero' is not a number"),
    ("x,y\n0,0\n1,0,5\n0,1\n", "line 3: 3 columns where the file has 2"),
    ("s,x,y\na,0,0\na,1,0\nb,1,1\na,0,1\n", "segment 'a' appears again"),
    ("x,y\n", "a header but no data rows"),
    ("", "no rows"),
    ("x,y\n0,0\n1,inf\n0,1\n", "not finite"),
])
def test_csv_bad_input(tmp_path, text, words):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(BoundaryError) as exc:
        load_boundary(path)
    assert words in str(exc.value) and str(path) in str(exc.value)


SVG = """<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
  <path id="domain" d="{d}"/>{extra}
</svg>"""


def svg_file(tmp_path, d, extra=""):
    path = tmp_path / "domain.svg"
    path.write_text(SVG.format(d=d, extra=extra))
    return path


def test_svg_pieces_are_exact_and_y_is_flipped(tmp_path):
    import svgelements as se

    # down, right, up, left on the screen (y down): counter-clockwise as seen, so kept, y flipped
    d = "M 0 0 L 0 40 L 0 80 L 40 80 C 60 80 80 60 80 30 Q 80 10 60 0 Z"
    B = load_boundary(svg_file(tmp_path, d))
    pieces = [s for s in se.Path(d) if not isinstance(s, se.Move)]
    assert B.b == len(pieces) == 6
    assert "orientation" not in B.meta and B.area > 0
    assert [s.degree for s in B.segments] == [1, 1, 1, 3, 2, 1]
    s = np.linspace(0, 1, 9)
    for seg, piece in zip(B.segments, pieces):
        theirs = np.array([(q[0], -q[1]) for q in piece.npoint(s)])
        assert np.allclose(seg(s), theirs, atol=1e-9)


def test_svg_arc_is_approximated_within_the_reported_error(tmp_path):
    path = svg_file(tmp_path, "M 0 0 L 60 0 A 40 40 0 0 1 100 40 L 100 100 L 50 100 L 0 100 Z")
    B = load_boundary(path)
    assert B.b == 6 and "clockwise" in B.meta["orientation"]  # right, then down on the screen: reversed
    (entry,) = B.meta["approximations"]
    err = entry["max_error"]
    assert any("arc" in n for n in B.meta["notes"])
    arc = next(s for s in B.segments if s.degree == 3)
    centre = np.array([60.0, -40.0])
    radial = np.abs(np.linalg.norm(arc(np.linspace(0, 1, 500)) - centre, axis=1) - 40).max()
    assert radial <= err + 1e-9 and err <= 1e-4 * math.hypot(100, 100)


def test_svg_join_smooth_merges_g1_pieces(tmp_path):
    # line, a rounded corner (cubic), line: two G1 joints; the other four joints are corners
    d = "M 0 0 L 50 0 C 77.6 0 100 22.4 100 50 L 100 100 L 50 120 L 0 100 Z"
    path = svg_file(tmp_path, d)
    A = load_boundary(path)
    B = load_boundary(path, join_smooth=True)
    assert A.b == 6 and B.b == 4 and B.area == pytest.approx(A.area, rel=1e-12)
    joined = next(s for s in B.segments if s.degree == 3)  # the line, the cubic and the line, C0 at the joints
    assert {tuple(joined.ctrl[0]), tuple(joined.ctrl[-1])} == {(0.0, 0.0), (100.0, -100.0)}
    dense = np.vstack([seg(np.linspace(0, 1, 4001)) for seg in B.segments])
    for piece in A.segments:  # the same curves: every point of a piece lies on the joined boundary
        pts = piece(np.linspace(0, 1, 9))
        assert np.min(np.linalg.norm(dense[:, None] - pts[None], axis=2), axis=0).max() < 0.05


def test_svg_orientation_reversal(tmp_path):
    B = load_boundary(svg_file(tmp_path, "M 0 0 L 0 100 L 100 100 L 100 50 L 50 50 L 50 0 Z"))
    C = load_boundary(svg_file(tmp_path, "M 0 0 L 50 0 L 50 50 L 100 50 L 100 100 L 0 100 Z"))
    assert B.area == pytest.approx(C.area) and B.area > 0
    assert ("orientation" in B.meta) != ("orientation" in C.meta)


@pytest.mark.parametrize("d,extra,words", [
    ("M 0 0 L 10 0 L 10 10 L 0 10", "", "the path is open"),
    ("M 0 0 L 10 0 L 10 10 L 0 10 Z M 2 2 L 3 2 L 3 3 Z", "", "2 subpaths"),
    ("M 0 0 L 10 0 L 10 10 L 0 10 Z", '<rect x="20" y="20" width="5" height="5"/>', "2 shapes"),
    ("M 0 0 L 10 0 L 10 10 Z", "", "b must be even"),
])
def test_svg_bad_input(tmp_path, d, extra, words):
    with pytest.raises(BoundaryError, match=words):
        load_boundary(svg_file(tmp_path, d, extra))


def test_svg_damaged_file(tmp_path):
    path = tmp_path / "broken.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 L 1')
    with pytest.raises(BoundaryError, match="broken.svg"):
        load_boundary(path)


def quarter_circle_xml(weights="1 0.7071067811865476 1", wrap=None, second_loop=False):
    curves = []
    for k in range(4):
        c, s = math.cos(k * math.pi / 2), math.sin(k * math.pi / 2)
        rot = lambda x, y: (c * x - s * y, s * x + c * y)  # noqa: E731
        pts = [rot(1, 0), rot(1, 1), rot(0, 1)]
        coefs = "\n".join(f"{x!r} {y!r}" for x, y in pts)
        curves.append(f"""<Geometry type="Nurbs" id="{k}">
 <Basis type="NurbsBasis"><Basis type="BSplineBasis"><KnotVector degree="2">0 0 0 1 1 1</KnotVector></Basis>
 <weights>{weights}</weights></Basis>
 <coefs geoDim="2">{coefs}</coefs>
</Geometry>""")
    body = "\n".join(curves)
    if wrap:
        loops = f"<CurveLoop>{body}</CurveLoop>" + ("<CurveLoop>" + curves[0] + "</CurveLoop>" if second_loop else "")
        body = f"<PlanarDomain>{loops}</PlanarDomain>"
    return f'<?xml version="1.0"?>\n<xml>\n{body}\n</xml>\n'


def test_gismo_nurbs_circle_kept_exact(tmp_path):
    path = tmp_path / "disk.xml"
    path.write_text(quarter_circle_xml())
    B = load_boundary(path)
    assert B.b == 4 and B.rational and all("read exactly" in n for n in B.meta["notes"])
    assert not B.meta["approximations"]
    for seg in B.segments:
        assert np.abs(np.linalg.norm(seg(np.linspace(0, 1, 500)), axis=1) - 1).max() <= 3e-16
    assert B.area == pytest.approx(np.pi, rel=1e-15)


def test_gismo_nurbs_circle_approximated_within_the_reported_error_on_request(tmp_path):
    path = tmp_path / "disk.xml"
    path.write_text(quarter_circle_xml())
    B = Boundary.from_file(path, rel_tol_nurbs=1e-4)
    assert B.b == 4 and len(B.meta["notes"]) == 4 and not B.rational
    errs = [e["max_error"] for e in B.meta["approximations"]]
    for seg, err in zip(B.segments, errs):
        radial = np.abs(np.linalg.norm(seg(np.linspace(0, 1, 500)), axis=1) - 1).max()
        assert radial <= err + 1e-12 and err <= 1e-4 * 2 * math.sqrt(2)
    assert B.area == pytest.approx(np.pi, rel=1e-4)


def test_gismo_planar_domain_and_equal_weights(tmp_path):
    path = tmp_path / "square.xml"
    path.write_text(quarter_circle_xml(weights="2 2 2", wrap=True))
    B = load_boundary(path)  # equal weights: a B-spline, read exactly
    assert B.b == 4 and all("exactly" in n for n in B.meta["notes"])
    assert np.allclose(B.segments[0].ctrl, [[1, 0], [1, 1], [0, 1]])
    path.write_text(quarter_circle_xml(wrap=True, second_loop=True))
    with pytest.raises(BoundaryError, match="a second <CurveLoop> .a hole."):
        load_boundary(path)
    path.write_text(quarter_circle_xml(weights="1 -1 1"))
    with pytest.raises(BoundaryError, match="weights must be finite and positive"):
        load_boundary(path)
    path.write_text(quarter_circle_xml(weights="1 1"))
    with pytest.raises(BoundaryError, match="2 weights for 3 control points"):
        load_boundary(path)


@pytest.mark.slow
def test_rational_to_bspline_refuses_an_impossible_tolerance():
    with pytest.raises(BoundaryError, match="halved 8 times"):
        rational_to_bspline(2, [0, 0, 0, 1, 1, 1], [[1, 0], [1, 1], [0, 1]], [1, 0.7, 1], tol=1e-15)
