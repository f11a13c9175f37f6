"""NURBS segments kept exact: standard form, homogeneous knot insertion, elevation, reversal,
the common space, the area; every check against the exact circle or the curve before the operation."""
import math

import numpy as np
import pytest

from paramopt.errors import BoundaryError
from paramopt.geometry.boundary import Boundary
from paramopt.geometry.rational import standard_form
from paramopt.geometry.resolve import load_boundary
from paramopt.geometry.segments import Segment
from paramopt.geometry.spline import SplineSpace
from paramopt.io.gismo_curves import write_boundary

S = math.sqrt(0.5)
S_DENSE = np.linspace(0.0, 1.0, 1001)


def radial_error(seg, centre=(0.0, 0.0), r=1.0):
    return float(np.abs(np.linalg.norm(seg(S_DENSE) - np.asarray(centre), axis=1) - r).max())


def quarter_circle(r=1.0):
    """The quarter circle (r, 0) -> (0, r): control points of the square's corner, weights 1, √2/2, 1."""
    return Segment.make(2, [0, 0, 0, 1, 1, 1], [[r, 0], [r, r], [0, r]], weights=[1, S, 1])


def quarter_annulus():
    """b = 4: the arc of radius 1 (clockwise), a line, the arc of radius 2 (counter-clockwise), a line."""
    inner = quarter_circle().reversed()                         # (0, 1) -> (1, 0)
    outer = quarter_circle(2.0)                                 # (2, 0) -> (0, 2)
    line = lambda a, b: Segment.make(1, [0, 0, 1, 1], [a, b])   # noqa: E731
    return Boundary([line([1, 0], [2, 0]), outer, line([0, 2], [0, 1]), inner])


def test_quarter_circle_is_exact_and_in_standard_form():
    seg = quarter_circle()
    assert seg.rational and seg.weights.tolist() == [1.0, S, 1.0]
    assert radial_error(seg) <= 3e-16
    back = seg.reversed()
    assert np.allclose(back(S_DENSE), seg(1 - S_DENSE), rtol=0, atol=1e-15)


def test_equal_weights_are_a_bspline():
    seg = Segment.make(2, [0, 0, 0, 1, 1, 1], [[1, 0], [1, 1], [0, 1]], weights=[2, 2, 2])
    assert not seg.rational and seg.weights is None


@pytest.mark.parametrize("degree,knots", [(2, [0, 0, 0, 0.3, 0.7, 1, 1, 1]), (3, [0, 0, 0, 0, 0.4, 0.4, 1, 1, 1, 1]),
                                          (2, [0, 0, 0, 1, 1, 1])])
def test_standard_form_is_the_same_curve_reparameterised(degree, knots):
    rng = np.random.default_rng(degree + len(knots))
    m = len(knots) - degree - 1
    P, w = rng.random((m, 2)), rng.uniform(0.3, 3.0, m)
    t2, w2 = standard_form(degree, knots, w)
    assert w2[0] == 1 and w2[-1] == 1 and np.all(w2 > 0)
    c = (w[-1] / w[0]) ** (1 / degree)  # u = s / (s + c (1 - s)) maps the new parameter to the old
    s = np.linspace(0, 1, 201)
    old = Segment(degree, np.asarray(knots, dtype=float), P, w)
    new = Segment(degree, t2, P, w2)
    assert np.allclose(new(s), old(s / (s + c * (1 - s))), rtol=0, atol=1e-14)


def test_homogeneous_knot_insertion_and_elevation_keep_the_circle():
    seg = quarter_circle()
    refined = seg.insert_knot(0.3).insert_knot(0.3).insert_knot(0.8)
    assert len(refined.ctrl) == 6 and radial_error(refined) <= 1e-15
    assert np.allclose(refined(S_DENSE), seg(S_DENSE), rtol=0, atol=1e-15)
    elevated = seg.projected(SplineSpace.uniform(3, 6))
    assert elevated.rational and elevated.weights[0] == elevated.weights[-1] == 1
    assert radial_error(elevated) <= 2e-15 and np.allclose(elevated(S_DENSE), seg(S_DENSE), rtol=0, atol=2e-15)


def test_common_space_quarter_circle_and_elevated_lines():
    """The brief's case: the arcs stay rational quadratics with weights 1, √2/2, 1; the lines are elevated to
    degree 2 with weights 1 (B-splines), all exact."""
    B = quarter_annulus()
    assert B.rational and B.area == pytest.approx(3 * math.pi / 4, rel=1e-15)
    C, rep = B.to_common_space()
    assert C.space == SplineSpace(2, (0.0, 0.0, 0.0, 1.0, 1.0, 1.0)) and rep.exact
    assert [e["method"] for e in rep.entries] == ["degree elevation", "unchanged", "degree elevation", "unchanged"]
    assert C.weights[1].tolist() == [1.0, S, 1.0] and C.weights[3].tolist() == [1.0, S, 1.0]
    assert C.weights[0].tolist() == [1.0, 1.0, 1.0] and C.segments[0].weights is None
    assert radial_error(C.segments[1], r=2.0) <= 5e-16 and radial_error(C.segments[3]) <= 5e-16
    assert np.allclose(C.segments[0].ctrl, [[1, 0], [1.5, 0], [2, 0]], rtol=0, atol=1e-15)


