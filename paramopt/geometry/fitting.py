"""Boundary segments from what users have: corner points, point lists, arcs, NURBS curves.

* :func:`line_segment`: a straight segment as a B-spline of any degree and
  number of control points, parameterised proportionally to arc length (the
  control points at the Greville abscissae, which reproduce linear functions
  exactly).
* :func:`fit_points`: a least-squares B-spline through a list of points,
  parameterised by chord length, both end points kept (so consecutive
  segments still meet), with the largest distance of a point from the curve.
* :func:`approximate`: a curve given as a function (an SVG arc, a NURBS
  curve) approximated by a B-spline, its knot spans halved until the error is
  below a tolerance; :func:`rational_to_bspline` for a NURBS curve (equal
  weights: exact).
* :func:`projected`: a segment brought into another space by least squares.

Each fit keeps the end points, and where end tangent directions are given
(``tangents=(t0, t1)``, either may be None) it keeps them *exactly*: the
second control point is ``C_0 + a t0`` and the last but one ``C_n - b t1``
with ``a, b > 0`` among the unknowns of the least-squares problem, so the
end tangent of the B-spline (parallel to ``C_1 - C_0``) has the given
direction up to the rounding of one addition.  A G1 joint (§2.1: interior
angle pi, non-convex) therefore stays one after the fit.
:func:`end_direction` is the one implementation of a segment's end tangent
direction; :func:`estimate_tangent` estimates one from points.

Each returns a :class:`~paramopt.geometry.segments.Segment` and an error (a
length, in the units of the input).
"""
from __future__ import annotations

import numpy as np
from scipy.interpolate import BSpline

from ..errors import BoundaryError
from .limits import MAX_CONTROL_POINTS
from .segments import Segment
from .spline import SplineSpace

MAX_HALVINGS = 8  # rational_to_bspline: at most 2^8 times the spans of the given curve


def greville(space: SplineSpace):
    """The Greville abscissae: ``sum_i g_i N_i(t) = t``."""
    t, d = space.t, space.degree
    return np.array([t[i + 1:i + d + 1].mean() for i in range(space.n + 1)])


def line_segment(a, b, degree=2, n_ctrl=5) -> Segment:
    """The straight segment from ``a`` to ``b`` in the uniform space of
    ``degree`` with ``n_ctrl`` control points (arc-length parameterisation)."""
    space = SplineSpace.uniform(degree, n_ctrl)
    g = greville(space)[:, None]
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return Segment(degree, space.t.copy(), (1 - g) * a + g * b)


def end_direction(ctrl, at_end, tol=0.0):
    """Unit tangent (direction of travel) at the start or end of a clamped
    B-spline with control points ``ctrl``: parallel to the first control point
    difference longer than ``tol`` (also where the derivative vanishes);
    None if all control points coincide."""
    P = ctrl[::-1] if at_end else ctrl
    for Q in P[1:]:
        v = Q - P[0]
        n = float(np.hypot(*v))
        if n > tol:
            return -v / n if at_end else v / n
    return None


def estimate_tangent(points, at_end, count=5):
    """The direction of travel at the first (or last) of ``points`` (m, 2):
    the derivative of the polynomial through the ``count`` points there
    (chord length parameter; degree ``count - 1``, a line through two points).
    On points of a circle 3.4 units apart (radius 20.6) it is 0.003 degrees
    off, against 0.6 degrees for a least-squares quadratic."""
    P = np.asarray(points, dtype=float)
    P = (P[::-1] if at_end else P)[:count]
    chord = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))]
    chord = chord / chord[-1]
    deg = len(P) - 1
    d = np.array([np.polyder(np.polyfit(chord, P[:, i], deg))[-1] for i in range(2)])
    d = d / np.hypot(*d)
    return -d if at_end else d


def _unit(t, where):
    if t is None:
        return None
    t = np.asarray(t, dtype=float)
    n = float(np.hypot(*t)) if t.shape == (2,) else 0.0
    if not (np.isfinite(n) and n > 0):
        raise BoundaryError(f"{where}: a tangent direction must be a non-zero (x, y), got {t.tolist()}")
    return t / n


