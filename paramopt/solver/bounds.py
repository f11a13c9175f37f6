"""Proven lower bounds on (6) per layout, before any solve (beyond the paper; ``proofs/lower_bounds.md``).

The engine's (6) of a PAG is a function F(x) of the free control points x
(§3.1: the boundary points fixed by (3), interfaces shared by (4)), summed over
the Gauss points q of every patch with weights W_q (Σ_q W_q = 1 per patch):

    F(x) = q(x) + Σ_q W_q (λ_a D_q(x)² + λ_o P_q(x)² + λ_s S_q(x)²),

q the quadratic part λ_l Q_l + λ_u Q_u, D_q = det(g_u, g_v) and P_q = g_u . g_v
at q (quadratic forms in x).  For any numbers μ_q, ν_q, since (D - μ)² >= 0,
D² >= 2 μ D - μ², and S_q² >= 0:

    F(x) >= q(x) + Σ_q W_q (λ_a (2 μ_q D_q(x) - μ_q²) + λ_o (2 ν_q P_q(x) - ν_q²)) =: L_{μ,ν}(x),

a quadratic in x.  If its Hessian is positive definite (Cholesky succeeds), its
minimum, one linear solve, is a lower bound of F over every x: of every
parameterization with that layout and boundary, the Gauss–Newton result
included.  The bound is raised by ascent on (μ, ν) (the dual of the Shor
relaxation): from μ_q = A/p, ν_q = 0, where it is q_min + λ_a A²/p (A the
domain's area, Σ_patches ∫ det = A by Green), towards μ_q = D_q(x*),
ν_q = P_q(x*) at the minimiser x*, keeping the best value found.

Every value returned is certified against rounding (:mod:`paramopt.solver.bound_certificate`,
``proofs/lower_bounds.md`` §4): the best (μ, ν) of the ascent is re-evaluated at its computed minimiser
with a derived a-posteriori margin; a PAG whose Hessian is singular to rounding is not certified.

:func:`layout_free_bound` is λ_a A²/p: every PAG with p patches is above it.

Rational (NURBS) boundaries are refused (:func:`check_polynomial`): the
identity Σ_q W_q D_q = A behind λ_a A²/p holds because the Gauss rule is exact
for the polynomial det J; a NURBS patch's det J is rational, its quadrature
(:mod:`paramopt.solver.rational_kernel`) is not exact, and no bound is proven
for it here (``proofs/rational_certificate.md`` §4).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

from ..errors import SearchError
from .assembly import Assembly
from .blas import single_threaded
from .bound_certificate import certified_bounds, multiplier_blocks
from .kernel import coordinate_major, patch_kernel
from .structure import ControlStructure

GUARD = 1e-9
"""Relative margin of :func:`layout_free_bound` only (proofs/lower_bounds.md §4.4): the per-layout bounds
carry the derived a-posteriori rounding margin of :mod:`paramopt.solver.bound_certificate`."""
ITERATIONS = 20
"""Ascent steps on (μ, ν) per PAG (each one linear solve); see bench/pruning.py."""
FIRST_STEP = 0.25
"""The first ascent step, as a fraction of the way to μ_q = D_q(x*), ν_q = P_q(x*)."""


class Batch:
    """PAGs with the same p as one stacked problem, condensed on the side points (the interior
    points of a patch enter only its own block): the engine's
    :class:`~paramopt.solver.assembly.Assembly` scatter of each PAG, offset per PAG."""

    def __init__(self, asms, interior):
        self.asms = asms
        a0 = asms[0]
        self.n, self.p, self.m = len(asms), a0.p, a0.on_sides.size
        self.interior = interior
        self.side = np.setdiff1d(np.arange(a0.unknown_of.shape[1]), interior)
        ns = self.side.size
        # the side scatters of every PAG, offset to its place in the stack
        self.side_matrix_slots = np.concatenate([a.side_matrix_slots + j * a.p * ns * ns for j, a in enumerate(asms)])
        self.side_matrix_entries = np.concatenate([a.side_matrix_entries + j * self.m ** 2
                                                   for j, a in enumerate(asms)])
        self.side_vector_slots = np.concatenate([a.side_vector_slots + j * a.p * ns for j, a in enumerate(asms)])
        self.side_vector_unknowns = np.concatenate([a.side_vector_unknowns + j * self.m for j, a in enumerate(asms)])
        c = np.stack([coordinate_major(a.c.reshape(a.p, -1)) for a in asms])      # (n, p, 2N²)
        self.cb = np.ascontiguousarray(c[..., self.side])                         # fixed side values

    @classmethod
    def of(cls, pags, segments, space, interior) -> "Batch":
        return cls([Assembly(ControlStructure(pag, segments, space), interior) for pag in pags], interior)

    def subset(self, idx) -> "Batch":
        """The batch of the PAGs ``idx`` of this one."""
        return Batch([self.asms[j] for j in idx], self.interior)

    def matrices(self, blocks):
        """Assembled ``(n, m, m)`` on the free side coordinates from side blocks ``(n, p, ns, ns)``."""
        return np.bincount(self.side_matrix_entries, blocks.ravel()[self.side_matrix_slots],
                           self.n * self.m ** 2).reshape(self.n, self.m, self.m)

    def vectors(self, local):
        """Assembled ``(n, m)`` from side vectors ``(n, p, ns)``."""
        return np.bincount(self.side_vector_unknowns, local.ravel()[self.side_vector_slots],
                           self.n * self.m).reshape(self.n, self.m)

    def sides(self, x):
        """Side vectors ``(n, p, ns)`` of the free side coordinates ``x`` ``(n, m)``."""
        z = self.cb.copy()
        z.reshape(-1)[self.side_vector_slots] = x.reshape(-1)[self.side_vector_unknowns]
        return z


def cholesky_ok(H):
    """Which of the stacked symmetric matrices are positive definite: all if one stacked Cholesky
    succeeds, else one LAPACK Cholesky (``dpotrf``) each."""
    try:
        np.linalg.cholesky(H)
        return np.ones(len(H), dtype=bool)
    except np.linalg.LinAlgError:
        return np.array([lapack.dpotrf(h, lower=True, clean=False)[1] == 0 for h in H])


def dual_values(kernel, batch, lam_a, lam_o, mu, nu):
    """min_x L_{μ,ν}(x) (module docstring) for the stacked PAGs as computed (not yet certified), NaN
    where L_{μ,ν} is not positive definite, D_q, P_q ``(n, p, m²)`` and the patch coordinates ``(n, p, 2N²)``
    at the computed minimisers (what :func:`~paramopt.solver.bound_certificate.certified_bounds` certifies)."""
    n, p, m2 = mu.shape
    N2, I, Bd = kernel.N2, batch.interior, batch.side
    W = kernel.W
    blocks = multiplier_blocks(kernel, lam_a, lam_o, mu, nu)   # (n p, 2N², 2N²)
    ok = np.ones(n, dtype=bool)
    L = blocks.shape[1]
    flat = blocks.reshape(len(blocks), L * L)
    pick = lambda r, c: np.take(flat, (r[:, None] * L + c).ravel(), axis=1).reshape(len(blocks), r.size, c.size)  # noqa: E731
    Bbb = pick(Bd, Bd)
    if I.size:
        Bii, Bib = pick(I, I), pick(I, Bd)
        ok &= cholesky_ok(Bii).reshape(n, p).all(axis=1)
        X = np.zeros_like(Bib)
        good = np.repeat(ok, p)
        X[good] = np.linalg.solve(Bii[good], Bib[good])
        Bbb = Bbb - Bib.transpose(0, 2, 1) @ X
    Sb = Bbb.reshape(n, p, Bd.size, Bd.size)
    H = batch.matrices(Sb)
    Sc = np.einsum("npij,npj->npi", Sb, batch.cb)
    h = batch.vectors(Sc)
    const = np.einsum("npi,npi->n", batch.cb, Sc) - ((lam_a * mu ** 2 + lam_o * nu ** 2) * W).sum(axis=(1, 2))
    ok &= cholesky_ok(H)
    value = np.full(n, np.nan)
    x = np.zeros((n, batch.m))
    if ok.any():
        x[ok] = -np.linalg.solve(H[ok], h[ok][..., None])[..., 0]
        value[ok] = const[ok] + np.einsum("ni,ni->n", h[ok], x[ok])
    zb = batch.sides(x)
    z = np.zeros((n * p, 2 * N2))
    z[:, Bd] = zb.reshape(n * p, -1)
    if I.size:
        z[:, I] = -(X @ z[:, Bd, None])[..., 0]
    zx, zy = z[:, :N2], z[:, N2:]
    Ku, Kv = np.split(kernel.K, 5)[:2]
    ux, vx, uy, vy = zx @ Ku.T, zx @ Kv.T, zy @ Ku.T, zy @ Kv.T
    D, P = (ux * vy - uy * vx).reshape(n, p, m2), (ux * vx + uy * vy).reshape(n, p, m2)
    return value, D, P, z.reshape(n, p, 2 * N2)


def interior_coordinates(kernel) -> np.ndarray:
    """The local coordinates (x block, then y) of a patch's interior control points, those not on its sides."""
    ij = [i * kernel.N + j for i in range(1, kernel.N - 1) for j in range(1, kernel.N - 1)]
    return np.array(ij + [kernel.N2 + t for t in ij], dtype=int)


