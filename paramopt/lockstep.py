"""Lockstep solver: the algorithms of :func:`paramopt.solve.solve` for a group of PAGs at once.

The search (:mod:`paramopt.search`) solves thousands of small problems of one
spline space.  This engine runs the linear start (5) and either the authors'
undamped Gauss-Newton steps or the Levenberg-Marquardt rules of
:func:`paramopt.gauss_newton.gauss_newton` on (6) over a group of PAGs in
lockstep: the basis on the Gauss points and the constant patch blocks of the
quadratic functionals are built once per space and weights (:class:`_Kernel`),
J^T J is assembled from dense patch blocks by sum factorisation, patch-interior
control points are eliminated before the global solve (static condensation).
It agrees with ``solve`` to rounding (``tests/test_search.py``).
"""
from __future__ import annotations

import math
import time

import numpy as np
from scipy.linalg import lapack

from .functionals import NAMES
from .gauss_newton import GNResult
from .regularity import certify
from .solve import MultiPatch, Solution
from .structure import ControlStructure

NONLINEAR = ("orthogonality", "skewness", "area")
CACHE = {}  # per process: kernels per (space, weights), Functionals per (space, p)


def cached(key, make):
    if key not in CACHE:
        if len(CACHE) > 64:
            CACHE.clear()
        CACHE[key] = make()
    return CACHE[key]



def _cmajor(a):
    """Patch-local coordinates ordered (xy, i, j): the order of the patch blocks."""
    return np.asarray(a).reshape(len(a), -1, 2).transpose(0, 2, 1).reshape(len(a), -1)


class _Kernel:
    """Per spline space and weights: the basis on the Gauss points (the rule of
    :class:`paramopt.functionals.Functionals`), and the constant patch blocks
    ``kron(I_2, M)`` of the linear functionals Q_l, Q_u of (5) and (6)."""

    def __init__(self, space, weights, start_weights):
        x, w = space.gauss_points()
        B = [space.basis(x, nu) for nu in range(3)]
        self.N2, self.m2 = (space.n + 1) ** 2, x.size ** 2
        self.K = np.vstack([np.kron(B[du], B[dv]) for du, dv in ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))])
        self.sw = np.sqrt(np.outer(w, w)).ravel()
        self.W = W = self.sw ** 2
        Ku, Kv, Kuu, Kuv, Kvv = np.split(self.K, 5)
        gram = lambda A: A.T @ (W[:, None] * A)  # noqa: E731
        Ml, Mu = gram(Ku) + gram(Kv), gram(Kuu) + 2 * gram(Kuv) + gram(Kvv)
        blk = lambda w: np.kron(np.eye(2), w.get("length", 0.0) * Ml + w.get("uniformity", 0.0) * Mu)  # noqa: E731
        self.weights, self.H_lin, self.H_start = weights, blk(weights), blk(start_weights)
        self.lam = {n: math.sqrt(weights[n]) * self.sw for n in NONLINEAR if n in weights}
        self.Phi = np.stack([Ku, Kv], axis=1).reshape(-1, self.N2)          # (m^2 s, N^2)
        # sum factorization of J^T J: d g_s / dC[ij] at (a1, a2) is U_s[a1, i] V_s[a2, j]
        UV = {0: (B[1], B[0]), 1: (B[0], B[1])}                               # s = u, v
        pair = lambda X, Y: (X[:, :, None] * Y[:, None, :]).reshape(len(X), -1)  # noqa: E731
        self.CV = np.stack([pair(UV[s][1], UV[t][1]) for s in (0, 1) for t in (0, 1)])         # (st, a2, jl)
        self.CU = np.concatenate([pair(UV[s][0], UV[t][0]) for s in (0, 1) for t in (0, 1)]).T  # (ik, st a1)
        self.N, self.m = space.n + 1, x.size

    def derivatives(self, nets):
        """(5, P, m^2, 2): g_u, g_v, g_uu, g_uv, g_vv of P patches at the Gauss points."""
        G = np.matmul(self.K, nets.reshape(len(nets), self.N2, 2))
        return G.reshape(len(nets), 5, self.m2, 2).transpose(1, 0, 2, 3)

    def terms(self, nets):
        """The five unweighted functionals of one multi-patch (as :meth:`Functionals.value`)."""
        G = self.derivatives(nets)
        (ux, uy), (vx, vy) = np.moveaxis(G[0], -1, 0), np.moveaxis(G[1], -1, 0)
        P, U, V = ux * vx + uy * vy, ux * ux + uy * uy, vx * vx + vy * vy
        with np.errstate(divide="ignore", invalid="ignore"):
            X = np.stack([U + V, P, P * P / (U * V), ux * vy - uy * vx])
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
        n, loc, N2, m2 = len(nets), _cmajor(nets), self.N2, self.m2
        g = loc @ self.H_lin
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
        N, m = self.N, self.m
        Y = np.matmul(Q.reshape(4, 3 * n * m, m), self.CV).reshape(4, 3 * n, m, N2)
        Z = self.CU @ Y.transpose(0, 2, 1, 3).reshape(4 * m, 3 * n * N2)  # (ik, (3, P, jl))
        Hb = Z.reshape(N, N, 3, n, N, N).transpose(3, 2, 0, 4, 1, 5).reshape(n, 3, N2, N2)
        H = np.empty((n, 2 * N2, 2 * N2))
        H[:, :N2, :N2], H[:, :N2, N2:], H[:, N2:, N2:] = Hb[:, 0], Hb[:, 1], Hb[:, 2]
        H[:, N2:, :N2] = Hb[:, 1].transpose(0, 2, 1)
        w = (r[:, None] * e).sum(0).reshape(2, 2, n, m2).transpose(2, 0, 3, 1).reshape(n * 2, m2 * 2)
        return F, H + self.H_lin, g + (w @ self.Phi).reshape(n, 2 * N2)


