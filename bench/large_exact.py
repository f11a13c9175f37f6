"""The large example domains (b = 14, 16, 20) solved exactly, beside the anytime local search, in fresh processes.

    python bench/large_exact.py [NAME[:P_MAX] ...] [--seconds 120]

For each domain (default: blade_passage:10, gear_tooth:10, ship:11): the exact search with pruning by proven
lower bounds (``search(..., method="prune")``; generator G builds only the PAGs valid for the geometry's corners),
then the local search with the same p_max and a time budget, each in a fresh interpreter with 2 workers and
the damped solver.  Prints a markdown table: valid PAGs, PAGs solved, wall time, the best PAG and its (6);
the local search's best, whether it is the exact optimum, its solves and seconds to its best, and the gap to
the layout-free bound it reports (what it can prove without listing the layouts).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

DEFAULT = ["blade_passage:10", "gear_tooth:10", "ship:11"]


def one(name, mode, p_max, seconds):
    """In the child: one run, one JSON line on stdout."""
    from paramopt import Budget, Execution, SearchOptions, search

    t0 = time.perf_counter()
    if mode == "exact":
        r = search(name, p_max, method="prune", execution=Execution(workers=2), options=SearchOptions(authors=False))
        out = {"b": r.problem.b, "valid": r.valid_pags, "solved": r.solved, "best": r.best and r.best.label,
               "objective": r.best and r.best.objective, "wall": time.perf_counter() - t0}
    else:
        r = search(name, p_max, method="local", execution=Execution(workers=2), budget=Budget(seconds=seconds))
        out = {"b": r.problem.b, "best": r.best and r.best.label, "objective": r.best and r.best.objective, "solves": r.solved,
               "to_best": [r.walk.solves_to_best, r.walk.time_to_best_s], "first": [r.walk.solves_to_first, r.walk.time_to_first_s],
               "gap": r.gap_relative, "wall": time.perf_counter() - t0}
    print(json.dumps(out))


def child(name, mode, p_max, seconds):
    res = subprocess.run([sys.executable, __file__, "--one", name, mode, str(p_max), str(seconds)],
                         capture_output=True, text=True, env={**os.environ, "PYTHONHASHSEED": "0"}, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", default=DEFAULT, help="NAME:P_MAX (default: %(default)s)")
    ap.add_argument("--seconds", type=float, default=120.0, help="the local search's time budget")
    ap.add_argument("--one", nargs=4, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        name, mode, p_max, seconds = args.one
        return one(name, mode, int(p_max), float(seconds))
    print(f"load average at start: {os.getloadavg()[0]:.1f}; local search budget {args.seconds:g} s\n")
    print("| example | b | p_max | valid PAGs | exact: solved | exact wall s | exact best | (6) | local best "
          "| exact optimum? | local: solves, s to its best | local: first regular after (solves, s) "
          "| local gap to the layout-free bound |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for spec in args.names:
        name, _, p = spec.partition(":")
        p_max = int(p) if p else 10
        ex = child(name, "exact", p_max, 0)
        lo = child(name, "local", p_max, args.seconds)
        same = lo["objective"] is not None and ex["objective"] is not None and lo["objective"] == ex["objective"]
        b = ex["b"]
        g = lambda x, f: "-" if x is None else format(x, f)  # noqa: E731  (None: no certified-regular layout)
        print(f"| {name} | {b} | {p_max} | {ex['valid']} | {ex['solved']} | {ex['wall']:.1f} | {ex['best'] or 'none'} "
              f"| {g(ex['objective'], '.6g')} | {lo['best'] or 'none'} | {'yes' if same else 'no'} "
              f"| {lo['to_best'][0]}, {g(lo['to_best'][1], '.1f')} | {lo['first'][0]}, {g(lo['first'][1], '.1f')} "
              f"| {g(None if lo['gap'] is None else 100 * lo['gap'], '.1f')} % |", flush=True)
    print(f"\nload average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