def shor_bounds(problem, pags, iterations=ITERATIONS, above=None, A=None) -> np.ndarray:
    """The bound of the module docstring for PAGs of one p, after ``iterations`` ascent steps
    (a PAG stops early once its computed bound exceeds ``above``); NaN where no positive definite point was
    found or its value could not be certified."""
    check_polynomial(problem)
    w = problem.settings.weights
    k = patch_kernel(problem.space, w, w)
    batch = Batch.of(pags, problem.segments, problem.space, interior_coordinates(k))
    n, p, m2 = batch.n, batch.p, k.W.size
    lam_a, lam_o = w.area, w.orthogonality
    mu = np.full((n, p, m2), (area(problem) if A is None else A) / p)
    nu = np.zeros((n, p, m2))
    best, D, P, best_z = dual_values(k, batch, lam_a, lam_o, mu, nu)
    best_mu, best_nu, asms = mu, nu, batch.asms
    dmu, dnu = (D - mu) * (lam_a > 0), (P - nu) * (lam_o > 0)
    t = np.full(n, FIRST_STEP)
    live = np.arange(n)                      # the PAGs still ascending; batch holds them
    for _ in range(iterations):
        keep = np.isfinite(best[live]) & ~(best[live] > (np.inf if above is None else above))
        if not keep.all():
            live, batch = live[keep], batch.subset(np.flatnonzero(keep)) if keep.any() else None
        if batch is None:
            break
        tl = t[live, None, None]
        mu, nu = best_mu[live] + tl * dmu[live], best_nu[live] + tl * dnu[live]
        value, D, P, z = dual_values(k, batch, lam_a, lam_o, mu, nu)
        up = np.isfinite(value) & ~(value <= best[live])
        j = live[up]
        best[j], best_mu[j], best_nu[j], best_z[j] = value[up], mu[up], nu[up], z[up]
        dmu[j], dnu[j] = (D[up] - mu[up]) * (lam_a > 0), (P[up] - nu[up]) * (lam_o > 0)
        t[live] = np.where(up, np.minimum(1.0, 1.5 * t[live]), 0.5 * t[live])
    # the ascent compares computed values; what is returned is certified (proofs/lower_bounds.md §4)
    ok = np.flatnonzero(np.isfinite(best))
    out = np.full(n, np.nan)
    if ok.size:
        out[ok] = certified_bounds(k, [asms[j] for j in ok], lam_a, lam_o, best_mu[ok], best_nu[ok], best_z[ok])
    return out