def _fit(space, x, Y, w=None, tangents=(None, None), where="curve"):
    """Least-squares control points in ``space`` of the values ``Y`` at ``x``
    (weights ``w``), the first and last control point fixed to ``Y[0]``,
    ``Y[-1]``, and the end tangent directions fixed where ``tangents`` gives
    them (see the module docstring)."""
    B = space.basis(x)
    n = space.n
    t0, t1 = (_unit(t, where) for t in tangents)
    if (t0 is not None or t1 is not None) and n < (3 if t0 is not None and t1 is not None else 2):
        raise BoundaryError(f"{where}: {n + 1} control points cannot keep both end tangents; give at least "
                            f"{4 if t0 is not None and t1 is not None else 3} (--ctrl N, or --fit K=N for this "
                            "segment)")
    C = np.zeros((n + 1, 2))
    C[0], C[-1] = Y[0], Y[-1]
    lo, hi = (2 if t0 is not None else 1), (n - 2 if t1 is not None else n - 1)
    known = np.outer(B[:, 0], C[0]) + np.outer(B[:, n], C[n])
    cols = []  # the unknowns: a, b, then x and y of the free control points
    if t0 is not None:
        known += np.outer(B[:, 1], C[0])
        cols.append(np.r_[B[:, 1] * t0[0], B[:, 1] * t0[1]])
    if t1 is not None:
        known += np.outer(B[:, n - 1], C[n])
        cols.append(np.r_[-B[:, n - 1] * t1[0], -B[:, n - 1] * t1[1]])
    zero = np.zeros(len(x))
    for i in range(lo, hi + 1):
        cols += [np.r_[B[:, i], zero], np.r_[zero, B[:, i]]]
    if cols:
        sw = np.sqrt(np.r_[w, w]) if w is not None else np.ones(2 * len(x))
        A = np.column_stack(cols) * sw[:, None]
        z = np.linalg.lstsq(A, (Y - known).T.reshape(-1) * sw, rcond=None)[0]
        k = 0
        if t0 is not None:
            C[1], k = C[0] + z[0] * t0, 1
            if not z[0] > 0:
                raise BoundaryError(f"{where}: the fit cannot keep the start tangent (it would turn back); "
                                    "give more control points (--ctrl N, or --fit K=N for this segment)")
        if t1 is not None:
            C[n - 1] = C[n] - z[k] * t1
            if not z[k] > 0:
                raise BoundaryError(f"{where}: the fit cannot keep the end tangent (it would turn back); "
                                    "give more control points (--ctrl N, or --fit K=N for this segment)")
            k += 1
        if hi >= lo:
            C[lo:hi + 1] = z[k:].reshape(-1, 2)
    return C


def fit_points(points, degree=3, n_ctrl=6, where="segment", tangents=(None, None)):
    """``(Segment, error)``: least-squares fit of ``points`` (m, 2), chord
    length parameter, end points kept (and the end tangent directions
    ``tangents``, where given); ``error`` the largest distance from a point
    to the curve at its parameter."""
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] != 2:
        raise BoundaryError(f"{where}: points must be an (m, 2) array, got shape {P.shape}")
    if not np.all(np.isfinite(P)):
        raise BoundaryError(f"{where}: a point is not finite")
    keep = np.r_[True, np.any(np.diff(P, axis=0) != 0, axis=1)]
    P = P[keep]  # repeated points carry no information about the parameter
    if len(P) < 2:
        raise BoundaryError(f"{where}: needs at least 2 distinct points, got {len(P)}")
    if n_ctrl < degree + 1:
        raise BoundaryError(f"{where}: {n_ctrl} control points are too few for degree {degree}; give at least "
                            f"{degree + 1} (--ctrl N, or --fit K=N for this segment)")
    if len(P) < n_ctrl:
        raise BoundaryError(f"{where}: {len(P)} points cannot determine {n_ctrl} control points; "
                            f"give more points or fewer control points (at most {len(P)}: --ctrl N for every "
                            "segment, or --fit K=N for this one)")
    chord = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))]
    x = chord / chord[-1]
    space = SplineSpace.uniform(degree, n_ctrl)
    C = _fit(space, x, P, tangents=tangents, where=where)
    seg = Segment(degree, space.t.copy(), C)
    return seg, float(np.max(np.linalg.norm(seg(x) - P, axis=1)))


def rational_curve(degree, knots, ctrl, weights):
    """The NURBS curve as a function ``s -> (len(s), 2)`` (homogeneous form)."""
    w = np.asarray(weights, dtype=float)
    num = BSpline(np.asarray(knots, dtype=float), np.asarray(ctrl, dtype=float) * w[:, None], degree)
    den = BSpline(np.asarray(knots, dtype=float), w, degree)
    return lambda s: num(s) / den(s)[:, None]


