"""A certified floating-point lower bound of min_x L_{μ,ν}(x) (proofs/lower_bounds.md §4; beyond the paper).

The bound of :mod:`paramopt.solver.bounds` is the minimum of a positive definite quadratic
L(x) = xᵀHx + 2hᵀx + c.  For *any* point x̂ and r = Hx̂ + h (half the gradient),

    min L = L(x̂) − rᵀH⁻¹r ≥ L(x̂) − ‖r‖² / σ     for every 0 < σ ≤ λ_min(H).

:func:`certified_bounds` evaluates L(x̂) and r at the computed minimiser from the Gauss-point formula
(the data: basis values, weights, multipliers, fixed control points), each with the a-priori bound
γ_d · (the same computation on absolute values) of its rounding error, γ_d = d u / (1 − d u), u = 2⁻⁵³,
d the depth of the evaluation; and σ from the computed H: a Cholesky factor R of H̃ − sI and its residual
E = H̃ − sI − RRᵀ give H ⪰ (s − ‖E‖_F − ‖H − H̃‖_F) I.  The result is rounded down.
"""
from __future__ import annotations

import numpy as np

U = 2.0 ** -53
"""Unit roundoff of IEEE double, round to nearest."""


def gamma(k):
    """γ_k = k u / (1 − k u) (Higham, Lemma 3.1)."""
    return k * U / (1 - k * U)


def up(x, k):
    """An upper bound of the exact value of a sum of ``k`` non-negative terms whose floating value is
    ``x`` (x / (1 − γ_k) with the rounding of this product covered by the factor 2)."""
    return x * (1 + 2 * gamma(k + 2))


def multiplier_blocks(kernel, lam_a, lam_o, mu, nu, K=None):
    """Patch blocks ``(n p, 2N², 2N²)`` of the quadratic form of L_{μ,ν} (its Gauss-point terms plus
    the quadratic part H_lin); ``K``: another kernel whose ``blocks`` to use (the absolute one)."""
    n, p, m2 = mu.shape
    W = kernel.W
    Q = np.zeros((2, 2, 3, n * p, m2))                     # per Gauss point: xx, xy, yy over (u, v)
    Q[0, 1, 0] = Q[1, 0, 0] = Q[0, 1, 2] = Q[1, 0, 2] = (lam_o * W) * nu.reshape(n * p, m2)
    Q[0, 1, 1] = (lam_a * W) * mu.reshape(n * p, m2)
    Q[1, 0, 1] = -Q[0, 1, 1]
    return kernel.blocks(Q) + kernel.H_lin


class _Absolute:
    """The kernel's sum factorisation on absolute values (for the bound of the blocks' rounding)."""

    def __init__(self, kernel):
        self.N, self.m, self.N2 = kernel.N, kernel.m, kernel.N2
        self.CU, self.CV = np.abs(kernel.CU), np.abs(kernel.CV)

    blocks = None


def _absolute_unit_blocks(kernel):
    """Σ_a Σ_{s,t} |D_a|ᵀ|D_a| per block (xx, xy, yy) with every |Q| = 1, ``(2N², 2N²)``."""
    from .kernel import PatchKernel
    a = _Absolute(kernel)
    Q = np.ones((2, 2, 3, 1, kernel.m2))
    return PatchKernel.blocks(a, Q)[0]


def _values_and_residuals(kernel, lam_a, lam_o, mu, nu, z):
    """Per patch: L's share at the coordinates ``z`` ``(n p, 2N²)`` and half its gradient by the patch's
    coordinates, and the same computations on absolute values (for the rounding bound)."""
    N2, m2 = kernel.N2, kernel.m2
    Ku, Kv = np.split(kernel.K, 5)[:2]
    aKu, aKv = np.abs(Ku), np.abs(Kv)
    zx, zy = z[:, :N2], z[:, N2:]
    ux, vx, uy, vy = zx @ Ku.T, zx @ Kv.T, zy @ Ku.T, zy @ Kv.T
    Ux, Vx, Uy, Vy = np.abs(zx) @ aKu.T, np.abs(zx) @ aKv.T, np.abs(zy) @ aKu.T, np.abs(zy) @ aKv.T
    mu, nu = mu.reshape(-1, m2), nu.reshape(-1, m2)
    cm, cn = (lam_a * kernel.W) * mu, (lam_o * kernel.W) * nu
    acm, acn = np.abs(cm), np.abs(cn)
    Hz, aHz = z @ kernel.H_lin, np.abs(z) @ np.abs(kernel.H_lin)
    D, P = ux * vy - uy * vx, ux * vx + uy * vy
    value = (z * Hz).sum(axis=1) + (2 * cm * D - cm * mu + 2 * cn * P - cn * nu).sum(axis=1)
    bar = (np.abs(z) * aHz).sum(axis=1) + (2 * acm * (Ux * Vy + Uy * Vx) + acm * np.abs(mu)
                                           + 2 * acn * (Ux * Vx + Uy * Vy) + acn * np.abs(nu)).sum(axis=1)
    gx = Hz[:, :N2] + (cm * vy + cn * vx) @ Ku + (cn * ux - cm * uy) @ Kv
    gy = Hz[:, N2:] + (cn * vy - cm * vx) @ Ku + (cm * ux + cn * uy) @ Kv
    bx = aHz[:, :N2] + (acm * Vy + acn * Vx) @ aKu + (acn * Ux + acm * Uy) @ aKv
    by = aHz[:, N2:] + (acn * Vy + acm * Vx) @ aKu + (acm * Ux + acn * Uy) @ aKv
    return value, bar, np.hstack([gx, gy]), np.hstack([bx, by])


