"""Measurement: the quadrature error of (6) on NURBS patches, and what the exact arc costs.

    python bench/rational_quadrature.py [--p-max 6] [--n-ctrl N]

The packaged ``plate_with_hole`` (the arc as two exact rational quadratics) is
solved (every valid PAG up to p_max, the solver's rule: 2d + 4 Gauss points
per knot span on NURBS patches); for the best layout and for every certified
one, the five terms of (6) at the result are integrated again with 2d, 2d + 2,
2d + 4, 2d + 6 points and with 24 points (the reference), and the table gives
the largest relative difference from the reference per rule (Q_l, Q_u, Q_o, Q_a,
which are exact on B-spline patches, apart from Q_s, which is exact on none).  A second table
compares the cost: the search in a fresh interpreter with the exact NURBS
boundary beside the same boundary approximated by B-splines within 1e-4 of the
diagonal (what the reader did before), each with its default space.
Prints Markdown.
"""
from __future__ import annotations

import argparse

from common import ROOT, run_fresh

MEASURE = r"""
import json, sys
import numpy as np
from paramopt import Execution, search
from paramopt.solver.rational_kernel import RationalPatchKernel, MixedKernel
p_max, n_ctrl = int(sys.argv[1]), (int(sys.argv[2]) or None)
r = search("plate_with_hole", p_max, settings={"n_ctrl": n_ctrl}, execution=Execution(workers=1))
space, w = r.problem.space, r.problem.settings.weights
d = space.degree
rules = [2 * d, 2 * d + 2, 2 * d + 4, 2 * d + 6, 24]
rows = {k: [0.0, 0.0] for k in rules[:-1]}
best = {}
for c in r.candidates:
    if not c.regular:
        continue
    mp = c.solution.multipatch
    vals = {}
    for k in rules:
        total = {}
        for net, wn in zip(mp.nets, mp.weights):
            for name, v in RationalPatchKernel(space, w, w, wn, per_element=k).terms(net[None]).items():
                total[name] = total.get(name, 0.0) + v
        vals[k] = total
    ref = vals[24]
    for k in rules[:-1]:
        rel = {n: abs(vals[k][n] - ref[n]) / abs(ref[n]) for n in ref if ref[n]}
        err = [max(v for n, v in rel.items() if n != "skewness"), rel.get("skewness", 0.0)]
        rows[k] = [max(a, b) for a, b in zip(rows[k], err)]
        if c is r.best:
            best[k] = err
print(json.dumps({"rows": rows, "best": best, "label": r.best.label, "regular": sum(c.regular for c in r.candidates),
                  "degree": d, "ctrl": space.n + 1}))
"""

COST = r"""
import json, sys, time
from paramopt.geometry.boundary import Boundary
from paramopt import Execution, search
from paramopt import examples
from importlib import resources
mode, p_max = sys.argv[1], int(sys.argv[2])
with resources.as_file(examples.path("plate_with_hole")) as f:
    B = Boundary.from_file(f, rel_tol_nurbs=None if mode == "exact" else 1e-4)
B.meta.update(examples.meta("plate_with_hole"))
t0 = time.perf_counter()
r = search(B, p_max, execution=Execution(workers=1))
wall = time.perf_counter() - t0
mp = r.best.solution.multipatch
import numpy as np
t = np.linspace(0, 1, 2001)
radial = 0.0
for j, side, k in mp.boundary_sides:
    if k >= 4:
        uv = {0: (t, [0.0]), 1: ([1.0], t), 2: (t, [1.0]), 3: ([0.0], t)}[side]
        xy = mp.evaluate(j, *uv).reshape(-1, 2)
        radial = max(radial, float(np.abs(np.hypot(*xy.T) - 1).max()))
print(json.dumps({"wall": wall, "ctrl": r.problem.space.n + 1, "best": r.best.label, "objective": r.best.objective,
                  "radial": radial, "sj": r.best.solution.certificate.min_scaled_jacobian}))
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--p-max", type=int, default=6)
    ap.add_argument("--n-ctrl", type=int, default=0, help="control points per side (0: the default space)")
    a = ap.parse_args()
    m = run_fresh(ROOT, MEASURE, a.p_max, a.n_ctrl)
    print(f"plate_with_hole, p <= {a.p_max}, degree {m['degree']}, {m['ctrl']} control points per side, "
          f"{m['regular']} certified-regular layouts, best {m['label']}\n")
    print("| Gauss points per span | Q_l, Q_u, Q_o, Q_a: best layout | all certified | Q_s: best layout | all "
          "certified |")
    print("|---|---|---|---|---|")
    for k in m["rows"]:
        print(f"| {k} | {m['best'][k][0]:.1e} | {m['rows'][k][0]:.1e} | {m['best'][k][1]:.1e} | "
              f"{m['rows'][k][1]:.1e} |")
    print("\n(the largest relative difference of a term from the 24-point rule; Q_s is not polynomial, so no rule "
          "is exact for it on B-spline patches either)")
    print("\n| boundary | control points per side | search wall s | best | (6) | min scaled J | hole: max abs(r - 1) |")
    print("|---|---|---|---|---|---|---|")
    for mode in ("exact", "approximated"):
        c = run_fresh(ROOT, COST, mode, a.p_max)
        print(f"| {mode} | {c['ctrl']} | {c['wall']:.2f} | {c['best']} | {c['objective']:.6g} | {c['sj']:.3f} | "
              f"{c['radial']:.1e} |")


if __name__ == "__main__":
    main()