def _gauss_fit(f, space, tangents, where):
    """``(Segment, error)``: ``f`` fitted in ``space`` at Gauss points (end points and ``tangents`` kept),
    the error the largest distance at equal parameters, sampled."""
    xg, wg = np.polynomial.legendre.leggauss(space.degree + 4)
    br = space.breaks
    x = np.concatenate([(a + b) / 2 + (b - a) / 2 * xg for a, b in zip(br[:-1], br[1:])])
    w = np.concatenate([(b - a) / 2 * wg for a, b in zip(br[:-1], br[1:])])
    x, w = np.r_[0.0, x, 1.0], np.r_[0.0, w, 0.0]
    seg = Segment(space.degree, space.t.copy(), _fit(space, x, f(x), w, tangents, where))
    check = np.linspace(0, 1, 2049)
    return seg, float(np.max(np.linalg.norm(seg(check) - f(check), axis=1)))


def approximate(f, degree, inner, tol, where="curve", what="curve", tangents=(None, None), space=None):
    """``(Segment, error)``: a B-spline of ``degree`` approximating the curve
    ``f`` on [0, 1] (a function ``s -> (len(s), 2)``): least squares at Gauss
    points with the end points (and the end tangent directions ``tangents``,
    where given) kept, starting from the interior knots ``inner`` and halving
    every knot span until the largest distance at equal parameters (sampled)
    is at most ``tol``; in the one ``space`` if given (the user's choice of
    control points: no halving, the error whatever it is)."""
    if space is not None:
        return _gauss_fit(f, space, tangents, where)
    inner = list(inner)
    halvings, err = 0, float("inf")
    for halvings in range(MAX_HALVINGS + 1):
        if len(inner) + degree + 1 > MAX_CONTROL_POINTS:
            break  # the next space would be too large: give up as after the last halving
        space = SplineSpace(degree, tuple([0.0] * (degree + 1) + sorted(inner) + [1.0] * (degree + 1)))
        if space.n + 1 >= (4 if tangents[0] is not None and tangents[1] is not None else 3) or \
                all(t is None for t in tangents):
            seg, err = _gauss_fit(f, space, tangents, where)
            if err <= tol:
                return seg, err
        br = space.breaks
        inner += [(a + b) / 2 for a, b in zip(br[:-1], br[1:])]
    raise BoundaryError(f"{where}: with its knot spans halved {halvings} times, the B-spline approximation of "
                        f"this {what} is still {err:.3g} off (tolerance {tol:.3g}); convert it to a B-spline "
                        "first or accept a larger tolerance")


def projected(seg, space, keep_tangents=True):
    """``seg`` in ``space``: exact where the space contains the segment's
    (:meth:`Segment.lies_in`), else a least-squares fit at Gauss points with the
    end points and (``keep_tangents``) the end tangent directions kept."""
    if seg.lies_in(space) or not keep_tangents:
        return seg.projected(space)
    tangents = (end_direction(seg.ctrl, False), end_direction(seg.ctrl, True))
    br = np.union1d(seg.breaks, space.breaks)
    xg, wg = np.polynomial.legendre.leggauss(2 * space.degree + 2)
    x = np.concatenate([(a + b) / 2 + (b - a) / 2 * xg for a, b in zip(br[:-1], br[1:])])
    w = np.concatenate([(b - a) / 2 * wg for a, b in zip(br[:-1], br[1:])])
    x, w = np.r_[0.0, x, 1.0], np.r_[0.0, w, 0.0]
    try:
        C = _fit(space, x, seg(x), w, tangents)
    except BoundaryError:  # too few control points to keep them: the plain fit (its error is reported)
        return seg.projected(space)
    return Segment(space.degree, space.t.copy(), C)


def rational_to_bspline(degree, knots, ctrl, weights, tol, where="curve"):
    """``(Segment, error)``: the NURBS curve approximated by a B-spline of the
    same degree (:func:`approximate`, from the curve's own knots); ``tol`` is
    the largest accepted distance at equal parameters."""
    base = Segment.make(degree, knots, ctrl, where)  # checks the knots and control points
    w = np.asarray(weights, dtype=float)
    if w.shape != (len(base.ctrl),):
        raise BoundaryError(f"{where}: {w.size} weights for {len(base.ctrl)} control points")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise BoundaryError(f"{where}: the weights must be finite and positive, got {w.tolist()}")
    if np.allclose(w, w[0], rtol=1e-14, atol=0):
        return base, 0.0
    f = rational_curve(degree, base.knots, base.ctrl, w)
    tangents = (end_direction(base.ctrl, False), end_direction(base.ctrl, True))  # a NURBS curve's, w > 0
    return approximate(f, degree, base.knots[degree + 1:-degree - 1], tol, where, "NURBS curve", tangents)