def test_a_space_without_the_circle_says_how_far_off():
    B = quarter_annulus()
    C, rep = B.to_common_space(SplineSpace.uniform(1, 5))
    assert not rep.exact
    arcs = [e for e in rep.entries if e["segment"] in (2, 4)]
    assert all(e["method"] == "least squares" for e in arcs)
    worst = max(radial_error(C.segments[1], r=2.0) / 2, radial_error(C.segments[3]))
    assert 1e-3 < worst and max(e["max_error"] for e in arcs) >= radial_error(C.segments[3]) - 1e-12


def test_reader_keeps_nurbs_exact_and_normalises_end_weights(tmp_path):
    # the quarter circle with weights scaled by 3 and its end weights made different by a Möbius map
    seg = quarter_circle()
    w = seg.weights * 3 * np.array([1.0, 1.7, 1.7 ** 2])  # w_i -> w_i γ^i: the same circle, another parameter
    curves = [f"""<Geometry type="Nurbs" id="0"><Basis type="NurbsBasis"><Basis type="BSplineBasis">
<KnotVector degree="2">0 0 0 1 1 1</KnotVector></Basis><weights>{' '.join(map(repr, w.tolist()))}</weights></Basis>
<coefs geoDim="2">1 0 1 1 0 1</coefs></Geometry>""",
              """<Geometry type="BSpline" id="1"><Basis type="BSplineBasis"><KnotVector degree="1">0 0 1 1</KnotVector>
</Basis><coefs geoDim="2">0 1 0 0</coefs></Geometry>""",
              """<Geometry type="BSpline" id="2"><Basis type="BSplineBasis"><KnotVector degree="1">0 0 1 1</KnotVector>
</Basis><coefs geoDim="2">0 0 0.5 0</coefs></Geometry>""",
              """<Geometry type="BSpline" id="3"><Basis type="BSplineBasis"><KnotVector degree="1">0 0 1 1</KnotVector>
</Basis><coefs geoDim="2">0.5 0 1 0</coefs></Geometry>"""]
    path = tmp_path / "sector.xml"
    path.write_text("<xml>" + "".join(curves) + "</xml>")
    B = load_boundary(path)
    arc = B.segments[0]
    assert arc.weights[0] == arc.weights[-1] == 1 and radial_error(arc) <= 1e-15
    assert "brought to 1" in B.meta["notes"][0] and "read exactly" in B.meta["notes"][0]
    assert B.area == pytest.approx(math.pi / 4, rel=1e-14)
    approx = Boundary.from_file(path, rel_tol_nurbs=1e-4)  # the old reading, on request
    assert not approx.rational and 0 < approx.meta["approximations"][0]["max_error"] <= 1e-4 * math.sqrt(2)
    out = tmp_path / "back.xml"
    write_boundary(out, B)
    again = load_boundary(out)
    assert again.rational and np.allclose(again.segments[0](S_DENSE), arc(S_DENSE), rtol=0, atol=1e-15)


def test_bad_weights_are_one_line():
    with pytest.raises(BoundaryError, match="weights must be finite and positive"):
        Segment.make(2, [0, 0, 0, 1, 1, 1], [[1, 0], [1, 1], [0, 1]], weights=[1, 0, 1])
    with pytest.raises(BoundaryError, match="2 weights for 3 control points"):
        Segment.make(2, [0, 0, 0, 1, 1, 1], [[1, 0], [1, 1], [0, 1]], weights=[1, 1])


def test_nurbs_patches_need_a_larger_kernel_and_say_so():
    from paramopt.errors import SpaceError
    from paramopt.geometry.limits import kernel_bytes, max_control_points
    from paramopt.geometry.spaces import choose_space

    B = load_boundary("plate_with_hole")
    assert max_control_points(2, 8) < max_control_points(2) and kernel_bytes(2, 24, per_span=8) <= 1 << 30
    with pytest.raises(SpaceError, match=r"NURBS patch kernel \(8 Gauss points per span\).*at most 24"):
        choose_space(B.segments, n_ctrl=30)
    assert choose_space(B.segments, n_ctrl=24).space.n + 1 == 24
    polygon = [s for s in B.segments if not s.rational]
    assert choose_space(polygon, n_ctrl=30).space.n + 1 == 30  # B-spline segments: the B-spline kernel's limit
