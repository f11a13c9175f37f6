"""Benchmark: exact pruning by lower bounds (search(..., method="prune")) beside the exhaustive search, same run.

    python bench/pruning.py [NAME ...] [--workers 2] [--mode damped|25]

Per paper example (``paramopt examples``, the authors' corner groups as in
bench/search.py): the valid PAGs, the PAGs solved, the wall time of the whole
search, exhaustive and pruned, each in a fresh interpreter, one right after
the other (same machine load), and whether the best PAG and its (6) agree
exactly (they must).  Also the lower-bound pass of the pruned search (wall s),
and, in a third fresh interpreter on one thread, the CPU of one bound (the
cheap one: no ascent; the full ascent) beside one solve, ms per PAG, on up to
128 PAGs of the largest p.  Prints Markdown; the load average beside the table.
"""
from __future__ import annotations

import argparse
import os

from common import ROOT, run_fresh

NAMES = ("hexagon", "tunnel", "yacht", "jet", "hammer", "muffin", "car", "puzzle_piece_1", "puzzle_piece_2",
         "flow_passage")

SEARCH = r"""
import json, sys, time
from paramopt import Execution, SearchOptions, search
name, mode, workers, prune = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1"
t0 = time.perf_counter()
r = search(name, method="prune" if prune else "exhaustive", settings={"scheme": "undamped", "steps": 25} if mode == "25" else None,
           execution=Execution(workers=workers), options=SearchOptions(corners="groups"))
wall = time.perf_counter() - t0
b = r.best
print(json.dumps({"valid": r.valid_pags, "solved": r.solved, "wall": wall,
                  "bound_s": None if r.pruning is None else r.pruning.bound_time_s,
                  "best": None if b is None else b.label, "objective": None if b is None else b.objective}))
"""

COST = r"""
import json, sys, time
from paramopt.solver.blas import blas_threads
blas_threads(1)
from paramopt.layout_search.candidates import generated
from paramopt.layout_search.search import corner_pattern
from paramopt.solver.bounds import lower_bounds
from paramopt.solver.problem import Problem
from paramopt.solver.solve import solve_group
name, mode = sys.argv[1], sys.argv[2]
pr = Problem.of(name, scheme="undamped", steps=25) if mode == "25" else Problem.of(name)
items = list(generated(pr.b, pr.boundary.p_max, corner_pattern(pr.boundary, "groups")))
pmax = max(p for p, _, _ in items)
pags = [g for p, _, g in items if p == pmax][-128:]
lower_bounds(pr, pags[:2]); solve_group(pr, pags[:1])          # warm caches
out = {}
for key, it in (("cheap", 0), ("full", None)):
    t = time.process_time()
    for s in range(0, len(pags), 64):
        lower_bounds(pr, pags[s:s + 64]) if it is None else lower_bounds(pr, pags[s:s + 64], it)
    out[key] = 1e3 * (time.process_time() - t) / len(pags)
t = time.process_time()
for s in range(0, len(pags), 16):
    solve_group(pr, pags[s:s + 16])
out["solve"] = 1e3 * (time.process_time() - t) / len(pags)
print(json.dumps(out))
"""


def paper_name(name):
    from paramopt.geometry.resolve import load_boundary

    return load_boundary(name).meta.get("paper_name", name)


def table(rows):
    head = ("| example | valid PAGs | solved, pruned | fewer solves | exhaustive wall s | pruned wall s | "
            "speed-up | bound pass s | bound ms/PAG cheap / full | solve ms/PAG | best PAG | (6) | identical |")
    out = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        e, p, c = r["exhaustive"], r["pruned"], r["cost"]
        same = e["best"] == p["best"] and e["objective"] == p["objective"]
        obj = "-" if e["objective"] is None else f"{e['objective']:.4f}"
        out.append(f"| {r['name']} | {e['valid']} | {p['solved']} | {e['valid'] / max(1, p['solved']):.1f}x | "
                   f"{e['wall']:.2f} | {p['wall']:.2f} | {e['wall'] / p['wall']:.2f}x | {p['bound_s']:.2f} | "
                   f"{c['cheap']:.1f} / {c['full']:.1f} | {c['solve']:.1f} | {str(e['best']).replace('|', chr(92) + '|')} "
                   f"| {obj} | {'yes' if same else 'NO: ' + str(p['best']) + ' ' + str(p['objective'])} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", default=list(NAMES))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--mode", choices=["damped", "25"], default="damped")
    args = ap.parse_args()
    rows = []
    for name in args.names:
        exhaustive = run_fresh(ROOT, SEARCH, name, args.mode, args.workers, 0)
        pruned = run_fresh(ROOT, SEARCH, name, args.mode, args.workers, 1)
        cost = run_fresh(ROOT, COST, name, args.mode)
        rows.append({"name": paper_name(name), "exhaustive": exhaustive, "pruned": pruned, "cost": cost})
        print(f"{name}: {exhaustive['valid']} PAGs, exhaustive {exhaustive['wall']:.2f} s, pruned "
              f"{pruned['wall']:.2f} s ({pruned['solved']} solved)", flush=True)
    print(f"\n{args.workers} workers, {os.cpu_count()} cores, the {args.mode} solver, load average "
          f"{os.getloadavg()[0]:.2f} at the end\n")
    print(table(rows))


if __name__ == "__main__":
    main()
