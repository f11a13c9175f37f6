"""Which spline space the patches use (§3.1): a choice the user always sees.

All patches share one degree and one knot vector in both directions, and the
b segments must lie in that space.  :func:`choose_space` makes the choice
from what the user gave and says in words how it was made (the words go to
``paramopt check``, the solve's first line and ``result.json``):

* nothing: :func:`default_space`, the smallest space containing every
  segment (the largest degree; at every knot the largest multiplicity after
  degree elevation), closed under reversal, at least quadratic;
* a degree ``D`` only: the default space elevated to degree ``D`` (every
  knot's multiplicity raised by the elevation, so the segments stay exact);
* a number of control points ``N`` per side (with the degree ``D`` or the
  default's): clamped uniform knots, the segments fitted by least squares
  where they do not lie in it (the error is reported per segment);
* a :class:`SplineSpace`: taken as it is, closed under reversal.

Closure under reversal: two patches meeting at an interface run along it in
opposite directions (eq. (4)), so a side is also read with ``t -> 1 - t``;
the control points of a side can be reversed only if the knot vector is
symmetric, ``t = 1 - reversed(t)``.  A non-symmetric knot vector (a CAD
curve's, or different knots per segment) is therefore closed by adding the
mirror image of every knot; this is a refinement, so every segment of the
original space is still represented exactly (by knot insertion).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SpaceError
from .limits import MAX_DEGREE, check_patch_space
from .rational import rational_points
from .segments import KNOT_TOL, knot_multiplicities
from .spline import SplineSpace

MIN_DEGREE = 2  # the patches are at least quadratic unless a space is given
MIN_CTRL = 5  # control points per side for straight segments given with degree 1 (the paper's 5)


@dataclass(frozen=True)
class SpaceChoice:
    """The chosen ``space`` and ``how`` it was chosen, in words."""

    space: SplineSpace
    how: str

    def as_dict(self):
        s = self.space
        return {"degree": s.degree, "control_points_per_side": s.n + 1,
                "knots": [float(x) for x in s.knots], "chosen": self.how}


def _merge(mult, x, m, D):
    y = next((y for y in mult if abs(y - x) <= KNOT_TOL), x)
    mult[y] = min(D, max(mult.get(y, 0), m))


def _space(D, mult):
    inner = sorted(x for x, m in mult.items() for _ in range(m))
    return SplineSpace(D, tuple([0.0] * (D + 1) + inner + [1.0] * (D + 1)))


def symmetric_closure(space: SplineSpace) -> SplineSpace:
    """The smallest space containing ``space`` whose knot vector is symmetric
    (``t = 1 - reversed(t)``): every interior knot ``x`` also at ``1 - x`` with
    the larger of the two multiplicities."""
    D, mult = space.degree, {}
    for mirror in (False, True):  # the given knots first, so their values are kept
        for x, m in knot_multiplicities(space.t, D).items():
            _merge(mult, 1.0 - x if mirror else x, m, D)
    return _space(D, mult)


def is_symmetric(space: SplineSpace) -> bool:
    t = space.t
    return bool(np.allclose(t, 1.0 - t[::-1], rtol=0, atol=KNOT_TOL))


def _straight(segments):
    """Are all segments below :data:`MIN_DEGREE` and without interior knots (straight lines)?"""
    return all(s.degree < MIN_DEGREE and len(s.knots) == 2 * s.degree + 2 for s in segments)


def default_space(segments, degree=None) -> SplineSpace:
    """The smallest space of degree ``>= max(degree, MIN_DEGREE)`` containing
    every segment, closed under reversal (see the module docstring); for
    straight segments of degree 1 without interior knots the paper's degree 2
    with :data:`MIN_CTRL` control points per side."""
    if degree is None and _straight(segments):
        return SplineSpace.uniform(MIN_DEGREE, MIN_CTRL)
    D = max(max(s.degree for s in segments), MIN_DEGREE, degree or 0)
    mult = {}
    for s in segments:
        for x, m in knot_multiplicities(s.knots, s.degree).items():
            _merge(mult, x, m + D - s.degree, D)
    return symmetric_closure(_space(D, mult))


def choose_space(segments, space=None, degree=None, n_ctrl=None) -> SpaceChoice:
    """The patches' space from what the user gave (see the module docstring),
    within the limits of :func:`~paramopt.geometry.limits.check_patch_space`
    (checked before any array is built)."""
    if degree is not None and degree > MAX_DEGREE:
        check_patch_space(degree, degree + 1)
    choice = _choose(segments, space, degree, n_ctrl)
    s = choice.space
    rational = any(getattr(seg, "rational", False) for seg in segments or ())  # NURBS patches: a larger rule
    check_patch_space(s.degree, s.n + 1, len(s.breaks) - 1, rational_points(s.degree) if rational else None)
    return choice


def _choose(segments, space, degree, n_ctrl):
    if space is not None:
        if degree is not None or n_ctrl is not None:
            raise SpaceError("give either a spline space or a degree and a number of control points, not both")
        if is_symmetric(space):
            return SpaceChoice(space, "given")
        closed = symmetric_closure(space)
        return SpaceChoice(closed, f"given ({space.n + 1} control points per side), closed under reversal "
                                   f"t -> 1 - t (eq. (4)): {closed.n + 1} control points per side")
    if degree is not None and degree < 1:
        raise SpaceError(f"degree {degree}: need degree >= 1")
    if n_ctrl is not None:
        base = default_space(segments)
        D = degree if degree is not None else base.degree
        if n_ctrl < D + 1:
            raise SpaceError(f"{n_ctrl} control points per side are too few for degree {D}: need at least {D + 1}")
        check_patch_space(D, n_ctrl)
        return SpaceChoice(SplineSpace.uniform(D, n_ctrl),
                           f"degree {D}" + (" (given)" if degree is not None else " (the segments')")
                           + f", {n_ctrl} control points per side (given), uniform knots")
    if degree is not None:
        D0 = max(s.degree for s in segments)
        if _straight(segments):
            n = max(MIN_CTRL, degree + 1)
            return SpaceChoice(SplineSpace.uniform(degree, n), f"degree {degree} (given) with {n} control points "
                                                               "per side (straight segments), uniform knots")
        if degree < D0:
            base = default_space(segments)
            n = max(base.n + 1, degree + 1)
            return SpaceChoice(SplineSpace.uniform(degree, n),
                               f"degree {degree} (given, below the segments' degree {D0}: they are fitted by "
                               f"least squares), {n} control points per side, uniform knots")
        return SpaceChoice(default_space(segments, degree),
                           f"degree {degree} (given): the segments' knots with multiplicities raised by the "
                           "degree elevation, closed under reversal")
    if _straight(segments):
        how = (f"default for straight segments: degree {MIN_DEGREE} with the paper's {MIN_CTRL} control points "
               "per side (never bilinear)")
    else:
        how = "default: the smallest space containing every segment, closed under reversal t -> 1 - t"
    return SpaceChoice(default_space(segments), how)


def segment_in_space(s, space):
    """``(segment, method)``: the segment ``s`` in ``space`` (§3.1) and how it got
    there: ``"unchanged"``, ``"knot insertion"`` (Boehm, exact),
    ``"degree elevation"`` (exact: the space contains the segment's) or
    ``"least squares"`` (end points and end tangent directions kept,
    :func:`~paramopt.geometry.fitting.projected`); NURBS weights travel along."""
    from .fitting import projected
    from .segments import Segment

    w = None if s.weights is None else s.weights.copy()
    if s.degree == space.degree and len(s.knots) == len(space.t) and \
            np.allclose(s.knots, space.t, rtol=0, atol=KNOT_TOL):
        return Segment(s.degree, space.t.copy(), s.ctrl.copy(), w), "unchanged"
    if s.lies_in(space) and s.degree == space.degree:
        new, have = s, knot_multiplicities(s.knots, s.degree)
        for x in space.t[space.degree + 1:-space.degree - 1]:
            y = next((y for y in have if abs(y - x) <= KNOT_TOL), None)
            if y is not None and have[y] > 0:
                have[y] -= 1
            else:
                new = new.insert_knot(x)
        return Segment(new.degree, space.t.copy(), new.ctrl, new.weights), "knot insertion"
    return projected(s, space), ("degree elevation" if s.lies_in(space) else "least squares")
