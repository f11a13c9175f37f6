"""Proven lower bounds on (6) per layout, before any solve (beyond the paper; proofs/lower_bounds.md).

For a PAG with p patches and the fixed boundary of the problem, every choice of
the free control points (every parameterization with that layout, regular or
not, and in particular the one Gauss–Newton ends at) has

    (6) >= LB(PAG) = q_min(PAG) + λ_a A² / p

* ``q_min``: the minimum of the quadratic part λ_l Q_l + λ_u Q_u of (6) over
  the layout's control structure (§3.1: boundary points fixed by (3), the rest
  free, interfaces (4) shared): one linear solve.  The interior points of every
  patch are eliminated once for all patches (they enter only their own patch,
  all patches have the same Gram matrix), so the system has only the side points
  of the layout (28 for the Flow Passage at p = 9).
* ``λ_a A² / p``: the sum of ``∫ det`` over the patches is the domain's area A
  for every map with the boundary (Green; the rule of the kernel integrates det
  exactly), so Cauchy–Schwarz on the p unit squares gives Q_a >= A²/p.
* λ_o Q_o, λ_s Q_s >= 0.

The floating-point value is lowered by the relative guard :data:`GUARD`; a
quadratic part that is not positive definite counts 0 (still a bound).
:func:`layout_free_bound` is the same without the layout: λ_a A² / p.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .kernel import patch_kernel
from .structure import ControlStructure

GUARD = 1e-9
"""Relative safety margin on the computed bound (rounding; proofs/lower_bounds.md §4)."""


@dataclass(frozen=True)
class _Condensed:
    """The quadratic part of (6) of one patch as a form on its side points: ``S`` (nb, nb), one
    coordinate (x and y decouple), and the local ids ``side`` of the side points."""

    S: np.ndarray
    side: np.ndarray


@lru_cache(maxsize=32)
def condensed(space, weights) -> _Condensed:
    """Schur complement of λ_l Ml + λ_u Mu (the kernel's patch Gram matrix) on a patch's side points."""
    kernel = patch_kernel(space, weights, weights)  # only its linear block is read
    N, N2 = kernel.N, kernel.N2
    M = kernel.H_lin[:N2, :N2]
    interior = np.array([i * N + j for i in range(1, N - 1) for j in range(1, N - 1)], dtype=int)
    side = np.setdiff1d(np.arange(N2), interior)
    Mbb, Mbi, Mii = M[np.ix_(side, side)], M[np.ix_(side, interior)], M[np.ix_(interior, interior)]
    S = Mbb - Mbi @ np.linalg.solve(Mii, Mbi.T) if interior.size else Mbb
    return _Condensed(0.5 * (S + S.T), side)


def side_data(pag, segments, space, side):
    """For one PAG: ``(f, z)`` with ``f`` (p, nb) the compact index of each patch's free side point
    (local ids ``side``; -1 where fixed by (3)) and ``z`` (p, nb, 2) the fixed positions (0 where free)."""
    S = ControlStructure(pag, segments, space)
    gid = S.index.reshape(S.p, -1)[:, side]
    free = S.free_of[gid] >= 0
    _, f = np.unique(np.where(free, gid, -1), return_inverse=True)
    f = f.reshape(gid.shape) - (0 if free.all() else 1)
    f[~free] = -1
    z = np.where(free[..., None], 0.0, np.nan_to_num(S.fixed_xy[gid]))
    return f, z


def quadratic_minima(S, fs, zs) -> np.ndarray:
    """min over the free side points of Σ_patches z^T S z (x and y), for PAGs of one p, batched.

    ``fs`` (B, p, nb), ``zs`` (B, p, nb, 2) from :func:`side_data`.  NaN where the assembled
    matrix is not positive definite."""
    fs, zs = np.asarray(fs), np.asarray(zs, dtype=float)
    nB, p, nb = fs.shape
    m = int(fs.max(initial=-1)) + 1
    Sz = np.einsum("ij,bpjc->bpic", S, zs)                   # S z per patch and coordinate
    const = np.einsum("bpic,bpic->b", zs, Sz)
    if m == 0:
        return const
    base = (np.arange(nB) * m)[:, None, None]
    fr = np.where(fs >= 0, fs + base, -1)                    # rows of the stacked systems
    pair = (fr[..., :, None] >= 0) & (fs[..., None, :] >= 0)
    lin = (fr[..., :, None] * m + fs[..., None, :])[pair]
    K = np.bincount(lin, np.broadcast_to(S, pair.shape)[pair], nB * m * m).reshape(nB, m, m)
    sel = fr >= 0
    R = np.stack([np.bincount(fr[sel], Sz[..., c][sel], nB * m) for c in (0, 1)], axis=-1).reshape(nB, m, 2)
    out = np.full(nB, np.nan)
    ok = np.ones(nB, dtype=bool)
    try:
        L = np.linalg.cholesky(K)
    except np.linalg.LinAlgError:  # find the ones that are not positive definite
        L = np.zeros_like(K)
        for j in range(nB):
            try:
                L[j] = np.linalg.cholesky(K[j])
            except np.linalg.LinAlgError:
                ok[j] = False
    Y = np.linalg.solve(L[ok], R[ok])                        # L^-1 R: min = const - |L^-1 R|^2
    out[ok] = const[ok] - np.einsum("bic,bic->b", Y, Y)
    return out


def area(problem) -> float:
    """The domain's area A = Σ over the patches of ∫ det, for every map with the boundary (Green)."""
    return float(problem.boundary.area)


def lower_bounds(problem, pags) -> np.ndarray:
    """LB(PAG) of the module docstring for every PAG of ``pags`` (any p, any order), batched by p."""
    pags = list(pags)
    w, space, segments = problem.settings.weights, problem.space, problem.segments
    C = condensed(space, w)
    out = np.zeros(len(pags))
    by_p = {}
    for j, pag in enumerate(pags):
        by_p.setdefault(pag.p, []).append(j)
    quadratic = w.length > 0 or w.uniformity > 0
    A2 = area(problem) ** 2
    for p, idx in by_p.items():
        q = np.zeros(len(idx))
        if quadratic:
            data = [side_data(pags[j], segments, space, C.side) for j in idx]
            q = quadratic_minima(C.S, np.stack([d[0] for d in data]), np.stack([d[1] for d in data]))
            q = np.where(np.isfinite(q), np.maximum(q, 0.0), 0.0)
        out[idx] = q + w.area * A2 / p
    return out * (1 - GUARD)


def lower_bound(problem, pag) -> float:
    """LB(PAG) of one PAG (:func:`lower_bounds`)."""
    return float(lower_bounds(problem, [pag])[0])


def layout_free_bound(problem, p) -> float:
    """A bound valid for every PAG with ``p`` patches: λ_a A² / p (q_min >= 0; with the guard)."""
    return problem.settings.weights.area * area(problem) ** 2 / p * (1 - GUARD)
