"""The Gauss–Newton systems of a group of PAGs, assembled and solved together (§3.2, §3.3).

A :class:`Group` holds the control structures (§3.1) of several PAGs of one
spline space and a :class:`~paramopt.solver.kernel.PatchKernel`.  It
evaluates (6) and its Gauss–Newton system for all of them in one kernel call,
solves the linear start (5), and solves the Gauss–Newton steps with the
interior control points of every patch eliminated first (static
condensation: a patch's interior points belong to it alone), then one small
system on the side points per PAG.  Dense Cholesky (the systems are SPD as a
rule), else LU, NaN where singular.  A candidate's numbers are the same bits in
any group (alone, with others, in any order): every batched product and
factorisation works patch by patch (:func:`eliminated`,
:meth:`~paramopt.solver.kernel.PatchKernel.system`), so the exact pruning of
the search may solve the PAGs in other groups than the exhaustive search.
For a rational boundary the kernel is a
:class:`~paramopt.solver.rational_kernel.MixedKernel` and every patch has its
own (by its weights); a B-spline boundary runs the one shared kernel as before.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from .kernel import coordinate_major


class Assembly:
    """Scatter of patch blocks to the free coordinates of one control structure (§3.1).
    Interior control points of a patch belong to it alone; the Gauss–Newton systems are
    condensed onto the side points (static condensation, beyond the paper).

    The free coordinates ("unknowns") are numbered ``0 .. n_unknowns - 1``; a patch block
    is indexed by the patch's local coordinates.  Each scatter is a pair: the ``*_slots``
    of the flattened patch blocks that belong to an unknown, and the unknown (or the
    entry ``row * n + column`` of the assembled matrix) each slot goes to:

    * ``net_slots`` / ``net_unknowns``: the control nets ``(p, n+1, n+1, 2)``;
    * ``vector_slots`` / ``vector_unknowns`` and ``matrix_slots`` / ``matrix_entries``:
      the coordinate-major patch vectors and matrices (the kernel's order);
    * ``unknown_of`` ``(p, 2(n+1)²)``: the unknown of each local coordinate, -1 where fixed;
      ``interior_unknowns`` and ``side_unknowns`` its interior and side columns;
    * ``on_sides``: the unknowns on patch sides (sorted), the condensed system's; and
      ``side_vector_*`` / ``side_matrix_*``: the scatters of the side blocks onto them.
    """

    def __init__(self, S, interior):
        self.p, self.shape, self.n_unknowns = S.p, (S.p, S.n + 1, S.n + 1, 2), 2 * S.n_free
        f = S.free_of[S.index.reshape(-1)]
        var = np.where(f[:, None] >= 0, 2 * f[:, None] + np.arange(2), -1).reshape(S.p, -1)
        self.c = np.asarray(S.c, dtype=float)
        self.net_slots, self.net_unknowns = _scatter(var)
        self.unknown_of = var = coordinate_major(var)
        self.vector_slots, self.vector_unknowns = _scatter(var)
        self.matrix_slots, self.matrix_entries = _scatter(_pairs(var, self.n_unknowns))
        side = np.setdiff1d(np.arange(var.shape[1]), interior)
        self.interior_unknowns, self.side_unknowns = var[:, interior], var[:, side]
        self.on_sides = np.unique(self.side_unknowns[self.side_unknowns >= 0])
        compact = np.full(self.n_unknowns + 1, -1)
        compact[self.on_sides] = np.arange(self.on_sides.size)
        cb = compact[self.side_unknowns]
        self.side_vector_slots, self.side_vector_unknowns = _scatter(cb)
        self.side_matrix_slots, self.side_matrix_entries = _scatter(_pairs(cb, self.on_sides.size))

    def nets(self, x):
        v = self.c.copy()
        v[self.net_slots] = x[self.net_unknowns]
        return v.reshape(self.shape)

    def vector(self, g):
        """The assembled vector of patch blocks ``g``."""
        return np.bincount(self.vector_unknowns, np.ravel(g)[self.vector_slots], self.n_unknowns)

    def matrix(self, H):
        """The assembled matrix of patch blocks ``H``."""
        n = self.n_unknowns
        return np.bincount(self.matrix_entries, np.ravel(H)[self.matrix_slots], n * n).reshape(n, n)

    def diag(self, H):
        """The diagonal of the assembled matrix of patch blocks ``H``."""
        return np.bincount(self.vector_unknowns, np.diagonal(H, axis1=1, axis2=2).ravel()[self.vector_slots],
                           self.n_unknowns)

    def quad(self, H, d):
        """``d^T H d`` for the assembled matrix of patch blocks ``H``."""
        loc = np.append(d, 0.0)[self.unknown_of]
        return float(np.einsum("pi,pij,pj->", loc, H, loc))


def _scatter(index):
    """``(slots, targets)``: the flat positions of ``index`` that are >= 0 and their values."""
    slots = np.flatnonzero(index.ravel() >= 0)
    return slots, index.ravel()[slots]


def _pairs(index, n):
    """The entry ``row * n + column`` of every pair of a patch's local coordinates, -1 where one is fixed."""
    pairs = index[:, :, None] * n + index[:, None, :]
    return np.where((index[:, :, None] >= 0) & (index[:, None, :] >= 0), pairs, -1)


def linsolve(H, rhs):
    """Cholesky (the normal matrices are SPD as a rule), else LU; NaN if singular."""
    c, info = lapack.dpotrf(H, lower=False, clean=False)
    if info == 0:
        return lapack.dpotrs(c, rhs, lower=False)[0]
    try:
        return np.linalg.solve(H, rhs)
    except np.linalg.LinAlgError:
        return np.full_like(rhs, np.nan)


def eliminated(Hii, rhs, cut):
    """``Hii^-1 rhs`` patch by patch (stacked LAPACK, one factorisation per patch), cut into the
    candidates' slices ``cut``; a candidate with a singular patch block gets None.  Each slice is
    the same bits whatever the other candidates are (a failure elsewhere does not change it)."""
    try:
        X = np.linalg.solve(Hii, rhs)
        return [X[e:s] for e, s in zip(cut[:-1], cut[1:])]
    except np.linalg.LinAlgError:
        out = []
        for e, s in zip(cut[:-1], cut[1:]):
            try:
                out.append(np.linalg.solve(Hii[e:s], rhs[e:s]))
            except np.linalg.LinAlgError:
                out.append(None)
        return out


class Group:
    """Candidates evaluated and solved together: one kernel call for all their patches."""

    def __init__(self, kernel, structures):
        n = kernel.N
        ij = [i * n + j for i in range(1, n - 1) for j in range(1, n - 1)]
        self.I = np.array(ij + [kernel.N2 + k for k in ij], dtype=int)   # interior, (xy, i, j)
        self.B = np.setdiff1d(np.arange(2 * kernel.N2), self.I)
        self.kernel, self.asms = kernel, [Assembly(S, self.I) for S in structures]
        self.patch_kernels = None if not hasattr(kernel, "of") else [kernel.of(S.patch_weights) for S in structures]

    def start(self, j):
        """Linear start (5): ``(A^T H A) x = -A^T H c`` from the patch blocks."""
        a = self.asms[j]
        loc = coordinate_major(a.c.reshape(a.p, -1))
        if self.patch_kernels is None:
            Hs = self.kernel.H_start
            K, Hc = a.matrix(np.broadcast_to(Hs, (a.p,) + Hs.shape)), a.vector(loc @ Hs)
        else:
            Hs = self.kernel.start_blocks(self.patch_kernels[j])
            K, Hc = a.matrix(Hs), a.vector(np.matmul(loc[:, None, :], Hs)[:, 0])
        return linsolve(K, -Hc) if a.n_unknowns else np.zeros(0)

    def terms(self, j, nets):
        """The five unweighted functionals of candidate ``j`` with the control nets ``nets``."""
        if self.patch_kernels is None:
            return self.kernel.terms(nets)
        return self.kernel.terms(nets, self.patch_kernels[j])

    def evaluate(self, idx, xs, jac=True):
        """(6) of candidates ``idx`` at ``xs`` and, if ``jac``, their (patch blocks H, assembled g)."""
        asms = [self.asms[j] for j in idx]
        nets = np.concatenate([a.nets(x) for a, x in zip(asms, xs)])
        if self.patch_kernels is None:
            out = self.kernel.system(nets, jac)
        else:
            out = self.kernel.system(nets, [k for j in idx for k in self.patch_kernels[j]], jac)
        Fp = out[0] if jac else out
        cut = np.cumsum([0] + [a.p for a in asms])
        F = np.add.reduceat(Fp, cut[:-1]).tolist()
        if not jac:
            return F
        return F, [(out[1][s:e], a.vector(out[2][s:e])) for a, s, e in zip(asms, cut[:-1], cut[1:])]

    def solve(self, items):
        """Gauss-Newton steps ``-(H + diag(shift))^{-1} g`` for ``(j, H, g, shift or None)``:
        the interior points of all patches eliminated at once, then one small solve each."""
        if not items:
            return []
        asms = [self.asms[j] for j, *_ in items]
        H = np.concatenate([it[1] for it in items])
        I, B = self.I, self.B
        Hii, Hib, Hbb = H[:, I[:, None], I], H[:, I[:, None], B], H[:, B[:, None], B]
        for (_, _, _, shift), a, s in zip(items, asms, np.cumsum([0] + [a.p for a in asms])):
            if shift is not None:
                Hii[s:s + a.p, np.arange(I.size), np.arange(I.size)] += shift[a.interior_unknowns]
        gi = np.concatenate([g[a.interior_unknowns] for (_, _, g, _), a in zip(items, asms)])
        rhs = np.concatenate([Hib, gi[..., None]], axis=2)
        cut = np.cumsum([0] + [a.p for a in asms])
        X = eliminated(Hii, rhs, cut) if I.size else [None] * len(items)
        out = []
        for (_, Hl, g, shift), a, e, s, Xj in zip(items, asms, cut[:-1], cut[1:], X):
            if not a.n_unknowns:
                out.append(np.zeros(0))
            elif Xj is None:  # no interior points, or a singular interior block: the full system
                out.append(linsolve(a.matrix(Hl) + (0 if shift is None else np.diag(shift)), -g))
            else:
                out.append(self._condensed(a, Hbb[e:s], Hib[e:s], Xj, g, shift))
        return out

    @staticmethod
    def _condensed(a, Hbb, Hib, X, g, shift):
        """The step of one candidate from its patches' eliminated interiors ``X = Hii^-1 [Hib, gi]``."""
        XH, Xg, HbiT = X[:, :, :-1], X[:, :, -1], Hib.transpose(0, 2, 1)
        m = a.on_sides.size
        S = np.bincount(a.side_matrix_entries, (Hbb - HbiT @ XH).ravel()[a.side_matrix_slots],
                        m * m).astype(float).reshape(m, m)
        if shift is not None:
            S[np.arange(m), np.arange(m)] += shift[a.on_sides]
        r = g[a.on_sides] - np.bincount(a.side_vector_unknowns, (HbiT @ Xg[..., None]).ravel()[a.side_vector_slots],
                                        m)
        d = np.zeros(a.n_unknowns + 1)  # the last entry stands for the fixed coordinates
        d[a.on_sides] = linsolve(S, -r) if m else 0.0
        d[a.interior_unknowns] = -(Xg + (XH @ d[a.side_unknowns][..., None])[..., 0])
        return d[:-1]
