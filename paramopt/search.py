"""The search of §3: every valid PAG with p <= p_max solved, the best regular one chosen.

For each PAG meeting condition (2) the three steps of §3 run (structure §3.1,
linear start (5) §3.2, Gauss-Newton on (6) §3.3), then our regularity
certificate; the result is the certified-regular candidate with the smallest
(6), ties (within ``tie_rtol``) broken by (p, our id).  Candidates are solved
in groups of ``group`` consecutive PAGs (in (p, id) order), one group a task,
over any :class:`concurrent.futures.Executor` (a process pool, or
``dask.distributed.Client.get_executor()``); results are collected by index
and the groups do not depend on the executor, so neither does the result.

``engine="fast"`` (default) runs the algorithms of :func:`paramopt.solve.solve`
(undamped steps, or its Levenberg-Marquardt rules) in lockstep over a group:
J^T J and J^T r come as dense patch blocks (sum factorization over the tensor
Gauss rule), the linear parts of (5)/(6) are constant blocks cached per
spline space, and the interior control points of every patch are eliminated
patch by patch before the global solve.  It agrees with ``engine="reference"``
(``solve`` itself) to rounding; in the step mode it stops once a step is
below ``step_tol`` |x| (status "converged": the steps left change nothing).
``screen=K`` (beyond the paper, which leaves it as future work): rank all
candidates by (6) at the linear start and run Gauss-Newton on the K lowest.
"""
from __future__ import annotations

import ctypes
import math
import os
import signal
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import lapack
from tqdm import tqdm

from pagenum.canonical import from_code
from pagenum.catalog import iter_records, pag_from_record, read_header
from pagenum.generate import iter_codes
from pagenum.shared import authors_catalog_path

from .corners import corner_flags
from .functionals import NAMES, Functionals, normalize_weights
from .gauss_newton import PAPER_WEIGHTS, GNResult
from .regularity import certify
from .solve import START_WEIGHTS, MultiPatch, Solution, solve
from .structure import ControlStructure
from .validity import load_geometry

MAX_P_GENERATE = 12  # the cell (12, 12) alone has 1.1 million PAGs; beyond, pass a catalog
SCREENED_OUT = "screened-out"
NONLINEAR = ("orthogonality", "skewness", "area")


class SearchError(ValueError):
    """No valid PAG, or a search that cannot be run as asked."""


@dataclass
class Candidate:
    """One valid PAG and its result (``objective`` None where screened out)."""

    index: int
    b: int
    p: int
    id: int
    pag: object
    authors_id: str | None = None
    authors_ids: list = field(default_factory=list)
    objective: float | None = None
    start_objective: float | None = None
    terms: dict = field(default_factory=dict)
    weights: dict = field(default_factory=dict)
    regularity: dict = field(default_factory=dict)
    time_s: float = 0.0
    iterations: int = 0
    status: str = ""
    solution: Solution | None = None

    label = property(lambda self: f"({self.b}|{self.p}|{self.id})")
    regular = property(lambda self: self.regularity.get("status") == "certified-regular")


@dataclass
class SearchResult:
    """``best``: the chosen candidate with its ``solution`` (None if no candidate
    is certified regular); ``candidates``: every valid PAG in (p, id) order."""

    best: Candidate | None
    candidates: list
    valid_pags: int
    time_s: float
    nonconvex: tuple
    p_max: int
    screened: int | None = None

    @property
    def multipatch(self):
        return None if self.best is None else self.best.solution.multipatch

    def __str__(self):
        c = self.best
        best = "none certified regular" if c is None else (
            f"best {c.label}" + (f" = authors' {c.authors_id}" if c.authors_id else "") + f", (6) = {c.objective:.6g}")
        return f"{self.valid_pags} valid PAGs (p <= {self.p_max}), {best}, {self.time_s:.2f} s"


