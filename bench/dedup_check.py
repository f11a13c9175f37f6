"""Benchmark / check: generator T de-duplicated without G's canonical code.

    python bench/dedup_check.py [--cells 10,9 12,8 12,9]

For each cell, one pass over generator T's raw candidates (the paper's method,
every PAG once per spanning tree of its inner multigraph) collects two sets
side by side: the candidates' canonical codes (:mod:`pagenum.model.canonical`,
what ``count_tree`` uses) and their rooted-map codes
(:mod:`pagenum.oracles.map_code`, darts numbered breadth-first from the spoke
of boundary vertex b, sharing no code with the first).  Printed beside the
substitution count (:func:`pagenum.count`) and the paper's number.  The three
largest cells where the paper is disputed are the default.
"""
from __future__ import annotations

import argparse
import time

import pagenum
from pagenum.generators.tree_gluing import iter_candidates
from pagenum.model.canonical import canonical_code
from pagenum.oracles.map_code import map_code
from pagenum.shared import paper_table_a3


class _Lite:
    __slots__ = ("b", "p", "I", "nbr", "mate")

    def __init__(self, b, p, I, nbr, mate):
        self.b, self.p, self.I, self.nbr, self.mate = b, p, I, nbr, mate


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", nargs="*", default=["10,9", "12,8", "12,9"])
    args = ap.parse_args()
    paper = paper_table_a3()
    print("| b | p | T raw candidates | distinct by G's code | distinct by the map code | substitution | paper "
          "| T s | de-dup s (code / map code) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for cell in args.cells:
        b, p = map(int, cell.split(","))
        by_code, by_map = set(), set()
        t_gen = t_code = t_map = 0.0
        raw = 0
        t0 = time.perf_counter()
        for _, I, nbr, mate in iter_candidates(b, p, "raw"):
            t1 = time.perf_counter()
            by_code.add(canonical_code(_Lite(b, p, I, nbr, mate)))
            t2 = time.perf_counter()
            by_map.add(map_code(b, p, I, nbr, mate))
            t3 = time.perf_counter()
            t_code += t2 - t1
            t_map += t3 - t2
            raw += 1
        t_gen = time.perf_counter() - t0 - t_code - t_map
        print(f"| {b} | {p} | {raw} | {len(by_code)} | {len(by_map)} | {pagenum.count(b, p)} | "
              f"{paper.get((b, p), '')} | {t_gen:.1f} | {t_code:.1f} / {t_map:.1f} |", flush=True)


if __name__ == "__main__":
    main()