class _Assembly:
    """Scatter of patch blocks to the free coordinates of one control structure (§3.1).
    Interior control points of a patch belong to it alone; the Gauss-Newton systems are
    condensed onto the side points (static condensation, beyond the paper)."""

    def __init__(self, S, interior):
        self.p, self.shape, self.nv = S.p, (S.p, S.n + 1, S.n + 1, 2), 2 * S.n_free
        f = S.free_of[S.index.reshape(-1)]
        var = np.where(f[:, None] >= 0, 2 * f[:, None] + np.arange(2), -1).reshape(S.p, -1)
        self.c = np.asarray(S.c, dtype=float)
        self.gsel = np.flatnonzero(var.ravel() >= 0)
        self.gidx = var.ravel()[self.gsel]
        self.var = var = _cmajor(var)
        self.bsel = np.flatnonzero(var.ravel() >= 0)
        self.bidx = var.ravel()[self.bsel]
        self.hsel = np.flatnonzero(((var[:, :, None] >= 0) & (var[:, None, :] >= 0)).ravel())
        self.hidx = (var[:, :, None] * self.nv + var[:, None, :]).ravel()[self.hsel]
        side = np.setdiff1d(np.arange(var.shape[1]), interior)
        self.vi, self.vb = var[:, interior], var[:, side]
        self.sv = np.unique(self.vb[self.vb >= 0])                    # side variables
        compact = np.full(self.nv + 1, -1)
        compact[self.sv] = np.arange(self.sv.size)
        cb = compact[self.vb]
        self.tsel = np.flatnonzero(cb.ravel() >= 0)
        self.tidx = cb.ravel()[self.tsel]
        self.ssel = np.flatnonzero(((cb[:, :, None] >= 0) & (cb[:, None, :] >= 0)).ravel())
        self.sidx = (cb[:, :, None] * self.sv.size + cb[:, None, :]).ravel()[self.ssel]

    def nets(self, x):
        v = self.c.copy()
        v[self.gsel] = x[self.gidx]
        return v.reshape(self.shape)

    def vector(self, g):
        """The assembled vector of patch blocks ``g``."""
        return np.bincount(self.bidx, np.ravel(g)[self.bsel], self.nv)

    def matrix(self, H):
        """The assembled matrix of patch blocks ``H``."""
        return np.bincount(self.hidx, np.ravel(H)[self.hsel], self.nv ** 2).reshape(self.nv, self.nv)

    def diag(self, H):
        """The diagonal of the assembled matrix of patch blocks ``H``."""
        return np.bincount(self.bidx, np.diagonal(H, axis1=1, axis2=2).ravel()[self.bsel], self.nv)

    def quad(self, H, d):
        """``d^T H d`` for the assembled matrix of patch blocks ``H``."""
        loc = np.append(d, 0.0)[self.var]
        return float(np.einsum("pi,pij,pj->", loc, H, loc))


def _linsolve(H, rhs):
    """Cholesky (the normal matrices are SPD as a rule), else LU; NaN if singular."""
    c, info = lapack.dpotrf(H, lower=False, clean=False)
    if info == 0:
        return lapack.dpotrs(c, rhs, lower=False)[0]
    try:
        return np.linalg.solve(H, rhs)
    except np.linalg.LinAlgError:
        return np.full_like(rhs, np.nan)