# ------------------------------------------------------------------ fast engine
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
            X = np.linalg.solve(Hii, np.concatenate([Hib, gi[..., None]], axis=2))
        except np.linalg.LinAlgError:
            X = None
        out, s = [], 0
        for (_, Hl, g, shift), a in zip(items, asms):
            e, s = s, s + a.p
            if X is None:  # a singular interior block: the full system
                K = a.matrix(Hl) + (0 if shift is None else np.diag(shift))
                out.append(_linsolve(K, -g))
                continue
            XH, Xg, HbiT = X[e:s, :, :-1], X[e:s, :, -1], Hib[e:s].transpose(0, 2, 1)
            m = a.sv.size
            S = np.bincount(a.sidx, (Hbb[e:s] - HbiT @ XH).ravel()[a.ssel], m * m).reshape(m, m)
            if shift is not None:
                S[np.arange(m), np.arange(m)] += shift[a.sv]
            r = g[a.sv] - np.bincount(a.tidx, (HbiT @ Xg[..., None]).ravel()[a.tsel], m)
            d = np.zeros(a.nv + 1)
            d[a.sv] = _linsolve(S, -r) if m else 0.0
            d[a.vi] = -(Xg + (XH @ d[a.vb][..., None])[..., 0])
            out.append(d[:-1])
        return out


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


