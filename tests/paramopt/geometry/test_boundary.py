"""paramopt.geometry.boundary: loading, validation (§2.1) and the common spline space (§3.1)."""
import json

import numpy as np
import pytest

from paramopt.errors import BoundaryError
from paramopt.geometry.boundary import Boundary, from_control_points
from paramopt.geometry.segments import Segment
from paramopt.geometry.spline import SplineSpace
from paramopt.io.gismo_curves import write_boundary

SQUARE = [[[0, 0], [1, 0]], [[1, 0], [1, 1]], [[1, 1], [0, 1]], [[0, 1], [0, 0]]]
GISMO = """<?xml version="1.0" encoding="UTF-8"?>
<xml>
 <Geometry type="BSpline" id="0">
  <Basis type="BSplineBasis"><KnotVector degree="2">0 0 0 2 2 2</KnotVector></Basis>
  <coefs geoDim="2">0 0
  1 0
  2 0</coefs>
 </Geometry>
 <Geometry type="BSpline" id="1">
  <Basis type="BSplineBasis"><KnotVector degree="1">0 0 1 1</KnotVector></Basis>
  <coefs geoDim="2">2 0 2 2</coefs>
 </Geometry>
 <Geometry type="BSpline" id="2">
  <Basis type="BSplineBasis"><KnotVector degree="2">0 0 0 0.5 1 1 1</KnotVector></Basis>
  <coefs geoDim="2">2 2
  1.5 2.5
  0.5 2.5
  0 2</coefs>
 </Geometry>
 <Geometry type="BSpline" id="3">
  <Basis type="BSplineBasis"><KnotVector degree="1">0 0 1 1</KnotVector></Basis>
  <coefs geoDim="2">0 2 0 0</coefs>
 </Geometry>
</xml>
"""


def geometry_files(shared_dir):
    files = sorted((shared_dir / "geometries").glob("*.json"))
    assert len(files) == 10
    return files


def polygon(points):
    """Segments of degree 1 along a closed polygon (one segment an edge)."""
    pts = [np.asarray(p, float) for p in points]
    return [np.array([pts[k], pts[(k + 1) % len(pts)]]) for k in range(len(pts))]


def sample(seg, m=997):
    return seg(np.linspace(0, 1, m))


# ------------------------------------------------------------- shared files
def test_every_shared_geometry_loads(shared_dir):
    expected = {"hexagon": 25, "tunnel": 25, "yacht": 25, "jet": 25, "hammer": 25, "muffin": 25,
                "car": 25, "puzzle_piece_1": 36, "puzzle_piece_2": 36, "flow_passage": 16}
    for path in geometry_files(shared_dir):
        data = json.loads(path.read_text())
        B = Boundary.from_file(path)
        assert B.b == len(data["segments"]) and B.b % 2 == 0
        assert B.area > 0 and B.in_common_space
        n = B.space.n
        assert (n + 1) ** 2 == len(data["segments"][0]) ** 2 == expected[B.name]
        assert [P.shape for P in B.control_points] == [(n + 1, 2)] * B.b
        assert B.corner_groups == data["corner_groups"] and B.p_max == data["p_max"]
        assert B.meta["paper_result"] == data["paper_result"] and "weights" in B.meta
        lo, hi = B.bbox
        if data["scale_to_square"] is None:
            assert np.allclose(np.vstack(B.control_points), np.vstack(data["segments"]))
        else:
            assert np.allclose(lo, 0) and np.isclose((hi - lo).max(), data["scale_to_square"])
        C, rep = B.to_common_space()
        assert rep.exact and {e["method"] for e in rep.entries} == {"unchanged"}


def test_jet_area_and_scaling(shared_dir):
    B = Boundary.from_file(shared_dir / "geometries" / "jet.json")
    assert np.isclose(B.area, 80 * (12 / 16) ** 2)  # the polygon's area, scaled by 12/16
    assert np.allclose(B.bbox[1], [9, 12])


# ------------------------------------------------------------------ errors
def test_odd_number_of_segments():
    with pytest.raises(BoundaryError, match="3 boundary segments: b must be even"):
        from_control_points(polygon([[0, 0], [1, 0], [0, 1]]))


def test_open_loop_names_the_segments():
    segs = polygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    segs[2] = segs[2] + [0, 0.01]
    with pytest.raises(BoundaryError, match="open at corner 2: segment 2 ends .* segment 3 starts"):
        from_control_points(segs)


