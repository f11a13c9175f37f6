"""The exhaustive search split by generator prefixes: no process holds the whole catalog.

Generator G visits its decision prefixes in catalog order
(:mod:`pagenum.generators.canonical_growth`), so the cells ``(b, p)`` cut at a fixed depth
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

from pagenum.generators.canonical_growth import iter_codes
from pagenum.model.corner_pattern import CornerPattern
from pagenum.model.pag import PAG
from pagenum.theory.counting import count_cell

from ..solver.solve import solve_group
from .candidates import Candidate, lowest_uncertified
from .cluster import executor_for, progress_bar
from .dispatch import pin_blas_once
from .options import Execution
from .result import Found

UNIT_CODES = 200  # a unit holds about this many codes of the cell (valid or not): ~20 ms of G
COUNT_UNITS = 16  # units per task of the counting pass
MAX_DEPTH = 12
TASK_GROUPS = 4  # a solving task: this many groups of consecutive valid PAGs (64 PAGs, about 1 s of CPU)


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


def valid_codes(b, unit, flags, stop=None):
    """``(number of all codes of the unit, [(1-based position in the unit, code)
    valid for the corner pattern])``; with ``stop``, the listing ends after
    that many valid codes (and the count is not the unit's).  The one place
    that reads condition (2): with valid-only generation (``iter_codes(...,
    pattern=)``) the filter below becomes that argument and the positions its
    full-cell ranks."""
    pattern = CornerPattern(tuple(flags))
    codes = unit.codes if unit.codes is not None else iter_codes(b, unit.p, prefix=unit.prefix)
    n, out = 0, []
    for n, code in enumerate(codes, 1):
        if pattern.admits_code(code):
            out.append((n, code))
            if len(out) == stop:
                break
    return n, out


def compact(solution):
    """The row of a solved PAG that a search keeps: the Solution without its
    PAG, patches and history (p, id come with the candidate)."""
    return dataclasses.replace(solution, pag=None, multipatch=None, history=[])


def kept(rows, tie_rtol):
    """Indices of the rows whose full Solution a unit returns: every certified-
    regular row within ``tie_rtol`` of the unit's lowest (6) (the global best,
    chosen by :func:`~paramopt.layout_search.candidates.best_of` with a lower or
    equal lowest (6), is among them if it is in this unit), and the unit's
    :func:`~paramopt.layout_search.candidates.lowest_uncertified` (the global
    one is among those of the units)."""
    regular = [k for k, s in enumerate(rows) if s.regular]
    out = set()
    if regular:
        low = min(rows[k].objective for k in regular)
        out |= {k for k in regular if rows[k].objective <= low + tie_rtol * abs(low)}
    other = lowest_uncertified(rows)
    if other is not None:
        out.add(other)
    return sorted(out)


def count_units(b, units, flags, worker=True):
    """Pass 1 of a sharded search, one task: ``[(number of all codes, number of valid codes)]`` of ``units``."""
    return [(n, len(valid)) for n, valid in (valid_codes(b, unit, flags) for unit in units)]


def solve_slice(b, pieces, problem, flags, group, tie_rtol, worker=True):
    """Pass 2, one task: the valid PAGs ``skip .. skip + take - 1`` (0-based
    among the valid ones) of each ``(unit, skip, take)`` in ``pieces``, solved
    in groups of ``group`` consecutive ones; ``(positions per piece, rows,
    {k: full Solution})``."""
    if worker:
        pin_blas_once()
    positions, pags = [], []
    for unit, skip, take in pieces:
        valid = valid_codes(b, unit, flags, stop=skip + take)[1][skip:]
        positions.append([pos for pos, _ in valid])
        pags += [PAG.from_code(b, code) for _, code in valid]
    solutions = []
    for k in range(0, len(pags), group):
        solutions += solve_group(problem, pags[k:k + group])
    rows = [compact(s) for s in solutions]
    return positions, rows, {k: solutions[k] for k in kept(rows, tie_rtol)}


def map_unit(b, unit, problem, flags, f, worker=True):
    """A task of :func:`map_valid`: ``(n_all, positions, f(problem, pags) as an array)`` of one unit."""
    if worker:
        pin_blas_once()
    n, valid = valid_codes(b, unit, flags)
    pags = [PAG.from_code(b, code) for _, code in valid]
    values = np.asarray(f(problem, pags)) if pags else np.zeros(0)
    if len(values) != len(pags):
        raise ValueError(f"the map function returned {len(values)} values for {len(pags)} PAGs")
    return n, [pos for pos, _ in valid], values


def run_tasks(task, calls, executor, window, bar, size):
    """``task(*call, ...)`` for every call, results in call order; ``size(result)``
    advances the bar.  At most ``window`` tasks are out at once; Ctrl-C cancels the rest."""
    from concurrent.futures import FIRST_COMPLETED, wait

    results = [None] * len(calls)
    if executor is None:
        for i, call in enumerate(calls):
            results[i] = task(*call, worker=False)
            bar.update(size(results[i]))
        return results
    pending = {}

    def collect():
        done, _ = wait(pending, return_when=FIRST_COMPLETED)
        for fut in done:
            results[pending.pop(fut)] = fut.result()
            bar.update(size(fut.result()))

    try:
        for i, call in enumerate(calls):
            while len(pending) >= window:
                collect()
            pending[executor.submit(task, *call)] = i
        while pending:
            collect()
    except BaseException:
        for fut in pending:  # a task already running ends on its own; its result is dropped
            fut.cancel()
        raise
    return results


def cell_offsets(units, counts):
    """The number of codes of each unit's cell before the unit (ids are offset + position)."""
    out, offset, cell = [], 0, None
    for unit, n in zip(units, counts):
        if unit.p != cell:
            offset, cell = 0, unit.p
        out.append(offset)
        offset += n
    return out


