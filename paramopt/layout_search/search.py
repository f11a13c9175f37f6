"""The search of §3, the one entry point: every valid PAG with p <= p_max, the best certified-regular one chosen.

For each PAG meeting condition (2) the three steps of §3 run (structure
§3.1, linear start (5) §3.2, Gauss–Newton on (6) §3.3; :mod:`paramopt.solver`),
then the regularity certificate; the choice is the certified-regular
candidate with the smallest (6), ties (within ``tie_rtol``) broken by
``(p, our id)``.  Candidates are solved in groups over any executor
(:mod:`paramopt.layout_search.dispatch`); the result does not depend on the
executor or the number of workers.

``method`` (:mod:`paramopt.layout_search.plan`): ``"exhaustive"`` (§3);
``"prune"`` (exact: the same best PAG and (6), bit for bit, with fewer
solves; :mod:`paramopt.layout_search.pruned`); ``"screen"`` with
``budget=Budget(solves=K)`` (beyond the paper, which leaves it as future
work; a heuristic: rank all candidates by (6) at the linear start, run
Gauss–Newton on the K lowest only); ``"local"`` with a budget (the anytime
local search of :mod:`paramopt.layout_search.local_walk`, for domains too large
for the others).  The exhaustive search can be split by generator prefixes
(``Execution(shards=True)`` or a dask scheduler; :mod:`paramopt.layout_search.shards`).
"""
from __future__ import annotations

import time
from collections.abc import Mapping

from pagenum.model.corner_pattern import CornerPattern

from ..errors import SearchError
from ..geometry.corners import corner_flags
from ..solver.problem import Problem
from .candidates import Candidate, attach_authors_ids, best_of, no_valid_pag
from .cluster import Run, executor_for, progress_bar
from .dispatch import dispatch
from .legacy import old_keywords
from .local_walk import run_local
from .options import Budget, Execution, SearchOptions
from .plan import plan
from .pruned import run_pruned
from .result import Found, SearchResult, SearchStatus
from .shards import run_sharded, unpack
from .valid_stream import valid_stream

__all__ = [  # the entry point and the values it takes and gives
    "Budget", "Execution", "SearchOptions", "SearchResult", "SearchStatus", "corner_pattern", "search"]


def corner_pattern(boundary, corners) -> CornerPattern:
    """``corners``: "geometry", "groups" (the authors' ``corner_groups``), or a
    pattern (N/C string or b flags, True = non-convex)."""
    if isinstance(corners, str) and corners in ("geometry", "groups"):
        return CornerPattern(corner_flags(boundary, corners))
    return CornerPattern.parse(corners, boundary.b)


def problem_of(boundary, settings) -> Problem:
    """The :class:`Problem` of ``boundary`` with ``settings``: a Settings, or a
    mapping of overrides on the geometry's (Settings fields, ``space``, ``degree``, ``n_ctrl``)."""
    if isinstance(settings, Mapping):
        return Problem.of(boundary, **settings)
    return Problem.of(boundary, settings)


def p_max_of(boundary, p_max) -> int:
    p_max = p_max if p_max is not None else boundary.p_max
    if p_max is None:
        raise SearchError("p_max is not given and the geometry names none: give p_max")
    if not isinstance(p_max, int) or isinstance(p_max, bool) or p_max < 1:
        raise SearchError(f"p_max = {p_max!r}: the largest number of patches is a whole number >= 1")
    return p_max


