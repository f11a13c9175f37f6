"""Benchmark: valid PAGs counted without listing (the pattern filling polynomial) beside listing them.

    python bench/valid_count.py [--timeout 60]

For each case (a cell and a corner pattern: the Flow Passage's (12, 9), the ship's (20, 10..14)),
in **fresh interpreters**, one after the other in the same run:

* ``listing``: ``sum(1 for _ in valid.codes())``, generator G under the pattern (the baseline:
  what ``ValidCell.cardinality`` did before);
* ``formula``: ``Cell(b, p).valid_for(pattern).cardinality()``, the pattern filling polynomial of
  G's initial region (:func:`pagenum.generators.pattern_rules.count_valid`), nothing listed.

``cold``: the first count in the fresh process (imports excluded); ``warm``: the same count
again in that process.  A run over ``--timeout`` seconds is stopped and shown as ``> T s``.
The two counts must agree where both finish.  Prints Markdown and the load average (2 shared cores).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHIP = "NNNCCNNCCNNCCNCNCCNC"  # paramopt check ship: corner_flags (groups = geometry)
CASES = [(12, 9, "CNNCCCCNNCCC")] + [(20, p, SHIP) for p in range(10, 15)]

RUN = r"""
import json, sys, time
mode, b, p, pattern = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
from pagenum.cell import Cell
valid = Cell(b, p).valid_for(pattern)
count = (lambda: sum(1 for _ in valid.codes())) if mode == "listing" else valid.cardinality
t = time.perf_counter(); n = count(); cold = time.perf_counter() - t
t = time.perf_counter(); count(); warm = time.perf_counter() - t
print(json.dumps({"count": n, "cold": cold, "warm": warm}))
"""


def run(mode, b, p, pattern, timeout):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    try:
        out = subprocess.run([sys.executable, "-c", RUN, mode, str(b), str(p), pattern], capture_output=True,
                             text=True, env=env, cwd=ROOT, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    if out.returncode:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per run (default 60)")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}; cold and warm seconds, fresh process per run\n")
    print("| b | p | pattern | valid PAGs | listing cold | listing warm | formula cold | formula warm |")
    print("|---|---|---|---|---|---|---|---|")
    for b, p, pattern in CASES:
        res = {mode: run(mode, b, p, pattern, args.timeout) for mode in ("listing", "formula")}
        counts = {r["count"] for r in res.values() if r}
        if len(counts) > 1:
            raise SystemExit(f"({b}, {p}) {pattern}: the counts differ: {res}")
        cols = []
        for mode in ("listing", "formula"):
            r = res[mode]
            cols += [f"{r['cold']:.2f}", f"{r['warm']:.3f}"] if r else [f"> {args.timeout:.0f}", "-"]
        print(f"| {b} | {p} | {pattern} | {counts.pop() if counts else '?'} | " + " | ".join(cols) + " |",
              flush=True)


if __name__ == "__main__":
    main()