def _fast_group(segments, space, pags, s, screen_only):
    """Solutions (or start values, ``screen_only``) of a group of PAGs."""
    t0 = time.perf_counter()
    kernel = _cached(("kernel", space, tuple(s["weights"].items()), tuple(s["start_weights"].items())),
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


# ------------------------------------------------------------------- workers
_CACHE = {}  # per process: kernels per (space, weights), Functionals per (space, p)


def _cached(key, make):
    if key not in _CACHE:
        if len(_CACHE) > 64:
            _CACHE.clear()
        _CACHE[key] = make()
    return _CACHE[key]


def _reference(segments, space, pag, s, screen_only):
    fun = _cached(("functionals", space, pag.p), lambda: Functionals(space, pag.p))
    if screen_only:
        sol = solve((segments, space), pag, s["weights"], s["start_weights"], steps=0, functionals=fun)
        return {"start_objective": sol.start_objective, "terms": None, "time_s": sol.time_s}
    return solve((segments, space), pag, s["weights"], s["start_weights"], steps=s["steps"], method=s["method"],
                 max_iter=s["max_iter"], functionals=fun, max_depth=s["max_depth"])


def _run_group(segments, space, settings, items, screen_only=False, worker=True):
    """One task: a group of ``(index, pag)``; the boundary is pickled once per task."""
    if worker and _CACHE.get("blas") != os.getpid():  # also for dask workers: once per process
        _CACHE["blas"] = os.getpid()
        blas_threads(1)
    idx, pags = [i for i, _ in items], [g for _, g in items]
    if settings["engine"] == "fast" and (settings["steps"] is not None or settings["method"] == "lm"):
        return list(zip(idx, _fast_group(segments, space, pags, settings, screen_only)))
    return [(i, _reference(segments, space, g, settings, screen_only)) for i, g in items]


_BLAS = [(f"{a}_get_num_threads{s}", f"{a}_set_num_threads{s}")
         for a in ("scipy_openblas", "openblas") for s in ("64_", "", "_64_")]


def blas_threads(n=None):
    """Set (to ``n``) and return the previous thread counts of the OpenBLAS
    libraries loaded (numpy's, scipy's): the search's tiny dense solves run
    5-50 times slower threaded on a busy machine, so it runs them on one."""
    try:
        with open("/proc/self/maps") as fh:
            paths = sorted({ln.split()[-1] for ln in fh if "openblas" in ln.lower() and "/" in ln})
    except OSError:
        return {}
    prev = {}
    for path in paths:
        lib = ctypes.CDLL(path)
        for get, put in _BLAS:
            if hasattr(lib, get) and hasattr(lib, put):
                prev[path] = getattr(lib, get)()
                if n is not None:
                    getattr(lib, put)(int(n[path] if isinstance(n, dict) else n))
                break
    return prev


def _worker_init():
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent cancels on Ctrl-C
    blas_threads(1)


# ------------------------------------------------------------------ the search
def _nonconvex(B, corners):
    if isinstance(corners, str):
        return tuple(corner_flags(B, corners))
    flags = tuple(bool(c) for c in corners)
    if len(flags) != B.b:
        raise SearchError(f"corners has {len(flags)} flags, the boundary has b = {B.b} corners")
    return flags


def _check_generate(p_max):
    if p_max > MAX_P_GENERATE:
        raise SearchError(f"p_max = {p_max} is too large to generate the PAGs on the fly (at most "
                          f"{MAX_P_GENERATE}; the cell (12, 12) alone has 1.1 million); pass catalog= with a "
                          "JSONL catalog written by 'pagenum catalog'")


def _generated(b, p_max, nonconvex):
    """Valid ``(p, id, pag)`` from generator G, in (p, our id) order.  Condition
    (2) is read off the code (segment k meets patch t where code[4t + r] = k - 1,
    :mod:`pagenum.canonical`) before the PAG is built."""
    corners = [k for k, f in enumerate(nonconvex) if f]
    for p in range(1, p_max + 1):
        for i, code in enumerate(iter_codes(b, p), 1):
            patch = [0] * b
            for q, c in enumerate(code):
                if c < b:
                    patch[c] = q >> 2
            if all(patch[k] != patch[(k + 1) % b] for k in corners):
                yield p, i, from_code(b, code)


def _from_catalogs(paths, b, p_max, nonconvex):
    """Valid ``(p, id, pag)`` from JSONL catalogs (:mod:`pagenum.catalog`), which must cover p = 1..p_max."""
    paths = [paths] if isinstance(paths, (str, os.PathLike)) else list(paths)
    cells = {int(p) for path in paths if read_header(path)["b"] == b for p in read_header(path)["cells"]}
    missing = sorted(set(range(1, p_max + 1)) - cells)
    if missing:
        raise SearchError(f"the catalog(s) {[str(p) for p in paths]} have no cells (b = {b}, p) for p = {missing}; "
                          f"write them with 'pagenum catalog {b} {p_max} -o FILE'")
    seen = {}
    for path in paths:
        for rec in iter_records(path):
            if rec["b"] == b and rec["p"] <= p_max and (rec["p"], rec["id"]) not in seen:
                pag = pag_from_record(rec)
                seen[(rec["p"], rec["id"])] = pag if pag.is_valid_for(nonconvex) else None
    return [(p, i, g) for (p, i), g in sorted(seen.items()) if g is not None]


def _no_valid_pag(b, p_max, nonconvex):
    pattern = "".join("N" if f else "C" for f in nonconvex)
    msg = (f"no PAG with p <= {p_max} is valid for the corner pattern {pattern} "
           f"(corners 1..{b}, N non-convex, C convex; condition (2))")
    try:
        from pagenum.fewest import fewest_patches
    except ImportError:
        return SearchError(msg + "; try a larger p_max")
    need = fewest_patches(nonconvex)[0]  # pagenum.fewest: the least p with a valid PAG
    return SearchError(msg + f"; a valid PAG needs at least {need} patches: use p_max >= {need}")


def _authors_ids(cands, b, authors):
    """The authors' rows (b|p|row) of each candidate (b <= 10, their catalogs)."""
    if authors is False or b > 10 or authors_catalog_path(b) is None:
        return
    from pagenum.reconcile import AuthorsIndex
    index = AuthorsIndex([authors_catalog_path(b)])
    for c in cands:
        c.authors_ids = [f"({b}|{c.p}|{r})" for r in index.cell(b, c.p).rows_of(c.id)]
        c.authors_id = c.authors_ids[0] if c.authors_ids else None


def _dispatch(executor, size, items, payload, screen_only, bar):
    """Solve ``(index, pag)`` items, groups of ``size`` submitted as they fill; results by index."""
    out, futures, group = {}, [], []

    def flush():
        if executor is None:
            res = _run_group(*payload, group, screen_only, worker=False)
            out.update(res)
            bar.update(len(res))
        else:
            futures.append(executor.submit(_run_group, *payload, list(group), screen_only))
        group.clear()

    def collect(block):
        nonlocal futures
        done, pending = wait(futures, timeout=None if block else 0, return_when=FIRST_COMPLETED)
        for f in done:
            res = f.result()
            out.update(res)
            bar.update(len(res))
        futures = list(pending)

    try:
        for item in items:
            group.append(item)
            if len(group) == size:
                flush()
                if futures:
                    collect(False)
        if group:
            flush()
        while futures:
            collect(True)
    except BaseException:
        for f in futures:
            f.cancel()
        raise
    return out


def search(boundary, p_max=None, weights=None, start_weights=None, corners="geometry", catalog=None,
           workers=None, executor=None, screen=None, steps=None, progress=True, method="lm",
           engine="fast", max_iter=100, max_depth=8, authors=None, group=16, tie_rtol=1e-9,
           keep_solutions=False, step_tol=1e-12):
    """Search all PAGs with p <= ``p_max`` valid for ``boundary`` (§3); a :class:`SearchResult`.

    ``boundary``: a :class:`~paramopt.boundary.Boundary`, path or geometry name;
    ``weights``/``start_weights``: of (6)/(5) (default the boundary's
    ``weights``/``initial_weights``); ``corners``: "geometry", "groups" (the
    authors' corner_groups) or b flags (True = non-convex); ``catalog``: None
    (generate on the fly) or JSONL catalog path(s); ``workers``: processes of
    the default pool (1: in-process); ``executor``: any Executor instead;
    ``steps``/``method``/``max_iter``/``max_depth``: as :func:`paramopt.solve.solve`;
    ``screen``: K, see the module doc; ``authors``: False skips the authors'
    ids; ``keep_solutions``: keep every candidate's Solution, not only the best's.
    """
    t0 = time.perf_counter()
    B = load_geometry(boundary)
    if not B.in_common_space:
        B = B.to_common_space()[0]
    b, meta = B.b, B.meta
    p_max = p_max or B.p_max
    if not p_max:
        raise SearchError("p_max is not given and the boundary has none")
    if catalog is None:
        _check_generate(p_max)
    if engine not in ("fast", "reference"):
        raise ValueError(f"engine must be 'fast' or 'reference', got {engine!r}")
    nonconvex = _nonconvex(B, corners)
    weights = normalize_weights(weights if weights is not None else meta.get("weights") or PAPER_WEIGHTS)
    start_weights = normalize_weights(start_weights if start_weights is not None
                                      else meta.get("initial_weights") or START_WEIGHTS)
    settings = {"weights": weights, "start_weights": start_weights, "steps": steps, "method": method,
                "engine": engine, "max_iter": max_iter, "max_depth": max_depth, "step_tol": step_tol}
    payload = (B.control_points, B.space, settings)
    source = _generated(b, p_max, nonconvex) if catalog is None else _from_catalogs(catalog, b, p_max, nonconvex)
    cands = []

    def numbered(items):  # candidates numbered in (p, id) order as they come
        for p, i, pag in items:
            cands.append(Candidate(len(cands), b, p, i, pag, weights=weights))
            yield len(cands) - 1, pag

    own = None
    workers = workers or os.cpu_count() or 1
    if executor is None and workers > 1:
        executor = own = ProcessPoolExecutor(max_workers=workers, initializer=_worker_init)
    blas = blas_threads(1) if executor is None else None
    bar = tqdm(desc=B.name or "search", disable=not progress, unit="PAG", leave=False)
    try:
        if screen is None:
            results = _dispatch(executor, group, numbered(source), payload, False, bar)
        else:
            starts = _dispatch(executor, group, numbered(source), payload, True, bar)
            ranked = sorted(starts, key=lambda i: (starts[i]["start_objective"], cands[i].p, cands[i].id))
            chosen = sorted(ranked[:max(0, int(screen))])
            bar.set_description(f"{B.name or 'search'}: {len(chosen)} screened in")
            results = _dispatch(executor, group, [(i, cands[i].pag) for i in chosen], payload, False, bar)
            for i, r in starts.items():
                if i not in results:
                    c = cands[i]
                    c.start_objective, c.terms, c.time_s, c.status = (r["start_objective"], r["terms"],
                                                                      r["time_s"], SCREENED_OUT)
                    c.regularity = {"status": SCREENED_OUT, "min_det": None, "min_scaled_jacobian": None}
    except BaseException:
        if own is not None:
            own.shutdown(wait=False, cancel_futures=True)
            own = None
        raise
    finally:
        bar.close()
        if own is not None:
            own.shutdown(wait=True)
        if blas:
            blas_threads(blas)
    if not cands:
        raise _no_valid_pag(b, p_max, nonconvex)
    for i, sol in results.items():
        c, cert = cands[i], sol.certificate
        c.objective, c.start_objective, c.terms = sol.objective, sol.start_objective, sol.terms
        c.regularity = {"status": cert.status, "min_det": cert.min_det, "min_scaled_jacobian": cert.min_scaled_jacobian}
        c.time_s, c.iterations, c.status, c.solution = sol.time_s, sol.iterations, sol.status, sol
    regular = [c for c in cands if c.regular]
    best = None
    if regular:
        low = min(c.objective for c in regular)
        best = min((c for c in regular if c.objective <= low + tie_rtol * abs(low)), key=lambda c: (c.p, c.id))
    for c in cands:
        if not keep_solutions and c is not best:
            c.solution = None
    _authors_ids(cands, b, authors)
    return SearchResult(best, cands, len(cands), time.perf_counter() - t0, nonconvex, p_max,
                        None if screen is None else int(screen))
