"""Benchmark: what a user of ``pagenum count B P`` waits for, cold and warm, per cell.

    python bench/count_cold.py [--cells 2,9 10,9 12,9 12,10] [--region] [--baseline REV]

Every figure of a cell comes from a **fresh interpreter** (cold caches):

* ``CLI``: the wall time of the whole command ``python -m pagenum -q count B P``
  (interpreter start, imports, the count; today's command lists with generator G);
* ``G cold``: listing the cell with generator G, first call in a fresh process
  (imports excluded); ``G warm``: the same listing again in that process (regions,
  moves and masks cached), which is how the README's per-cell G times were taken;
* ``count() cold / warm``: :func:`pagenum.count` (this tree: the substitution
  formula; before the substitution formula, commit 25f1fe4: G's filling polynomial), first and second call, in the
  same fresh process before G runs there (so the filling polynomial starts cold too).

``--region`` adds the README's region b <= 12, p <= 9: the sum over its 54 cells of
the fresh-process G times, beside one process listing them in order (each cell with
the caches of the earlier cells warm, as the README measured).  ``--baseline REV``
runs the same scripts with the code of commit ``REV`` in the same run, interleaved.
Prints Markdown and the load average.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import subprocess
import sys
import time

import shutil
import tempfile

from common import ROOT, run_fresh


@contextlib.contextmanager
def exported(rev):
    """The files of commit ``rev`` in a temporary folder (``git archive``: no worktree, the
    repository is not touched)."""
    tmp = tempfile.mkdtemp(prefix="pag-baseline-")
    try:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        yield tmp
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

CELL = r"""
import json, sys, time
b, p = int(sys.argv[1]), int(sys.argv[2])
t0 = time.perf_counter()
import pagenum
from pagenum.generators.canonical_growth import iter_codes
t_import = time.perf_counter() - t0
t0 = time.perf_counter(); c = pagenum.count(b, p); c_cold = time.perf_counter() - t0
t0 = time.perf_counter(); pagenum.count(b, p); c_warm = time.perf_counter() - t0
t0 = time.perf_counter(); n = sum(1 for _ in iter_codes(b, p)); g_cold = time.perf_counter() - t0
t0 = time.perf_counter(); sum(1 for _ in iter_codes(b, p)); g_warm = time.perf_counter() - t0
assert c == n, (c, n)
print(json.dumps({"n": n, "import": t_import, "g_cold": g_cold, "g_warm": g_warm, "c_cold": c_cold, "c_warm": c_warm}))
"""

REGION = r"""
import json, sys, time
from pagenum.generators.canonical_growth import iter_codes
out = {}
for b in range(2, 13, 2):
    for p in range(1, 10):
        t0 = time.perf_counter(); n = sum(1 for _ in iter_codes(b, p)); out[f"{b},{p}"] = [n, time.perf_counter() - t0]
print(json.dumps(out))
"""

ONE_CELL_G = r"""
import json, sys, time
b, p = int(sys.argv[1]), int(sys.argv[2])
from pagenum.generators.canonical_growth import iter_codes
t0 = time.perf_counter(); n = sum(1 for _ in iter_codes(b, p)); print(json.dumps([n, time.perf_counter() - t0]))
"""


def cli_wall(tree, b, p):
    env = dict(os.environ, PYTHONPATH=str(tree))
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "pagenum", "-q", "count", str(b), str(p)], capture_output=True,
                         text=True, env=env, cwd=tree, check=True)
    return time.perf_counter() - t0, int(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", nargs="*", default=["2,9", "10,9", "12,8", "12,9", "12,10"])
    ap.add_argument("--region", action="store_true")
    ap.add_argument("--baseline", default=None, help="a commit to run side by side (e.g. 25f1fe4, the one before the substitution formula)")
    args = ap.parse_args()
    with contextlib.ExitStack() as stack:
        trees = [("this tree", ROOT)]
        if args.baseline:
            trees.append((f"baseline {args.baseline}", stack.enter_context(exported(args.baseline))))
        print(f"load average before: {os.getloadavg()[0]:.2f}")
        print()
        print("| cell | PAGs | code | CLI `pagenum count` s | G cold s | G warm s | count() cold s | count() warm s |")
        print("|---|---|---|---|---|---|---|---|")
        for cell in args.cells:
            b, p = map(int, cell.split(","))
            for name, tree in trees:
                wall, n_cli = cli_wall(tree, b, p)
                r = run_fresh(tree, CELL, b, p)
                assert n_cli == r["n"]
                print(f"| ({b}, {p}) | {r['n']} | {name} | {wall:.2f} | {r['g_cold']:.3f} | {r['g_warm']:.3f} | "
                      f"{r['c_cold']:.4f} | {r['c_warm']:.5f} |", flush=True)
        if args.region:
            print()
            print("| region b <= 12, p <= 9 | code | G, each cell in a fresh process (sum) s | G, one process, "
                  "cells in order (README's way) s |")
            print("|---|---|---|---|")
            for name, tree in trees:
                cold = sum(run_fresh(tree, ONE_CELL_G, b, p)[1] for b in range(2, 13, 2) for p in range(1, 10))
                warm = sum(t for _, t in run_fresh(tree, REGION).values())
                print(f"| 54 cells, 56,992 PAGs | {name} | {cold:.2f} | {warm:.2f} |", flush=True)
        print()
        print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
