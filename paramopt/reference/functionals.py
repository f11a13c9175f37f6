"""Reference implementation (the tests' independent oracle): the quality
functionals of §3.2 and §3.3 as sums of squared residuals, with sparse
analytic Jacobians.  The solver uses :mod:`paramopt.solver.kernel` instead;
the tests check the two against each other and against finite differences.

For a patch ``g`` over ``[0, 1]^2`` (integrals summed over all patches):

* length (§3.2)         Q_l = ∫ |g_u|^2 + |g_v|^2
* uniformity (§3.2)     Q_u = ∫ |g_uu|^2 + 2 |g_uv|^2 + |g_vv|^2
* orthogonality (§3.3)  Q_o = ∫ (g_u . g_v)^2
* skewness (§3.3)       Q_s = ∫ ((g_u . g_v)^2 / ((g_u . g_u)(g_v . g_v)))^2
* area (§3.3)           Q_a = ∫ det(g_u, g_v)^2

Each integral is a tensor Gauss-Legendre rule per knot span (weights
``w_a w_b``), so ``Q_f = |r_f|^2`` with residuals ``r_f`` = sqrt(weight) times
the integrand's square root (componentwise for Q_l, Q_u).  With the default
``2d`` points per span Q_l, Q_u, Q_o and Q_a are integrated exactly; Q_s is
not polynomial and is approximated.

Residuals are ordered ``(patch, a, b, component)`` (``a`` a u-point, ``b`` a
v-point); Jacobians are sparse with columns in ``nets.ravel()`` order
``(patch, i, j, xy)``, so ``J @ A`` chains them to the free variables of a
control structure ``nets.ravel() = A x + c``.

NURBS patches (``weights`` ``(p, N, N)``), independently of the
solver's :mod:`paramopt.solver.rational_kernel`: the rational basis
``R_ij = w_ij N_i N_j / W`` and its derivatives are written out by the quotient
rule term by term (:meth:`Functionals._rational_local`: ``R_u = (w N_i' N_j -
W_u R) / W``, ``R_uu = (w N_i'' N_j - 2 W_u R_u - W_uu R) / W``, ``R_uv = (w N_i'
N_j' - W_u R_v - W_v R_u - W_uv R) / W``, ...) on the ``(d+1)^2`` basis
functions that do not vanish at a point, per patch, and the derivatives of
``g`` are sums over them.  No rule is exact then; give ``quad`` (the tests use
the solver's).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from ..solver.settings import LINEAR, NAMES, Weights, canonical_name

# partial derivatives (order in u, order in v) the residuals depend on
_DERIVS = {"length": ((1, 0), (0, 1)), "uniformity": ((2, 0), (1, 1), (0, 2)),
           "orthogonality": ((1, 0), (0, 1)), "skewness": ((1, 0), (0, 1)),
           "area": ((1, 0), (0, 1))}
_NCOMP = {"length": 4, "uniformity": 6, "orthogonality": 1, "skewness": 1, "area": 1}


class Objective(NamedTuple):
    """Σ λ_f Q_f (eq. (5)/(6)), the stacked residuals sqrt(λ_f) r_f and their Jacobian."""

    value: float
    residuals: np.ndarray
    jacobian: sp.csr_matrix | None


class Functionals:
    """Residuals and Jacobians of Q_l, Q_u, Q_o, Q_s, Q_a for ``n_patches``
    patches in ``space``; ``quad`` = Gauss points per knot span (default 2d);
    ``weights`` ``(n_patches, N, N)``: NURBS patches (module docstring)."""

    def __init__(self, space, n_patches, quad=None, weights=None):
        self.space = space
        self.n_patches = p = int(n_patches)
        d, N = space.degree, space.n + 1
        self.N = N
        x, w = space.gauss_points(quad)
        self.points, self.weights = x, w
        self.m = m = x.size
        self.sqrt_w = np.sqrt(np.outer(w, w))                      # (m, m)
        self.B = [space.basis(x, nu) for nu in range(3)]             # (m, N) each
        # basis functions nonzero at x_a: spans - d .. span, local arrays (m, d+1)
        span = np.clip(np.searchsorted(space.t, x, side="right") - 1, d, space.n)
        self.first = first = span - d
        loc = first[:, None] + np.arange(d + 1)
        self.local = [np.take_along_axis(B, loc, axis=1) for B in self.B]
        self.n_vars = p * N * N * 2
        # Jacobian pattern for q components: entry (k, a, b, q, l1, l2, c)
        K, A_, B_, L1, L2, C = np.meshgrid(np.arange(p), np.arange(m), np.arange(m),
                                           np.arange(d + 1), np.arange(d + 1), np.arange(2),
                                           indexing="ij", sparse=True)
        self._col = (((K * N + first[A_] + L1) * N + first[B_] + L2) * 2 + C)
        self._row_point = (K * m + A_) * m + B_
        self._patterns, self._linear_cache = {}, {}
        self.rational = None if weights is None else self._rational_local(np.asarray(weights, dtype=float), loc)

    def _rational_local(self, w, loc):
        """``{(du, dv): R}``, ``R[k, a, b, l1, l2]`` the derivative of the rational basis function
        ``(first[a] + l1, first[b] + l2)`` of patch ``k`` at the Gauss point ``(a, b)``."""
        N0, N1, N2 = self.local
        wl = w[:, loc[:, None, :, None], loc[None, :, None, :]]                       # (p, a, b, l1, l2)
        t = lambda X, Y: X[:, None, :, None] * Y[None, :, None, :]                   # noqa: E731
        W = {dd: (wl * t(X, Y)).sum(axis=(3, 4))[..., None, None]
             for dd, (X, Y) in {(0, 0): (N0, N0), (1, 0): (N1, N0), (0, 1): (N0, N1), (2, 0): (N2, N0),
                                (1, 1): (N1, N1), (0, 2): (N0, N2)}.items()}
        R = wl * t(N0, N0) / W[0, 0]
        Ru = (wl * t(N1, N0) - W[1, 0] * R) / W[0, 0]
        Rv = (wl * t(N0, N1) - W[0, 1] * R) / W[0, 0]
        Ruu = (wl * t(N2, N0) - 2 * W[1, 0] * Ru - W[2, 0] * R) / W[0, 0]
        Ruv = (wl * t(N1, N1) - W[1, 0] * Rv - W[0, 1] * Ru - W[1, 1] * R) / W[0, 0]
        Rvv = (wl * t(N0, N2) - 2 * W[0, 1] * Rv - W[0, 2] * R) / W[0, 0]
        return {(0, 0): R, (1, 0): Ru, (0, 1): Rv, (2, 0): Ruu, (1, 1): Ruv, (0, 2): Rvv}

    # ---- evaluation -------------------------------------------------------
    def _nets(self, nets):
        nets = np.asarray(nets, dtype=float)
        return nets.reshape(self.n_patches, self.N, self.N, 2)

    def derivative(self, nets, du, dv):
        """``∂^{du+dv} g / ∂u^du ∂v^dv`` at all Gauss points: (p, m, m, 2)."""
        if self.rational is not None:
            C = self._nets(nets)
            d1, first = self.space.degree + 1, self.first
            loc = first[:, None] + np.arange(d1)
            Cl = C[:, loc[:, None, :, None], loc[None, :, None, :]]                   # (p, a, b, l1, l2, xy)
            return np.einsum("kabxy,kabxyc->kabc", self.rational[du, dv], Cl, optimize=True)
        return np.einsum("ai,bj,kijc->kabc", self.B[du], self.B[dv], self._nets(nets), optimize=True)

    def _pattern(self, q):
        if q not in self._patterns:
            shape = (self.n_patches, self.m, self.m, q, self.space.degree + 1, self.space.degree + 1, 2)
            rows = self._row_point[:, :, :, None] * q + np.arange(q)[:, None, None, None]
            self._patterns[q] = (np.broadcast_to(rows, shape).ravel(), np.broadcast_to(
                self._col[:, :, :, None], shape).ravel())
        return self._patterns[q]

    def _local_terms(self, name, nets):
        """Residual array (p, m, m, q) and, per derivative (du, dv), the
        partials ∂r/∂(∂g, xy) as arrays (p, m, m, q, 2)."""
        g = {dd: self.derivative(nets, *dd) for dd in _DERIVS[name]}
        sw = self.sqrt_w[None, :, :, None]                          # (1, m, m, 1)
        p, m = self.n_patches, self.m
        if name in LINEAR:
            parts, coef = [], {}
            scale = {(1, 0): 1.0, (0, 1): 1.0, (2, 0): 1.0, (1, 1): np.sqrt(2.0), (0, 2): 1.0}
            for t, dd in enumerate(_DERIVS[name]):
                parts.append(scale[dd] * sw * g[dd])
                c = np.zeros((p, m, m, 2 * len(_DERIVS[name]), 2))
                c[..., 2 * t, 0] = c[..., 2 * t + 1, 1] = scale[dd] * self.sqrt_w
                coef[dd] = c
            return np.concatenate(parts, axis=-1), coef
        gu, gv = g[(1, 0)], g[(0, 1)]
        P = np.sum(gu * gv, axis=-1, keepdims=True)                 # (p, m, m, 1)
        if name == "orthogonality":
            return sw * P, {(1, 0): (sw * gv)[:, :, :, None], (0, 1): (sw * gu)[:, :, :, None]}
        if name == "area":
            det = gu[..., :1] * gv[..., 1:] - gu[..., 1:] * gv[..., :1]
            du = np.concatenate([gv[..., 1:], -gv[..., :1]], axis=-1)
            dv = np.concatenate([-gu[..., 1:], gu[..., :1]], axis=-1)
            return sw * det, {(1, 0): (sw * du)[:, :, :, None], (0, 1): (sw * dv)[:, :, :, None]}
        # skewness: r = cos^2 = P^2 / (Uu Vv)
        U = np.sum(gu * gu, axis=-1, keepdims=True)
        V = np.sum(gv * gv, axis=-1, keepdims=True)
        r = P * P / (U * V)
        f = 2 * sw * P / (U * V)
        return sw * r, {(1, 0): (f * (gv - (P / U) * gu))[:, :, :, None],
                        (0, 1): (f * (gu - (P / V) * gv))[:, :, :, None]}

    # ---- public API -------------------------------------------------------
    def residuals(self, nets, name):
        """Residual vector ``r_f`` with ``Q_f = |r_f|^2``."""
        return self._local_terms(canonical_name(name), nets)[0].ravel()

    def value(self, nets, name):
        """``Q_f`` summed over all patches."""
        r = self.residuals(nets, name)
        return float(r @ r)

    def values(self, nets):
        """``{name: Q_f}`` for all five functionals."""
        return {name: self.value(nets, name) for name in NAMES}

    def n_residuals(self, name):
        return self.n_patches * self.m * self.m * _NCOMP[canonical_name(name)]

    def jacobian(self, nets, name):
        """Sparse ``dr_f / d nets.ravel()`` (constant for length, uniformity)."""
        name = canonical_name(name)
        if name in LINEAR and name in self._linear_cache:
            return self._linear_cache[name]
        r, coef = self._local_terms(name, nets if name not in LINEAR else np.zeros(self.n_vars))
        q = r.shape[-1]
        data = 0.0
        for (du, dv), c in coef.items():
            if self.rational is not None:
                data = data + np.einsum("kabqc,kabxy->kabqxyc", c, self.rational[du, dv], optimize=True)
                continue
            data = data + np.einsum("kabqc,ax,by->kabqxyc", c, self.local[du], self.local[dv], optimize=True)
        rows, cols = self._pattern(q)
        J = sp.csr_matrix((np.ravel(data), (rows, cols)), shape=(r.size, self.n_vars))
        if name in LINEAR:
            J.eliminate_zeros()
            self._linear_cache[name] = J
        return J

    def objective(self, nets, weights, jac=True):
        """Σ λ_f Q_f for ``weights`` (:class:`~paramopt.solver.settings.Weights`
        or ``{name or alias: λ_f}``), with the stacked residuals ``sqrt(λ_f) r_f``
        (|r|^2 = value) and, if ``jac``, their Jacobian."""
        rs, Js = [], []
        for name, lam in Weights.of(weights).items():
            s = np.sqrt(lam)
            rs.append(s * self.residuals(nets, name))
            if jac:
                Js.append(s * self.jacobian(nets, name))
        r = np.concatenate(rs) if rs else np.zeros(0)
        J = (sp.vstack(Js, format="csr") if Js else sp.csr_matrix((0, self.n_vars))) if jac else None
        return Objective(float(r @ r), r, J)
