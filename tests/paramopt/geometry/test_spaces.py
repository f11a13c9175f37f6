"""The patches' spline space: visible, never bilinear, closed under t -> 1 - t,
and any knot vectors of the segments (non-symmetric, non-uniform, per segment) handled exactly."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from paramopt.errors import SpaceError
from paramopt.geometry.boundary import Boundary, from_control_points
from paramopt.geometry.resolve import load_boundary
from paramopt.geometry.segments import Segment
from paramopt.geometry.spaces import (
    choose_space,
    default_space,
    is_symmetric,
    symmetric_closure,
)
from paramopt.geometry.spline import SplineSpace
from paramopt.solver.problem import Problem

L_CORNERS = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]


def l_shape_lines():
    return from_control_points([np.array([L_CORNERS[k], L_CORNERS[(k + 1) % 6]], float) for k in range(6)])


def test_straight_segments_never_give_bilinear_patches():
    B = l_shape_lines()
    assert all(s.degree == 1 for s in B.segments)
    choice = choose_space(B.segments)
    assert choice.space == SplineSpace.uniform(2, 5) and "never bilinear" in choice.how
    P = Problem.of(B)
    assert P.space.degree == 2 and P.space.n + 1 == 5 and P.space_report.exact
    assert choose_space(B.segments, degree=3).space == SplineSpace.uniform(3, 5)
    assert choose_space(B.segments, n_ctrl=7).space == SplineSpace.uniform(2, 7)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(st.floats(0.01, 0.99), max_size=3), min_size=2, max_size=4), st.integers(1, 3))
def test_default_space_contains_every_segment_and_is_symmetric(knots_per_segment, degree):
    # segments of different degrees and arbitrary (non-symmetric) interior knots
    segs = []
    for k, inner in enumerate(knots_per_segment):
        d = 1 + (degree + k) % 3
        inner = sorted(set(round(x, 3) for x in inner))
        t = [0.0] * (d + 1) + inner + [1.0] * (d + 1)
        segs.append(Segment.make(d, t, np.zeros((len(t) - d - 1, 2))))
    space = default_space(segs)
    assert is_symmetric(space) and space.degree >= 2
    assert all(s.lies_in(space) for s in segs)
    # and it is the smallest: removing any interior knot loses a segment or the symmetry
    t = list(space.knots)
    D = space.degree
    for i in range(D + 1, len(t) - D - 1):
        smaller = SplineSpace(D, tuple(t[:i] + t[i + 1:]))
        assert not is_symmetric(smaller) or not all(s.lies_in(smaller) for s in segs)


def test_symmetric_closure_adds_the_mirror_knots():
    space = SplineSpace(3, (0, 0, 0, 0, 0.2, 0.2, 0.7, 1, 1, 1, 1))
    closed = symmetric_closure(space)
    assert is_symmetric(closed) and not is_symmetric(space)
    inner = closed.knots[4:-4]
    assert np.allclose(inner, [0.2, 0.2, 0.3, 0.7, 0.8, 0.8])
    choice = choose_space([], space=space)
    assert choice.space == closed and "closed under reversal" in choice.how
    assert choose_space([], space=SplineSpace.uniform(2, 6)).how == "given"


def test_choose_space_refuses_nonsense():
    segs = l_shape_lines().segments
    with pytest.raises(SpaceError, match="too few for degree 3"):
        choose_space(segs, degree=3, n_ctrl=3)
    with pytest.raises(SpaceError, match="not both"):
        choose_space(segs, space=SplineSpace.uniform(2, 5), degree=2)


def refined_hexagon():
    """The hexagon with knots inserted (Boehm): the same curves, non-uniform,
    non-symmetric knot vectors that differ per segment."""
    H = load_boundary("hexagon")
    inserts = [(0.2,), (), (0.8,), (0.2,), (), (0.8,)]
    segs = []
    for s, xs in zip(H.segments, inserts):
        for x in xs:
            s = s.insert_knot(x)
        segs.append(s)
    return H, Boundary(segs, meta=H.meta)


def test_knot_insertion_keeps_the_curves_and_gives_a_nested_space():
    H, R = refined_hexagon()
    x = np.linspace(0, 1, 101)
    for a, b in zip(H.segments, R.segments):
        assert np.allclose(a(x), b(x), atol=1e-13)
    assert not R.in_common_space and not is_symmetric(R.segments[0].space())
    P, Q = Problem.of(H), Problem.of(R)
    assert is_symmetric(Q.space) and Q.space.n > P.space.n
    assert Q.space_report.exact and Q.space_report.max_error < 1e-12
    # the original space is contained in the refined one (nested), so the refined problem can only do better
    orig = P.boundary.segments[0]
    assert orig.lies_in(Q.space)