def all_units(b, p_max, unit_codes):
    return [u for p in range(1, p_max + 1) for u in plan_units(b, p, unit_codes)]


def slices(n_valid, size):
    """Tasks of ``size`` consecutive valid PAGs in catalog order (over all
    cells, as the in-process search's groups): per task the ``(unit index,
    skip, take)`` pieces.  Depends on the counts only."""
    tasks, piece, room = [], [], size
    for i, n in enumerate(n_valid):
        skip = 0
        while n - skip > 0:
            take = min(room, n - skip)
            piece.append((i, skip, take))
            skip, room = skip + take, room - take
            if room == 0:
                tasks.append(piece)
                piece, room = [], size
    if piece:
        tasks.append(piece)
    return tasks


def run_sharded(problem, pattern, p_max, how, run, unit_codes=UNIT_CODES, task_groups=TASK_GROUPS) -> Found:
    """Every valid PAG with p <= ``p_max`` solved: pass 1 counts the valid
    PAGs of every unit, pass 2 solves tasks of ``task_groups`` groups of
    ``group`` consecutive valid PAGs, so the groups are the in-process
    search's (:func:`paramopt.layout_search.dispatch.dispatch`: the same
    bits) and the tasks are of equal work.  The :class:`Candidate` list in
    (p, id) order, each with its compact row, and the full Solutions (with
    their PAG) that can be the best or the best uncertified, by index."""
    b, group, tie_rtol = problem.b, how.group, how.options.tie_rtol
    flags = tuple(pattern.flags)
    units = all_units(b, p_max, unit_codes)
    name, executor, window = problem.boundary.name or "search", run.executor, run.window
    with progress_bar(run.progress, f"{name}: counting", len(units), " unit") as bar:
        batches = [units[k:k + COUNT_UNITS] for k in range(0, len(units), COUNT_UNITS)]
        counts = [c for r in run_tasks(count_units, [(b, u, flags) for u in batches], executor, window, bar, len)
                  for c in r]
    tasks = slices([v for _, v in counts], task_groups * group)
    calls = [(b, [(units[i], skip, take) for i, skip, take in t], problem, flags, group, tie_rtol) for t in tasks]
    with progress_bar(run.progress, f"{name} (shards)", sum(v for _, v in counts)) as bar:
        results = run_tasks(solve_slice, calls, executor, window, bar, lambda r: len(r[1]))
    offsets = cell_offsets(units, [n for n, _ in counts])
    cands, full = [], {}
    for task, (positions, rows, sols) in zip(tasks, results):
        ids = [offsets[i] + pos for (i, _, _), pos_list in zip(task, positions) for pos in pos_list]
        ps = [units[i].p for (i, _, _), pos_list in zip(task, positions) for _ in pos_list]
        for k, (p, i, row) in enumerate(zip(ps, ids, rows)):
            cands.append(Candidate(len(cands), b, p, i, None, solution=dataclasses.replace(
                row, settings=problem.settings)))
            if k in sols:
                full[len(cands) - 1] = sols[k]
    return Found(cands, full=full)


@dataclass
class MapResult:
    """Per valid PAG in (p, id) order: ``p``, ``id`` (catalog id in the full cell) and ``value``."""

    p: np.ndarray
    id: np.ndarray
    value: np.ndarray

    def __len__(self):
        return len(self.id)


def map_valid(problem, pattern, p_max, f, *, execution=None, progress=False, unit_codes=UNIT_CODES) -> MapResult:
    """``f(problem, pags) -> array`` over every valid PAG with p <= ``p_max``,
    unit by unit, in one pass (a lower-bound pass: ``f = lower_bounds``), where
    ``execution`` says (an :class:`~paramopt.layout_search.options.Execution`;
    default in this process); ``f`` must be picklable (a module-level function)
    when it runs in workers."""
    b = problem.boundary.b
    units = all_units(b, p_max, unit_codes)
    calls = [(b, u, problem, tuple(pattern.flags), f) for u in units]
    with executor_for(execution or Execution(workers=1)) as (ex, window), \
            progress_bar(progress, f"{problem.boundary.name or 'map'} (shards)", len(units), " unit") as bar:
        results = run_tasks(map_unit, calls, ex, window, bar, lambda r: 1)
    offsets = cell_offsets(units, [r[0] for r in results])
    p = np.concatenate([np.full(len(r[1]), u.p, dtype=np.int64) for u, r in zip(units, results)] or [np.zeros(0, int)])
    i = np.concatenate([o + np.asarray(r[1], dtype=np.int64) for o, r in zip(offsets, results)] or [np.zeros(0, int)])
    values = [r[2] for r in results if len(r[2])]
    return MapResult(p, i, np.concatenate(values) if values else np.zeros(0))
