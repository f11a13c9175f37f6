"""Anytime local search over layouts (beyond the paper: domains too large for §3's full search).

§3 solves every valid PAG with p <= p_max.  Where that is out of reach
(b = 14..20: the catalogs have 10^5..10^7 PAGs) this search walks the layouts
by the moves of :mod:`pagenum.model.moves` (edge rotations, p stays; diagonal
collapse and split, p -/+ 1), each of which gives a PAG again:

1. **start**: every valid PAG of the smallest p that has one
   (:func:`pagenum.theory.fewest.fewest_patches`), and of the next cells while
   they are small (``start_cells``, ``start_limit``), all solved (§3.1–§3.3 and
   the certificate);
2. **walk**: the valid neighbours (condition (2), p <= p_max) of every solved
   PAG go into a frontier; the next ``batch`` are solved, best first: those
   next to the certified-regular layout with the smallest (6) first
   (``order="parent"``; next to layouts that are not certified regular, those
   with more patches first, since too few patches are what fails there) or those with the smallest lower bound
   (``order="bound"``, :func:`paramopt.solver.bounds.lower_bound`); a
   neighbour whose lower bound is already >= the best (6) is skipped (exact);
3. **stop** when the budget (``max_solves`` or ``max_seconds``) is spent, the
   frontier is empty, or the best (6) meets the proven lower bound.

The proven lower bound of every layout with p <= p_max is the minimum over p of
``layout_free_bound(problem, p)`` (:mod:`paramopt.solver.bounds`; without it,
0, which (6) never goes below: all its terms are >= 0).  The result reports the
best certified-regular layout, the bound and the gap, the solves and the time
to the first certified-regular layout and to the best.  With a solve budget the
run is deterministic (fixed batches, keys ``(parent (6), p, code)``); a time
budget stops wherever the clock says, so it may end at different points.
"""
from __future__ import annotations

import heapq
import itertools
import math
import os
import time
from dataclasses import dataclass, field

from tqdm import tqdm

from pagenum.generators.g import iter_codes
from pagenum.theory.counting import count_cell
from pagenum.model.moves import neighbours
from pagenum.model.pag import PAG
from pagenum.theory.fewest import fewest_patches

from ..errors import SearchError
from ..solver.blas import blas_threads
from ..solver.problem import Problem
from .candidates import Candidate, attach_authors_ids, no_valid_pag
from .cluster import executor_for
from .dispatch import dispatch
from .search import corner_pattern

OPTIMAL, SOLVES, TIME, EXHAUSTED = "optimal", "solve-budget", "time-budget", "exhausted"
MESSAGES = {
    OPTIMAL: "the best (6) meets the proven lower bound: no layout with p <= p_max is better",
    SOLVES: "the solve budget is spent",
    TIME: "the time budget is spent",
    EXHAUSTED: "every valid layout reachable by the moves within p <= p_max is solved",
}
IDS_UP_TO_B = 12  # catalog ids (by listing the cells) up to this b; beyond, None: the cells are too large to list


def zero_bound(problem, p):
    """0 <= (6) for every layout: all terms are squares or integrals of squares, weights >= 0."""
    return 0.0


def default_bounds(problem=None):
    """``(layout_free_bound, lower_bound, source)`` of :mod:`paramopt.solver.bounds`, or the zero bound
    (also for a boundary with NURBS segments, for which those bounds are not proven)."""
    if problem is not None and problem.boundary.rational:
        return zero_bound, None, "zero ((6) >= 0; the proven bounds need B-spline patches, the boundary is NURBS)"
    try:
        from ..solver import bounds
    except ImportError:
        return zero_bound, None, "zero ((6) >= 0; paramopt.solver.bounds is not available)"
    return bounds.layout_free_bound, bounds.lower_bound, "paramopt.solver.bounds.layout_free_bound"


