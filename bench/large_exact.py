"""The large example domains (b = 14, 16, 20) solved exactly, beside the anytime local search, in fresh processes.

    python bench/large_exact.py [NAME[:P_MAX] ...] [--seconds 120]

For each domain (default: blade_passage:10, gear_tooth:10, ship:11): the exact search with pruning by proven
lower bounds (``search(..., method="prune")``; generator G builds only the PAGs valid for the geometry's corners),
then the local search with the same p_max and a time budget, each in a fresh interpreter with 2 workers and
the damped solver (``--workers``, default 2).  Prints a markdown table: valid PAGs and PAGs solved per p,
wall time, its CPU split into listing, bound passes and solves, the solving rounds, the wall time projected
on 64 cores (:func:`projected`), the best PAG and its (6); the local search's best, whether it is the exact
optimum, its solves and seconds to its best, and the gap to the layout-free bound it reports (what it can
prove without listing the layouts).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

DEFAULT = ["blade_passage:10", "gear_tooth:10", "ship:11"]


def one(name, mode, p_max, seconds, workers):
    """In the child: one run, one JSON line on stdout."""
    import resource

    from paramopt import Budget, Execution, SearchOptions, search

    t0 = time.perf_counter()
    if mode == "exact":
        r = search(name, p_max, method="prune", execution=Execution(workers=workers), options=SearchOptions(authors=False))
        pr = r.pruning
        out = {"b": r.problem.b, "valid": r.valid_pags, "solved": r.solved, "best": r.best and r.best.label,
               "objective": r.best and r.best.objective, "wall": time.perf_counter() - t0,
               "by_p": {str(p): v for p, v in sorted(pr.by_p.items())}, "list_s": pr.list_time_s,
               "bound_s": pr.bound_time_s - pr.list_time_s, "rounds": pr.rounds}
    else:
        r = search(name, p_max, method="local", execution=Execution(workers=workers), budget=Budget(seconds=seconds))
        out = {"b": r.problem.b, "best": r.best and r.best.label, "objective": r.best and r.best.objective, "solves": r.solved,
               "to_best": [r.walk.solves_to_best, r.walk.time_to_best_s], "first": [r.walk.solves_to_first, r.walk.time_to_first_s],
               "gap": r.gap_relative, "wall": time.perf_counter() - t0}
    me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    out["cpu"] = me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime
    print(json.dumps(out))


def split_cpu(ex, workers):
    """(listing, bounds, solves) CPU seconds of a run: the listing in the parent, the bound passes on the
    ``workers`` (their wall times that many), the solves the rest of the CPU of all processes."""
    bounds = ex["bound_s"] * workers
    return ex["list_s"], bounds, max(ex["cpu"] - ex["list_s"] - bounds, 0.0)


def projected(ex, workers, cores=64):
    """Wall seconds on ``cores`` workers (``--prune --shards``: the listing on the workers too), from this run's
    CPU spread over the cores: the bound passes are independent tasks, and the solving rounds keep the cores
    busy by solving the next rounds' groups ahead (``pruned.Lookahead``; what is solved ahead and dropped at
    the stop is not counted, at most one group per core)."""
    return sum(split_cpu(ex, workers)) / cores


def child(name, mode, p_max, seconds, workers):
    res = subprocess.run([sys.executable, __file__, "--one", name, mode, str(p_max), str(seconds), str(workers)],
                         capture_output=True, text=True, env={**os.environ, "PYTHONHASHSEED": "0",
                                                              "OPENBLAS_NUM_THREADS": "1"}, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", default=DEFAULT, help="NAME:P_MAX (default: %(default)s)")
    ap.add_argument("--seconds", type=float, default=120.0, help="the local search's time budget")
    ap.add_argument("--workers", type=int, default=2, help="worker processes of both searches (default 2)")
    ap.add_argument("--one", nargs=5, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        name, mode, p_max, seconds, workers = args.one
        return one(name, mode, int(p_max), float(seconds), int(workers))
    print(f"load average at start: {os.getloadavg()[0]:.1f}; {args.workers} workers; local search budget "
          f"{args.seconds:g} s\n")
    print("| example | b | p_max | valid PAGs per p | solved per p | exact wall s | listing, bounds, solves s (CPU) "
          "| rounds | projected 64 cores s | exact best | (6) | local best | exact optimum? "
          "| local: solves, s to its best | local gap to the layout-free bound |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for spec in args.names:
        name, _, p = spec.partition(":")
        p_max = int(p) if p else 10
        ex = child(name, "exact", p_max, 0, args.workers)
        lo = child(name, "local", p_max, args.seconds, args.workers)
        same = lo["objective"] is not None and ex["objective"] is not None and lo["objective"] == ex["objective"]
        g = lambda x, f: "-" if x is None else format(x, f)  # noqa: E731  (None: no certified-regular layout)
        valid = ", ".join(f"{p}: {v}" for p, (v, _) in ex["by_p"].items())
        solved = ", ".join(f"{p}: {k}" for p, (_, k) in ex["by_p"].items())
        cpu = ", ".join(f"{x:.0f}" for x in split_cpu(ex, args.workers))
        print(f"| {name} | {ex['b']} | {p_max} | {valid} | {solved} | {ex['wall']:.1f} "
              f"| {cpu} | {ex['rounds']} | {projected(ex, args.workers):.0f} "
              f"| {ex['best'] or 'none'} | {g(ex['objective'], '.6g')} | {lo['best'] or 'none'} | {'yes' if same else 'no'} "
              f"| {lo['to_best'][0]}, {g(lo['to_best'][1], '.1f')} "
              f"| {g(None if lo['gap'] is None else 100 * lo['gap'], '.1f')} % |", flush=True)
    print(f"\nload average at the end: {os.getloadavg()[0]:.1f}")
    print("CPU: the listing in the parent, the bound passes (their wall x the workers), the solves (the rest of the CPU "
          "of all processes). Projected: all of it over 64 cores (projected(); the groups solved ahead and dropped at "
          "the stop, at most one per core, not counted).")


if __name__ == "__main__":
    main()
