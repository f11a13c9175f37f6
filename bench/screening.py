"""Benchmark: screening (beyond the paper) against the full search.

    python bench/screening.py [names ...] [--k 1,3,10,30] [--workers 2] [--corners groups]

For each example it runs the full search (every valid PAG through
Gauss-Newton, the authors' 25-step scheme) and then searches that run
Gauss-Newton only on the K candidates with the lowest (6) at the linear
start.  It reports whether the screened search finds the same best layout,
how far its best is from the full optimum, where the full optimum ranks
among the linear starts, and the time saved.  Prints a Markdown table.
"""
from __future__ import annotations

import argparse
import time

from paramopt import Budget, Execution, SearchOptions, search

NAMES = ("hexagon", "tunnel", "yacht", "jet", "muffin", "puzzle_piece_1", "hammer", "car", "puzzle_piece_2",
         "flow_passage")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("names", nargs="*", default=list(NAMES))
    ap.add_argument("--k", default="1,3,10,30")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--corners", default="groups")
    args = ap.parse_args()
    ks = [int(k) for k in args.k.split(",")]
    print("| example | valid | rank of the optimum by linear start | K | same best | (6) screened / full | "
          "time screened s | time full s | saved |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in args.names:
        t0 = time.perf_counter()
        how = {"settings": {"steps": 25}, "execution": Execution(workers=args.workers),
               "options": SearchOptions(corners=args.corners)}
        full = search(name, **how)
        t_full = time.perf_counter() - t0
        if full.best is None:
            print(f"| {name} | {full.valid_pags} | no regular candidate | | | | | {t_full:.1f} | |")
            continue
        ranked = sorted(full.candidates, key=lambda c: (c.solution.start_objective, c.p, c.id))
        rank = 1 + next(i for i, c in enumerate(ranked) if (c.p, c.id) == (full.best.p, full.best.id))
        for k in ks:
            if k >= full.valid_pags:
                continue
            t0 = time.perf_counter()
            scr = search(name, method="screen", budget=Budget(solves=k), **how)
            t_scr = time.perf_counter() - t0
            same = scr.best is not None and (scr.best.p, scr.best.id) == (full.best.p, full.best.id)
            val = f"{scr.best.objective:.1f}" if scr.best else "none"
            print(f"| {name} | {full.valid_pags} | {rank} | {k} | {'yes' if same else 'no'} | "
                  f"{val} / {full.best.objective:.1f} | {t_scr:.1f} | {t_full:.1f} | "
                  f"{100 * (1 - t_scr / t_full):.0f} % |", flush=True)


if __name__ == "__main__":
    main()
