"""Benchmark: valid PAGs counted without listing (the ear recursion) beside the earlier count and listing.

    python bench/valid_count.py [--timeout 60] [--limits]

For each case (a cell and a corner pattern: the Flow Passage's (12, 9), the ship's (20, 10..14), and
cells no listing reaches), in **fresh interpreters**, one after the other in the same run:

* ``listing``: ``sum(1 for _ in valid.codes())``, generator G under the pattern;
* ``filling``: G's pattern filling polynomial of its initial region
  (:func:`pagenum.generators.pattern_rules.count_valid`), what ``ValidCell.cardinality`` did before
  (the baseline);
* ``ear``: ``Cell(b, p).valid_for(pattern).cardinality()``, the ear recursion
  (:mod:`pagenum.theory.valid_counting`, ``proofs/valid_counting.md``), and the number of words it met.

``cold``: the first count in the fresh process (imports excluded); ``warm``: the same count again in that
process (the ear recursion's row is cached, so its warm figure is a lookup).  A run over ``--timeout``
seconds is stopped and shown as ``> T s``.  The counts must agree where they finish.  ``--limits``
times the ear recursion alone on large cells (all-N, alternating and random patterns) beside the time
model :func:`pagenum.theory.valid_counting.estimated_seconds` that ``pagenum count --pattern`` uses to ask
for ``--yes``.  Prints Markdown and the load average (2 shared cores).
"""
from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHIP = "NNNCCNNCCNNCCNCNCCNC"  # paramopt check ship: corner_flags (groups = geometry)
CASES = [(12, 9, "CNNCCCCNNCCC")] + [(20, p, SHIP) for p in range(10, 15)] + [(20, 20, SHIP)]
MODES = ("listing", "filling", "ear")

RUN = r"""
import json, sys, time
mode, b, p, pattern = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
from pagenum.cell import Cell
from pagenum.generators.pattern_rules import count_valid
from pagenum.theory import valid_counting
valid = Cell(b, p).valid_for(pattern)
count = {"listing": lambda: sum(1 for _ in valid.codes()), "filling": lambda: count_valid(b, p, valid.pattern),
         "ear": valid.cardinality}[mode]
t = time.perf_counter(); n = count(); cold = time.perf_counter() - t
t = time.perf_counter(); count(); warm = time.perf_counter() - t
words = None
if mode == "ear":
    ears = valid_counting.EarRecursion(p); ears.series(tuple(valid.pattern.flags)); words = len(ears.memo)
print(json.dumps({"count": n, "cold": cold, "warm": warm, "words": words}))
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


def limits(timeout):
    from pagenum.theory.valid_counting import estimated_seconds

    rng = random.Random(5)
    print("\n| b | p | pattern | words | ear cold | estimate |")
    print("|---|---|---|---|---|---|")
    for b, p in [(40, 30), (60, 40), (100, 49), (100, 60)]:
        for kind, pattern in [("all N", "N" * b), ("alternating", "NC" * (b // 2)),
                              ("random", "".join(rng.choice("NC") for _ in range(b)))]:
            r = run("ear", b, p, pattern, timeout)
            cold = f"{r['cold']:.2f} s" if r else f"> {timeout:.0f} s"
            print(f"| {b} | {p} | {kind} | {r['words'] if r else '?'} | {cold} | {estimated_seconds(b, p):.1f} s |",
                  flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per run (default 60)")
    ap.add_argument("--limits", action="store_true", help="also time the ear recursion on large cells")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}; cold and warm seconds, fresh process per run\n")
    print("| b | p | pattern | valid PAGs | listing cold / warm | filling (before) cold / warm | ear cold | words |")
    print("|---|---|---|---|---|---|---|---|")
    for b, p, pattern in CASES:
        res = {mode: run(mode, b, p, pattern, args.timeout) for mode in MODES}
        counts = {r["count"] for r in res.values() if r}
        if len(counts) > 1:
            raise SystemExit(f"({b}, {p}) {pattern}: the counts differ: {res}")
        cols = []
        for mode in ("listing", "filling"):
            r = res[mode]
            cols.append(f"{r['cold']:.2f} s / {r['warm']:.3f} s" if r else f"> {args.timeout:.0f} s")
        ear = res["ear"]
        cols += [f"{1000 * ear['cold']:.1f} ms", str(ear["words"])]
        print(f"| {b} | {p} | {pattern} | {counts.pop():,} | " + " | ".join(cols) + " |", flush=True)
    print(f"\nload average after: {os.getloadavg()[0]:.2f}")
    if args.limits:
        limits(max(args.timeout, 300.0))


if __name__ == "__main__":
    main()
