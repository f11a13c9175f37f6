"""Rational (NURBS) curves and patches with fixed weights: evaluation and standard form.

A NURBS curve ``c(s) = Σ w_i P_i N_i(s) / Σ w_i N_i(s)`` (weights ``w_i > 0``)
is the central projection of the polynomial spline ``H(s) = Σ (w_i P_i, w_i)
N_i(s)`` in homogeneous coordinates; a patch likewise, with weights
``w_ij``.  Knot insertion, degree elevation and reversal act on ``H``, so they
are exact where the target space contains the curve's space
(:mod:`paramopt.geometry.segments`).

* :func:`quotient_derivatives`: the derivatives of ``c = A / W`` from those of
  ``A`` and ``W`` (Leibniz: ``A^(k) = Σ_j C(k, j) W^(j) c^(k - j)``), in one
  or two parameters: the one implementation of the rational quotient rule
  (curves, patches, the rational basis of the solver's kernel).
* :func:`patch_derivative`, :func:`rational_basis`: a patch's map and its
  rational basis ``R_ij = w_ij N_i N_j / W`` with derivatives on a grid.
* :func:`standard_form`: end weights 1, by scaling and, where the end weights
  differ, the Möbius reparameterisation ``u = s / (s + c (1 - s))`` with
  ``c = (w_n / w_0)^(1/d)``: the knots become ``τ = c t / (1 - t + c t)`` and
  ``w_i -> w_i Π_{j=i+1}^{i+d} (c + (1 - c) τ_j)`` (for a Bézier curve
  ``w_i c^(d-i)``, i.e. ``w_i -> w_i γ^i``).  The curve is the same point set;
  only its parameter changes.  Two segments meeting at a corner share that
  control point in the patches (§3.1, (3)), so its weight must be the same
  for both: with end weights 1 every corner has weight 1.
"""
from __future__ import annotations

from math import comb

import numpy as np
from scipy.interpolate import BSpline

from ..errors import BoundaryError

WEIGHT_RTOL = 1e-14  # weights equal to this relative tolerance: a polynomial B-spline
EXTRA_POINTS = 4
"""Gauss points per knot span on a NURBS patch beyond the ``2d`` of a B-spline patch
(:mod:`paramopt.solver.rational_kernel` states and measures the rule)."""


def rational_points(degree) -> int:
    """Gauss–Legendre points per knot span and direction on a NURBS patch of ``degree``."""
    return 2 * int(degree) + EXTRA_POINTS


def check_weights(weights, m, where):
    """The weights as a float array ``(m,)``, finite and positive, else a :class:`BoundaryError`."""
    try:
        w = np.asarray(weights, dtype=float).ravel()
    except (TypeError, ValueError):
        raise BoundaryError(f"{where}: the weights must be numbers") from None
    if w.shape != (m,):
        raise BoundaryError(f"{where}: {w.size} weights for {m} control points")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise BoundaryError(f"{where}: the weights must be finite and positive, got {w.tolist()[:8]}")
    return w


def equal_weights(w) -> bool:
    """Are all weights equal (the curve is then the polynomial B-spline of its control points)?"""
    return bool(np.allclose(w, w[0], rtol=WEIGHT_RTOL, atol=0))


def standard_form(degree, knots, weights):
    """``(knots, weights)`` of the same curve with end weights 1 (module docstring);
    the knots change only where the end weights differ and there are interior knots."""
    t, w, d = np.asarray(knots, dtype=float), np.asarray(weights, dtype=float), int(degree)
    if w[0] == w[-1]:
        return t, w / w[0] if w[0] != 1 else w.copy()
    c = (w[-1] / w[0]) ** (1.0 / d)
    tau = c * t / (1.0 - t + c * t)
    tau[:d + 1], tau[-d - 1:] = 0.0, 1.0
    D = c + (1.0 - c) * tau
    alpha = np.array([np.prod(D[i + 1:i + d + 1]) for i in range(len(w))])
    ww = w * alpha
    ww = ww / ww[0]
    ww[-1] = 1.0  # equal to 1 up to rounding by the choice of c
    return tau, ww