class _Group:
    """Candidates evaluated and solved together: one kernel call for all their patches."""

    def __init__(self, kernel, structures):
        n = kernel.N
        ij = [i * n + j for i in range(1, n - 1) for j in range(1, n - 1)]
        self.I = np.array(ij + [kernel.N2 + k for k in ij], dtype=int)   # interior, (xy, i, j)
        self.B = np.setdiff1d(np.arange(2 * kernel.N2), self.I)
        self.kernel, self.asms = kernel, [_Assembly(S, self.I) for S in structures]

    def start(self, j):
        """Linear start (5): ``(A^T H A) x = -A^T H c`` from the patch blocks."""
        a, Hs = self.asms[j], self.kernel.H_start
        K, Hc = a.matrix(np.broadcast_to(Hs, (a.p,) + Hs.shape)), a.vector(_cmajor(a.c.reshape(a.p, -1)) @ Hs)
        return _linsolve(K, -Hc) if a.nv else np.zeros(0)

    def evaluate(self, idx, xs, jac=True):
        """(6) of candidates ``idx`` at ``xs`` and, if ``jac``, their (patch blocks H, assembled g)."""
        asms = [self.asms[j] for j in idx]
        out = self.kernel.system(np.concatenate([a.nets(x) for a, x in zip(asms, xs)]), jac)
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
                Hii[s:s + a.p, np.arange(I.size), np.arange(I.size)] += shift[a.vi]
        gi = np.concatenate([g[a.vi] for (_, _, g, _), a in zip(items, asms)])
        try:
            X = np.linalg.solve(Hii, np.concatenate([Hib, gi[..., None]], axis=2)) if I.size else None
        except np.linalg.LinAlgError:
            X = None
        out, s = [], 0
        for (_, Hl, g, shift), a in zip(items, asms):
            e, s = s, s + a.p
            if not a.nv:
                out.append(np.zeros(0))
            elif X is None:  # no interior points, or a singular interior block: the full system
                out.append(_linsolve(a.matrix(Hl) + (0 if shift is None else np.diag(shift)), -g))
            else:
                out.append(self._condensed(a, Hbb[e:s], Hib[e:s], X[e:s], g, shift))
        return out

    @staticmethod
    def _condensed(a, Hbb, Hib, X, g, shift):
        """The step of one candidate from its patches' eliminated interiors ``X = Hii^-1 [Hib, gi]``."""
        XH, Xg, HbiT = X[:, :, :-1], X[:, :, -1], Hib.transpose(0, 2, 1)
        m = a.sv.size
        S = np.bincount(a.sidx, (Hbb - HbiT @ XH).ravel()[a.ssel], m * m).reshape(m, m)
        if shift is not None:
            S[np.arange(m), np.arange(m)] += shift[a.sv]
        r = g[a.sv] - np.bincount(a.tidx, (HbiT @ Xg[..., None]).ravel()[a.tsel], m)
        d = np.zeros(a.nv + 1)  # the last entry stands for the fixed coordinates
        d[a.sv] = _linsolve(S, -r) if m else 0.0
        d[a.vi] = -(Xg + (XH @ d[a.vb][..., None])[..., 0])
        return d[:-1]


def _plain(group, xs, steps, step_tol):
    """``steps`` undamped Gauss-Newton steps each (the authors' scheme), in lockstep."""
    F, HG = group.evaluate(range(len(xs)), xs)
    res = [GNResult(x=x, history=[f], status="" if steps > 0 else "fixed_steps") for x, f in zip(xs, F)]
    active, HG = [j for j in range(len(xs)) if steps > 0], dict(enumerate(HG))
    while active:
        go, stop = [], []
        for j, delta in zip(active, group.solve([(j, *HG.pop(j), None) for j in active])):
            r = res[j]
            r.n_solves += 1
            if not np.all(np.isfinite(delta)):
                r.status = "singular"
                continue
            r.x = r.x + delta
            r.iterations += 1
            if np.linalg.norm(delta) <= step_tol * np.linalg.norm(r.x):
                r.status = "converged"
            elif r.iterations == steps:
                r.status = "fixed_steps"
            (stop if r.status else go).append(j)
        if stop:
            for j, f in zip(stop, group.evaluate(stop, [res[j].x for j in stop], jac=False)):
                res[j].history.append(f)
        if go:
            F, systems = group.evaluate(go, [res[j].x for j in go])
            for j, f, hg in zip(go, F, systems):
                res[j].history.append(f)
                HG[j] = hg
        active = go
    return res


