"""The numerator of det J of a NURBS patch in Bernstein form, with rigorous error bounds.

For a patch ``g = P / W`` with fixed weights (``P = Σ w_ij C_ij N_i N_j``,
``W = Σ w_ij N_i N_j > 0``),

    det J = [W det(P_u, P_v) - W_u det(P, P_v) - W_v det(P_u, P)] / W^3

(``proofs/rational_certificate.md``), so det J > 0 wherever the numerator, a
polynomial spline of bidegree ``(3d - 1, 3d - 1)`` per element, is > 0.
:func:`numerator_coefficients` gives its Bernstein coefficients per element
from the Bézier nets of ``P``, ``P_u``, ``P_v``, ``W``, ``W_u``, ``W_v`` (the
exact extraction of :mod:`paramopt.regularity`) by the Bernstein product
formula, either in exact rationals or in floats with the error bound of the
polynomial certificate: the same pipeline on absolute values gives ``M`` with
``|c_hat - c| <= eta M``, ``eta = g_N / (1 - g_N)``, ``N`` an upper bound on
the rounded operations along any path (:func:`operation_bound`).  The control
points enter as the rounded differences ``C_ij - C_00`` (the numerator is
invariant under translation, ``P -> P - c W``), so the bound scales with the
patch's size, not with its distance from the origin.
:func:`numerator_at` evaluates the numerator and ``W`` exactly at a point (the
certificate's exact corners).  The weights must be positive
(:func:`check_positive`); then ``min w <= W <= max w``, which turns a bound of
the numerator into one of det J (:func:`det_lower_bound`).
"""
from __future__ import annotations

from fractions import Fraction
from math import comb

import numpy as np

U = 2.0 ** -53


def check_positive(weights):
    """The weights ``(p, N, N)`` as floats; a :class:`ValueError` unless all are finite and > 0."""
    w = np.asarray(weights, dtype=float)
    if not np.all(np.isfinite(w)) or not np.all(w > 0):
        raise ValueError("the weights of a NURBS patch must be finite and positive (W > 0)")
    return w


def product_weights(a, b, exact):
    """``(a + b + 1, (a + 1)(b + 1))``: the Bernstein product ``x_i y_j -> z_{i+j}`` of degrees ``a``, ``b``."""
    P = np.full((a + b + 1, (a + 1) * (b + 1)), Fraction(0), dtype=object)
    for i in range(a + 1):
        for j in range(b + 1):
            P[i + j, i * (b + 1) + j] = Fraction(comb(a, i) * comb(b, j), comb(a + b, i + j))
    return P if exact else P.astype(float)


def _nets(Q, A, B):
    """Bézier nets ``X[p, e, f, i, j, ...] = Σ A[e, i, a] Q[p, a, b, ...] B[f, j, b]``."""
    X = np.tensordot(A, Q, axes=([2], [1]))         # (e, i, p, b, ...)
    X = np.tensordot(X, B, axes=([3], [2]))         # (e, i, p, ..., f, j)
    X = np.moveaxis(X, [-2, -1], [3, 4])            # (e, i, p, f, j, ...)
    return np.moveaxis(X, 2, 0).swapaxes(2, 3)      # (p, e, f, i, j, ...)


def _mul(X, Y, cross, absolute, cache):
    """Bernstein coefficients of the product of the nets ``X`` and ``Y`` (``..., a+1, b+1[, 2]``):
    with ``cross`` the 2-d cross product ``X × Y``, else ``X Y`` (``Y`` scalar)."""
    a, b = X.shape[-3:-1] if cross else X.shape[-2:]
    c, e = Y.shape[-3:-1] if cross else Y.shape[-2:]
    if cross:
        x, y = X[..., :, None, :, None, :], Y[..., None, :, None, :, :]
        T = x[..., 0] * y[..., 1] + (1 if absolute else -1) * (x[..., 1] * y[..., 0])
    else:
        T = X[..., :, None, :, None] * Y[..., None, :, None, :]
    T = T.reshape(T.shape[:-4] + (a * c, b * e))
    exact = T.dtype == object
    Pu = cache.setdefault((a - 1, c - 1, exact), product_weights(a - 1, c - 1, exact))
    Pv = cache.setdefault((b - 1, e - 1, exact), product_weights(b - 1, e - 1, exact))
    return Pu @ T @ Pv.T


