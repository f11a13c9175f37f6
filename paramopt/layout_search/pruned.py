"""Exact pruning of the search by proven lower bounds (beyond the paper; ``proofs/lower_bounds.md``).

Every valid PAG gets a lower bound LB on the (6) any parameterization with
its layout can have (:mod:`paramopt.solver.bounds`); the PAGs are then solved
in increasing LB order and the search stops when the next LB is above the best
certified-regular (6) found, ``f``, by more than the tie tolerance:
``LB > f + tie_rtol |f|``.  Every PAG left unsolved then has (6) > f + tie_rtol |f|,
so the exhaustive search's choice (smallest (6) among the certified-regular,
ties within ``tie_rtol`` broken by ``(p, id)``) is among the solved ones, and
a PAG's Solution does not depend on the other PAGs of its group
(:mod:`paramopt.solver.assembly`): the result is the exhaustive one, bit for bit.

Passes, all over the search's executor in fixed chunks (the result does not
depend on the executor or the number of workers):

1. the valid PAGs, streamed: only ``(p, id, code)`` are kept per PAG (and
   then its LB), never a Solution of an unsolved PAG;
2. the bound of a sample of the stream (evenly spread, n/8 PAGs, at most
   :data:`SAMPLE`), and its n/8 lowest (at least 1, at most :data:`FIRST`)
   solved: a first best ``f``;
3. the bound of every other PAG, its ascent stopped once it is above ``f``;
4. rounds of :data:`ROUND` groups in increasing (LB, p, id), each round taken
   while the next LB is within the threshold of the best so far; with many
   workers the next rounds' groups are solved ahead (:class:`Lookahead`), so
   a cluster is not held to one round's groups at a time, and the result is
   that of the rounds one after the other.
"""
from __future__ import annotations

import time
from concurrent.futures import FIRST_COMPLETED

import numpy as np

from pagenum.processes import wait  # notices a lost worker itself

from ..solver.bounds import ITERATIONS, lower_bounds
from .candidates import Candidate
from .cluster import WINDOW_PER_WORKER, progress_bar
from .dispatch import dispatch, pin_blas_once, run_group
from .result import Found
from .shards import unpack
from .valid_stream import valid_stream

CHUNK = 64
"""PAGs per bound task."""
ROUND = 4
"""Groups per round of the solve pass (a fixed number: the solved set does not depend on the workers)."""
SAMPLE = 128
"""PAGs, evenly spread over the stream, whose cheap bounds choose the first ones solved."""
FIRST = 16
"""At most this many PAGs of the sample (those of the lowest bounds) are solved first, for a first best."""


def bound_task(problem, b, items, iterations, above, worker=True):
    """One task: ``[(index, packed PAG), ...]`` -> ``(indices, LB)``."""
    if worker:
        pin_blas_once()
    return [i for i, _ in items], lower_bounds(problem, [unpack(b, x) for _, x in items], iterations, above)


def bound_pass(executor, problem, b, chunks, iterations, above, put, bar):
    """``put(indices, LB)`` for every chunk of the iterable ``chunks``, tasks submitted as they come
    (at most a few per worker waiting)."""
    futures, most = [], 4 * (getattr(executor, "_max_workers", None) or 2)

    def take(block):
        nonlocal futures
        done, pending = wait(futures, timeout=None if block else 0, return_when=FIRST_COMPLETED)
        for f in done:
            put(*f.result())
            bar.update(len(f.result()[0]))
        futures = list(pending)

    try:
        for chunk in chunks:
            if executor is None:
                put(*bound_task(problem, b, chunk, iterations, above, worker=False))
                bar.update(len(chunk))
                continue
            futures.append(executor.submit(bound_task, problem, b, chunk, iterations, above))
            take(len(futures) > most)
        while futures:
            take(True)
    except BaseException:
        for f in futures:
            f.cancel()
        raise


def threshold(best, tie_rtol):
    """The stop level: a PAG with LB above it cannot be the search's choice."""
    return np.inf if best is None else best + tie_rtol * abs(best)