def depths(N2, m2, m, p):
    """Upper bounds of the number of roundings on any path of the evaluation of L(x̂), of r and of the
    blocks of H (proofs/lower_bounds.md §4.2): a dot of N² (gradients) or 2N² (H_lin z, then z · H_lin z)
    terms, the coefficients λ W μ 2, D or P 2, the sums over the m² Gauss points (4 kinds of terms) and
    over ≤ p patches, the sum factorisation over m and 4m; 16 to spare."""
    return 4 * N2 + 4 * m2 + p + 16, 2 * N2 + m2 + p + 16, 5 * m + p + 16


def certified_bounds(kernel, asms, lam_a, lam_o, mu, nu, z, sign=-1.0):
    """A certified lower bound of min_x L_{μ,ν} for each PAG (its :class:`~paramopt.solver.assembly.Assembly`
    ``asms[j]``, multipliers ``mu[j]``, ``nu[j]`` ``(p, m²)``, patch coordinates ``z[j]`` ``(p, 2N²)`` at an
    approximate minimiser); NaN where λ_min(H) is not certified positive.  ``sign``: the side the margin is
    applied on (−1; anything else is for the tests that must catch it)."""
    n, p, m2 = mu.shape
    N2, N, m = kernel.N2, kernel.N, kernel.m
    zf = z.reshape(n * p, 2 * N2)
    val, bar, g, gb = _values_and_residuals(kernel, lam_a, lam_o, mu, nu, zf)
    d_value, d_grad, d_matrix = depths(N2, m2, m, p)
    blocks = multiplier_blocks(kernel, lam_a, lam_o, mu, nu)
    unit = _absolute_unit_blocks(kernel)
    qmax = np.maximum(np.abs(lam_a * kernel.W * mu.reshape(n * p, m2)).max(axis=1),
                      np.abs(lam_o * kernel.W * nu.reshape(n * p, m2)).max(axis=1))
    absH = np.abs(kernel.H_lin)
    out = np.full(n, np.nan)
    for j, a in enumerate(asms):
        sl = slice(j * p, (j + 1) * p)
        value = float(np.sum(val[sl]))
        err_value = gamma(d_value) * up(float(np.sum(bar[sl])), d_value)
        r, rb = a.vector(g[sl]), a.vector(gb[sl])
        e = gamma(d_grad) * up(rb, d_grad)
        rn2 = up(float(np.sum((np.abs(r) + e) ** 2)), r.size + 4)
        sigma = _lambda_min_below(a.matrix(blocks[sl]), a.matrix(absH + qmax[sl, None, None] * unit),
                                  d_matrix)
        if not sigma > 0:
            continue
        margin = up(err_value + up(rn2 / sigma, 2), 2)
        out[j] = np.nextafter(value + sign * margin, -np.inf)
    return out


def _lambda_min_below(H, Hbar, depth):
    """σ ≤ λ_min of the exact matrix H_ex with |H_ex − H| ≤ γ_depth · Hbar (entrywise), or NaN: from a
    Cholesky factor R of H − sI, H_ex ⪰ (s − ‖H − sI − RRᵀ‖_F − γ_depth ‖Hbar‖_F) I."""
    dim = len(H)
    dH = gamma(depth) * up(float(np.linalg.norm(Hbar)), dim * dim + depth + 4)
    s = 4 * (gamma(dim + 2) * up(float(np.trace(np.abs(H))), dim) + dH)
    Hs = H - s * np.eye(dim)
    try:
        R = np.linalg.cholesky(Hs)
    except np.linalg.LinAlgError:
        return np.nan
    E = Hs - R @ R.T
    rf2 = up(float(np.sum(R * R)), dim * dim)
    err = (up(float(np.linalg.norm(E)), dim * dim + 4) * (1 + 4 * U) + U * up(float(np.linalg.norm(np.diag(Hs))), dim + 4)
           + gamma(dim + 2) * rf2)
    return (s - up(err + dH, 2)) * (1 - 4 * U)