def test_clockwise_loop_and_reverse():
    cw = polygon([[0, 0], [0, 1], [1, 1], [1, 0]])
    with pytest.raises(BoundaryError, match=r"clockwise.*Boundary.reversed\(\) or reverse=True"):
        from_control_points(cw)
    B = from_control_points(cw, reverse=True)
    assert np.isclose(B.area, 1)
    assert np.allclose(B.segments[0].ctrl, [[0, 0], [1, 0]])  # old last segment (1,0)->(0,0), run backwards
    R = from_control_points(cw, validate=False).reversed()
    assert all(np.array_equal(a.ctrl, b.ctrl) for a, b in zip(R.segments, B.segments))
    ccw = from_control_points(SQUARE, meta={"corner_groups": [1, 3]})
    with pytest.raises(BoundaryError, match="clockwise"):
        ccw.reversed()
    back = ccw.reversed(validate=False).reversed()
    assert back.corner_groups == [1, 3] and ccw.reversed(validate=False).corner_groups == [3, 1]
    assert all(np.array_equal(a.ctrl, b.ctrl) for a, b in zip(back.segments, ccw.segments))


def test_reversed_curve_is_the_same_curve():
    s = Segment.make(2, [0, 0, 0, 0.2, 1, 1, 1], [[0, 0], [1, 2], [3, 1], [4, 0]])
    x = np.linspace(0, 1, 101)
    assert np.allclose(s.reversed()(x), s(1 - x))


def test_figure_eight():
    segs = polygon([[0, 0], [2, 2], [2, 0], [0, 2]])
    with pytest.raises(BoundaryError, match="segments 1 and 3 intersect near"):
        from_control_points(segs)


def test_segment_crossing_itself():
    loop = np.array([[0, 0], [3, 1], [-1, 1], [2, 0]], float)  # a cubic Bezier with a loop
    segs = [loop] + polygon([[2, 0], [2, -1], [0, -1], [0, 0]])[:3]
    with pytest.raises(BoundaryError, match="segment 1 intersects itself"):
        from_control_points(segs)


def test_touching_segments():
    # a hexagon-like loop whose segment 4 touches the corner of segments 1/2 from inside
    segs = polygon([[0, 0], [2, 0], [2, 2], [1, 0], [0, 2], [0, 1]])
    with pytest.raises(BoundaryError, match="segments 1 and 3 intersect|segments 1 and 4 intersect"):
        from_control_points(segs)


def test_degenerate_segment():
    segs = polygon([[0, 0], [1, 0], [1, 1], [0.5, 1], [0, 1]])
    segs.insert(1, np.array([[1, 0], [1, 0], [1, 0]], float))
    with pytest.raises(BoundaryError, match="segment 2 is degenerate"):
        from_control_points(segs)


def test_nan_and_inf():
    segs = polygon([[0, 0], [1, 0], [1, 1], [0, 1]])
    segs[2] = np.array([[1, 1], [np.nan, 1], [0, 1]])
    with pytest.raises(BoundaryError, match="segment 3: control point 1 is not finite"):
        from_control_points(segs)
    segs[2] = np.array([[1, 1], [0.5, np.inf], [0, 1]])
    with pytest.raises(BoundaryError, match="segment 3"):
        from_control_points(segs)


def test_bad_knots():
    with pytest.raises(BoundaryError, match="segment 1: degree 2 with 3 control points needs 6 knots"):
        Boundary([(2, [0, 0, 1, 1], [[0, 0], [1, 0], [1, 1]])])
    with pytest.raises(BoundaryError, match="clamped"):
        Segment.make(2, [0, 0, 0.5, 0.6, 1, 1], [[0, 0], [1, 0], [1, 1]])


def test_valid_square_and_knot_domain_normalised():
    B = from_control_points(SQUARE)
    assert np.isclose(B.area, 1) and B.space.degree == 1
    s = Segment.make(2, [2, 2, 2, 3, 4, 4, 4], [[0, 0], [1, 0], [2, 1], [3, 0]])
    assert np.allclose(s.knots, [0, 0, 0, 0.5, 1, 1, 1])


# ----------------------------------------------------------- common space
def test_knot_insertion_is_exact():
    P = np.array([[0, 0], [1, 2], [3, 3], [4, 1], [6, 0]], float)
    s = Segment.make(2, ["0", "0", "0", "1/3", "2/3", "1", "1", "1"], P)
    for x in (0.5, 1 / 3, 0.9):  # a new knot, an existing one (multiplicity 2), one near the end
        r = s.insert_knot(x)
        assert len(r.ctrl) == len(P) + 1 and np.isclose(r.knots, x).sum() == np.isclose(s.knots, x).sum() + 1
        assert np.abs(sample(r) - sample(s)).max() < 1e-13
    target = SplineSpace(2, (0, 0, 0, 0.25, 1 / 3, 0.5, 2 / 3, 1, 1, 1))
    other = [np.array([[6, 0], [6, 3], [0, 3], [0, 0]], float)]
    B = from_control_points([P] + other, degree=2)
    C, rep = B.to_common_space(target)
    assert [e["method"] for e in rep.entries] == ["knot insertion", "knot insertion"]
    assert rep.exact and rep.max_error < 1e-12 and C.space == target
    for a, b in zip(B.segments, C.segments):
        assert np.abs(sample(a) - sample(b)).max() < 1e-12