def quotient_derivatives(A, W, orders):
    """``{(k, l): c^(k, l)}`` for ``c = A / W`` and every ``(k, l)`` in ``orders``
    (a 1-parameter curve uses ``l = 0``).  ``A[(i, j)]`` (``..., dim``) and
    ``W[(i, j)]`` (``...``) must hold every ``i <= k``, ``j <= l``."""
    c = {}
    for k, l in sorted({(i, j) for K, L in orders for i in range(K + 1) for j in range(L + 1)}):
        acc = A[(k, l)].copy()
        for i in range(k + 1):
            for j in range(l + 1):
                if i or j:
                    acc = acc - (comb(k, i) * comb(l, j)) * (W[(i, j)][..., None] * c[(k - i, l - j)])
        c[(k, l)] = acc / W[(0, 0)][..., None]
    return {o: c[o] for o in orders}


def curve_derivative(degree, knots, ctrl, weights, s, nu=0):
    """The NURBS curve's ``nu``-th derivative at ``s``: array ``(len(s), 2)``."""
    t, s = np.asarray(knots, dtype=float), np.asarray(s, dtype=float)
    w = np.asarray(weights, dtype=float)
    num = BSpline(t, np.asarray(ctrl, dtype=float) * w[:, None], degree)
    den = BSpline(t, w, degree)
    A = {(k, 0): np.atleast_2d(num(s, k)) if s.ndim else num(s, k)[None] for k in range(nu + 1)}
    W = {(k, 0): np.atleast_1d(den(s, k)) for k in range(nu + 1)}
    out = quotient_derivatives(A, W, [(nu, 0)])[(nu, 0)]
    return out if s.ndim else out[0]


def _grid_values(space, C, w, u, v, du, dv):
    """Derivatives of the homogeneous numerator and of W on the grid ``u x v``."""
    Bu = [space.basis(u, k) for k in range(du + 1)]
    Bv = [space.basis(v, k) for k in range(dv + 1)]
    wC = np.asarray(C, dtype=float) * w[..., None]
    A = {(i, j): np.einsum("ai,bj,ijk->abk", Bu[i], Bv[j], wC) for i in range(du + 1) for j in range(dv + 1)}
    W = {(i, j): Bu[i] @ w @ Bv[j].T for i in range(du + 1) for j in range(dv + 1)}
    return A, W


def patch_derivative(space, C, w, u, v, du=0, dv=0):
    """``∂^{du+dv} g / ∂u^du ∂v^dv`` of the NURBS patch (net ``C`` (N, N, 2),
    weights ``w`` (N, N)) on the grid ``u x v``: ``(len(u), len(v), 2)``."""
    w = np.asarray(w, dtype=float)
    A, W = _grid_values(space, C, w, np.atleast_1d(u), np.atleast_1d(v), du, dv)
    return quotient_derivatives(A, W, [(du, dv)])[(du, dv)]


def rational_basis(space, w, x, orders):
    """``{(k, l): R}`` with ``R[a, b, i, j] = ∂^{k+l} R_ij / ∂u^k ∂v^l (x_a, x_b)``,
    ``R_ij = w_ij N_i(u) N_j(v) / W(u, v)``, for the weights ``w`` (N, N) on the grid ``x x x``."""
    w = np.asarray(w, dtype=float)
    K, L = max(k for k, _ in orders), max(l for _, l in orders)
    B = [space.basis(x, k) for k in range(max(K, L) + 1)]
    A = {(i, j): np.einsum("ai,bj,ij->abij", B[i], B[j], w)[..., None] for i in range(K + 1) for j in range(L + 1)}
    W = {(i, j): (B[i] @ w @ B[j].T)[:, :, None, None] for i in range(K + 1) for j in range(L + 1)}
    return {o: r[..., 0] for o, r in quotient_derivatives(A, W, orders).items()}
