"""The search split by generator prefixes: no process lists the cells.

Generator G under the corner pattern visits its decision prefixes in catalog
order and keeps every valid code's full-cell rank
(:func:`pagenum.generators.canonical_growth.iter_ranked_codes`,
``proofs/valid_generation.md``), so the cells ``(b, p)`` cut at a fixed depth
``d`` of decisions give *work units* ``(p, prefix, rank)`` whose valid codes,
concatenated in unit order, are the valid PAGs in (p, id) order (codes
complete before depth ``d`` form small units of their own).  A task carries
only ``(b, unit, problem, corner pattern, settings of the task)``; it
regenerates its unit's valid codes, with their catalog ids, and runs a task
function on their PAGs:

* :func:`solve_slice`: :func:`paramopt.solver.solve.solve_group` in fixed
  groups of consecutive valid PAGs, returning a compact row per PAG (a
  :class:`~paramopt.solver.solution.Solution` without PAG, patches and
  history: p, id, (6), terms, certificate, status) and the full Solutions
  that can be the search's best (see :func:`kept`);
* :func:`packed_units`: the units' valid PAGs as compact codes (:func:`pack`),
  for the pruned search (:func:`paramopt.layout_search.pruned.run_pruned`);
* :func:`map_unit`: any ``f(problem, pags) -> array`` (a bound pass, ...).

The depth depends on the cell and the pattern only (:func:`plan_units`),
never on the workers, and the parent combines the units in order: the same
rows, ids and best for 1 worker, a process pool or a dask cluster
(:mod:`paramopt.layout_search.cluster`).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from pagenum.generators.canonical_growth import iter_codes, iter_ranked_codes
from pagenum.model.corner_pattern import CornerPattern
from pagenum.model.pag import PAG
from pagenum.theory.counting import count_cell
from pagenum.theory.valid_counting import count_valid_cell

from ..solver.solve import solve_group
from .candidates import Candidate, lowest_uncertified
from .cluster import executor_for, progress_bar
from .dispatch import pin_blas_once
from .options import Execution
from .result import Found

UNIT_CODES = 200  # about this many valid codes per unit
MAX_UNITS = 1024  # units per cell at most: enough to keep 64 workers busy
COUNT_UNITS = 16  # units per task of the counting pass
MAX_DEPTH = 12
TASK_GROUPS = 4  # a solving task: this many groups of consecutive valid PAGs (64 PAGs, about 1 s of CPU)


@dataclass(frozen=True)
class Unit:
    """``codes`` given (``(id, code)`` of the valid codes complete before the
    split depth), else the valid codes of the cell ``p`` below ``prefix`` (G's
    decisions under the pattern), the first code there (valid or not) of
    full-cell rank ``start``."""

    p: int
    prefix: tuple = ()
    start: int = 0
    codes: tuple | None = None


def plan_units(b, p, flags=None, unit_codes=UNIT_CODES) -> list:
    """The units of the cell ``(b, p)`` under the corner pattern ``flags`` (None:
    every PAG) in catalog order: the least split depth of G's valid-only
    search giving at least ``count / unit_codes`` prefixes (``count`` the valid
    PAGs, counted without listing: the ear recursion; at most :data:`MAX_UNITS`),
    one unit if the cell is small.  The depth is chosen by G's unranked split
    (the ranks of the prefixes cost the full counts of every branch left out:
    only the chosen depth pays them).  Depends on the cell and the pattern only."""
    pattern = None if flags is None else CornerPattern(tuple(flags))
    n = count_cell(b, p) if pattern is None else count_valid_cell(b, p, pattern)
    if n == 0:
        return []
    target = min(MAX_UNITS, math.ceil(n / unit_codes))
    if target <= 1:
        return [Unit(p)]
    for depth in range(1, MAX_DEPTH + 1):
        prefixes = sum(item[0] == "prefix" for item in iter_codes(b, p, split_depth=depth, pattern=pattern))
        if prefixes >= target or prefixes == 0 or depth == MAX_DEPTH:
            break
    plan = list(iter_ranked_codes(b, p, pattern, split_depth=depth))
    units, run = [], []
    for item in plan:
        if item[0] == "code":
            rank, code = item[1]
            run.append((rank + 1, code))
            continue
        if run:
            units.append(Unit(p, codes=tuple(run)))
            run = []
        units.append(Unit(p, prefix=tuple(item[1]), start=item[2]))
    if run:
        units.append(Unit(p, codes=tuple(run)))
    return units


def valid_codes(b, unit, flags, stop=None):
    """``[(catalog id, code)]`` of the unit's codes valid for the corner pattern
    ``flags`` (condition (2), read during the construction); with ``stop``, the
    listing ends after that many."""
    if unit.codes is not None:
        return list(unit.codes[:stop])
    out = []
    pattern = None if flags is None else CornerPattern(tuple(flags))
    for rank, code in iter_ranked_codes(b, unit.p, pattern, prefix=unit.prefix, start=unit.start):
        out.append((rank + 1, code))
        if len(out) == stop:
            break
    return out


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
    """Pass 1 of a sharded search, one task: the number of valid codes of each of ``units``."""
    return [len(valid_codes(b, unit, flags)) for unit in units]


def pack(pag):
    """A compact, exact record of ``pag``: its code (uint16 bytes) when the code rebuilds it in
    the same labelling (generator G's PAGs), else the PAG itself."""
    code = pag.code
    if max(code, default=0) < 65536:
        again = PAG.from_code(pag.b, code)
        if again.nbr == pag.nbr and again.mate == pag.mate:
            return np.asarray(code, dtype=np.uint16).tobytes()
    return pag


def unpack(b, item):
    """The PAG of a :func:`pack` record."""
    return PAG.from_code(b, np.frombuffer(item, dtype=np.uint16).tolist()) if isinstance(item, bytes) else item


def packed_units(b, units, flags, worker=True):
    """The pruned search's pass 1, one task: per unit, ``(catalog ids, packed PAGs)`` of its valid PAGs."""
    out = []
    for unit in units:
        valid = valid_codes(b, unit, flags)
        out.append(([i for i, _ in valid], [pack(PAG.from_code(b, code)) for _, code in valid]))
    return out


def solve_slice(b, pieces, problem, flags, group, tie_rtol, worker=True):
    """Pass 2, one task: the valid PAGs ``skip .. skip + take - 1`` (0-based
    among the valid ones) of each ``(unit, skip, take)`` in ``pieces``, solved
    in groups of ``group`` consecutive ones; ``(positions per piece, rows,
    {k: full Solution})``."""
    if worker:
        pin_blas_once()
    positions, pags = [], []
    for unit, skip, take in pieces:
        valid = valid_codes(b, unit, flags, stop=skip + take)[skip:]
        positions.append([i for i, _ in valid])
        pags += [PAG.from_code(b, code) for _, code in valid]
    solutions = []
    for k in range(0, len(pags), group):
        solutions += solve_group(problem, pags[k:k + group])
    rows = [compact(s) for s in solutions]
    return positions, rows, {k: solutions[k] for k in kept(rows, tie_rtol)}


def map_unit(b, unit, problem, flags, f, worker=True):
    """A task of :func:`map_valid`: ``(catalog ids, f(problem, pags) as an array)`` of one unit."""
    if worker:
        pin_blas_once()
    valid = valid_codes(b, unit, flags)
    pags = [PAG.from_code(b, code) for _, code in valid]
    values = np.asarray(f(problem, pags)) if pags else np.zeros(0)
    if len(values) != len(pags):
        raise ValueError(f"the map function returned {len(values)} values for {len(pags)} PAGs")
    return [i for i, _ in valid], values


def run_tasks(task, calls, executor, window, bar, size):
    """``task(*call, ...)`` for every call, results in call order; ``size(result)``
    advances the bar.  At most ``window`` tasks are out at once; Ctrl-C cancels the rest."""
    from concurrent.futures import FIRST_COMPLETED

    from pagenum.processes import wait  # notices a lost worker itself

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


def all_units(b, p_max, flags, unit_codes=UNIT_CODES):
    """The units of every cell p <= ``p_max``, in (p, id) order."""
    return [u for p in range(1, p_max + 1) for u in plan_units(b, p, flags, unit_codes)]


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
    units = all_units(b, p_max, flags, unit_codes)
    name, executor, window = problem.boundary.name or "search", run.executor, run.window
    with progress_bar(run.progress, f"{name}: counting", len(units), " unit") as bar:
        batches = [units[k:k + COUNT_UNITS] for k in range(0, len(units), COUNT_UNITS)]
        counts = [c for r in run_tasks(count_units, [(b, u, flags) for u in batches], executor, window, bar, len)
                  for c in r]
    tasks = slices(counts, task_groups * group)
    calls = [(b, [(units[i], skip, take) for i, skip, take in t], problem, flags, group, tie_rtol) for t in tasks]
    with progress_bar(run.progress, f"{name} (shards)", sum(counts)) as bar:
        results = run_tasks(solve_slice, calls, executor, window, bar, lambda r: len(r[1]))
    cands, full = [], {}
    for task, (positions, rows, sols) in zip(tasks, results):
        ids = [i for pos_list in positions for i in pos_list]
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
    flags = tuple(pattern.flags)
    units = all_units(b, p_max, flags, unit_codes)
    calls = [(b, u, problem, flags, f) for u in units]
    with executor_for(execution or Execution(workers=1)) as (ex, window), \
            progress_bar(progress, f"{problem.boundary.name or 'map'} (shards)", len(units), " unit") as bar:
        results = run_tasks(map_unit, calls, ex, window, bar, lambda r: 1)
    p = np.concatenate([np.full(len(r[0]), u.p, dtype=np.int64) for u, r in zip(units, results)] or [np.zeros(0, int)])
    i = np.concatenate([np.asarray(r[0], dtype=np.int64) for r in results] or [np.zeros(0, int)])
    values = [r[1] for r in results if len(r[1])]
    return MapResult(p, i, np.concatenate(values) if values else np.zeros(0))
