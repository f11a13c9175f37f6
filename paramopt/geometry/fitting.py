"""Boundary segments from what users have: corner points, point lists, NURBS curves.

* :func:`line_segment`: a straight segment as a B-spline of any degree and
  number of control points, parameterised proportionally to arc length (the
  control points at the Greville abscissae, which reproduce linear functions
  exactly).
* :func:`fit_points`: a least-squares B-spline through a list of points,
  parameterised by chord length, both end points kept (so consecutive
  segments still meet), with the largest distance of a point from the curve.
* :func:`rational_to_bspline`: a NURBS curve approximated by a non-rational
  B-spline of the same degree (least squares at Gauss points, end points
  kept), its knot spans halved until the error is below a tolerance; the
  error is returned.  A NURBS curve with equal weights is a B-spline and comes
  back exact.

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


def _fit(space, x, Y, w=None):
    """Least-squares control points in ``space`` of the values ``Y`` at ``x``
    (weights ``w``), the first and last control point fixed to ``Y[0]``, ``Y[-1]``."""
    B = space.basis(x)
    C = np.empty((space.n + 1, 2))
    C[0], C[-1] = Y[0], Y[-1]
    rhs = Y - np.outer(B[:, 0], C[0]) - np.outer(B[:, -1], C[-1])
    if space.n > 1:
        sw = np.ones(len(x)) if w is None else np.sqrt(w)
        C[1:-1] = np.linalg.lstsq(B[:, 1:-1] * sw[:, None], rhs * sw[:, None], rcond=None)[0]
    return C


def fit_points(points, degree=3, n_ctrl=6, where="segment"):
    """``(Segment, error)``: least-squares fit of ``points`` (m, 2), chord
    length parameter, end points kept; ``error`` the largest distance from a
    point to the curve at its parameter."""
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
        raise BoundaryError(f"{where}: {n_ctrl} control points are too few for degree {degree}")
    if len(P) < n_ctrl:
        raise BoundaryError(f"{where}: {len(P)} points cannot determine {n_ctrl} control points; "
                            f"give more points or fewer control points (at most {len(P)})")
    chord = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))]
    x = chord / chord[-1]
    space = SplineSpace.uniform(degree, n_ctrl)
    C = _fit(space, x, P)
    seg = Segment(degree, space.t.copy(), C)
    return seg, float(np.max(np.linalg.norm(seg(x) - P, axis=1)))


def rational_curve(degree, knots, ctrl, weights):
    """The NURBS curve as a function ``s -> (len(s), 2)`` (homogeneous form)."""
    w = np.asarray(weights, dtype=float)
    num = BSpline(np.asarray(knots, dtype=float), np.asarray(ctrl, dtype=float) * w[:, None], degree)
    den = BSpline(np.asarray(knots, dtype=float), w, degree)
    return lambda s: num(s) / den(s)[:, None]


def approximate(f, degree, inner, tol, where="curve", what="curve"):
    """``(Segment, error)``: a B-spline of ``degree`` approximating the curve
    ``f`` on [0, 1] (a function ``s -> (len(s), 2)``): least squares at Gauss
    points with the end points kept, starting from the interior knots
    ``inner`` and halving every knot span until the largest distance at equal
    parameters (sampled) is at most ``tol``."""
    inner = list(inner)
    check = np.linspace(0, 1, 2049)
    xg, wg = np.polynomial.legendre.leggauss(degree + 4)
    halvings, err = 0, float("inf")
    for halvings in range(MAX_HALVINGS + 1):
        if len(inner) + degree + 1 > MAX_CONTROL_POINTS:
            break  # the next space would be too large: give up as after the last halving
        space = SplineSpace(degree, tuple([0.0] * (degree + 1) + sorted(inner) + [1.0] * (degree + 1)))
        br = space.breaks
        x = np.concatenate([(a + b) / 2 + (b - a) / 2 * xg for a, b in zip(br[:-1], br[1:])])
        w = np.concatenate([(b - a) / 2 * wg for a, b in zip(br[:-1], br[1:])])
        x, w = np.r_[0.0, x, 1.0], np.r_[0.0, w, 0.0]
        seg = Segment(degree, space.t.copy(), _fit(space, x, f(x), w))
        err = float(np.max(np.linalg.norm(seg(check) - f(check), axis=1)))
        if err <= tol:
            return seg, err
        inner += [(a + b) / 2 for a, b in zip(br[:-1], br[1:])]
    raise BoundaryError(f"{where}: with its knot spans halved {halvings} times, the B-spline approximation of "
                        f"this {what} is still {err:.3g} off (tolerance {tol:.3g}); convert it to a B-spline "
                        "first or accept a larger tolerance")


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
    return approximate(f, degree, base.knots[degree + 1:-degree - 1], tol, where, "NURBS curve")