class Lookahead:
    """The solving rounds' groups (``group`` consecutive PAGs of ``packed``, the unsolved ones in increasing
    (LB, p, id), :func:`~paramopt.layout_search.shards.pack` records), submitted ahead of need: at most
    ``ahead`` groups out beyond the current round, each only while its first PAG can still be solved.  A
    round takes the solutions of its own PAGs, so what was solved ahead and not needed is work lost, never a
    change: the result is the rounds', one after the other (a PAG's Solution does not depend on its group),
    for any executor and number of workers."""

    def __init__(self, executor, problem, packed, group, ahead):
        self.executor, self.problem, self.packed, self.group, self.ahead = executor, problem, packed, group, ahead
        self.out, self.next = {}, 0

    def _submit(self):
        g, size = self.next, self.group
        b = self.problem.b
        items = [(pos, unpack(b, x)) for pos, x in enumerate(self.packed[g * size:(g + 1) * size], g * size)]
        if self.executor is None:
            self.out[g] = run_group(self.problem, items, False, worker=False)
        else:
            self.out[g] = self.executor.submit(run_group, self.problem, items, False)
        self.next += 1

    def solutions(self, lo, hi, wanted):
        """``[(position, Solution)]`` of the PAGs at positions ``lo .. hi - 1``; ``wanted(position)``: whether
        a group starting there may be solved ahead."""
        last = (hi - 1) // self.group
        while self.next <= last:
            self._submit()
        while (self.executor is not None and self.next <= last + self.ahead
               and self.next * self.group < len(self.packed) and wanted(self.next * self.group)):
            self._submit()
        out = []
        for g in range(lo // self.group, last + 1):
            res = self.out.pop(g)
            out += [(pos, sol) for pos, sol in (res if isinstance(res, list) else res.result()) if lo <= pos < hi]
        return out

    def cancel(self):
        for res in self.out.values():
            if not isinstance(res, list):
                res.cancel()


class Pruned:
    """The outcome of :func:`pruned_candidates`: the solved candidates (in (p, id) order), the number
    of valid PAGs, how the search stopped, ``bounds`` (the LB of every valid PAG in (p, id)
    order; an ascent stopped early once above the threshold), ``by_p``: ``{p: (valid PAGs, solved)}``, the
    seconds of pass 1 (``list_time_s``, part of ``bound_time_s``) and the number of solving ``rounds``."""

    def __init__(self, solved, valid, unsolved, stop_bound, bound_time_s, bounds=None, by_p=None, list_time_s=0.0,
                 rounds=0):
        self.solved, self.valid, self.unsolved = solved, valid, unsolved
        self.stop_bound, self.bound_time_s = stop_bound, bound_time_s
        self.bounds = np.zeros(0) if bounds is None else bounds
        self.by_p, self.list_time_s, self.rounds = by_p or {}, list_time_s, rounds


BOUND_SOURCE = "paramopt.solver.bounds.lower_bounds (the least over the valid PAGs)"


def run_pruned(problem, pattern, p_max, how, run) -> Found:
    """``method="prune"``: the passes of the module docstring on the valid PAGs (pass 1:
    :func:`~paramopt.layout_search.valid_stream.valid_stream`); the solved ones as candidates, the least bound
    of a valid PAG as the proven lower bound of every layout with p <= p_max."""
    stream = valid_stream(problem, pattern, p_max, how.options.catalog, run)
    name = problem.boundary.name or "search"
    with progress_bar(run.progress, name, len(stream)) as bar, \
            progress_bar(run.progress, f"{name}: solves") as solve_bar:
        pruning = pruned_candidates(problem, stream, run.executor, how.group, bar, how.options.tie_rtol, solve_bar,
                                    run.window // WINDOW_PER_WORKER)
    least = float(np.min(pruning.bounds)) if len(pruning.bounds) else None
    lower = None if least is None else (least if np.isfinite(least) and least > 0 else 0.0)  # (6) >= 0
    return Found(pruning.solved, lower_bound=lower, bound_source=BOUND_SOURCE, pruning=pruning)


def pruned_candidates(problem, stream, executor, group, bar, tie_rtol, solve_bar, workers=1):
    """Run the passes of the module docstring on the ``(p, id, packed PAG)`` stream;
    ``workers``: how many groups the rounds may have out at once (:class:`Lookahead`)."""
    b = problem.b
    t0 = time.perf_counter()
    P, ids, packed = [], [], []
    for p, i, item in stream:                              # 1. the stream, packed
        P.append(p), ids.append(i), packed.append(item)
        bar.update(1)
    n, list_time = len(packed), time.perf_counter() - t0
    if n == 0:
        return Pruned([], 0, 0, None, time.perf_counter() - t0)
    P, ids, lb = np.array(P), np.array(ids), np.full(n, -np.inf)
    solutions, best, solve_time = {}, None, 0.0

    def put(idx, lbs):
        lb[idx] = lbs

    def solve(indices):
        nonlocal best, solve_time
        t = time.perf_counter()
        items = [(int(j), unpack(b, packed[j])) for j in indices]
        for j, sol in dispatch(executor, group, items, problem, False, solve_bar).items():
            solutions[j] = sol
            if sol.regular and (best is None or sol.objective < best):
                best = sol.objective
        solve_time += time.perf_counter() - t

    first = max(1, min(FIRST, n // 8))                     # 2. a first best
    sample = np.unique(np.linspace(0, n - 1, min(n, SAMPLE, max(first, n // 8))).astype(int))
    bound_pass(executor, problem, b, ([(int(j), packed[j]) for j in sample[s:s + CHUNK // 2]]
                                      for s in range(0, sample.size, CHUNK // 2)), ITERATIONS, None, put, bar)
    solve(sorted(sample[np.lexsort((ids[sample], P[sample], lb[sample]))[:first]]))
    thr = threshold(best, tie_rtol)                        # 3. every other PAG's bound, up to thr
    ask = [j for j in range(n) if j not in solutions]
    bar.reset(total=len(ask))
    bar.set_description(f"{problem.boundary.name or 'search'}: lower bounds")
    bound_pass(executor, problem, b, ([(j, packed[j]) for j in ask[s:s + CHUNK]] for s in range(0, len(ask), CHUNK)),
               ITERATIONS, thr, put, bar)
    bound_time = time.perf_counter() - t0 - solve_time
    order = [int(j) for j in np.lexsort((ids, P, lb)) if int(j) not in solutions]
    k, rounds = 0, 0                                       # 4. rounds in increasing LB
    ahead = Lookahead(executor, problem, [packed[j] for j in order], group, max(ROUND, workers))
    try:
        while k < len(order) and lb[order[k]] <= threshold(best, tie_rtol):
            thr, t = threshold(best, tie_rtol), time.perf_counter()
            take = [j for j in order[k:k + ROUND * group] if lb[j] <= thr]   # a prefix: ``order`` is by LB
            for pos, sol in ahead.solutions(k, k + len(take), lambda q, thr=thr: lb[order[q]] <= thr):
                solutions[order[pos]] = sol
            for j in take:
                if solutions[j].regular and (best is None or solutions[j].objective < best):
                    best = solutions[j].objective
            solve_bar.update(len(take))
            solve_time += time.perf_counter() - t
            k += len(take)
            rounds += 1
    finally:
        ahead.cancel()
    cands = []
    for j in sorted(solutions):
        c = Candidate(j, b, int(P[j]), int(ids[j]), unpack(b, packed[j]))
        c.solution, c.lower_bound = solutions[j], float(lb[j])
        cands.append(c)
    rest = order[k:]
    stop = float(lb[rest[0]]) if rest else None
    by_p = {int(q): (int(np.sum(P == q)), sum(c.p == q for c in cands)) for q in np.unique(P)}
    return Pruned(cands, n, len(rest), stop, bound_time, lb, by_p, list_time, rounds)