@dataclass
class LocalSearchResult:
    """One result object, like scipy's ``OptimizeResult``: ``status`` (one of
    ``optimal``, ``solve-budget``, ``time-budget``, ``exhausted``) and its
    ``message``; ``best``: the certified-regular :class:`Candidate` with the
    smallest (6) found (None if none); ``candidates``: the solved ones in
    (p, code) order; ``bound``: proven lower bound of (6) over all layouts with
    p <= p_max; ``gap`` = best - bound, ``gap_relative`` = gap / best."""

    status: str
    best: Candidate | None
    candidates: list
    problem: Problem
    pattern: object
    p_max: int
    p_min: int
    bound: float
    bound_source: str
    time_s: float
    time_to_first_s: float | None
    time_to_best_s: float | None
    solves_to_first: int | None
    solves_to_best: int | None
    start_solves: int
    met: int
    pruned: int
    budget: dict = field(default_factory=dict)
    order: str = "parent"
    trace: list = field(default_factory=list)  # (solves, seconds, (6)) each time the best improved
    screened = None

    message = property(lambda self: MESSAGES[self.status])
    solves = property(lambda self: len(self.candidates))
    solved = solves
    valid_pags = property(lambda self: len(self.candidates), doc="here: the valid PAGs solved")
    deterministic = property(lambda self: "max_seconds" not in self.budget or self.status != TIME)
    multipatch = property(lambda self: None if self.best is None else self.best.solution.multipatch)

    @property
    def gap(self):
        return None if self.best is None else self.best.objective - self.bound

    @property
    def gap_relative(self):
        return None if self.best is None else self.gap / abs(self.best.objective)

    @property
    def best_uncertified(self):
        others = [c for c in self.candidates if not c.regular and c.objective is not None]
        return min(others, key=lambda c: (c.objective, c.p, c.pag.code), default=None)

    def search_json(self, times=True):
        """The ``search`` object of ``result.json`` (:mod:`paramopt.io.result_json`)."""
        t = (lambda x: None if x is None else round(x, 6)) if times else (lambda x: None)
        return {"mode": "local", "status": self.status, "message": self.message, "order": self.order,
                "budget": dict(self.budget), "deterministic": self.deterministic, "p_min": self.p_min,
                "start_solves": self.start_solves, "valid_pags_met": self.met, "pruned_by_bound": self.pruned,
                "lower_bound": self.bound, "bound_source": self.bound_source, "gap": self.gap,
                "gap_relative": self.gap_relative, "solves_to_first": self.solves_to_first,
                "solves_to_best": self.solves_to_best, "time_to_first_s": t(self.time_to_first_s),
                "time_to_best_s": t(self.time_to_best_s)}

    def __str__(self):
        c = self.best
        best = "none certified regular" if c is None else (
            f"best {c.label}, (6) = {c.objective:.6g}, bound {self.bound:.6g}, gap {100 * self.gap_relative:.1f} %")
        return f"local search ({self.status}): {self.solves} solves (p <= {self.p_max}), {best}, {self.time_s:.2f} s"


def start_pags(b, pattern, p_min, p_max, start_cells, start_limit):
    """Every valid PAG of the cells p_min, p_min + 1, ... (at most ``start_cells``; a
    cell after the first only while it holds <= ``start_limit`` PAGs, counted without
    listing), in (p, code) order, from generator G under the corner pattern (it
    builds only the valid ones)."""
    out = []
    for p in range(p_min, min(p_max, p_min + start_cells - 1) + 1):
        if p > p_min and count_cell(b, p) > start_limit:
            break
        out += [PAG.from_code(b, code) for code in iter_codes(b, p, pattern=pattern)]
    return out


def catalog_ids(b, cells):
    """``{p: {code: our id}}`` for the cells ``(b, p)``, by listing them with generator G
    (as the full search does; :func:`pagenum.generators.ranking.rank_code` is slower where p is large)."""
    return {p: {code: i for i, code in enumerate(iter_codes(b, p), 1)} for p in sorted(cells)}


def _check_budget(max_solves, max_seconds):
    if max_solves is None and max_seconds is None:
        raise SearchError("the local search needs a budget: max_solves (solves) or max_seconds (seconds)")
    if max_solves is not None and (not isinstance(max_solves, int) or isinstance(max_solves, bool)
                                   or max_solves < 1):
        raise SearchError(f"max_solves = {max_solves!r}: a whole number >= 1")
    if max_seconds is not None and (not isinstance(max_seconds, (int, float)) or isinstance(max_seconds, bool)
                                    or not max_seconds > 0 or not math.isfinite(max_seconds)):
        raise SearchError(f"max_seconds = {max_seconds!r}: a number of seconds > 0")


