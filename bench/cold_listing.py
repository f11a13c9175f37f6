"""Benchmark: generator G's cold listing, this tree beside a baseline commit, full cells and valid-only.

    python bench/cold_listing.py [--baseline d4c4243] [--rounds 3] [--cells 12,9 12,10 14,10]
                                 [--pattern CNNCCCCNNCCC] [--instructions]

What a user waits for when a fresh process lists a cell (``pagenum catalog``, ``count
--method G``, a search's listing): every figure is the CPU seconds of
``pagenum.iter_codes`` in a **fresh interpreter** (imports excluded), the fastest of
``--rounds`` rounds, this tree and the baseline interleaved in every round.  For the
cells of the pattern's b also the valid-only listing under it (the Flow Passage's by
default) and its share of the full cell's time.  Branches entered (dead) come from one
more search per tree (``search_stats``, not timed).  The counts of the two trees must
agree (checked).  Prints a Markdown table and the load average.  ``--instructions``: the
cold listings' instructions under valgrind's callgrind instead (imports subtracted, two
processes at a time), which the machine's load does not move.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import sys
from concurrent.futures import ThreadPoolExecutor

from common import ROOT, callgrind_instructions, fresh_env, run_fresh, worktree

LIST = r"""
import json, sys, time
from pagenum import iter_codes
b, p, pattern = int(sys.argv[1]), int(sys.argv[2]), (None if sys.argv[3] == "-" else sys.argv[3])
if sys.argv[4:] == ["imports"]:
    sys.exit()
t = time.process_time()
n = sum(1 for _ in iter_codes(b, p, pattern=pattern))
print(json.dumps([n, time.process_time() - t]))
"""

STATS = r"""
import json, sys
from pagenum.generators.canonical_growth import search_stats
b, p, pattern = int(sys.argv[1]), int(sys.argv[2]), (None if sys.argv[3] == "-" else sys.argv[3])
print(json.dumps(search_stats(b, p, pattern)))
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", default="d4c4243", help="the commit to compare with (default: G before the shape memo)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cells", nargs="*", default=["12,9", "12,10", "14,10"])
    ap.add_argument("--pattern", default="CNNCCCCNNCCC", help="a corner pattern (N/C per corner); '' for none")
    ap.add_argument("--instructions", action="store_true",
                    help="count the cold listings' instructions with valgrind instead of timing them (~50x slower)")
    args = ap.parse_args()
    cells = [tuple(map(int, c.split(","))) for c in args.cells]
    runs = [(b, p, "-") for b, p in cells]
    if args.pattern:
        runs += [(b, p, args.pattern) for b, p in cells if b == len(args.pattern)]
    with contextlib.ExitStack() as stack:
        trees = {"this tree": ROOT, f"baseline {args.baseline}": stack.enter_context(worktree(args.baseline))}
        if args.instructions:
            return instruction_table(trees, runs)
        best = {}
        for _ in range(args.rounds):
            for run in runs:
                for name, tree in trees.items():
                    n, sec = run_fresh(tree, LIST, *run)
                    key = (run, name)
                    if key in best and best[key][0] != n:
                        raise AssertionError(f"{run}: {name} listed {n} and {best[key][0]}")
                    best[key] = (n, min(sec, best.get(key, (n, sec))[1]))
        stats = {(run, name): run_fresh(tree, STATS, *run) for run in runs for name, tree in trees.items()}
    names = list(trees)
    print(f"| cell | listing | PAGs | cold CPU s, {names[0]} | cold CPU s, {names[1]} | speed-up | "
          f"branches (dead), {names[0]} | branches (dead), {names[1]} |")
    print("|---|---|---|---|---|---|---|---|")
    for run in runs:
        (n, new), (n_old, old) = best[(run, names[0])], best[(run, names[1])]
        assert n == n_old, (run, n, n_old)
        b, p, pattern = run
        what = "full cell" if pattern == "-" else f"valid for `{pattern}`"
        if pattern != "-":
            full_new, full_old = best[((b, p, "-"), names[0])][1], best[((b, p, "-"), names[1])][1]
            what += f" ({new / full_new:.2f} / {old / full_old:.2f} of the full cell)"
        br = [f"{stats[(run, k)]['entered']:,} ({stats[(run, k)]['dead']:,})" for k in names]
        print(f"| ({b}, {p}) | {what} | {n:,} | {new:.2f} | {old:.2f} | {old / new:.1f}x | {br[0]} | {br[1]} |")
    print(f"\nload average after the run: {os.getloadavg()[0]:.2f}")


def instruction_table(trees, runs, workers=2):
    """The ``--instructions`` table: per run and tree the cold listing's instructions (callgrind,
    one fresh process each, ``workers`` at a time) less that tree's imports."""
    def count(tree, *args):
        env = dict(fresh_env(tree), OPENBLAS_NUM_THREADS="1")
        return callgrind_instructions([sys.executable, "-c", LIST, *args], env=env, cwd=tree)

    jobs = [(name, run) for run in runs for name in trees]
    with ThreadPoolExecutor(workers) as pool:
        imports = {name: pool.submit(count, tree, 1, 1, "-", "imports") for name, tree in trees.items()}
        counts = dict(zip(jobs, pool.map(lambda job: count(trees[job[0]], *job[1]), jobs)))
    names = list(trees)
    print(f"| cell | listing | cold instructions (10⁹), {names[0]} | cold instructions (10⁹), {names[1]} | ratio |")
    print("|---|---|---|---|---|")
    for run in runs:
        new, old = ((counts[(k, run)] - imports[k].result()) / 1e9 for k in names)
        b, p, pattern = run
        what = "full cell" if pattern == "-" else f"valid for `{pattern}`"
        print(f"| ({b}, {p}) | {what} | {new:.2f} | {old:.2f} | {old / new:.1f}x |")


if __name__ == "__main__":
    main()
