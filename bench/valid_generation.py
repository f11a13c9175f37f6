"""Benchmark: valid-only generation (generator G under the corner pattern) against generate-then-filter.

    python bench/valid_generation.py [--examples flow_passage,puzzle_piece_2,car,hammer] [--exact]

For each paper example (its b, its p_max and its corner pattern from the geometry,
``corner_flags(boundary, "geometry")`` as ``paramopt search`` uses by default) and every
p <= p_max, in **fresh interpreters**, interleaved, one after the other in the same run:

* ``filter``: G lists the full cells, condition (2) is read off each code
  (``CornerPattern.admits_code``), the id is the position (the search's baseline today);
* ``valid-only``: ``iter_codes(b, p, pattern=...)``: no invalid PAG is built, no ids;
* ``valid-only + ids``: ``iter_ranked_codes(b, p, pattern)``: the same with each code's full-cell id.

``cold`` is the first pass over p = 1..p_max in the fresh process (imports excluded),
``warm`` a second pass in the same process (regions and masks cached).  The runs check that
the three agree (same codes, same ids).  ``branches``: the branches G enters on the full
cells, and the valid-only search (how many of them hold no valid code: dead).  ``--exact``
adds, for the first example, the valid-only search with the oracle knowing the pattern for
up to 0, 1, 2 new patches (``pagenum.generators.canonical_growth.PATTERN_EXACT``, default 0).
Prints Markdown and the load average (the machine has 2 cores and is shared).
"""
from __future__ import annotations

import argparse
import os

from common import ROOT, run_fresh

RUN = r"""
import hashlib, json, sys, time
mode, pattern, p_max, exact = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
import pagenum.generators.canonical_growth as g
from pagenum.model.corner_pattern import CornerPattern
g.PATTERN_EXACT = exact
pat = CornerPattern.parse(pattern)
b = pat.b

def once():
    out = []
    for p in range(1, p_max + 1):
        if mode == "filter":
            out += [(p, i, c) for i, c in enumerate(g.iter_codes(b, p)) if pat.admits_code(c)]
        elif mode == "valid":
            out += [(p, None, c) for c in g.iter_codes(b, p, pattern=pat)]
        else:
            out += [(p, i, c) for i, c in g.iter_ranked_codes(b, p, pat)]
    return out

t0 = time.perf_counter(); rows = once(); cold = time.perf_counter() - t0
t0 = time.perf_counter(); again = once(); warm = time.perf_counter() - t0
assert rows == again
codes = hashlib.sha256(repr([(p, c) for p, _, c in rows]).encode()).hexdigest()
ids = hashlib.sha256(repr([(p, i) for p, i, _ in rows]).encode()).hexdigest() if mode != "valid" else None
stats = {"entered": 0, "dead": 0}
for p in range(1, p_max + 1):
    s = g.search_stats(b, p, None if mode == "filter" else pat)
    stats["entered"] += s["entered"]
    stats["dead"] += s["dead"]
total = sum(1 for p in range(1, p_max + 1) for _ in g.iter_codes(b, p)) if mode == "filter" else None
print(json.dumps({"cold": cold, "warm": warm, "n": len(rows), "codes": codes, "ids": ids, "total": total, **stats}))
"""

PATTERN = r"""
import json, sys
from paramopt.geometry.corners import corner_flags
from paramopt.geometry.resolve import load_boundary
from pagenum.model.corner_pattern import CornerPattern
B = load_boundary(sys.argv[1])
print(json.dumps({"b": B.b, "p_max": B.p_max, "pattern": str(CornerPattern(corner_flags(B, "geometry")))}))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", default="flow_passage,puzzle_piece_2,car,hammer")
    ap.add_argument("--exact", action="store_true", help="also compare PATTERN_EXACT = 0, 1, 2 on the first example")
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f}\n")
    print("| example | b | p ≤ | corner pattern | valid PAGs / all | filter cold / warm | valid-only cold / warm "
          "| valid-only + ids cold / warm | branches: G full / valid-only (dead) |")
    print("|---|---|---|---|---|---|---|---|---|")
    first = None
    for name in args.examples.split(","):
        geo = run_fresh(ROOT, PATTERN, name)
        first = first or geo
        res = {mode: run_fresh(ROOT, RUN, mode, geo["pattern"], geo["p_max"], 1) for mode in ("filter", "valid", "ranked")}
        f, v, r = res["filter"], res["valid"], res["ranked"]
        assert f["codes"] == v["codes"] == r["codes"] and f["ids"] == r["ids"], name
        print(f"| {name} | {geo['b']} | {geo['p_max']} | `{geo['pattern']}` | {v['n']:,} / {f['total']:,} "
              f"| {f['cold']:.2f} s / {f['warm']:.2f} s | {v['cold']:.2f} s / {v['warm']:.2f} s "
              f"| {r['cold']:.2f} s / {r['warm']:.2f} s | {f['entered']:,} / {v['entered']:,} ({v['dead']:,}) |",
              flush=True)
    if args.exact:
        print(f"\n{args.examples.split(',')[0]}, the oracle knowing the pattern up to q new patches:\n")
        print("| PATTERN_EXACT | valid-only cold / warm | valid-only + ids cold / warm | branches entered | dead |")
        print("|---|---|---|---|---|")
        for e in (0, 1, 2):
            v = run_fresh(ROOT, RUN, "valid", first["pattern"], first["p_max"], e)
            r = run_fresh(ROOT, RUN, "ranked", first["pattern"], first["p_max"], e)
            print(f"| {e} | {v['cold']:.2f} s / {v['warm']:.2f} s | {r['cold']:.2f} s / {r['warm']:.2f} s "
                  f"| {v['entered']:,} | {v['dead']:,} |", flush=True)
    print(f"\nload average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
