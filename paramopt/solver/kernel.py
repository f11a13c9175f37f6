"""The functionals of §3.2 and §3.3 on the Gauss points, patch by patch, for many patches at once.

For a patch ``g`` over ``[0, 1]^2`` (integrals summed over all patches):

* length (§3.2)         Q_l = ∫ |g_u|^2 + |g_v|^2
* uniformity (§3.2)     Q_u = ∫ |g_uu|^2 + 2 |g_uv|^2 + |g_vv|^2
* orthogonality (§3.3)  Q_o = ∫ (g_u . g_v)^2
* skewness (§3.3)       Q_s = ∫ ((g_u . g_v)^2 / ((g_u . g_u)(g_v . g_v)))^2
* area (§3.3)           Q_a = ∫ det(g_u, g_v)^2

Each integral is a tensor Gauss–Legendre rule with ``2d`` points per knot
span (:meth:`~paramopt.geometry.spline.SplineSpace.gauss_points`): exact for
the four polynomial functionals, an approximation for Q_s.  Q_l and Q_u are
quadratic forms with constant patch blocks; Q_o, Q_s, Q_a enter (6) as sums of
squared residuals ``sqrt(λ w_a w_b) r``, whose Gauss–Newton matrix J^T J is
assembled from dense patch blocks by sum factorisation over the tensor rule.
:class:`PatchKernel` does this for any number of patches in one call; it is
the only implementation the solver uses.  Every product over many patches is
stacked patch by patch (``np.matmul`` on 3-d arrays), never one GEMM whose row
count is the number of patches: BLAS rounds a row differently with the shape
of the whole product, and a PAG's result must not depend on its group (the sparse
:mod:`paramopt.reference.functionals` is the tests' independent oracle).
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

NONLINEAR = ("orthogonality", "skewness", "area")
DERIVATIVES = ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))
"""The partial derivatives (order in u, order in v) of the rows of ``PatchKernel.K``."""


def coordinate_major(a):
    """Patch-local coordinates ordered (xy, i, j): the order of the patch blocks."""
    return np.asarray(a).reshape(len(a), -1, 2).transpose(0, 2, 1).reshape(len(a), -1)


class PatchKernel:
    """Per spline space and weights: the basis on the Gauss points, and the
    constant patch blocks ``kron(I_2, M)`` of the linear functionals Q_l, Q_u of
    (5) and (6).  Build it with :func:`patch_kernel` (cached)."""

    def __init__(self, space, weights, start_weights):
        x, w = space.gauss_points()
        B = [space.basis(x, nu) for nu in range(3)]
        self.setup(space, x, w, np.vstack([np.kron(B[du], B[dv]) for du, dv in DERIVATIVES]), weights, start_weights)
        # sum factorization of J^T J: d g_s / dC[ij] at (a1, a2) is U_s[a1, i] V_s[a2, j]
        UV = {0: (B[1], B[0]), 1: (B[0], B[1])}                               # s = u, v
        pair = lambda X, Y: (X[:, :, None] * Y[:, None, :]).reshape(len(X), -1)  # noqa: E731
        self.CV = np.stack([pair(UV[s][1], UV[t][1]) for s in (0, 1) for t in (0, 1)])         # (st, a2, jl)
        self.CU = np.concatenate([pair(UV[s][0], UV[t][0]) for s in (0, 1) for t in (0, 1)]).T  # (ik, st a1)

    def setup(self, space, x, w, K, weights, start_weights):
        """Everything that follows from the tensor rule ``x``, ``w`` (per direction) and the
        basis derivatives ``K`` ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2) stacked, ``(5 m², N²)``)."""
        self.N2, self.m2 = (space.n + 1) ** 2, x.size ** 2
        self.K = K
        self.sw = np.sqrt(np.outer(w, w)).ravel()
        self.W = W = self.sw ** 2
        Ku, Kv, Kuu, Kuv, Kvv = np.split(self.K, 5)
        gram = lambda A: A.T @ (W[:, None] * A)  # noqa: E731
        Ml, Mu = gram(Ku) + gram(Kv), gram(Kuu) + 2 * gram(Kuv) + gram(Kvv)
        blk = lambda w: np.kron(np.eye(2), w.length * Ml + w.uniformity * Mu)  # noqa: E731
        self.weights, self.H_lin, self.H_start = weights, blk(weights), blk(start_weights)
        self.lam = {n: math.sqrt(w) * self.sw for n, w in weights.items() if n in NONLINEAR}
        self.Phi = np.stack([Ku, Kv], axis=1).reshape(-1, self.N2)          # (m^2 s, N^2)
        self.N, self.m = space.n + 1, x.size

    def derivatives(self, nets):
        """(5, P, m^2, 2): g_u, g_v, g_uu, g_uv, g_vv of P patches at the Gauss points."""
        G = np.matmul(self.K, nets.reshape(len(nets), self.N2, 2))
        return G.reshape(len(nets), 5, self.m2, 2).transpose(1, 0, 2, 3)

    @staticmethod
    def det_and_dot(G):
        """D = det(g_u, g_v) and P = g_u · g_v, ``(P, m²)`` each, from :meth:`derivatives` ``G``."""
        (ux, uy), (vx, vy) = np.moveaxis(G[0], -1, 0), np.moveaxis(G[1], -1, 0)
        return ux * vy - uy * vx, ux * vx + uy * vy

    def terms(self, nets):
        """The five unweighted functionals ``{name: Q_f}`` of one multi-patch, summed over its patches."""
        G = self.derivatives(nets)
        (ux, uy), (vx, vy) = np.moveaxis(G[0], -1, 0), np.moveaxis(G[1], -1, 0)
        D, P = self.det_and_dot(G)
        U, V = ux * ux + uy * uy, vx * vx + vy * vy
        with np.errstate(divide="ignore", invalid="ignore"):
            X = np.stack([U + V, P, P * P / (U * V), D])
        q = (X[:1].sum(axis=1) @ self.W).tolist() + ((X[1:] ** 2).sum(axis=1) @ self.W).tolist()
        lin = ((G[2:] ** 2).sum(axis=(1, 3)) @ self.W).tolist()
        return {"length": q[0], "uniformity": lin[0] + 2 * lin[1] + lin[2], "orthogonality": q[1],
                "skewness": q[2], "area": q[3]}

    def system(self, nets, jac=True):
        """Per patch: (6) ``(P,)`` and, if ``jac``, the blocks of J^T J ``(P, L, L)`` and J^T r ``(P, L)``."""
        G = self.derivatives(nets)
        (ux, uy), (vx, vy) = np.moveaxis(G[0], -1, 0), np.moveaxis(G[1], -1, 0)
        P = ux * vx + uy * vy
        R, E = [], []  # residuals; their partials by (xy, s) = (x, u), (x, v), (y, u), (y, v), s = g_u, g_v
        for name, s in self.lam.items():
            if name == "orthogonality":
                R.append(s * P)
                E.append((s * vx, s * ux, s * vy, s * uy))
            elif name == "area":
                R.append(s * (ux * vy - uy * vx))
                E.append((s * vy, -s * uy, -s * vx, s * ux))
            else:  # skewness: r = cos^2 = P^2 / (U V)
                U, V = ux * ux + uy * uy, vx * vx + vy * vy
                cs = P / (U * V)
                f, a, b = 2 * s * cs, P / U, P / V
                R.append(s * P * cs)
                E.append((f * (vx - a * ux), f * (ux - b * vx), f * (vy - a * uy), f * (uy - b * vy)))
        n, loc, N2, m2 = len(nets), coordinate_major(nets), self.N2, self.m2
        g = np.matmul(loc[:, None, :], self.H_lin)[:, 0]  # stacked: one product per patch (see below)
        F = (loc * g).sum(axis=1)
        if R:
            r = np.array(R)                                             # (nf, P, m^2)
            F = F + (r * r).transpose(1, 0, 2).reshape(n, -1).sum(axis=1)
        if not jac:
            return F
        if not R:
            return F, np.broadcast_to(self.H_lin, (n,) + self.H_lin.shape), g
        # J^T J = sum_a D_a^T Q_a D_a with Q_a = sum_f e_f e_f^T (4 x 4 in (xy, s)) and D_a the
        # basis derivatives at a; blocks xx, xy, yy, summed over a2 and then over (s, t, a1)
        e = np.array(E)
        ex, ey = e[:, :2, None], e[:, 2:, None]                        # (nf, s, 1, P, m^2)
        Q = np.stack([(ex * ex.swapaxes(1, 2)).sum(0), (ex * ey.swapaxes(1, 2)).sum(0),
                      (ey * ey.swapaxes(1, 2)).sum(0)], axis=2)        # (s, t, 3, P, m^2)
        H = self.blocks(Q)
        w = (r[:, None] * e).sum(0).reshape(2, 2, n, m2).transpose(2, 0, 3, 1).reshape(n, 2, m2 * 2)
        return F, H + self.H_lin, g + np.matmul(w, self.Phi).reshape(n, 2 * N2)


    def blocks(self, Q):
        """Patch blocks ``(P, 2N², 2N²)`` of ``Σ_a D_a^T Q_a D_a``: ``Q`` ``(s, t, 3, P, m²)`` holds at
        each Gauss point ``a`` the 2 x 2 blocks xx, xy, yy over the derivatives s, t in (u, v), and
        ``D_a`` maps the coordinates to (x_u, x_v, y_u, y_v); by sum factorisation over the tensor rule."""
        n, N, m, N2 = Q.shape[3], self.N, self.m, self.N2
        Y = np.matmul(Q.reshape(4, 3 * n, m, m), self.CV[:, None])                  # (st, (3, P), a1, jl)
        Z = np.matmul(self.CU, Y.transpose(1, 0, 2, 3).reshape(3 * n, 4 * m, N2))  # ((3, P), ik, jl)
        Hb = Z.reshape(3, n, N, N, N, N).transpose(1, 0, 2, 4, 3, 5).reshape(n, 3, N2, N2)
        H = np.empty((n, 2 * N2, 2 * N2))
        H[:, :N2, :N2], H[:, :N2, N2:], H[:, N2:, N2:] = Hb[:, 0], Hb[:, 1], Hb[:, 2]
        H[:, N2:, :N2] = Hb[:, 1].transpose(0, 2, 1)
        return H


@lru_cache(maxsize=32)
def patch_kernel(space, weights, start_weights) -> PatchKernel:
    """The :class:`PatchKernel` of a spline space and the weights of (6) and (5)
    (:class:`~paramopt.solver.settings.Weights`), built once per process."""
    return PatchKernel(space, weights, start_weights)