def _lm(group, xs, max_iter, ftol=1e-12, xtol=1e-10, gtol=1e-10, mu0=1e-4):
    """Levenberg-Marquardt with the rules of :func:`paramopt.gauss_newton.gauss_newton`, in lockstep."""
    n = len(xs)
    F, HG = group.evaluate(range(n), xs)
    res = [GNResult(x=x, history=[f]) for x, f in zip(xs, F)]
    st = [{"F": f, "H": H, "g": g, "mu": mu0, "nu": 2.0, "D": None} for f, (H, g) in zip(F, HG)]
    active = list(range(n))
    while active:
        trying = []
        for j in active:
            r, s = res[j], st[j]
            if s["D"] is None:  # a new outer iteration
                r.gradient_norm = 2 * float(np.abs(s["g"]).max(initial=0.0))
                if r.gradient_norm <= gtol * (1 + s["F"]):
                    r.status = "gtol"
                elif r.iterations == max_iter:
                    r.status = "max_iter"
                if r.status:
                    continue
                D = group.asms[j].diag(s["H"])
                s["D"] = np.maximum(D, 1e-12 * max(D.max(initial=0.0), 1e-300))
            r.n_solves += 1
            trying.append(j)
        deltas = group.solve([(j, st[j]["H"], st[j]["g"], st[j]["mu"] * st[j]["D"]) for j in trying])
        trials = [(j, d, -(2 * st[j]["g"] @ d + group.asms[j].quad(st[j]["H"], d))) for j, d in zip(trying, deltas)]
        finite = [t for t in trials if np.all(np.isfinite(t[1]))]
        F_try = dict(zip([t[0] for t in finite], group.evaluate(
            [t[0] for t in finite], [res[t[0]].x + t[1] for t in finite], jac=False))) if finite else {}
        accepted = []
        for j, delta, pred in trials:
            r, s, Ft = res[j], st[j], F_try.get(j, np.inf)
            if np.isfinite(Ft) and Ft < s["F"] and pred > 0:
                s["mu"] *= max(1 / 3, 1 - (2 * (s["F"] - Ft) / pred - 1) ** 3)
                s["nu"] = 2.0
                accepted.append((j, delta))
                continue
            s["mu"], s["nu"] = s["mu"] * s["nu"], s["nu"] * 2
            if np.linalg.norm(delta) <= xtol * (np.linalg.norm(r.x) + xtol):
                r.status = "xtol"
            elif s["mu"] > 1e20:
                r.status = "stalled"
        if accepted:
            idx = [j for j, _ in accepted]
            F, HG = group.evaluate(idx, [res[j].x + d for j, d in accepted])
            for (j, delta), f, (H, g) in zip(accepted, F, HG):
                r, s = res[j], st[j]
                x_old, r.x = r.x, r.x + delta
                r.iterations += 1
                r.history.append(f)
                decrease, s["F"], s["H"], s["g"], s["D"] = s["F"] - f, f, H, g, None
                if decrease <= ftol * f:
                    r.status = "ftol"
                elif np.linalg.norm(delta) <= xtol * (np.linalg.norm(x_old) + xtol):
                    r.status = "xtol"
                if r.status:
                    r.gradient_norm = 2 * float(np.abs(g).max(initial=0.0))
        active = [j for j in active if not res[j].status]
    return res


def fast_group(segments, space, pags, s, screen_only):
    """Solutions (or start values, ``screen_only``) of a group of PAGs."""
    t0 = time.perf_counter()
    kernel = cached(("kernel", space, tuple(s["weights"].items()), tuple(s["start_weights"].items())),
                     lambda: _Kernel(space, s["weights"], s["start_weights"]))
    structures = [ControlStructure(pag, segments, space) for pag in pags]
    group = _Group(kernel, structures)
    xs = [group.start(j) for j in range(len(pags))]

    def value(x, a):  # the unweighted terms and (6), as solve() reports them
        t = kernel.terms(a.nets(x))
        return t, float(sum(s["weights"].get(k, 0.0) * t[k] for k in NAMES))

    starts = [value(x, a) for x, a in zip(xs, group.asms)]
    if screen_only:
        dt = (time.perf_counter() - t0) / len(pags)
        return [{"start_objective": v, "terms": t, "time_s": dt} for t, v in starts]
    res = (_plain(group, xs, s["steps"], s["step_tol"]) if s["steps"] is not None else _lm(group, xs, s["max_iter"]))
    share, out = (time.perf_counter() - t0) / len(pags), []
    for S, a, r, (_, v0) in zip(structures, group.asms, res, starts):
        t1 = time.perf_counter()
        nets = a.nets(r.x)
        terms, objective = value(r.x, a)
        cert = certify(nets, space, max_depth=s["max_depth"])
        mp = MultiPatch(space, nets, list(S.interfaces), list(S.boundary_sides))
        out.append(Solution(mp, terms, objective, v0, s["weights"], s["start_weights"], cert, r.iterations,
                            r.status, list(r.history), share + time.perf_counter() - t1))
    return out


