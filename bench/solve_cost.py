"""Benchmark: the CPU of one ``paramopt.solve`` against one solve inside the search, side by side.

    python bench/solve_cost.py [--repeat 20] [--baseline REV]

The hexagon with the authors' PAG (6|6|16) in the authors' 25-step scheme.
Each figure comes from a fresh interpreter: ``solve() cold`` is the first call
(it builds the per-space kernel), ``solve() warm`` the mean of ``--repeat``
further calls, ``inside the search`` the CPU of a whole in-process search of
the hexagon's 34 PAGs divided by 34 (groups of 16 share their kernel calls).
``--baseline REV`` runs the same script with the code of commit ``REV``
(a temporary git worktree) in the same run.  Prints Markdown.
"""
from __future__ import annotations

import argparse
import contextlib
import os

from common import ROOT, run_fresh, worktree

# Only the API that the current code and the commit before the restructuring share.
SCRIPT = r"""
import json, sys, time
repeat = int(sys.argv[1])
try:
    from paramopt import Boundary, solve
    from paramopt.layout_search.search import search
    try:
        from paramopt import Execution
    except ImportError:  # before the one search entry point
        Execution = None
except ImportError:  # before the restructuring
    from paramopt.boundary import Boundary
    from paramopt.search import search
    from paramopt.solve import solve
    Execution = None
try:
    from pagenum.io.gismo_xml import read_gismo_catalog
except ImportError:
    from pagenum.gismo_xml import read_gismo_catalog
from pagenum.shared import shared_dir
root = shared_dir()
read = getattr(Boundary, "from_file", None) or Boundary.from_json  # from_file: since the paramopt.io readers
B = read(root / "geometries" / "hexagon.json")
pag = read_gismo_catalog(root / "reference-catalogs" / "Top6.xml")[(6, 6)][15]
kw = dict(weights=B.meta["weights"], start_weights=B.meta["initial_weights"], steps=25)
try:
    from paramopt.solver.settings import SCHEMES  # noqa: F401  (Settings(scheme=); steps alone is older)
    kw["scheme"] = "undamped"
except ImportError:
    pass
t0 = time.process_time(); s = solve(B, pag, **kw); cold = time.process_time() - t0
t0 = time.process_time()
for _ in range(repeat):
    solve(B, pag, **kw)
warm = (time.process_time() - t0) / repeat
t0 = time.process_time()
if Execution is None:
    r = search(B, steps=25, workers=1, progress=False)
else:
    r = search(B, settings={"scheme": "undamped", "steps": 25}, execution=Execution(workers=1))
whole = time.process_time() - t0
print(json.dumps({"cold": cold, "warm": warm, "inside": whole / r.valid_pags, "objective": s.objective,
                  "valid": r.valid_pags}))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--baseline", default=None, help="a git revision to run side by side")
    args = ap.parse_args()
    rows = []
    with contextlib.ExitStack() as stack:
        trees = [("this tree", ROOT)]
        if args.baseline:
            trees.append((f"baseline {args.baseline}", stack.enter_context(worktree(args.baseline))))
        for label, tree in trees:
            rows.append((label, run_fresh(tree, SCRIPT, args.repeat)))
    print(f"hexagon (6|6|16), 25-step scheme, CPU ms; {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}\n")
    print("| code | solve() cold | solve() warm | one solve inside the search | warm / inside | (6) |")
    print("|---|---|---|---|---|---|")
    for label, r in rows:
        print(f"| {label} | {1e3 * r['cold']:.1f} | {1e3 * r['warm']:.1f} | {1e3 * r['inside']:.1f} | "
              f"{r['warm'] / r['inside']:.2f} | {r['objective']:.4f} |")


if __name__ == "__main__":
    main()
