"""One boundary segment, a B-spline or NURBS curve, and bringing segments into one spline space (§3.1).

A :class:`Segment` is a clamped B-spline curve on [0, 1], or a NURBS curve
with fixed positive ``weights`` in standard form (end weights 1,
:func:`~paramopt.geometry.rational.standard_form`); knot insertion (Boehm)
and projection onto a larger space are exact where the target space contains
the segment's space, else a least-squares fit with the end points kept
(:class:`SpaceReport` records the method and the error per segment).  For a
NURBS curve they act on its homogeneous form ``(w P, w)``
(:mod:`paramopt.geometry.rational`), so they are exact on the same terms.
Used by :class:`paramopt.geometry.boundary.Boundary`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
from scipy.interpolate import BSpline

from pagenum.io.limits import MAX_INT_DIGITS, excerpt

from ..errors import BoundaryError
from .limits import COORDINATE_LIMIT, MAX_CONTROL_POINTS, coordinate_message, coordinate_problem
from .rational import check_weights, curve_derivative, equal_weights, standard_form
from .spline import SplineSpace

SAMPLES_PER_SPAN = 32  # polyline points per knot span for the intersection test
KNOT_TOL = 1e-12


def check_points(P, where, what="control point", limit=COORDINATE_LIMIT):
    """Raise :class:`BoundaryError` naming the first point of ``P`` (m, 2) with a
    coordinate that is not finite or out of range (:mod:`paramopt.geometry.limits`);
    points are numbered from 0, as in the file."""
    bad = coordinate_problem(P, limit)
    if bad is not None:
        (i, *j), value = bad
        axis = "xy"[j[0]] if j else "coordinate"
        if not np.isfinite(value):
            raise BoundaryError(f"{where}: {what} {i} is not finite ({axis} = {value}); fix the data")
        raise BoundaryError(f"{where}: {what} {i}: {axis} {coordinate_message(value, limit)}")


def parse_knot(k):
    """A knot given as a number or a string: a decimal (``"0.25"``, ``"1e-3"``)
    or an exact fraction of whole numbers (``"1/3"``, at most
    :data:`~pagenum.io.limits.MAX_INT_DIGITS` digits each); a
    :class:`ValueError` naming it where it is not a finite number."""
    try:
        if isinstance(k, str) and "/" in k:
            num, den = (part.strip() for part in k.split("/", 1))
            if max(len(num), len(den)) > MAX_INT_DIGITS:
                raise ValueError
            x = float(Fraction(int(num), int(den)))
        else:  # float() rounds a decimal exactly as Fraction would, and never expands 1e-999999999
            x = float(k.strip()) if isinstance(k, str) else float(k)
    except (ValueError, ZeroDivisionError, OverflowError, TypeError):
        raise ValueError(f"{excerpt(k, 30)} is not a finite number or fraction") from None
    if not np.isfinite(x):
        raise ValueError(f"{excerpt(k, 30)} is not a finite number")
    return x


def _knot(i, k, where):
    try:
        return parse_knot(k)
    except ValueError as exc:
        raise BoundaryError(f"{where}: knot {i}: {exc}") from None


@dataclass(frozen=True, eq=False)
class Segment:
    """One B-spline curve: ``degree``, clamped ``knots`` on [0, 1], ``ctrl`` (m, 2);
    a NURBS curve if ``weights`` (m,) is given (positive, end weights 1), else None."""

    degree: int
    knots: np.ndarray
    ctrl: np.ndarray
    weights: np.ndarray | None = None

    rational = property(lambda self: self.weights is not None)

    @classmethod
    def make(cls, degree, knots, ctrl, where="segment", weights=None):
        """Check and normalise the parameter domain to [0, 1]; ``weights``: a
        NURBS curve, brought to standard form (equal weights: a B-spline)."""
        try:
            P = np.asarray(ctrl, dtype=float)
        except (ValueError, TypeError, OverflowError):
            raise BoundaryError(f"{where}: control points must be an (m, 2) array of numbers") from None
        if P.ndim != 2 or P.shape[1] != 2:
            raise BoundaryError(f"{where}: control points must be an (m, 2) array, got shape {P.shape}")
        if len(P) > MAX_CONTROL_POINTS:
            raise BoundaryError(f"{where}: {len(P)} control points; at most {MAX_CONTROL_POINTS} per segment are "
                                "accepted (split the segment or fit it with fewer)")
        check_points(P, where)
        d = int(degree)
        t = np.array([_knot(i, k, where) for i, k in enumerate(knots)])
        if d < 1 or len(t) != len(P) + d + 1:
            raise BoundaryError(f"{where}: degree {d} with {len(P)} control points needs {len(P) + d + 1} "
                                f"knots, got {len(t)}")
        if not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0) or t[-1] <= t[0]:
            raise BoundaryError(f"{where}: the knot vector must be finite and non-decreasing: {t.tolist()}")
        if np.any(t[:d + 1] != t[0]) or np.any(t[-d - 1:] != t[-1]):
            raise BoundaryError(f"{where}: the knot vector must be clamped (end knots repeated {d + 1} times)")
        inner, mult = np.unique(t[d + 1:-d - 1], return_counts=True)
        if np.any((inner <= t[0]) | (inner >= t[-1])):
            raise BoundaryError(f"{where}: an end knot is repeated more than d+1 = {d + 1} times (a basis function "
                                "would vanish); give each end knot exactly d+1 times")
        if np.any(mult > d):
            raise BoundaryError(f"{where}: knot {inner[mult > d][0]} has multiplicity > degree {d} "
                                "(the curve would be discontinuous); split it into two segments")
        t = (t - t[0]) / (t[-1] - t[0])
        t[:d + 1], t[-d - 1:] = 0.0, 1.0
        if weights is None:
            return cls(d, t, P)
        w = check_weights(weights, len(P), where)
        if equal_weights(w):
            return cls(d, t, P)
        t, w = standard_form(d, t, w)
        return cls(d, t, P, w)

    def __call__(self, s, nu=0):
        if self.weights is not None:
            return curve_derivative(self.degree, self.knots, self.ctrl, self.weights, s, nu)
        return BSpline(self.knots, self.ctrl, self.degree)(np.asarray(s, dtype=float), nu)

    def homogeneous(self):
        """``(w P, w)`` as an array (m, 3) (a B-spline: weights 1)."""
        w = np.ones(len(self.ctrl)) if self.weights is None else self.weights
        return np.column_stack([self.ctrl * w[:, None], w])

    @classmethod
    def from_homogeneous(cls, degree, knots, H, where="segment"):
        """The segment of the homogeneous control points ``H`` (m, 3); a
        :class:`BoundaryError` where a weight is not positive."""
        w = H[:, 2]
        if not np.all(w > 0):
            raise BoundaryError(f"{where}: a weight of the fitted NURBS curve is not positive ({float(w.min()):.3g}); "
                                "choose a spline space that contains the curve (more knots, or its own degree)")
        return cls(degree, knots, H[:, :2] / w[:, None], w.copy())

    breaks = property(lambda self: np.unique(self.knots))

    def samples(self, per_span=SAMPLES_PER_SPAN):
        x = np.concatenate([np.linspace(a, b, per_span, endpoint=False)
                            for a, b in zip(self.breaks[:-1], self.breaks[1:])] + [[1.0]])
        return self(x)

    def reversed(self):
        w = None if self.weights is None else self.weights[::-1].copy()
        return Segment(self.degree, (1.0 - self.knots)[::-1].copy(), self.ctrl[::-1].copy(), w)

    def insert_knot(self, x):
        """Boehm's algorithm: the same curve with the knot ``x`` inserted once
        (a NURBS curve: on its homogeneous form, exact)."""
        t, d = self.knots, self.degree
        P = self.ctrl if self.weights is None else self.homogeneous()
        k = int(np.searchsorted(t, x, side="right")) - 1  # t[k] <= x < t[k+1]
        Q = np.empty((len(P) + 1, P.shape[1]))
        Q[:k - d + 1] = P[:k - d + 1]
        for i in range(k - d + 1, k + 1):
            a = (x - t[i]) / (t[i + d] - t[i])
            Q[i] = (1 - a) * P[i - 1] + a * P[i]
        Q[k + 1:] = P[k:]
        if self.weights is None:
            return Segment(d, np.insert(t, k + 1, x), Q)
        return Segment(d, np.insert(t, k + 1, x), Q[:, :2] / Q[:, 2:], Q[:, 2].copy())

    def space(self):
        return SplineSpace(self.degree, tuple(self.knots.tolist()))

    def lies_in(self, space) -> bool:
        """Does ``space`` contain this segment's spline space (degree and smoothness)?"""
        D, target = space.degree, knot_multiplicities(space.t, space.degree)
        if D < self.degree:
            return False
        need = {x: m + D - self.degree for x, m in knot_multiplicities(self.knots, self.degree).items()}
        return all(sum(m for y, m in target.items() if abs(y - x) <= KNOT_TOL) >= m for x, m in need.items())

    def projected(self, space) -> "Segment":
        """Least-squares fit of this segment in ``space`` with both end points
        kept (exact up to rounding when ``space`` contains the segment's space);
        a NURBS curve is fitted in homogeneous coordinates (the weights too)."""
        br = np.union1d(self.breaks, space.breaks)
        xg, _ = np.polynomial.legendre.leggauss(2 * space.degree + 2)
        x = np.concatenate([(a + b) / 2 + (b - a) / 2 * xg for a, b in zip(br[:-1], br[1:])])
        if self.weights is None:
            B, Y, ends = space.basis(x), self(x), self.ctrl
        else:
            B, Y, ends = space.basis(x), BSpline(self.knots, self.homogeneous(), self.degree)(x), self.homogeneous()
        C = np.empty((space.n + 1, Y.shape[1]))
        C[0], C[-1] = ends[0], ends[-1]
        rhs = Y - np.outer(B[:, 0], C[0]) - np.outer(B[:, -1], C[-1])
        C[1:-1] = np.linalg.lstsq(B[:, 1:-1], rhs, rcond=None)[0]
        if self.weights is None:
            return Segment(space.degree, space.t.copy(), C)
        return Segment.from_homogeneous(space.degree, space.t.copy(), C)

    def max_deviation(self, other, per_span=64) -> float:
        """Largest distance between this curve and ``other`` at equal parameters (sampled)."""
        br = np.union1d(self.breaks, other.breaks)
        x = np.concatenate([np.linspace(s, e, per_span) for s, e in zip(br[:-1], br[1:])])
        return float(np.max(np.linalg.norm(self(x) - other(x), axis=1)))


def knot_multiplicities(t, d) -> dict:
    """``{interior knot: multiplicity}`` of a clamped knot vector of degree ``d``."""
    inner, mult = np.unique(np.asarray(t)[d + 1:-d - 1], return_counts=True)
    return dict(zip(inner.tolist(), mult.tolist()))


@dataclass
class SpaceReport:
    """What :meth:`Boundary.to_common_space` did, one entry per segment:
    ``method`` ('unchanged', 'knot insertion', 'degree elevation',
    'least squares') and ``max_error`` (max parametric deviation, sampled)."""

    space: SplineSpace
    entries: list = field(default_factory=list)

    exact = property(lambda self: all(e["method"] != "least squares" for e in self.entries))
    max_error = property(lambda self: max((e["max_error"] for e in self.entries), default=0.0))

    def __str__(self):
        lines = [f"common space: degree {self.space.degree}, {self.space.n + 1} control points, "
                 f"knots {np.round(self.space.t, 6).tolist()}"]
        lines += [f"  segment {e['segment']}: {e['method']}, max error {e['max_error']:.3g}" for e in self.entries]
        return "\n".join(lines)


