"""The search split by generator prefixes: no process holds the whole catalog (issue 11, part 4).

Generator G visits its decision prefixes in catalog order
(:mod:`pagenum.generators.g`), so the cells ``(b, p)`` cut at a fixed depth
``d`` of decisions give *work units* ``(p, prefix)`` whose codes, concatenated
in unit order, are the catalog (codes complete before depth ``d`` form small
units of their own).  A task carries only ``(b, unit, problem, corner
pattern, settings of the task)``; it regenerates its unit's codes, keeps those
valid for condition (2), and runs a task function on their PAGs:

* :func:`solve_unit`: :func:`paramopt.solver.solve.solve_group` in fixed
  groups of consecutive valid PAGs *of the unit*, returning a compact row per
  PAG (a :class:`~paramopt.solver.solution.Solution` without PAG, patches and
  history: p, id, (6), terms, certificate, status) and the full Solutions
  that can be the search's best (see :func:`kept`);
* :func:`map_unit`: any ``f(problem, pags) -> array`` (a bound pass, ...).

Each task also returns the number of *all* codes of its unit; the parent
turns them into offsets, so a valid PAG's id is its 1-based position in the
full cell (the catalog id).  The depth depends on the cell only
(:func:`plan_units`), never on the workers, and the parent combines the units
in order: the same rows, ids and best for 1 worker, a process pool or a dask
cluster (:mod:`paramopt.layout_search.cluster`).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from pagenum.generators.g import iter_codes
from pagenum.model.corners import CornerPattern
from pagenum.model.pag import PAG
from pagenum.theory.counting import count_cell

from ..solver.blas import blas_threads
from ..solver.solve import solve_group
from .candidates import Candidate, best_of
from .cluster import executor_for
from .dispatch import pin_blas_once

UNIT_CODES = 2000  # a unit holds about this many codes of the cell (valid or not): ~0.2 s of G
MAX_DEPTH = 12


@dataclass(frozen=True)
class Unit:
    """``codes`` given (codes complete before the split depth), else all
    codes of the cell ``p`` below ``prefix`` (G's decisions)."""

    p: int
    prefix: tuple = ()
    codes: tuple | None = None


def plan_units(b, p, unit_codes=UNIT_CODES) -> list:
    """The units of the cell ``(b, p)`` in catalog order: the least split
    depth giving at least ``count / unit_codes`` prefixes (one unit if the
    cell is small).  Depends on the cell only."""
    n = count_cell(b, p)
    if n == 0:
        return []
    target = math.ceil(n / unit_codes)
    if target <= 1:
        return [Unit(p)]
    for depth in range(1, MAX_DEPTH + 1):
        plan = list(iter_codes(b, p, split_depth=depth))
        if sum(kind == "prefix" for kind, _ in plan) >= target or depth == MAX_DEPTH:
            break
    units, run = [], []
    for kind, value in plan:
        if kind == "code":
            run.append(value)
            continue
        if run:
            units.append(Unit(p, codes=tuple(run)))
            run = []
        units.append(Unit(p, prefix=tuple(value)))
    if run:
        units.append(Unit(p, codes=tuple(run)))
    return units


def valid_codes(b, unit, flags):
    """``(number of all codes of the unit, [(1-based position in the unit, code)
    valid for the corner pattern])``.  The one place that reads condition (2):
    with valid-only generation (``iter_codes(..., pattern=)``) the filter
    below becomes that argument and the positions its full-cell ranks."""
    pattern = CornerPattern(tuple(flags))
    codes = unit.codes if unit.codes is not None else iter_codes(b, unit.p, prefix=unit.prefix)
    n, out = 0, []
    for n, code in enumerate(codes, 1):
        if pattern.admits_code(code):
            out.append((n, code))
    return n, out


def compact(solution):
    """The row of a solved PAG that a search keeps: the Solution without its
    PAG, patches and history (p, id come with the candidate)."""
    return dataclasses.replace(solution, pag=None, multipatch=None, history=[])


def kept(rows, tie_rtol):
    """Indices of the rows whose full Solution a unit returns: every certified-
    regular row within ``tie_rtol`` of the unit's lowest (6) (the global best,
    chosen by :func:`~paramopt.layout_search.candidates.best_of` with a lower or
    equal lowest (6), is among them if it is in this unit), and the lowest
    (6) among the others that are certified (``best_uncertified``)."""
    regular = [k for k, s in enumerate(rows) if s.regular]
    out = set()
    if regular:
        low = min(rows[k].objective for k in regular)
        out |= {k for k in regular if rows[k].objective <= low + tie_rtol * abs(low)}
    others = [k for k, s in enumerate(rows) if not s.regular and s.certificate is not None and s.objective is not None]
    if others:
        out.add(min(others, key=lambda k: (rows[k].objective, k)))
    return sorted(out)


def solve_unit(b, unit, problem, flags, group, tie_rtol, worker=True):
    """Task (a): ``(n_all, positions, rows, {k: full Solution})`` of one unit."""
    if worker:
        pin_blas_once()
    n, valid = valid_codes(b, unit, flags)
    pags = [PAG.from_code(b, code) for _, code in valid]
    solutions = []
    for k in range(0, len(pags), group):
        solutions += solve_group(problem, pags[k:k + group])
    rows = [compact(s) for s in solutions]
    full = {k: solutions[k] for k in kept(rows, tie_rtol)}
    return n, [pos for pos, _ in valid], rows, full


def map_unit(b, unit, problem, flags, f, worker=True):
    """Task (b): ``(n_all, positions, f(problem, pags) as an array)`` of one unit."""
    if worker:
        pin_blas_once()
    n, valid = valid_codes(b, unit, flags)
    pags = [PAG.from_code(b, code) for _, code in valid]
    values = np.asarray(f(problem, pags)) if pags else np.zeros(0)
    if len(values) != len(pags):
        raise ValueError(f"the map function returned {len(values)} values for {len(pags)} PAGs")
    return n, [pos for pos, _ in valid], values


def run_units(task, b, units, args, executor, window, bar):
    """Results of ``task(b, unit, *args)`` for every unit, in unit order.
    At most ``window`` tasks are out at once; Ctrl-C cancels the rest."""
    from concurrent.futures import FIRST_COMPLETED, wait

    results = [None] * len(units)
    if executor is None:
        for i, unit in enumerate(units):
            results[i] = task(b, unit, *args, worker=False)
            bar.update(len(results[i][1]))
        return results
    pending = {}
    try:
        for i, unit in enumerate(units):
            while len(pending) >= window:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    results[pending.pop(fut)] = fut.result()
                    bar.update(len(fut.result()[1]))
            pending[executor.submit(task, b, unit, *args)] = i
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                results[pending.pop(fut)] = fut.result()
                bar.update(len(fut.result()[1]))
    except BaseException:
        for fut in pending:
            fut.cancel()
        raise
    return results


def full_ids(units, results):
    """Per unit, the catalog ids (1-based in the full cell) of its valid PAGs,
    from the units' code counts (offsets within each cell)."""
    out, offset, cell = [], 0, None
    for unit, res in zip(units, results):
        if unit.p != cell:
            offset, cell = 0, unit.p
        out.append([offset + pos for pos in res[1]])
        offset += res[0]
    return out


def all_units(b, p_max, unit_codes):
    return [u for p in range(1, p_max + 1) for u in plan_units(b, p, unit_codes)]


def running(problem, pattern, p_max, workers, executor, scheduler, progress, total, run):
    """Run ``run(units, executor, window, bar)`` with the executor chosen
    (:func:`~paramopt.layout_search.cluster.executor_for`), BLAS on one thread
    in-process, a progress bar over the valid PAGs."""
    name = problem.boundary.name or "search"
    with executor_for(workers, executor, scheduler) as (ex, window):
        blas = blas_threads(1) if ex is None else None
        bar = tqdm(desc=f"{name} (shards)", total=total() if progress else None, disable=not progress,
                   unit=" PAG", leave=False)
        try:
            return run(ex, window, bar)
        finally:
            bar.close()
            if blas:
                blas_threads(blas)


def sharded_candidates(problem, pattern, p_max, *, workers=1, executor=None, scheduler=None, group=16,
                       tie_rtol=1e-9, progress=False, unit_codes=UNIT_CODES, total=None):
    """Every valid PAG with p <= ``p_max`` solved unit by unit: the
    :class:`Candidate` list in (p, id) order, each with its compact row, and
    the full Solution (with its PAG) on the candidates that can be chosen best
    (:func:`~paramopt.layout_search.candidates.best_of`) or best uncertified."""
    b = problem.boundary.b
    units = all_units(b, p_max, unit_codes)
    args = (problem, tuple(pattern.flags), group, tie_rtol)
    results = running(problem, pattern, p_max, workers, executor, scheduler, progress, total,
                      lambda ex, window, bar: run_units(solve_unit, b, units, args, ex, window, bar))
    cands, full = [], {}
    for unit, ids, (_, _, rows, sols) in zip(units, full_ids(units, results), results):
        for k, (i, row) in enumerate(zip(ids, rows)):
            cands.append(Candidate(len(cands), b, unit.p, i, None, solution=dataclasses.replace(
                row, settings=problem.settings)))
            if k in sols:
                full[len(cands) - 1] = sols[k]
    chosen = [best_of(cands, tie_rtol)]
    others = [c for c in cands if c.solution.certificate is not None and not c.regular and c.objective is not None]
    chosen.append(min(others, key=lambda c: (c.objective, c.p, c.id), default=None))
    for c in filter(None, chosen):
        c.solution, c.pag = full[c.index], full[c.index].pag
    return cands


@dataclass
class MapResult:
    """Per valid PAG in (p, id) order: ``p``, ``id`` (catalog id in the full cell) and ``value``."""

    p: np.ndarray
    id: np.ndarray
    value: np.ndarray

    def __len__(self):
        return len(self.id)


def map_valid(problem, pattern, p_max, f, *, workers=1, executor=None, scheduler=None, progress=False,
              unit_codes=UNIT_CODES, total=None) -> MapResult:
    """``f(problem, pags) -> array`` over every valid PAG with p <= ``p_max``,
    unit by unit (a lower-bound pass: ``f = lower_bounds``); ``f`` must be
    picklable (a module-level function) when it runs in workers."""
    b = problem.boundary.b
    units = all_units(b, p_max, unit_codes)
    args = (problem, tuple(pattern.flags), f)
    results = running(problem, pattern, p_max, workers, executor, scheduler, progress, total,
                      lambda ex, window, bar: run_units(map_unit, b, units, args, ex, window, bar))
    ids = full_ids(units, results)
    p = np.concatenate([np.full(len(i), u.p, dtype=np.int64) for u, i in zip(units, ids)] or [np.zeros(0, int)])
    i = np.concatenate([np.asarray(i, dtype=np.int64) for i in ids] or [np.zeros(0, int)])
    values = [r[2] for r in results if len(r[2])]
    return MapResult(p, i, np.concatenate(values) if values else np.zeros(0))
