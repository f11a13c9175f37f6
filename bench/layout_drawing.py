"""Benchmark: the positions of ``pagenum show --png`` and ``pagenum export ... layout-json`` per PAG,
this tree beside a baseline (by default f8a8bd2, the commit before the crossing-free drawings).

    python bench/layout_drawing.py [--cells 4,8 6,8 2,10 4,10] [--baseline REV]

For every cell, in a **fresh interpreter** per tree: ``cold`` is the first PAG's positions (imports
excluded, caches empty), ``warm`` the mean over the whole cell after that; ``worst quad`` the smallest
signed area of a quad outline over the cell (0 or less: a collapsed or folded picture), ``collapsed`` how
many PAGs have a quad of area below 1e-9, and for this tree how many PAGs each method drew.  Prints Markdown
and the load average.
"""
from __future__ import annotations

import argparse
import os

from common import ROOT, run_fresh
from count_cold import exported

SCRIPT = r"""
import json, sys, time
import numpy as np
from pagenum import iter_pags
b, p = int(sys.argv[1]), int(sys.argv[2])
pags = list(iter_pags(b, p))
def shoelace(pts):
    x, y = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
try:
    from pagenum.io.plane_embedding import layout_drawing
    def outlines(pag):
        d = layout_drawing(pag)
        return d.method, [d.outline(j) for j in range(pag.p)]
except ImportError:  # before the crossing-free drawings: straight quads through layout_positions
    from pagenum.io.draw import layout_positions, quad_outline
    def outlines(pag):
        layout, xy = layout_positions(pag)
        return "tutte", [quad_outline(pag, layout, xy, j) for j in range(pag.p)]
t = time.perf_counter(); first = outlines(pags[0]); cold = time.perf_counter() - t
t = time.perf_counter(); results = [outlines(pag) for pag in pags]; warm = (time.perf_counter() - t) / len(pags)
areas = [min(shoelace(o) for o in outs) for _, outs in results]
methods = {}
for m, _ in results:
    methods[m] = methods.get(m, 0) + 1
print(json.dumps({"n": len(pags), "cold": cold, "warm": warm, "worst": min(areas),
                  "collapsed": sum(a < 1e-9 for a in areas), "methods": methods}))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", nargs="+", default=["4,8", "6,8", "2,10", "4,10"])
    ap.add_argument("--baseline", default="f8a8bd2")
    args = ap.parse_args()
    print("| cell | PAGs | tree | cold ms | warm ms/PAG | worst quad | collapsed | methods |")
    print("|---|---|---|---|---|---|---|---|")
    with exported(args.baseline) as base:
        for cell in args.cells:
            b, p = cell.split(",")
            for name, tree in ((f"baseline {args.baseline}", base), ("this tree", ROOT)):
                r = run_fresh(tree, SCRIPT, b, p)
                methods = ", ".join(f"{m} {k}" for m, k in sorted(r["methods"].items()))
                print(f"| ({b}, {p}) | {r['n']} | {name} | {1000 * r['cold']:.1f} | {1000 * r['warm']:.1f} | "
                      f"{r['worst']:.2e} | {r['collapsed']} | {methods} |")
    print(f"\nload average: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