def check_polynomial(problem):
    """A :class:`~paramopt.errors.SearchError` for a boundary with NURBS segments (module docstring)."""
    rational = [k + 1 for k, s in enumerate(problem.boundary.segments) if s.rational]
    if rational:
        raise SearchError(
            f"--prune (proven lower bounds, proofs/lower_bounds.md) needs B-spline patches: segments "
            f"{', '.join(map(str, rational))} are NURBS, whose patches' integrals of (6) are not exact under the "
            "Gauss rule the bounds rest on; solve without --prune (every valid PAG, the same best layout)")


def area(problem) -> float:
    """The domain's area A = Σ over the patches of ∫ det, for every map with the boundary (Green)."""
    return float(problem.boundary.area)


def lower_bounds(problem, pags, iterations=ITERATIONS, above=None) -> np.ndarray:
    """LB(PAG) for every PAG of ``pags`` (any p, any order), batched by p: the best of the ascent
    (module docstring), never below :func:`layout_free_bound`.  ``iterations``: ascent steps
    (0: q_min + λ_a A²/p, one solve); ``above``: a PAG stops ascending once its bound exceeds it
    (what the pruned search needs: it is then out)."""
    check_polynomial(problem)
    pags = list(pags)
    w = problem.settings.weights
    A = area(problem)
    free = {p: layout_free_bound(problem, p, A) for p in {pag.p for pag in pags}}
    out = np.array([free[pag.p] for pag in pags], dtype=float)
    if not (w.length > 0 or w.uniformity > 0) or not pags:
        return out  # no quadratic part: no positive definite L_{μ,ν} but at μ constant
    by_p = {}
    for j, pag in enumerate(pags):
        by_p.setdefault(pag.p, []).append(j)
    for idx in by_p.values():
        lb = shor_bounds(problem, [pags[j] for j in idx], iterations, above, A)
        out[idx] = np.where(np.isfinite(lb), np.maximum(lb, out[idx]), out[idx])
    return out


