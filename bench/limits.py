"""Measure what the limits on options and input sizes are derived from, beside their models.

Three tables, every row in a fresh interpreter (cold) and, where it means
something, again in the same interpreter (warm):

1. the patch kernel of (6) (``paramopt.solver.kernel.PatchKernel``): bytes of
   its arrays and the peak RSS beside ``paramopt.geometry.limits.kernel_bytes``,
   which bounds ``--ctrl`` (1 GiB of arrays);
2. the counting formula (``pagenum count B P``): seconds beside
   ``pagenum.theory.counting.estimated_seconds``, which decides when
   ``--yes`` is needed (60 s); the cell (12, 10) is the baseline;
3. with ``--degrees``: ``paramopt solve hexagon --degree d`` (time and peak
   RSS of the whole solve, the certificate dominating), which bounds
   ``--degree`` (6).  Degree 7 takes about 3 minutes and 3.4 GB.

    python bench/limits.py                 # tables 1 and 2 (about 3 minutes)
    python bench/limits.py --degrees 2,3,4,5,6
"""
from __future__ import annotations

import argparse
import os
import tempfile

from common import ROOT, run_fresh

KERNEL = """
import json, resource, sys, time
from paramopt.geometry.spline import SplineSpace
from paramopt.solver.kernel import PatchKernel
from paramopt.solver.settings import PAPER_WEIGHTS as w
d, n = int(sys.argv[1]), int(sys.argv[2])
t = time.perf_counter()
k = PatchKernel(SplineSpace.uniform(d, n), w, w)
cold = time.perf_counter() - t
t = time.perf_counter()
PatchKernel(SplineSpace.uniform(d, n), w, w)
warm = time.perf_counter() - t
arrays = sum(v.nbytes for v in vars(k).values() if hasattr(v, "nbytes"))
print(json.dumps({"arrays": arrays, "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
                  "cold": cold, "warm": warm}))
"""
FORMULA = """
import json, sys, time
from pagenum.theory.counting import count_cell_with_progress
b, p = int(sys.argv[1]), int(sys.argv[2])
t = time.perf_counter()
count_cell_with_progress(b, p, lambda f: None)
cold = time.perf_counter() - t
t = time.perf_counter()
count_cell_with_progress(b, p, lambda f: None)
print(json.dumps({"cold": cold, "warm": time.perf_counter() - t}))
"""
SOLVE = """
import json, resource, sys, time
from paramopt.cli import main
t = time.perf_counter()
assert main(["-q", "solve", "hexagon", "--degree", sys.argv[1], "-o", sys.argv[2]]) == 0
print(json.dumps({"seconds": time.perf_counter() - t,
                  "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))
"""
KERNEL_CELLS = [(2, 5), (2, 10), (2, 20), (3, 20), (2, 30), (3, 30), (6, 20)]
FORMULA_CELLS = [(12, 10), (40, 30), (60, 80), (100, 120), (200, 150), (40, 200)]


def kernel_table():
    from paramopt.geometry.limits import kernel_bytes

    print("patch kernel of (6): arrays and peak RSS (fresh process) beside the model 56 (2 d s)^2 N^2 bytes")
    print(f"{'d':>3} {'N':>4} {'model MB':>10} {'arrays MB':>10} {'RSS MB':>8} {'cold s':>7} {'warm s':>7}")
    for d, n in KERNEL_CELLS:
        r = run_fresh(ROOT, KERNEL, d, n)
        print(f"{d:>3} {n:>4} {kernel_bytes(d, n) / 1e6:>10.1f} {r['arrays'] / 1e6:>10.1f} {r['rss'] / 1e6:>8.0f} "
              f"{r['cold']:>7.2f} {r['warm']:>7.2f}")


def formula_table():
    from pagenum.theory.counting import estimated_seconds

    print("\ncounting formula: seconds of one cell (cold: fresh process; warm: again, same process) beside the model")
    print(f"{'b':>4} {'p':>4} {'model s':>9} {'cold s':>8} {'warm s':>8} {'cold/model':>10}")
    for b, p in FORMULA_CELLS:
        r = run_fresh(ROOT, FORMULA, b, p)
        model = estimated_seconds(b, p)
        print(f"{b:>4} {p:>4} {model:>9.3f} {r['cold']:>8.3f} {r['warm']:>8.3f} {r['cold'] / model:>10.2f}")


def degree_table(degrees):
    print("\nparamopt solve hexagon --degree d (34 PAGs, fresh process): seconds and peak RSS")
    print(f"{'d':>3} {'s':>8} {'RSS GB':>8}")
    for d in degrees:
        with tempfile.TemporaryDirectory() as tmp:
            r = run_fresh(ROOT, SOLVE, d, os.path.join(tmp, "out"))
            print(f"{d:>3} {r['seconds']:>8.1f} {r['rss'] / 1e9:>8.2f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--degrees", default=None, help="comma-separated degrees for table 3 (slow)")
    args = ap.parse_args()
    kernel_table()
    formula_table()
    if args.degrees:
        degree_table([int(x) for x in args.degrees.split(",")])


if __name__ == "__main__":
    main()
