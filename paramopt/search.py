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
import os
import signal
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field

from tqdm import tqdm

from pagenum.canonical import from_code
from pagenum.catalog import iter_records, pag_from_record, read_header
from pagenum.generate import iter_codes
from pagenum.shared import authors_catalog_path

from .corners import corner_flags
from .functionals import Functionals, normalize_weights
from .gauss_newton import PAPER_WEIGHTS
from .lockstep import CACHE as _CACHE
from .lockstep import cached as _cached
from .lockstep import fast_group as _fast_group
from .solve import START_WEIGHTS, Solution, solve
from .validity import load_geometry

MAX_P_GENERATE = 12  # the cell (12, 12) alone has 1.1 million PAGs; beyond, pass a catalog
SCREENED_OUT = "screened-out"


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


# ------------------------------------------------------------------- workers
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