def lower_bound(problem, pag) -> float:
    """LB(PAG) of one PAG (:func:`lower_bounds`)."""
    return float(lower_bounds(problem, [pag])[0])


def layout_free_bound(problem, p, A=None) -> float:
    """λ_a A² / p (with the guard): below (6) of every parameterization with p patches (``A``: the
    area, if known)."""
    check_polynomial(problem)
    A = area(problem) if A is None else A
    return problem.settings.weights.area * A ** 2 / p * (1 - GUARD)


@dataclass(frozen=True)
class LayoutBound:
    """A proven lower bound ``value`` of (6) over every map with one layout, beside the ``objective`` (6) of
    a solved map with it (``proofs/lower_bounds.md`` §5).  ``at_solved_map``: the bound is the one at the solved
    map's own multipliers (μ = D, ν = P; Theorem 5 (b): tight up to the map's stationarity and rounding,
    the map is then the layout's global optimum); otherwise the ascent's (:func:`lower_bound`), which at p =
    p_max stays well below (Theorem 5 (c))."""

    value: float
    objective: float
    at_solved_map: bool

    @property
    def gap_relative(self) -> float:
        """((6) − bound) / |(6)|: how much lower (6) could be with this layout, at most."""
        return (self.objective - self.value) / abs(self.objective) if self.objective else 0.0


def bound_at_map(problem, pag, nets) -> float:
    """The certified bound LB_{μ,ν} of ``pag`` at the multipliers of the map with control ``nets``
    (μ = D, ν = P at its Gauss points; Theorem 5 of ``proofs/lower_bounds.md``), NaN where L_{μ,ν}
    is not positive definite there or its value cannot be certified."""
    check_polynomial(problem)
    w = problem.settings.weights
    k = patch_kernel(problem.space, w, w)
    batch = Batch.of([pag], problem.segments, problem.space, interior_coordinates(k))
    D, P = k.det_and_dot(k.derivatives(np.asarray(nets, dtype=float)))
    mu, nu = D[None], P[None]
    value, _, _, z = dual_values(k, batch, w.area, w.orthogonality, mu, nu)
    if not np.isfinite(value[0]):
        return float("nan")
    return float(certified_bounds(k, batch.asms, w.area, w.orthogonality, mu, nu, z)[0])


def layout_bound(problem, solution) -> LayoutBound | None:
    """The proven lower bound of (6) over every map with ``solution``'s layout: the larger of the bound at
    the solved map (:func:`bound_at_map`) and the ascent's (:func:`lower_bound`); None for a boundary with
    NURBS segments (no bound is proven there, :func:`check_polynomial`).  On one BLAS thread, so the
    bits do not depend on where the search ran."""
    if problem.boundary.rational:
        return None
    with single_threaded():
        ascent = lower_bound(problem, solution.pag)
        at_map = bound_at_map(problem, solution.pag, solution.multipatch.nets)
    if np.isfinite(at_map) and at_map >= ascent:
        return LayoutBound(at_map, solution.objective, True)
    return LayoutBound(ascent, solution.objective, False)
