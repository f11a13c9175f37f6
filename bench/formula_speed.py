"""Benchmark: the substitution count and the sampler, each in a fresh interpreter.

    python bench/formula_speed.py [--cells 12,10 30,25 40,30] [--samples 10]

Per cell: a fresh ``python -c "import pagenum; print(pagenum.count(B, P))"`` (wall,
interpreter start and imports included; what ``pagenum count B P`` will cost once
the command uses the formula), :func:`pagenum.count` cold (first call in a fresh process) and
warm (second call), the whole table ``b <= 40, p <= 30`` cold, and a uniform random
PAG: the first one (it builds the tables of (R) for the sample size) and the mean
of ``--samples`` more.  Side by side, generator G's filling polynomial (the count
before the substitution formula, :func:`pagenum.generators.canonical_growth.count_filling`) on the cells it can do
in reasonable time.  Prints Markdown and the load average.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

from common import ROOT, run_fresh

COUNT = r"""
import json, sys, time
b, p, k = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
t0 = time.perf_counter(); import pagenum; t_import = time.perf_counter() - t0
t0 = time.perf_counter(); n = pagenum.count(b, p); cold = time.perf_counter() - t0
t0 = time.perf_counter(); pagenum.count(b, p); warm = time.perf_counter() - t0
t0 = time.perf_counter(); pagenum.random_pag(b, p, 1); first = time.perf_counter() - t0
t0 = time.perf_counter()
for s in range(k):
    pagenum.random_pag(b, p, 100 + s)
per = (time.perf_counter() - t0) / k
print(json.dumps({"n": str(n), "import": t_import, "cold": cold, "warm": warm, "first": first, "per": per}))
"""

TABLE = r"""
import json, time
t0 = time.perf_counter()
from pagenum.theory.counting import count_table
t = count_table(40, 30)
print(json.dumps({"s": time.perf_counter() - t0, "cells": len(t)}))
"""

FILLING = r"""
import json, sys, time
b, p = int(sys.argv[1]), int(sys.argv[2])
from pagenum.generators.canonical_growth import count_filling
t0 = time.perf_counter(); n = count_filling(b, p); print(json.dumps({"n": str(n), "s": time.perf_counter() - t0}))
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", nargs="*", default=["12,10", "20,16", "30,25", "40,30"])
    ap.add_argument("--samples", type=int, default=10)
    ap.add_argument("--filling-max-p", type=int, default=10, help="run the filling polynomial up to this p")
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    print()
    print("| cell | PAGs | fresh `python -c 'import pagenum; print(pagenum.count(B, P))'` s | count() cold s | count() warm s | filling polynomial s "
          "| first random PAG s | further random PAGs s each |")
    print("|---|---|---|---|---|---|---|---|")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    for cell in args.cells:
        b, p = map(int, cell.split(","))
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", f"import pagenum; print(pagenum.count({b}, {p}))"], env=env, cwd=ROOT,
                       check=True, capture_output=True)
        wall = time.perf_counter() - t0
        r = run_fresh(ROOT, COUNT, b, p, args.samples)
        fill = ""
        if p <= args.filling_max_p:
            f = run_fresh(ROOT, FILLING, b, p)
            assert f["n"] == r["n"]
            fill = f"{f['s']:.2f}"
        print(f"| ({b}, {p}) | {r['n']} | {wall:.2f} | {r['cold']:.4f} | {r['warm']:.6f} | {fill} | {r['first']:.2f} | "
              f"{r['per']:.3f} |", flush=True)
    t = run_fresh(ROOT, TABLE)
    print()
    print(f"whole table b <= 40, p <= 30 ({t['cells']} cells), fresh process, imports included: {t['s']:.2f} s")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
