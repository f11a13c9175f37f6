"""The common spline space of the boundary segments and the patches (§3.1).

All segments and all patches share one degree ``d`` and one clamped knot
vector ``t`` on [0, 1]; a segment has ``n + 1`` control points, a patch
``(n + 1)^2``, stored as an array ``C[i, j, xy]`` with ``i`` along ``u`` and
``j`` along ``v``: ``g(u, v) = sum_ij N_i(u) N_j(v) C[i, j]``.

Patch sides, counter-clockwise around the parameter square (the patch lies
on their left), as curves with parameter ``s`` running 0 -> 1 in that
direction, and their control points:

======  ========  ==========================
side    where     control points, s = 0 -> 1
======  ========  ==========================
S (0)   v = 0     ``C[i, 0]``,     i = 0..n
E (1)   u = 1     ``C[n, i]``,     i = 0..n
N (2)   v = 1     ``C[n - i, n]``, i = 0..n
W (3)   u = 0     ``C[0, n - i]``, i = 0..n
======  ========  ==========================

A boundary segment runs counter-clockwise (domain on its left), so it equals
the side of its patch in the same direction; two patches meeting along sides
``s`` and ``m`` run along them in opposite directions, so their control
points pair up as ``side_s[i] = side_m[n - i]`` (one rule for the 16 cases of
eq. (4)).
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property

import numpy as np
from scipy.interpolate import BSpline

from ..errors import SpaceError
from .limits import MAX_CONTROL_POINTS

KNOT_GAP = 1e-12  # interior knots keep at least this distance from 0 and 1 (their reversal 1 - t must stay inside)


def side_indices(n, side):
    """``(i, j)`` index arrays of the control points of ``side`` (0..3 =
    S, E, N, W) of a patch, in counter-clockwise order."""
    r = np.arange(n + 1)
    full, zero = np.full(n + 1, n), np.zeros(n + 1, dtype=int)
    return [(r, zero), (full, r), (n - r, full), (zero, n - r)][side]


@dataclass(frozen=True)
class SplineSpace:
    """Degree ``d`` and clamped knot vector ``knots`` (floats) on [0, 1]:
    finite, non-decreasing, clamped, every interior knot of multiplicity at
    most ``d`` (the space is continuous) and at most
    :data:`~paramopt.geometry.limits.MAX_CONTROL_POINTS` control points;
    anything else raises :class:`~paramopt.errors.SpaceError`."""

    degree: int
    knots: tuple

    def __post_init__(self):
        d = self.degree
        if not isinstance(d, (int, np.integer)) or isinstance(d, bool) or d < 1:
            raise SpaceError(f"degree {d!r}: need a whole number >= 1")
        if not d < MAX_CONTROL_POINTS or len(self.knots) > MAX_CONTROL_POINTS + d + 1:
            raise SpaceError(f"{len(self.knots)} knots of degree {d}: at most {MAX_CONTROL_POINTS} control points "
                             f"({MAX_CONTROL_POINTS + d + 1} knots) are accepted")
        t = np.asarray(self.knots, dtype=float)
        if t.ndim != 1 or len(t) < 2 * d + 2:
            raise SpaceError(f"{t.size} knots: degree {d} needs at least 2(d+1) = {2 * d + 2}")
        if not np.all(np.isfinite(t)):
            raise SpaceError(f"knot {int(np.argmin(np.isfinite(t))) + 1} is {t[~np.isfinite(t)][0]}: every knot "
                             "must be a finite number")
        if np.any((t < 0) | (t > 1)):
            k = int(np.argmax((t < 0) | (t > 1)))
            raise SpaceError(f"knot {k + 1} ({t[k]:.6g}) is outside [0, 1]: the knot vector runs from 0 to 1")
        if np.any(np.diff(t) < 0):
            k = int(np.argmax(np.diff(t) < 0))
            raise SpaceError(f"knot {k + 2} ({t[k + 1]:.6g}) is smaller than knot {k + 1} ({t[k]:.6g}): the knot "
                             "vector must be non-decreasing")
        if not (np.all(t[:d + 1] == t[0]) and np.all(t[-d - 1:] == t[-1])):
            raise SpaceError(f"the knot vector must be clamped (first and last knot repeated d+1 = {d + 1} times)")
        if t[0] != 0 or t[-1] != 1:
            raise SpaceError("the knot vector must run from 0 to 1")
        inner, mult = np.unique(t[d + 1:-d - 1], return_counts=True)
        if np.any((inner <= 0) | (inner >= 1)):
            raise SpaceError(f"the knot {inner[(inner <= 0) | (inner >= 1)][0]:.6g} is repeated more than d+1 = "
                             f"{d + 1} times at an end (a basis function would vanish)")
        near = inner[(inner > 0) & (inner < 1) & (np.minimum(inner, 1 - inner) < KNOT_GAP)]
        if near.size:
            raise SpaceError(f"the interior knot {near[0]:.6g} lies within {KNOT_GAP:g} of an end: reversed "
                             f"(t -> 1 - t, as every space is closed) it would be the end itself; interior knots lie "
                             f"in [{KNOT_GAP:g}, 1 - {KNOT_GAP:g}]")
        if np.any(mult > d):
            raise SpaceError(f"the interior knot {inner[mult > d][0]:.6g} has multiplicity {mult.max()}, more than "
                             f"the degree {d} (the patches would be discontinuous there)")

    @classmethod
    def uniform(cls, degree, n_ctrl):
        """Clamped uniform knots for ``n_ctrl`` control points."""
        inner = n_ctrl - degree - 1
        if inner < 0:
            raise SpaceError(f"{n_ctrl} control points are too few for degree {degree}")
        if n_ctrl > MAX_CONTROL_POINTS:
            raise SpaceError(f"{n_ctrl} control points: at most {MAX_CONTROL_POINTS} are accepted")
        knots = [0.0] * (degree + 1) + [k / (inner + 1) for k in range(1, inner + 1)] + [1.0] * (degree + 1)
        return cls(degree, tuple(knots))

    @classmethod
    def from_strings(cls, degree, knots):
        """Knots written as exact fractions (``"1/3"``), as in the geometry files."""
        return cls(degree, tuple(float(Fraction(k)) for k in knots))

    @property
    def t(self):
        return np.asarray(self.knots, dtype=float)

    @property
    def n(self):
        """Index of the last control point (``n + 1`` control points)."""
        return len(self.knots) - self.degree - 2

    @cached_property
    def breaks(self):
        """Distinct knots: the element boundaries."""
        return np.unique(self.t)

    def basis(self, x, nu=0):
        """Dense matrix ``B[a, i] = N_i^{(nu)}(x_a)`` for ``x`` in [0, 1]: one
        vector-valued :class:`~scipy.interpolate.BSpline` (identity
        coefficients) evaluates every basis function at once (faster here than
        ``BSpline.design_matrix``, which gives the values only)."""
        x = np.asarray(x, dtype=float).ravel()
        if np.any((x < 0) | (x > 1)):
            raise ValueError("basis functions are evaluated on [0, 1] only")
        return BSpline(self.t, np.eye(self.n + 1), self.degree)(x, nu)

    def gauss_points(self, per_element=None):
        """Gauss-Legendre points and weights on [0, 1], ``per_element`` points
        in every knot span.  The default ``2d`` integrates polynomials of
        degree ``4d - 1`` exactly per direction: ``(g_u . g_v)^2`` and
        ``det^2`` have degree ``4d - 2``, so Q_l, Q_u, Q_o and Q_a are exact."""
        m = per_element or 2 * self.degree
        xg, wg = np.polynomial.legendre.leggauss(m)
        pts, wts = [], []
        for a, b in zip(self.breaks[:-1], self.breaks[1:]):
            pts.append((a + b) / 2 + (b - a) / 2 * xg)
            wts.append((b - a) / 2 * wg)
        return np.concatenate(pts), np.concatenate(wts)

    def curve(self, ctrl):
        """A :class:`scipy.interpolate.BSpline` curve with control points ``ctrl``."""
        return BSpline(self.t, np.asarray(ctrl, dtype=float), self.degree)

    def evaluate_patch(self, C, u, v, du=0, dv=0):
        """``g`` (or a partial derivative) of a patch at the grid ``u x v``:
        array ``(len(u), len(v), 2)``."""
        Bu, Bv = self.basis(u, du), self.basis(v, dv)
        return np.einsum("ai,bj,ijk->abk", Bu, Bv, np.asarray(C, dtype=float))
