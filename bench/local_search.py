"""The anytime local search (``search(..., method="local")``, paramopt.layout_search.local_walk) beside the exhaustive search, in fresh processes.

    python bench/local_search.py paper [NAME ...]        # does it find the exhaustive optimum, and how fast
    python bench/local_search.py large [--seconds 240]   # b = 14, 16, 20: first regular layout, best, gap

Every run is a fresh interpreter (cold caches, as ``paramopt solve`` sees it), 2 workers, the damped solver;
``paper`` uses the authors' corner groups (the paper's valid PAGs, Table 2),
``large`` the corners of the geometry.  ``paper``: the exhaustive search and then the local search with a solve
budget as large as the number of valid PAGs (so it may visit all of them), and the solves and the wall time
until it first holds a layout with the exhaustive optimum's (6).  ``large``: the local search with a time
budget.  Prints markdown tables.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

PAPER = ["hexagon", "jet", "hammer", "muffin", "car", "puzzle_piece_1", "puzzle_piece_2", "flow_passage"]
LARGE = {"blade_passage": 10, "gear_tooth": 10, "ship": 14}


def one(args):
    """In the child: one run, one JSON line on stdout."""
    from paramopt import Budget, Execution, SearchOptions, search

    t0 = time.perf_counter()
    if args.mode == "exhaustive":
        r = search(args.name, execution=Execution(workers=2), options=SearchOptions(authors=False, corners=args.corners))
        out = {"valid": r.valid_pags, "best": r.best.label, "objective": r.best.objective,
               "wall": time.perf_counter() - t0}
    else:
        r = search(args.name, args.p_max, method="local", execution=Execution(workers=2),
                   budget=Budget(solves=args.solves, seconds=args.seconds), options=SearchOptions(corners=args.corners))
        w = r.walk
        out = {"status": r.status.value, "solves": r.solved, "best": r.best and r.best.label,
               "objective": r.best and r.best.objective, "bound": r.lower_bound, "gap": r.gap_relative,
               "first": [w.solves_to_first, w.time_to_first_s], "to_best": [w.solves_to_best, w.time_to_best_s],
               "trace": w.trace, "start": w.start_solves, "p_min": w.p_min, "met": w.met,
               "wall": time.perf_counter() - t0, "bound_source": r.bound_source}
    print(json.dumps(out))


def child(*argv):
    env = {**os.environ, "PYTHONHASHSEED": "0"}
    res = subprocess.run([sys.executable, __file__, "--one", *map(str, argv)], capture_output=True, text=True,
                         env=env, check=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def paper(names):
    rows = ["| example | valid PAGs | exhaustive: best, (6) | wall s | local: found it? | solves to it | wall s to it "
            "| local wall s (status) |", "|---|---|---|---|---|---|---|---|"]
    found = 0
    for name in names:
        corners = "groups"
        ex = child(name, "exhaustive", "--corners", corners)
        lo = child(name, "local", "--solves", ex["valid"], "--corners", corners)
        hit = next((t for t in lo["trace"] if t[2] <= ex["objective"] * (1 + 1e-9)), None)
        found += hit is not None
        rows.append(f"| {name} | {ex['valid']} | {ex['best']}, {ex['objective']:.1f} | {ex['wall']:.2f} | "
                    + (f"yes ({lo['best']}) | {hit[0]} | {hit[1]:.2f} |" if hit else
                       f"no ({lo['objective']:.1f}) | - | - |")
                    + f" {lo['wall']:.2f} ({lo['status']}, {lo['solves']} solves) |")
        print(rows[-1], file=sys.stderr, flush=True)
    print("\n".join(rows))
    print(f"\nfound the exhaustive optimum in {found} of {len(names)} examples")


def large(seconds):
    rows = ["| example | b | p_min..p_max | start PAGs | solves | first certified regular: solves, s | best: solves, s "
            "| best (6) | lower bound | gap | status |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    source = None
    for name, p_max in LARGE.items():
        lo = child(name, "local", "--p-max", p_max, "--seconds", seconds)
        source = lo["bound_source"]
        fmt = lambda pair: "-" if pair[0] is None else f"{pair[0]}, {pair[1]:.1f}"  # noqa: E731
        b = {"blade_passage": 14, "gear_tooth": 16, "ship": 20}[name]
        best = "-" if lo["objective"] is None else f"{lo['objective']:.6g}"
        gap = "-" if lo["gap"] is None else f"{100 * lo['gap']:.1f} %"
        rows.append(f"| {name} | {b} | {lo['p_min']}..{p_max} | {lo['start']} | {lo['solves']} | {fmt(lo['first'])} | "
                    f"{fmt(lo['to_best'])} | {best} | {lo['bound']:.6g} | {gap} | "
                    f"{lo['status']} |")
        print(rows[-1], file=sys.stderr, flush=True)
    print("\n".join(rows))
    print(f"\nlower bound: {source}; time budget {seconds} s per example")


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "--one":
        ap = argparse.ArgumentParser()
        ap.add_argument("name")
        ap.add_argument("mode", choices=["exhaustive", "local"])
        ap.add_argument("--solves", type=int, default=None)
        ap.add_argument("--seconds", type=float, default=None)
        ap.add_argument("--p-max", type=int, default=None)
        ap.add_argument("--corners", default="geometry")
        return one(ap.parse_args(argv[1:]))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=["paper", "large"])
    ap.add_argument("names", nargs="*", help="paper: the examples (default: the paper's ten)")
    ap.add_argument("--seconds", type=float, default=240, help="large: the time budget per example")
    args = ap.parse_args(argv)
    if args.what == "paper":
        paper(args.names or PAPER)
    else:
        large(args.seconds)


if __name__ == "__main__":
    main()