def _numerator(Q, w, E, D, absolute=False):
    """The numerator's coefficients from the homogeneous nets ``Q`` ``(p, N, N, 2)`` and ``w`` ``(p, N, N)``."""
    cache = {}
    P, Pu, Pv = _nets(Q, E, E), _nets(Q, D, E), _nets(Q, E, D)
    W, Wu, Wv = _nets(w, E, E), _nets(w, D, E), _nets(w, E, D)
    t1 = _mul(W, _mul(Pu, Pv, True, absolute, cache), False, absolute, cache)
    t2 = _mul(Wu, _mul(P, Pv, True, absolute, cache), False, absolute, cache)
    t3 = _mul(Wv, _mul(Pu, P, True, absolute, cache), False, absolute, cache)
    return t1 + t2 + t3 if absolute else t1 - t2 - t3


def operation_bound(n, d):
    """An upper bound on the rounded operations along any path of the float pipeline:
    a difference and a product (homogeneous nets), the extraction (per direction a
    rounded constant, a product and n + 1 sums), two Bernstein products (a product,
    the cross product's subtraction, per direction a rounded constant, a product and
    at most d + 1 non-zero sums, counted as (d + 1)^2; exact zeros add exactly) and
    the two subtractions of the three terms, with margin (proofs/rational_certificate.md §4)."""
    return 2 + 2 * ((n + 1) ** 2 + 5) + 2 * (2 + 2 * (2 + (d + 1) ** 2)) + 2 + 8


def numerator_coefficients(nets, weights, ex, exact=False):
    """``(c, M, eta)``: coefficients ``(p, ne, ne, 3d, 3d)`` of the numerator of
    det J (module docstring) and the error data (``M`` None when ``exact``);
    ``ex`` is the exact extraction of the space (``E``, ``D``, Fractions)."""
    w = check_positive(weights)
    C = np.asarray(nets, dtype=float)
    if not np.all(np.isfinite(C)):
        raise ValueError("control points must be finite")
    if exact:
        q = lambda a: np.vectorize(Fraction, otypes=[object])(a)  # noqa: E731
        Cq, wq = q(C), q(w)
        Q = (Cq - Cq[:, :1, :1]) * wq[..., None]
        return _numerator(Q, wq, ex.E, ex.D), None, 0.0
    E, D = np.asarray(ex.E, dtype=float), np.asarray(ex.D, dtype=float)
    Q = (C - C[:, :1, :1]) * w[..., None]
    c = _numerator(Q, w, E, D)
    M = _numerator(np.abs(Q), w, np.abs(E), np.abs(D), absolute=True)
    n, d = C.shape[1] - 1, E.shape[1] - 1
    N = operation_bound(n, d)
    g = N * U / (1 - N * U)
    return c, np.maximum(M, np.abs(c)), g / (1 - g)


def _bern(m, s):
    return [comb(m, k) * s ** k * (1 - s) ** (m - k) for k in range(m + 1)]


def bezier_value(net, s, t):
    """A Bézier net ``(a+1, b+1[, 2])`` of Fractions at ``(s, t)``, exactly."""
    a, b = net.shape[0] - 1, net.shape[1] - 1
    return np.tensordot(np.tensordot(_bern(a, s), net, 1), _bern(b, t), axes=([0], [0]))


def numerator_at(C, w, ex, e, f, s, t):
    """``(numerator, W)`` of det J of one patch (net ``C``, weights ``w``) at the
    local point ``(s, t)`` of element ``(e, f)``, exactly (Fractions)."""
    q = np.vectorize(Fraction, otypes=[object])
    Cq, wq = q(np.asarray(C, dtype=float)), q(np.asarray(w, dtype=float))
    Q, E, D = (Cq * wq[..., None])[None], ex.E[e:e + 1], ex.D[e:e + 1]
    Ev, Dv, wq = ex.E[f:f + 1], ex.D[f:f + 1], wq[None]
    P, Pu, Pv = (bezier_value(_nets(Q, A, B)[0, 0, 0], s, t) for A, B in ((E, Ev), (D, Ev), (E, Dv)))
    W, Wu, Wv = (bezier_value(_nets(wq, A, B)[0, 0, 0], s, t) for A, B in ((E, Ev), (D, Ev), (E, Dv)))
    cross = lambda x, y: x[0] * y[1] - x[1] * y[0]  # noqa: E731
    return W * cross(Pu, Pv) - Wu * cross(P, Pv) - Wv * cross(Pu, P), W


def det_lower_bound(lo, w):
    """A float <= det J wherever the numerator is >= ``lo`` (a float) on a patch with weights ``w``."""
    w = np.asarray(w, dtype=float)
    if lo > 0:  # lo / max(w)^3, three roundings, taken 8 units below
        return float(np.nextafter(lo / float(w.max()) ** 3 * (1 - 8 * U), -np.inf))
    return float(np.nextafter(lo / float(w.min()) ** 3 * (1 + 8 * U), -np.inf))
