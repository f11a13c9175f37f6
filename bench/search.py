"""Benchmark: the search of §3 on the paper's examples, beside Table 2 and beside a baseline commit.

    python bench/search.py [NAME ...] [--workers 2] [--modes 25,damped] [--baseline REV] [--profile]

Per geometry (``../shared/geometries``, the authors' ``corner_groups`` as in
Table 2): the number of valid PAGs, the wall time of the whole search (PAGs
generated on the fly), the CPU time of all processes, CPU per solve, the best
PAG and its (6), beside the paper's numbers (time on an Intel i7-4500U).
Every search runs in a fresh interpreter (cold caches: what a user of
``paramopt solve`` sees).  Mode ``25``: the authors' scheme (at most 25
undamped Gauss–Newton steps); ``damped``: our Levenberg–Marquardt.

``--baseline REV``: the same searches with the code of commit ``REV`` (checked
out into a temporary git worktree), interleaved with ours in the same run, so
that both see the same machine load; the table gets a column ``baseline s``.
``--profile``: cProfile of an in-process Flow Passage search of the first
p = 9 PAGs.  Prints Markdown.
"""
from __future__ import annotations

import argparse
import contextlib
import cProfile
import io
import itertools
import os
import pstats
import time

from common import ROOT, run_fresh, worktree

NAMES = ("hexagon", "tunnel", "yacht", "jet", "hammer", "muffin", "car", "puzzle_piece_1", "puzzle_piece_2",
         "flow_passage")

# Runs in a fresh interpreter against the code on PYTHONPATH: the one entry point search(name, settings=,
# execution=, options=) where it exists, else the keywords of the commits before it.
SEARCH = r"""
import json, os, sys, time
try:
    from paramopt import Execution, SearchOptions, search
except ImportError:  # before the one search entry point
    Execution = None
    try:
        from paramopt.layout_search.search import search
    except ImportError:  # before the restructuring
        from paramopt.search import search
name, mode, workers = sys.argv[1], sys.argv[2], int(sys.argv[3])
t = os.times(); c0 = t.user + t.system + t.children_user + t.children_system; t0 = time.perf_counter()
if Execution is None:
    r = search(name, corners="groups", steps=25 if mode == "25" else None, workers=workers, progress=False)
else:
    r = search(name, settings={"scheme": "undamped", "steps": 25} if mode == "25" else None, execution=Execution(workers=workers),
               options=SearchOptions(corners="groups"))
wall = time.perf_counter() - t0
t = os.times(); cpu = t.user + t.system + t.children_user + t.children_system - c0
iters = [c.iterations if hasattr(c, "iterations") else c.solution.iterations for c in r.candidates]
b = r.best
print(json.dumps({"valid": r.valid_pags, "wall": wall, "cpu": cpu,
                  "best": None if b is None else b.label + (f" = {b.authors_id}" if b.authors_id else ""),
                  "objective": None if b is None else b.objective,
                  "regular": sum(bool(c.regular) for c in r.candidates),
                  "iterations": sum(iters) / max(1, len(iters))}))
"""


def fresh_search(tree, name, mode, workers):
    """One search in a new interpreter with the code of ``tree``."""
    return run_fresh(tree, SEARCH, name, mode, workers)


def paper_row(name):
    from paramopt.geometry.resolve import load_boundary

    B = load_boundary(name)
    return B, B.meta.get("paper_result") or {}


def table(rows, baseline):
    head = ("| example | b | p_max | cps | mode | # valid (paper) | best PAG (paper) | (6) (paper) | regular | "
            "mean GN steps | search wall s | CPU s | CPU ms / solve |" + (" baseline wall s | baseline CPU s |"
                                                                          if baseline else "") + " paper s |")
    out = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        obj = "-" if r["objective"] is None else f"{r['objective']:.1f}"
        base = f" {r['base_wall']:.2f} | {r['base_cpu']:.2f} |" if baseline else ""
        out.append(
            f"| {r['name']} | {r['b']} | {r['p_max']} | {r['cps']} | {r['mode']} | {r['valid']} ({r['paper_valid']}) | "
            f"{_escape(r['best'])} ({_escape(r['paper_best'])}) | {obj} ({r['paper_objective']}) | {r['regular']} | "
            f"{r['iterations']:.1f} | {r['wall']:.2f} | {r['cpu']:.2f} | {1e3 * r['cpu'] / max(1, r['valid']):.1f} |"
            f"{base} {r['paper_time'] if r['paper_time'] is not None else '-'} |")
    return "\n".join(out)


def _escape(s):
    return str(s).replace("|", "\\|")


def profile(count=320):
    from paramopt.geometry.corners import corner_flags
    from paramopt.layout_search.candidates import generated
    from paramopt.layout_search.dispatch import blas_threads, run_group
    from paramopt.solver.problem import Problem
    from pagenum.model.corner_pattern import CornerPattern

    problem = Problem.of("flow_passage", scheme="undamped", steps=25)
    B = problem.boundary
    pattern = CornerPattern(corner_flags(B, "groups"))
    items = [(k, g) for k, (p, _, g) in enumerate(itertools.islice(
        ((p, i, g) for p, i, g in generated(B.b, 9, pattern) if p == 9), count))]
    blas_threads(1)
    prof = cProfile.Profile()
    t0 = time.process_time()
    prof.enable()
    for j in range(0, len(items), 16):
        run_group(problem, items[j:j + 16], False, worker=False)
    prof.disable()
    dt = time.process_time() - t0
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(15)
    return f"Flow Passage, {len(items)} PAGs with p = 9, 25-step mode, in-process: " \
           f"{1e3 * dt / len(items):.1f} ms CPU a PAG (under the profiler)\n\n```\n{buf.getvalue()}```"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", default=list(NAMES))
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    ap.add_argument("--modes", default="25,damped")
    ap.add_argument("--baseline", default=None, help="a git revision to run side by side (e.g. HEAD~5)")
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args()
    rows = []
    with contextlib.ExitStack() as stack:
        base = stack.enter_context(worktree(args.baseline)) if args.baseline else None
        for name in args.names:
            B, paper = paper_row(name)
            for mode in args.modes.split(","):
                ours = fresh_search(ROOT, name, mode, args.workers)
                row = {"name": B.meta.get("paper_name", name), "b": B.b, "p_max": B.p_max,
                       "cps": (B.to_common_space()[0].space.n + 1) ** 2, "mode": mode, **ours,
                       "paper_valid": paper.get("valid_pags"), "paper_best": paper.get("best_pag"),
                       "paper_objective": paper.get("objective"), "paper_time": paper.get("time_s")}
                if base is not None:
                    theirs = fresh_search(base, name, mode, args.workers)
                    row["base_wall"], row["base_cpu"] = theirs["wall"], theirs["cpu"]
                    if theirs["best"] != ours["best"]:
                        row["best"] = f"{ours['best']} (baseline: {theirs['best']})"
                rows.append(row)
                print(f"{name} {mode}: {row['valid']} PAGs, {row['wall']:.2f} s"
                      + (f", baseline {row['base_wall']:.2f} s" if base is not None else ""), flush=True)
    print(f"\n{args.workers} workers, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the end"
          + (f"; baseline: {args.baseline}" if args.baseline else "") + "\n")
    print(table(rows, args.baseline is not None))
    if args.profile:
        print("\n" + profile())


if __name__ == "__main__":
    main()
