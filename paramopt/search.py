"""The search of §3: every valid PAG with p <= p_max solved, the best regular one chosen.

For each PAG meeting condition (2) the three steps of §3 run (structure §3.1,
linear start (5) §3.2, Gauss-Newton on (6) §3.3), then our regularity
certificate; the result is the certified-regular candidate with the smallest
(6), ties (within ``tie_rtol``) broken by (p, our id).  The work is spread in
batches over any :class:`concurrent.futures.Executor` (a process pool, or
``dask.distributed.Client.get_executor()``); results are collected by index,
so they do not depend on the executor or the number of workers.

``engine="fast"`` (default) runs the same algorithms as :func:`paramopt.solve.solve`
on small dense per-patch blocks (the Gauss-Newton normal matrix is assembled
from 2(n+1)^2-square patch blocks, the linear parts of (5)/(6) are constant
blocks cached per spline space); it agrees with ``engine="reference"`` (which
calls ``solve`` itself) up to rounding.  ``screen=K`` (beyond the paper, which
leaves it as future work): rank all candidates by (6) at the linear start and
run Gauss-Newton on the K lowest only.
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
from tqdm import tqdm

from pagenum.canonical import from_code
from pagenum.catalog import iter_records, pag_from_record
from pagenum.generate import iter_codes
from pagenum.shared import authors_catalog_path

from .corners import corner_flags
from .functionals import NAMES, Functionals, normalize_weights
from .gauss_newton import PAPER_WEIGHTS, GNResult
from .regularity import certify
from .solve import START_WEIGHTS, MultiPatch, Solution, solve
from .structure import ControlStructure
from .validity import load_geometry

MAX_P_GENERATE = 12  # (12, 12) alone has 1.1 million PAGs; beyond, pass a catalog
SCREENED_OUT = "screened-out"


class SearchError(ValueError):
    """No valid PAG, or a search that cannot be run as asked."""


@dataclass
class Candidate:
    """One valid PAG and its result; ``objective`` None where screened out."""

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

    @property
    def label(self):
        return f"({self.b}|{self.p}|{self.id})"

    @property
    def regular(self):
        return self.regularity.get("status") == "certified-regular"


@dataclass
class SearchResult:
    """``best``: the chosen candidate (with its ``solution``), None if no
    candidate is certified regular; ``candidates`` in (p, id) order."""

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
        best = "none certified regular" if self.best is None else (
            f"best {self.best.label}" + (f" = authors' {self.best.authors_id}" if self.best.authors_id else "")
            + f", (6) = {self.best.objective:.6g}")
        return f"{self.valid_pags} valid PAGs (p <= {self.p_max}), {best}, {self.time_s:.2f} s"


# ------------------------------------------------------------------ fast engine
_DD = ((1, 0), (0, 1), (2, 0), (1, 1), (0, 2))


class _Kernel:
    """Per spline space and weights: basis matrices on the Gauss points (as in
    :class:`paramopt.functionals.Functionals`) and the constant patch blocks
    of the linear functionals."""

    def __init__(self, space, weights, start_weights):
        x, w = space.gauss_points()
        B = [space.basis(x, nu) for nu in range(3)]
        self.N2, self.m2 = (space.n + 1) ** 2, x.size ** 2
        self.K = np.vstack([np.kron(B[du], B[dv]) for du, dv in _DD])  # (5 m^2, N^2)
        self.sw = np.sqrt(np.outer(w, w)).ravel()
        self.W = self.sw ** 2
        Ku, Kv, Kuu, Kuv, Kvv = np.split(self.K, 5)
        gram = lambda A: A.T @ (self.W[:, None] * A)  # noqa: E731
        Ml, Mu = gram(Ku) + gram(Kv), gram(Kuu) + 2 * gram(Kuv) + gram(Kvv)
        blk = lambda w: np.kron(np.eye(2), w.get("length", 0.0) * Ml + w.get("uniformity", 0.0) * Mu)  # noqa: E731
        self.weights, self.H_lin, self.H_start = weights, blk(weights), blk(start_weights)
        self.Ku, self.Kv = Ku, Kv
        self.nonlinear = [(n, math.sqrt(weights[n])) for n in ("orthogonality", "skewness", "area") if n in weights]

    def derivatives(self, nets):
        """(5, p, m^2, 2): g_u, g_v, g_uu, g_uv, g_vv at the Gauss points."""
        G = np.matmul(self.K, nets.reshape(len(nets), self.N2, 2))
        return G.reshape(len(nets), 5, self.m2, 2).transpose(1, 0, 2, 3)

    def terms(self, G):
        """The five unweighted functionals of :mod:`paramopt.functionals`."""
        gu, gv, guu, guv, gvv = G
        W = self.W
        P = np.sum(gu * gv, axis=-1)
        U, V = np.sum(gu * gu, axis=-1), np.sum(gv * gv, axis=-1)
        det = gu[..., 0] * gv[..., 1] - gu[..., 1] * gv[..., 0]
        sq = lambda a: float(np.sum(W[:, None] * a * a)) if a.ndim == 3 else float(np.sum(W * a * a))  # noqa: E731
        with np.errstate(divide="ignore", invalid="ignore"):
            skew = P * P / (U * V)
        return {"length": sq(gu) + sq(gv), "uniformity": sq(guu) + 2 * sq(guv) + sq(gvv),
                "orthogonality": sq(P), "skewness": sq(skew), "area": sq(det)}

    def value(self, nets):
        t = self.terms(self.derivatives(nets))
        return float(sum(lam * t[n] for n, lam in self.weights.items()))

    def system(self, nets):
        """``(F, H, g)``: (6), patch blocks of J^T J (p, L, L) and of J^T r (p, L)."""
        G = self.derivatives(nets)
        gu, gv = G[0], G[1]
        sw = self.sw[None, :, None]
        rows, cols = [], []
        for name, s in self.nonlinear:
            P = np.sum(gu * gv, axis=-1, keepdims=True)
            if name == "orthogonality":
                r, cu, cv = sw * P, sw * gv, sw * gu
            elif name == "area":
                r = sw * (gu[..., :1] * gv[..., 1:] - gu[..., 1:] * gv[..., :1])
                cu = sw * np.concatenate([gv[..., 1:], -gv[..., :1]], axis=-1)
                cv = sw * np.concatenate([-gu[..., 1:], gu[..., :1]], axis=-1)
            else:
                U, V = np.sum(gu * gu, axis=-1, keepdims=True), np.sum(gv * gv, axis=-1, keepdims=True)
                f = 2 * sw * P / (U * V)
                r, cu, cv = sw * P * P / (U * V), f * (gv - (P / U) * gu), f * (gu - (P / V) * gv)
            rows.append(s * r[..., 0])
            # d r_a / d C[ij, c] = cu[a, c] Ku[a, ij] + cv[a, c] Kv[a, ij]; columns (c, ij)
            cols.append((s * cu[..., None] * self.Ku[None, :, None, :] + s * cv[..., None] * self.Kv[None, :, None, :]
                         ).reshape(len(nets), self.m2, -1))
        H = np.broadcast_to(self.H_lin, (len(nets),) + self.H_lin.shape)
        g = _cmajor(nets) @ self.H_lin
        if rows:
            r, J = np.concatenate(rows, axis=1), np.concatenate(cols, axis=1)
            JT = J.transpose(0, 2, 1)
            H, g = H + JT @ J, g + (JT @ r[..., None])[..., 0]
        t = self.terms(G)
        return float(sum(lam * t[n] for n, lam in self.weights.items())), H, g


def _cmajor(a):
    """Patch-local coordinates ordered (xy, i, j): the order of the patch blocks."""
    return np.asarray(a).reshape(len(a), -1, 2).transpose(0, 2, 1).reshape(len(a), -1)


class _Assembly:
    """Scatter of patch blocks to the free coordinates of one control structure."""

    def __init__(self, structure):
        S = structure
        self.p, self.shape = S.p, (S.p, S.n + 1, S.n + 1, 2)
        f = S.free_of[S.index.reshape(-1)]
        var = np.where(f[:, None] >= 0, 2 * f[:, None] + np.arange(2), -1).reshape(S.p, -1)
        self.nv = nv = 2 * S.n_free
        self.c = np.asarray(S.c, dtype=float)
        self.gsel = np.flatnonzero(var.ravel() >= 0)
        self.gidx = var.ravel()[self.gsel]
        var = _cmajor(var)
        self.bsel = np.flatnonzero(var.ravel() >= 0)
        self.bidx = var.ravel()[self.bsel]
        pair = (var[:, :, None] >= 0) & (var[:, None, :] >= 0)
        self.hsel = np.flatnonzero(pair.ravel())
        self.hidx = (var[:, :, None] * nv + var[:, None, :]).ravel()[self.hsel]

    def nets(self, x):
        v = self.c.copy()
        v[self.gsel] = x[self.gidx]
        return v.reshape(self.shape)

    def assemble(self, H, g):
        nv = self.nv
        H = np.bincount(self.hidx, np.ravel(H)[self.hsel], nv * nv).reshape(nv, nv)
        return H, np.bincount(self.bidx, np.ravel(g)[self.bsel], nv)


def _linsolve(H, rhs):
    try:
        return np.linalg.solve(H, rhs)
    except np.linalg.LinAlgError:
        return np.full_like(rhs, np.nan)


def _start(kernel, asm):
    """Linear start (5): ``(A^T H A) x = -A^T H c`` from the patch blocks."""
    H = np.broadcast_to(kernel.H_start, (asm.p,) + kernel.H_start.shape)
    K, Hc = asm.assemble(H, _cmajor(asm.c.reshape(asm.p, -1)) @ kernel.H_start)
    return _linsolve(K, -Hc) if asm.nv else np.zeros(0)


def _gauss_newton(kernel, asm, x, steps, max_iter, ftol=1e-12, xtol=1e-10, gtol=1e-10, mu0=1e-4):
    """``steps`` undamped steps, or Levenberg-Marquardt as
    :func:`paramopt.gauss_newton.gauss_newton` (method "lm", same rules)."""
    F, Hl, gl = kernel.system(asm.nets(x))
    res = GNResult(x=x, history=[F])
    if steps is not None:
        for _ in range(steps):
            H, g = asm.assemble(Hl, gl)
            res.n_solves += 1
            delta = _linsolve(H, -g)
            if not np.all(np.isfinite(delta)):
                res.status = "singular"
                break
            x = x + delta
            res.iterations += 1
            if res.iterations < steps:
                F, Hl, gl = kernel.system(asm.nets(x))
            else:
                F = kernel.value(asm.nets(x))
            res.history.append(F)
        res.x, res.status = x, res.status or "fixed_steps"
        return res
    mu, nu = mu0, 2.0
    H, g = asm.assemble(Hl, gl)
    while True:
        res.gradient_norm = 2 * float(np.abs(g).max(initial=0.0))
        if res.gradient_norm <= gtol * (1 + F):
            res.status = "gtol"
            break
        if res.iterations == max_iter:
            res.status = "max_iter"
            break
        D = np.diag(H).copy()
        D = np.maximum(D, 1e-12 * max(D.max(initial=0.0), 1e-300))
        while True:
            res.n_solves += 1
            delta = _linsolve(H + mu * np.diag(D), -g)
            pred = -(2 * g @ delta + delta @ (H @ delta))
            F_try = kernel.value(asm.nets(x + delta)) if np.all(np.isfinite(delta)) else np.inf
            if np.isfinite(F_try) and F_try < F and pred > 0:
                mu *= max(1 / 3, 1 - (2 * (F - F_try) / pred - 1) ** 3)
                nu = 2.0
                break
            mu, nu = mu * nu, nu * 2
            if np.linalg.norm(delta) <= xtol * (np.linalg.norm(x) + xtol):
                res.status = "xtol"
            elif mu > 1e20:
                res.status = "stalled"
            if res.status:
                break
        if res.status:
            break
        x_old, x = x, x + delta
        F_new, Hl, gl = kernel.system(asm.nets(x))
        H, g = asm.assemble(Hl, gl)
        res.iterations += 1
        res.history.append(F_new)
        decrease, F = F - F_new, F_new
        if decrease <= ftol * F:
            res.status = "ftol"
        elif np.linalg.norm(delta) <= xtol * (np.linalg.norm(x_old) + xtol):
            res.status = "xtol"
        if res.status:
            res.gradient_norm = 2 * float(np.abs(g).max(initial=0.0))
            break
    res.x = x
    return res


# ------------------------------------------------------------------- workers
_CACHE = {}  # per process: kernels per (space, weights), Functionals per (space, p)


def _cached(key, make):
    if key not in _CACHE:
        if len(_CACHE) > 64:
            _CACHE.clear()
        _CACHE[key] = make()
    return _CACHE[key]


def _fast_solve(segments, space, pag, s, screen_only):
    t0 = time.perf_counter()
    wkey = lambda d: tuple(sorted(d.items()))  # noqa: E731
    kernel = _cached(("kernel", space, wkey(s["weights"]), wkey(s["start_weights"])),
                     lambda: _Kernel(space, s["weights"], s["start_weights"]))
    structure = ControlStructure(pag, segments, space)
    asm = _Assembly(structure)
    x0 = _start(kernel, asm)
    if screen_only:
        nets = asm.nets(x0)
        terms = kernel.terms(kernel.derivatives(nets))
        value = float(sum(lam * terms[n] for n, lam in s["weights"].items()))
        return {"start_objective": value, "terms": terms, "time_s": time.perf_counter() - t0}
    start_value = kernel.value(asm.nets(x0))
    res = _gauss_newton(kernel, asm, x0, s["steps"], s["max_iter"])
    nets = asm.nets(res.x)
    terms = kernel.terms(kernel.derivatives(nets))
    objective = float(sum(s["weights"].get(n, 0.0) * terms[n] for n in NAMES))
    cert = certify(nets, space, max_depth=s["max_depth"])
    mp = MultiPatch(space, nets, list(structure.interfaces), list(structure.boundary_sides))
    return Solution(mp, terms, objective, start_value, s["weights"], s["start_weights"], cert, res.iterations,
                    res.status, list(res.history), time.perf_counter() - t0)


def _solve_item(segments, space, pag, s, screen_only):
    if s["engine"] == "fast" and (s["steps"] is not None or s["method"] == "lm"):
        return _fast_solve(segments, space, pag, s, screen_only)
    fun = _cached(("functionals", space, pag.p), lambda: Functionals(space, pag.p))
    if screen_only:
        sol = solve((segments, space), pag, s["weights"], s["start_weights"], steps=0, functionals=fun)
        return {"start_objective": sol.start_objective, "terms": None, "time_s": sol.time_s}
    return solve((segments, space), pag, s["weights"], s["start_weights"], steps=s["steps"], method=s["method"],
                 max_iter=s["max_iter"], functionals=fun, max_depth=s["max_depth"])


def _run_batch(segments, space, settings, items, screen_only=False, worker=True):
    """One task: a batch of ``(index, pag)``; the boundary is pickled once per batch."""
    if worker and _CACHE.get("blas") != os.getpid():  # dask workers: once per process
        _CACHE["blas"] = os.getpid()
        blas_threads(1)
    return [(i, _solve_item(segments, space, pag, settings, screen_only)) for i, pag in items]


def blas_threads(n=None):
    """Set (``n``) and return the previous thread counts of the OpenBLAS
    libraries loaded (numpy's, scipy's).  Tiny dense solves run 5-50 times
    slower threaded on a busy machine; the search runs them single-threaded."""
    try:
        with open("/proc/self/maps") as fh:
            paths = sorted({ln.split()[-1] for ln in fh if "openblas" in ln.lower() and "/" in ln})
    except OSError:
        return {}
    prev = {}
    for path in paths:
        lib = ctypes.CDLL(path)
        for get, put in _BLAS_SYMBOLS:
            if hasattr(lib, get) and hasattr(lib, put):
                prev[path] = getattr(lib, get)()
                if n is not None:
                    getattr(lib, put)(int(n[path] if isinstance(n, dict) else n))
                break
    return prev


_BLAS_SYMBOLS = [(f"{a}_get_num_threads{s}", f"{a}_set_num_threads{s}")
                 for a in ("scipy_openblas", "openblas") for s in ("64_", "", "_64_")]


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


def _generated(b, p_max, nonconvex):
    """Valid ``(p, id, pag)`` cell by cell from generator G (our ids)."""
    _check_generate(p_max)
    for p in range(1, p_max + 1):
        cell = []
        for i, code in enumerate(iter_codes(b, p), 1):
            pag = from_code(b, code)
            if pag.is_valid_for(nonconvex):
                cell.append((p, i, pag))
        yield cell


def _check_generate(p_max):
    if p_max > MAX_P_GENERATE:
        raise SearchError(f"p_max = {p_max} is too large to generate the PAGs on the fly (at most "
                          f"{MAX_P_GENERATE}; (12, 12) alone has 1.1 million); pass catalog= with a "
                          "JSONL catalog written by 'pagenum catalog'")


def _from_catalogs(paths, b, p_max, nonconvex):
    paths = [paths] if isinstance(paths, (str, os.PathLike)) else list(paths)
    seen = {}
    for path in paths:
        for rec in iter_records(path):
            if rec["b"] == b and rec["p"] <= p_max and (rec["p"], rec["id"]) not in seen:
                pag = pag_from_record(rec)
                seen[(rec["p"], rec["id"])] = pag if pag.is_valid_for(nonconvex) else None
    if not seen:
        raise SearchError(f"the catalog(s) {[str(p) for p in paths]} hold no PAG with b = {b} and p <= {p_max}")
    yield [(p, i, g) for (p, i), g in sorted(seen.items()) if g is not None]


def _no_valid_pag(b, p_max, nonconvex):
    pattern = "".join("N" if f else "C" for f in nonconvex)
    msg = (f"no PAG with p <= {p_max} is valid for the corner pattern {pattern} "
           f"(corners 1..{b}; N = non-convex, C = convex; condition (2))")
    try:
        from pagenum.fewest import fewest_patches
        need = fewest_patches(nonconvex)
        msg += f"; the fewest patches a valid PAG needs is {need}: use p_max >= {need}"
    except ImportError:
        msg += "; try a larger p_max"
    return SearchError(msg)


def _authors_ids(cands, b, authors):
    if authors is False or b > 10 or authors_catalog_path(b) is None:
        return
    from pagenum.reconcile import AuthorsIndex
    index = AuthorsIndex([authors_catalog_path(b)])
    for c in cands:
        c.authors_ids = [f"({b}|{c.p}|{r})" for r in index.cell(b, c.p).rows_of(c.id)]
        c.authors_id = c.authors_ids[0] if c.authors_ids else None


def _chunk(n, workers, chunksize):
    return chunksize or max(1, min(32, math.ceil(n / (4 * max(1, workers)))))


def _dispatch(executor, workers, chunksize, cells, payload, screen_only, progress, desc):
    """Solve cells of ``(index, pag)`` lists; results by index."""
    out, futures = {}, []
    bar = tqdm(desc=desc, disable=not progress, unit="PAG", leave=False)
    try:
        for cell in cells:
            bar.total = (bar.total or 0) + len(cell)
            bar.refresh()
            k = _chunk(len(cell), workers, chunksize)
            for j in range(0, len(cell), k):
                batch = cell[j:j + k]
                if executor is None:
                    out.update(_run_batch(*payload, batch, screen_only, worker=False))
                    bar.update(len(batch))
                else:
                    futures.append(executor.submit(_run_batch, *payload, batch, screen_only))
            pending = {f for f in futures if not f.done()}
            for f in set(futures) - pending:
                _collect(f, out, bar)
            futures = list(pending)
        while futures:
            done, pending = wait(futures, return_when=FIRST_COMPLETED)
            for f in done:
                _collect(f, out, bar)
            futures = list(pending)
    except BaseException:
        for f in futures:
            f.cancel()
        raise
    finally:
        bar.close()
    return out


def _collect(future, out, bar):
    res = future.result()
    out.update(res)
    bar.update(len(res))


def search(boundary, p_max=None, weights=None, start_weights=None, corners="geometry", catalog=None,
           workers=None, executor=None, screen=None, steps=None, progress=True, method="lm",
           engine="fast", max_iter=100, max_depth=8, authors=None, chunksize=None, tie_rtol=1e-9,
           keep_solutions=False):
    """Search all PAGs with p <= ``p_max`` valid for ``boundary`` (§3).

    ``boundary``: a :class:`~paramopt.boundary.Boundary`, path or geometry
    name; ``weights``/``start_weights`` of (6)/(5) (default the boundary's
    ``weights``/``initial_weights``); ``corners``: "geometry", "groups" (the
    authors' corner_groups) or b flags (True = non-convex); ``catalog``: None
    (generate), or JSONL catalog path(s); ``workers``: processes of the
    default pool (1: in-process); ``executor``: any Executor instead;
    ``steps``/``method``/``max_iter``: as :func:`paramopt.solve.solve`;
    ``screen``: K, see the module doc; ``keep_solutions``: keep every
    candidate's Solution (else only the best's).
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
        _check_generate(p_max)  # before any work
    if engine not in ("fast", "reference"):
        raise ValueError(f"engine must be 'fast' or 'reference', got {engine!r}")
    nonconvex = _nonconvex(B, corners)
    weights = normalize_weights(weights if weights is not None else meta.get("weights") or PAPER_WEIGHTS)
    start_weights = normalize_weights(start_weights if start_weights is not None
                                      else meta.get("initial_weights") or START_WEIGHTS)
    settings = {"weights": weights, "start_weights": start_weights, "steps": steps, "method": method,
                "engine": engine, "max_iter": max_iter, "max_depth": max_depth}
    payload = (B.control_points, B.space, settings)
    workers = workers or os.cpu_count() or 1
    own = None
    if executor is None and workers > 1:
        executor = own = ProcessPoolExecutor(max_workers=workers, initializer=_worker_init)
    cands, blas = [], (blas_threads(1) if executor is None else None)

    def cells(source):  # number the candidates in (p, id) order as they come
        for cell in source:
            items = []
            for p, i, pag in cell:
                cands.append(Candidate(len(cands), b, p, i, pag, weights=weights))
                items.append((len(cands) - 1, pag))
            yield items

    source = (_generated(b, p_max, nonconvex) if catalog is None else _from_catalogs(catalog, b, p_max, nonconvex))
    name = B.name or "search"
    try:
        if screen is None:
            results = _dispatch(executor, workers, chunksize, cells(source), payload, False, progress, name)
        else:
            starts = _dispatch(executor, workers, chunksize, cells(source), payload, True, progress,
                               f"{name}: screening")
            ranked = sorted(starts, key=lambda i: (starts[i]["start_objective"], cands[i].p, cands[i].id))
            chosen = sorted(ranked[:max(0, int(screen))])
            results = _dispatch(executor, workers, chunksize, [[(i, cands[i].pag) for i in chosen]], payload,
                                False, progress, f"{name}: solving {len(chosen)}")
            for i, r in starts.items():
                if i not in results:
                    c = cands[i]
                    c.start_objective, c.terms, c.time_s, c.status = r["start_objective"], r["terms"], r["time_s"], \
                        SCREENED_OUT
                    c.regularity = {"status": SCREENED_OUT, "min_det": None, "min_scaled_jacobian": None}
    except BaseException:
        if own is not None:
            own.shutdown(wait=False, cancel_futures=True)
            own = None
        raise
    finally:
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
    if not keep_solutions:
        for c in cands:
            if c is not best:
                c.solution = None
    _authors_ids(cands, b, authors)
    return SearchResult(best, cands, len(cands), time.perf_counter() - t0, nonconvex, p_max,
                        None if screen is None else int(screen))