def test_degree_elevation_is_exact_and_default_space():
    quad = Segment.make(2, [0, 0, 0, 1 / 3, 2 / 3, 1, 1, 1], [[0, 0], [1, -1], [2, 0], [3, -1], [4, 0]])
    cubic = Segment.make(3, [0, 0, 0, 0, 1, 1, 1, 1], [[4, 0], [5, 2], [3, 4], [2, 4]])
    line = Segment.make(1, [0, 0, 1, 1], [[2, 4], [0, 0]])
    B = Boundary([quad, cubic, line, Segment.make(1, [0, 0, 1, 1], [[0, 0], [0, 0.001]])], validate=False)
    space = B.default_space()
    assert space.degree == 3 and np.allclose(space.t, [0, 0, 0, 0, 1 / 3, 1 / 3, 2 / 3, 2 / 3, 1, 1, 1, 1])
    with pytest.raises(BoundaryError, match="to_common_space"):
        B.space
    top = Segment.make(1, [0, 0, 1, 1], [[2, 4], [0, 4]])
    left = Segment.make(1, [0, 0, 1, 1], [[0, 4], [0, 0]])
    B = Boundary([quad, cubic, top, left])
    C, rep = B.to_common_space()
    assert [e["method"] for e in rep.entries] == ["degree elevation", "knot insertion"] + ["degree elevation"] * 2
    assert rep.exact and rep.max_error < 1e-12 and C.space == space
    for a, b in zip(B.segments, C.segments):
        assert np.abs(sample(a) - sample(b)).max() < 1e-12
        assert np.array_equal(a.ctrl[[0, -1]], b.ctrl[[0, -1]])


def test_least_squares_reports_its_error():
    wave = Segment.make(2, [0, 0, 0, 0.2, 0.4, 0.6, 0.8, 1, 1, 1],
                        [[0, 0], [1, 1], [2, -1], [3, 1], [4, -1], [5, 1], [6, 0]])
    rest = [Segment.make(1, [0, 0, 1, 1], P) for P in ([[6, 0], [6, 5]], [[6, 5], [0, 5]], [[0, 5], [0, 0]])]
    B = Boundary([wave] + rest)
    C, rep = B.to_common_space(SplineSpace.uniform(2, 4))
    e = rep.entries[0]
    assert e["method"] == "least squares" and not rep.exact
    assert 0.05 < e["max_error"] < 2 and np.isclose(e["max_error"], rep.max_error)
    assert np.allclose(C.segments[0].ctrl[[0, -1]], wave.ctrl[[0, -1]], atol=0)  # loop stays closed
    assert [x["method"] for x in rep.entries[1:]] == ["degree elevation"] * 3
    assert "least squares" in str(rep)


# ------------------------------------------------------------- G+Smo XML
def test_gismo_xml_fixture(tmp_path):
    path = tmp_path / "domain.xml"
    path.write_text(GISMO)
    B = Boundary.from_file(path)
    assert B.b == 4 and B.area > 4 and not B.in_common_space
    assert np.allclose(B.segments[0].knots, [0, 0, 0, 1, 1, 1])
    C, rep = B.to_common_space()
    assert rep.exact and C.space.degree == 2 and np.allclose(C.space.t, [0, 0, 0, 0.5, 1, 1, 1])
    bad = tmp_path / "bad.xml"
    bad.write_text(GISMO.replace('"BSpline" id="1"', '"Nurbs" id="1"'))
    with pytest.raises(BoundaryError, match=r"line \d+, <Geometry> \(curve 2, id=1\): a Nurbs curve needs <Basis type=\"NurbsBasis\">"):
        Boundary.from_file(bad)


def test_gismo_xml_round_trip(tmp_path, shared_dir):
    B = Boundary.from_file(shared_dir / "geometries" / "puzzle_piece_1.json")
    write_boundary(tmp_path / "p.xml", B)
    R = Boundary.from_file(tmp_path / "p.xml")
    assert R.space == B.space
    assert all(np.array_equal(a, b) for a, b in zip(R.control_points, B.control_points))