@old_keywords
def search(boundary, p_max=None, *, method="exhaustive", settings=None, execution=None, budget=None,
           progress=None, options=None) -> SearchResult:
    """Search the layouts with p <= ``p_max`` valid for ``boundary`` (§3); one :class:`SearchResult`.

    ``boundary``: a :class:`~paramopt.solver.problem.Problem`, Boundary, file
    or example name; ``p_max``: default the geometry's; ``method``:
    ``"exhaustive"``, ``"prune"``, ``"screen"`` or ``"local"`` (module
    docstring); ``settings``: a :class:`~paramopt.solver.settings.Settings`
    or a dict of overrides on the geometry's (e.g. ``{"scheme": "undamped", "steps": 25}``, the
    authors' 25 undamped steps; ``n_ctrl``, ``degree``, ``space``), as
    :func:`paramopt.solve`; ``execution``: an :class:`Execution` (where it
    runs; default a pool of one process per core); ``budget``: a
    :class:`Budget` (``"local"``: its solves and/or seconds; ``"screen"``:
    ``Budget(solves=K)``); ``progress``: show tqdm bars; ``options``: a
    :class:`SearchOptions` (corners, catalog, authors' ids, tie tolerance,
    group size, the local search's walk).  A request that does not combine
    is one SearchError before any work (:func:`paramopt.layout_search.plan.plan`).
    """
    t0 = time.perf_counter()
    how = plan(method, execution, budget, options)
    problem = problem_of(boundary, settings)
    p_max = p_max_of(problem.boundary, p_max)
    pattern = corner_pattern(problem.boundary, how.options.corners)
    how.check(problem, p_max, pattern)
    run = RUNNERS[how.runner]
    with executor_for(how.execution, tasks_at_most(how, problem, pattern, p_max)) as (executor, window):
        found = run(problem, pattern, p_max, how, Run(executor, window, bool(progress), t0))
    return finished(found, problem, pattern, p_max, how, t0)


def run_full(problem, pattern, p_max, how, run) -> Found:
    """``"exhaustive"`` and ``"screen"``: every valid PAG (listed first,
    :func:`~paramopt.layout_search.valid_stream.valid_stream`) solved (or its linear start, and
    Gauss–Newton on the K lowest), in groups in (p, id) order."""
    b, name, executor = problem.b, problem.boundary.name or "search", run.executor
    source = valid_stream(problem, pattern, p_max, how.options.catalog, run)
    cands = []

    def numbered(items):  # candidates numbered in (p, id) order as they come
        for p, i, item in items:
            pag = unpack(b, item)
            cands.append(Candidate(len(cands), b, p, i, pag))
            yield len(cands) - 1, pag

    with progress_bar(run.progress, name, len(source)) as bar:
        if how.method == "exhaustive":
            results = dispatch(executor, how.group, numbered(source), problem, False, bar)
        else:
            starts = dispatch(executor, how.group, numbered(source), problem, True, bar)
            ranked = sorted(starts, key=lambda i: (starts[i].start_objective, cands[i].p, cands[i].id))
            chosen = sorted(ranked[:how.budget.solves])
            bar.set_description(f"{name}: {len(chosen)} screened in")
            results = dict(starts)
            results.update(dispatch(executor, how.group, [(i, cands[i].pag) for i in chosen], problem, False, bar))
    for i, sol in results.items():
        cands[i].solution = sol
    return Found(cands)


RUNNERS = {"exhaustive": run_full, "screen": run_full, "prune": run_pruned, "sharded": run_sharded,
           "local": run_local}
"""What runs for :attr:`Plan.runner <paramopt.layout_search.plan.Plan.runner>`."""


def tasks_at_most(how, problem, pattern, p_max):
    """How many solve tasks a run can have, where that is known without listing (the exhaustive and the
    screening search listed in this process: the valid PAGs, counted, over the group size), else None; the
    pool starts no more processes."""
    from pagenum.theory.valid_counting import count_valid_up_to, quick

    if how.runner not in ("exhaustive", "screen") or how.options.catalog is not None or not quick(problem.b, p_max):
        return None
    return -(-count_valid_up_to(pattern, p_max) // how.group)


def finished(found, problem, pattern, p_max, how, t0) -> SearchResult:
    """The result of a run: the best (:func:`best_of` over the solved candidates, whatever the method;
    the local search's incumbent only steers its walk), the authors' ids, and the complete Solution on the
    best and the best uncertified where the run kept rows."""
    cands = found.candidates
    if not cands:
        raise no_valid_pag(problem.b, p_max, pattern)
    attach_authors_ids(cands, problem.b, how.options.authors)
    best = best_of(cands, how.options.tie_rtol)
    result = SearchResult(best, cands, problem, pattern, p_max, time.perf_counter() - t0, how.method,
                          found.status, how.budget, found.lower_bound, found.bound_source, found.pruning, found.walk)
    for c in (result.best, result.best_uncertified):
        if c is not None and c.index in found.full:
            c.solution = found.full[c.index]
            c.pag = c.solution.pag
    return result

