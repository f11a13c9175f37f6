"""Anytime local search over layouts (beyond the paper: domains too large for §3's full search).

§3 solves every valid PAG with p <= p_max.  Where that is out of reach
(b = 14..20: the catalogs have 10^5..10^7 PAGs) this search walks the layouts
by the moves of :mod:`pagenum.model.moves` (edge rotations, p stays; diagonal
collapse and split, p -/+ 1), each of which gives a PAG again:

Run it with ``search(boundary, method="local", budget=Budget(...))``; the
walk's settings are fields of :class:`~paramopt.layout_search.options.SearchOptions`.

1. **start**: every valid PAG of the smallest p that has one
   (:func:`pagenum.theory.valid_counting.least_valid_p`), and of the next cells while
   they are small (``start_cells``, ``start_limit``), all solved (§3.1–§3.3 and
   the certificate);
2. **walk**: the valid neighbours (condition (2), p <= p_max) of every solved
   PAG go into a frontier; the next ``batch`` are solved, best first: those
   next to the certified-regular layout with the smallest (6) first
   (``order="parent"``; next to layouts that are not certified regular, those
   with more patches first, since too few patches are what fails there) or those with the smallest lower bound
   (``order="bound"``, :func:`paramopt.solver.bounds.lower_bound`); a
   neighbour whose lower bound is already >= the best (6) is skipped (exact);
3. **stop** when the budget (``Budget(solves=, seconds=)``) is spent, the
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
import time

from pagenum.generators.canonical_growth import iter_codes
from pagenum.model.moves import neighbours
from pagenum.model.pag import PAG
from pagenum.theory.counting import count_cell
from pagenum.theory.valid_counting import least_valid_p

from .candidates import Candidate
from .cluster import progress_bar
from .dispatch import dispatch
from .result import Found, SearchStatus, Walk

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


def bounds_for(problem, options):
    """``(bound per p, bound per PAG or None, source)``: the options' (``bound``, ``pag_bound``), else
    :func:`default_bounds`."""
    free, per_pag, source = default_bounds(problem) if options.bound is None else (options.bound, None, "given")
    return free, options.pag_bound if options.pag_bound is not None else per_pag, source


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


def run_local(problem, pattern, p_max, how, run) -> Found:
    """``method="local"``: the walk of the module docstring within ``how.budget``."""
    o, t0 = how.options, run.started
    max_solves, max_seconds, tie_rtol = how.budget.solves, how.budget.seconds, o.tie_rtol
    b = problem.b
    p_min = least_valid_p(pattern)
    free, per_pag, source = bounds_for(problem, o)
    lower = min(free(problem, p) for p in range(p_min, p_max + 1))

    cands, seen, frontier = [], set(), []
    best = first = None
    clock = {"first": None, "best": None, "n_first": None, "n_best": None}
    pruned, tick, trace = 0, itertools.count(), []
    bar = progress_bar(run.progress, problem.boundary.name or "local search", max_solves, " solve")

    def solve(pags):
        nonlocal best, first
        base = len(cands)
        for j, g in enumerate(pags):
            cands.append(Candidate(base + j, b, g.p, None, g))
        sols = dispatch(run.executor, how.group, [(base + j, g) for j, g in enumerate(pags)], problem, False, bar)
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
                    k = ((per_pag(problem, h),) if o.order == "bound" else (0, obj) if c.regular else (1, -h.p, obj))
                    heapq.heappush(frontier, (*k, h.p, h.code, next(tick), h))

    with bar:
        start = start_pags(b, pattern, p_min, p_max, o.start_cells, o.start_limit)
        if max_solves is not None:
            start = start[:max_solves]
        seen.update(start)
        solve(start)
        status = None
        while status is None:
            if best is not None and best.objective <= lower + tie_rtol * abs(lower):
                status = SearchStatus.OPTIMAL
            elif max_solves is not None and len(cands) >= max_solves:
                status = SearchStatus.SOLVE_BUDGET
            elif max_seconds is not None and time.perf_counter() - t0 >= max_seconds:
                status = SearchStatus.TIME_BUDGET
            if status is not None:
                break
            room = o.batch if max_solves is None else min(o.batch, max_solves - len(cands))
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
                status = SearchStatus.EXHAUSTED
                break
            solve(chosen)
    met = len(seen | {h for *_, h in frontier})
    cands.sort(key=lambda c: (c.p, c.pag.code))
    for i, c in enumerate(cands):
        c.index = i
    if b <= IDS_UP_TO_B:
        ids = catalog_ids(b, {c.p for c in cands})
        for c in cands:
            c.id = ids[c.p][c.pag.code]
    walk = Walk(o.order, p_min, len(start), met, pruned, clock["n_first"], clock["n_best"], clock["first"],
                clock["best"], trace)
    return Found(cands, best, status, lower, source, walk=walk)
