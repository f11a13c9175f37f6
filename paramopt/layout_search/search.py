"""The search of §3: every valid PAG with p <= p_max solved, the best certified-regular one chosen.

For each PAG meeting condition (2) the three steps of §3 run (structure
§3.1, linear start (5) §3.2, Gauss–Newton on (6) §3.3; :mod:`paramopt.solver`),
then the regularity certificate; the result is the certified-regular
candidate with the smallest (6), ties (within ``tie_rtol``) broken by
``(p, our id)``.  Candidates are solved in groups of ``group`` consecutive
PAGs over any executor (:mod:`paramopt.layout_search.dispatch`); the result does not
depend on the executor or the number of workers.

``screen=K`` (beyond the paper, which leaves it as future work; a heuristic,
not exact): rank all candidates by (6) at the linear start and run
Gauss–Newton on the K lowest only.

``prune=True`` (beyond the paper; exact): solve in increasing order of a
proven lower bound on (6) and stop when no unsolved PAG can be the choice
(:mod:`paramopt.layout_search.pruned`): the same best PAG and (6) as the
exhaustive search, bit for bit; ``candidates`` then holds the solved PAGs only.
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass

from tqdm import tqdm

from pagenum.model.corner_pattern import CornerPattern

from ..errors import SearchError
from ..geometry.corners import corner_flags
from ..solver.blas import blas_threads
from ..solver.problem import Problem
from ..solver.settings import Status
from .candidates import (Candidate, attach_authors_ids, best_of, check_generate, count_candidates, from_catalogs,
                         generated, no_valid_pag)
from .dispatch import dispatch
from .cluster import executor_for
from ..solver.bounds import check_polynomial
from .pruned import pruned_search


@dataclass
class SearchResult:
    """``best``: the chosen :class:`Candidate` (None if none is certified
    regular); ``candidates``: every valid PAG in (p, id) order, each with its
    Solution (a pruned search: the solved ones only, and ``pruning`` says how
    many were left and at which bound); ``problem``: the boundary and settings searched."""

    best: Candidate | None
    candidates: list
    problem: Problem
    pattern: CornerPattern
    p_max: int
    time_s: float
    screened: int | None = None
    pruning: object = None  # a paramopt.layout_search.pruned.Pruned for a pruned search

    @property
    def valid_pags(self) -> int:
        return len(self.candidates) if self.pruning is None else self.pruning.valid

    @property
    def solved(self) -> int:
        """How many candidates ran Gauss–Newton (all of them unless screened)."""
        return sum(1 for c in self.candidates if c.solution is not None and c.solution.status != Status.SCREENED_OUT)

    @property
    def nonconvex(self) -> tuple:
        return self.pattern.flags

    @property
    def best_uncertified(self):
        """The solved candidate with the smallest (6) that is not certified
        regular (None if there is none): what a user may look at when
        ``best`` is None."""
        others = [c for c in self.candidates if c.solution is not None and c.solution.certificate is not None
                  and not c.regular and c.objective is not None]
        return min(others, key=lambda c: (c.objective, c.p, c.id), default=None)

    @property
    def multipatch(self):
        return None if self.best is None else self.best.solution.multipatch

    def __str__(self):
        c = self.best
        best = "none certified regular" if c is None else (
            f"best {c.label}" + (f" = authors' {c.authors_id}" if c.authors_id else "") + f", (6) = {c.objective:.6g}")
        return f"{self.valid_pags} valid PAGs (p <= {self.p_max}), {best}, {self.time_s:.2f} s"


def corner_pattern(boundary, corners) -> CornerPattern:
    """``corners``: "geometry", "groups" (the authors' ``corner_groups``), or a
    pattern (N/C string or b flags, True = non-convex)."""
    if isinstance(corners, str) and corners in ("geometry", "groups"):
        return CornerPattern(corner_flags(boundary, corners))
    return CornerPattern.parse(corners, boundary.b)


def search(boundary, settings=None, *, p_max=None, corners="geometry", catalog=None, workers=None,
           executor=None, screen=None, prune=False, progress=False, group=16, authors=True, tie_rtol=1e-9,
           shards=False, scheduler=None, **overrides) -> SearchResult:
    """Search all PAGs with p <= ``p_max`` valid for ``boundary`` (§3).

    ``boundary``: a :class:`~paramopt.solver.problem.Problem`, Boundary, file
    or example name; ``settings`` and ``overrides`` as :func:`paramopt.solve`
    (Settings fields, ``space``, ``degree``, ``n_ctrl``);
    ``p_max``: default the geometry's; ``corners``: see :func:`corner_pattern`;
    ``catalog``: None (generate with G) or JSONL catalog path(s);
    ``workers``: processes of the default pool (1: in-process); ``executor``:
    any Executor instead; ``screen``: K, ``prune``: see the module docstring;
    ``authors``: False skips the authors' ids; ``shards``: split the work by
    generator prefixes, so no process holds the catalog (:mod:`paramopt.layout_search.shards`;
    candidates then keep compact rows, the PAG and patches only on the best);
    ``scheduler``: a dask scheduler address or Client (implies ``shards``; with
    ``prune``, the pruned search's bound and solve tasks run on its workers).
    """
    t0 = time.perf_counter()
    problem = Problem.of(boundary, settings, **overrides)
    B = problem.boundary
    b = B.b
    p_max = p_max if p_max is not None else B.p_max
    if p_max is None:
        raise SearchError("p_max is not given and the geometry names none: give p_max")
    if not isinstance(p_max, int) or isinstance(p_max, bool) or p_max < 1:
        raise SearchError(f"p_max = {p_max!r}: the largest number of patches is a whole number >= 1")
    if screen is not None and (not isinstance(screen, int) or isinstance(screen, bool) or screen < 1):
        raise SearchError(f"screen = {screen!r}: the number of candidates kept is a whole number >= 1")
    if prune and screen is not None:
        raise SearchError("prune and screen exclude each other: pruning is exact, screening a heuristic")
    if prune:
        check_polynomial(problem)  # no proven bound for NURBS patches
    if catalog is None:
        check_generate(p_max)
    pattern = corner_pattern(B, corners)
    if prune and scheduler is not None:  # the pruned search's tasks on the dask workers
        if executor is not None:
            raise SearchError("give scheduler= or executor=, not both")
        if shards:
            raise SearchError("prune and shards exclude each other: the pruned search streams the valid PAGs "
                              "from the parent; give scheduler= alone to run its tasks on dask")
        with executor_for(scheduler=scheduler) as (ex, _):
            return search(problem, p_max=p_max, corners=pattern, catalog=catalog, executor=ex, prune=True,
                          progress=progress, group=group, authors=authors, tie_rtol=tie_rtol)
    if prune and shards:
        raise SearchError("prune and shards exclude each other: the pruned search streams the valid PAGs "
                          "from the parent; give scheduler= to run its tasks on dask")
    if shards or scheduler is not None:  # issue 11: the work split by generator prefixes
        if catalog is not None or screen is not None:
            raise SearchError("shards/scheduler split the generator's work: they do not take catalog= or screen=")
        from .shards import sharded_candidates

        cands = sharded_candidates(
            problem, pattern, p_max, workers=workers or os.cpu_count() or 1, executor=executor, scheduler=scheduler,
            group=group, tie_rtol=tie_rtol, progress=progress)
        return finished(cands, problem, pattern, p_max, authors, tie_rtol, t0)
    source = generated(b, p_max, pattern) if catalog is None else from_catalogs(catalog, b, p_max, pattern)
    cands = []

    def numbered(items):  # candidates numbered in (p, id) order as they come
        for p, i, pag in items:
            cands.append(Candidate(len(cands), b, p, i, pag))
            yield len(cands) - 1, pag

    total = None
    if progress:  # the bar's total: a counting pass over the candidates first
        total = count_candidates(b, p_max, pattern) if catalog is None else len(source)
    # the pool (or the given executor; None: in-process) is shut down on every exit, its workers ended on an error
    with executor_for(workers or os.cpu_count() or 1, executor) as (executor, _):
        pruning, results = _solved(problem, source, executor, numbered, cands, group, tie_rtol, prune, screen,
                                   progress, total)
    if not cands:
        raise no_valid_pag(b, p_max, pattern)
    for i, sol in results.items():
        cands[i].solution = sol
    return finished(cands, problem, pattern, p_max, authors, tie_rtol, t0, screen, pruning)


def _solved(problem, source, executor, numbered, cands, group, tie_rtol, prune, screen, progress, total):
    """``(pruning, {index: Solution})`` of the candidates of ``source`` (the body of :func:`search`)."""
    B = problem.boundary
    blas = blas_threads(1) if executor is None else None
    bar = tqdm(desc=B.name or "search", total=total, disable=not progress, unit=" PAG", leave=False)
    pruning = None
    try:
        if prune:
            with tqdm(desc=f"{B.name or 'search'}: solves", disable=not progress, unit=" PAG", leave=False) as sb:
                pruning = pruned_search(problem, source, executor, group, bar, tie_rtol, sb)
            cands[:] = pruning.solved
            results = {}
        elif screen is None:
            results = dispatch(executor, group, numbered(source), problem, False, bar)
        else:
            starts = dispatch(executor, group, numbered(source), problem, True, bar)
            ranked = sorted(starts, key=lambda i: (starts[i].start_objective, cands[i].p, cands[i].id))
            chosen = sorted(ranked[:screen])
            bar.set_description(f"{B.name or 'search'}: {len(chosen)} screened in")
            results = dict(starts)
            results.update(dispatch(executor, group, [(i, cands[i].pag) for i in chosen], problem, False, bar))
    finally:
        bar.close()
        if blas:
            blas_threads(blas)
    return pruning, results


def finished(cands, problem, pattern, p_max, authors, tie_rtol, t0, screen=None, pruning=None) -> SearchResult:
    """The result of solved candidates: the best (:func:`best_of`), the authors' ids."""
    if not cands:
        raise no_valid_pag(problem.boundary.b, p_max, pattern)
    attach_authors_ids(cands, problem.boundary.b, authors)
    return SearchResult(best_of(cands, tie_rtol), cands, problem, pattern, p_max, time.perf_counter() - t0,
                        None if screen is None else int(screen), pruning)
