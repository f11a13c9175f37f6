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


def _absolute_unit_blocks(kernel):
    """The blocks ``(2N², 2N²)`` of Σ_a Σ_{s,t} abs(D_a)ᵀ abs(D_a) (xx, xy, yy) with every multiplier 1."""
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
    N2, m = kernel.N2, kernel.m
    zf = z.reshape(n * p, 2 * N2)
    val, bar, g, gb = _values_and_residuals(kernel, lam_a, lam_o, mu, nu, zf)
    d_value, d_grad, d_matrix = depths(N2, m2, m, p)
    blocks = multiplier_blocks(kernel, lam_a, lam_o, mu, nu)
    unit = _absolute_unit_blocks(kernel)
    qmax = np.maximum(np.abs(lam_a * kernel.W * mu.reshape(n * p, m2)).max(axis=1),
                      np.abs(lam_o * kernel.W * nu.reshape(n * p, m2)).max(axis=1))
    absH = np.abs(kernel.H_lin)
    out = np.full(n, np.nan)
    by_dim = {}
    for j, a in enumerate(asms):
        by_dim.setdefault(a.n_unknowns, []).append(j)
    for idx in by_dim.values():
        sl = [slice(j * p, (j + 1) * p) for j in idx]
        H = np.stack([asms[j].matrix(blocks[t]) for j, t in zip(idx, sl)])
        hbar = np.array([np.linalg.norm(asms[j].matrix(absH + qmax[t, None, None] * unit)) for j, t in zip(idx, sl)])
        sigma = lambda_min_below(H, hbar, d_matrix)
        for j, t, sg in zip(idx, sl, sigma):
            if not sg > 0:
                continue
            value = float(np.sum(val[t]))
            err_value = gamma(d_value) * up(float(np.sum(bar[t])), d_value)
            r, rb = asms[j].vector(g[t]), asms[j].vector(gb[t])
            e = gamma(d_grad) * up(rb, d_grad)
            rn2 = up(float(np.sum((np.abs(r) + e) ** 2)), r.size + 4)
            margin = up(err_value + up(rn2 / sg, 2), 2)
            out[j] = np.nextafter(value + sign * margin, -np.inf)
    return out


def lambda_min_below(H, hbar, depth):
    """σ ≤ λ_min of each exact matrix H_ex with ‖H_ex − H‖_F ≤ γ_depth · ``hbar`` (``H`` ``(k, n, n)``), NaN
    where not certified: from a Cholesky factor R of H − sI, H_ex ⪰ (s − ‖H − sI − RRᵀ‖_F − γ_depth hbar) I
    (Lemma F of proofs/lower_bounds.md §4.3; R is only a witness, checked by its residual)."""
    k, dim = H.shape[:2]
    dH = gamma(depth) * up(np.asarray(hbar, dtype=float), dim * dim + depth + 4)
    diag = np.abs(np.diagonal(H, axis1=1, axis2=2))
    s = 4 * (gamma(dim + 2) * up(diag.sum(axis=1), dim) + dH)
    Hs = H - s[:, None, None] * np.eye(dim)
    try:
        R = np.linalg.cholesky(Hs)
        ok = np.ones(k, dtype=bool)
    except np.linalg.LinAlgError:
        R, ok = np.zeros_like(Hs), np.zeros(k, dtype=bool)
        for i in range(k):
            try:
                R[i], ok[i] = np.linalg.cholesky(Hs[i]), True
            except np.linalg.LinAlgError:
                pass
    E = Hs - R @ R.transpose(0, 2, 1)
    rf2 = up((R * R).sum(axis=(1, 2)), dim * dim)
    err = (up(np.linalg.norm(E, axis=(1, 2)), dim * dim + 4) * (1 + 4 * U)
           + U * up(np.linalg.norm(np.diagonal(Hs, axis1=1, axis2=2), axis=1), dim + 4) + gamma(dim + 2) * rf2)
    sigma = (s - up(err + dH, 2)) * (1 - 4 * U)
    return np.where(ok, sigma, np.nan)