def local_search(boundary, settings=None, *, p_max=None, corners="geometry", max_solves=None, max_seconds=None,
                 order="parent", batch=8, start_cells=2, start_limit=5000, workers=None, executor=None,
                 bound=None, pag_bound=None, progress=False, tie_rtol=1e-9, **overrides) -> LocalSearchResult:
    """The anytime local search (module docstring); arguments as
    :func:`paramopt.layout_search.search.search`, and ``max_solves`` / ``max_seconds``
    (the budget, at least one), ``order`` ("parent" or "bound"), ``batch`` (PAGs
    solved per round), ``start_cells``/``start_limit`` (the start), ``bound``
    (``f(problem, p)``, valid for every PAG with p patches) and ``pag_bound``
    (``f(problem, pag)``; default both from :mod:`paramopt.solver.bounds`)."""
    t0 = time.perf_counter()
    _check_budget(max_solves, max_seconds)
    if order not in ("parent", "bound"):
        raise SearchError(f"order = {order!r}: 'parent' (next to the best layouts first) or 'bound'")
    problem = Problem.of(boundary, settings, **overrides)
    B = problem.boundary
    b = B.b
    p_max = p_max if p_max is not None else B.p_max
    if p_max is None or not isinstance(p_max, int) or isinstance(p_max, bool) or p_max < 1:
        raise SearchError(f"p_max = {p_max!r}: the largest number of patches is a whole number >= 1")
    pattern = corner_pattern(B, corners)
    p_min = fewest_patches(pattern.flags)[0]
    if p_min > p_max:
        raise no_valid_pag(b, p_max, pattern)
    free, per_pag, source = default_bounds(problem) if bound is None else (bound, pag_bound, "given")
    if pag_bound is not None:
        per_pag = pag_bound
    if order == "bound" and per_pag is None:
        raise SearchError("order='bound' needs a lower bound per layout (pag_bound, paramopt.solver.bounds)")
    lower = min(free(problem, p) for p in range(p_min, p_max + 1))

    cands, seen, frontier = [], set(), []
    best = first = None
    clock = {"first": None, "best": None, "n_first": None, "n_best": None}
    pruned, tick, trace = 0, itertools.count(), []
    workers = workers or os.cpu_count() or 1
    bar = tqdm(desc=B.name or "local search", total=max_solves, disable=not progress, unit=" solve", leave=False)

    def solve(pags):
        nonlocal best, first
        base = len(cands)
        for j, g in enumerate(pags):
            cands.append(Candidate(base + j, b, g.p, None, g))
        sols = dispatch(executor, 4, [(base + j, g) for j, g in enumerate(pags)], problem, False, bar)
        for i, sol in sorted(sols.items()):
            c = cands[i]
            c.solution = sol
            if c.regular:
                if first is None:
                    first = c
                    clock["first"], clock["n_first"] = time.perf_counter() - t0, i + 1
                if best is None or c.objective < best.objective - tie_rtol * abs(best.objective):
                    best = c
                    clock["best"], clock["n_best"] = time.perf_counter() - t0, i + 1
                    trace.append((i + 1, clock["best"], c.objective))
            obj = c.objective if c.objective is not None else math.inf
            for h in neighbours(c.pag, pattern=pattern, p_max=p_max):
                if h not in seen:
                    # next to a certified-regular layout: by its (6); next to a singular one: more patches first
                    k = ((per_pag(problem, h),) if order == "bound" else (0, obj) if c.regular else (1, -h.p, obj))
                    heapq.heappush(frontier, (*k, h.p, h.code, next(tick), h))

    # the pool (or the given executor; None: in-process) is shut down on every exit, its workers ended on an error
    with executor_for(workers, executor) as (executor, _):
        blas = blas_threads(1) if executor is None else None
        try:
            start = start_pags(b, pattern, p_min, p_max, start_cells, start_limit)
            if max_solves is not None:
                start = start[:max_solves]
            seen.update(start)
            solve(start)
            status = None
            while status is None:
                if best is not None and best.objective <= lower + tie_rtol * abs(lower):
                    status = OPTIMAL
                elif max_solves is not None and len(cands) >= max_solves:
                    status = SOLVES
                elif max_seconds is not None and time.perf_counter() - t0 >= max_seconds:
                    status = TIME
                if status is not None:
                    break
                room = batch if max_solves is None else min(batch, max_solves - len(cands))
                chosen = []
                while frontier and len(chosen) < room:
                    h = heapq.heappop(frontier)[-1]
                    if h in seen:
                        continue
                    seen.add(h)
                    if per_pag is not None and best is not None and per_pag(problem, h) >= best.objective:
                        pruned += 1
                        continue
                    chosen.append(h)
                if not chosen and not frontier:
                    status = EXHAUSTED
                    break
                solve(chosen)
        finally:
            bar.close()
            if blas:
                blas_threads(blas)
    met = len(seen | {h for *_, h in frontier})
    cands.sort(key=lambda c: (c.p, c.pag.code))
    for i, c in enumerate(cands):
        c.index = i
    if b <= IDS_UP_TO_B:
        ids = catalog_ids(b, {c.p for c in cands})
        for c in cands:
            c.id = ids[c.p][c.pag.code]
    attach_authors_ids(cands, b)
    budget = {k: v for k, v in (("max_solves", max_solves), ("max_seconds", max_seconds)) if v is not None}
    return LocalSearchResult(status, best, cands, problem, pattern, p_max, p_min, lower, source,
                             time.perf_counter() - t0, clock["first"], clock["best"], clock["n_first"],
                             clock["n_best"], len(start), met, pruned, budget, order, trace)
