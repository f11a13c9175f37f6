"""Benchmark: how close the proven lower bound comes to the solved (6) at p = p_max, by ascent length.

    python bench/bound_gap.py [NAME:P ...] [--sample 40] [--iterations 0 20 80 300] [--hessians 8]

Why the pruned search (``proofs/lower_bounds.md``) prunes little where the best layout has p = p_max:
per example, a seeded sample of its valid PAGs with p = P (default: three large examples and the first
puzzle piece, each at its p_max) is solved (the engine's (6), damped solver) and bounded by
``lower_bounds`` with each number of ascent steps (20 is the search's).  Printed per ascent length: the
median and the largest LB/(6) over the sample, how many sampled PAGs have an LB above the best
certified-regular (6) of the sample (those a search whose best were that one would prune), and the CPU ms
per bound; then the best sampled PAG's (6) split into its weighted terms beside the layout-free bound
λ_a A²/p, which shows which terms the bound does not see; and for the ``--hessians`` sampled PAGs of the
lowest (6) the eigenvalues of the Hessian Ĥ of L_{μ,ν} at the solved map's own multipliers (μ = D,
ν = P): where Ĥ has a negative one, no multiplier's bound reaches that PAG's (6) (Theorem 5 (c) of
``proofs/lower_bounds.md``).  Each example runs in a fresh interpreter on one thread.  Prints Markdown
and the load average.
"""
from __future__ import annotations

import argparse
import os
import sys

from common import ROOT, run_fresh

DEFAULT = ("gear_tooth:10", "flow_passage:9", "blade_passage:10", "puzzle_piece_1:6")

GAP = r"""
import json, sys, time
import numpy as np
from paramopt.layout_search.candidates import generated
from paramopt.layout_search.search import corner_pattern
from paramopt.solver.assembly import Assembly
from paramopt.solver.bound_certificate import multiplier_blocks
from paramopt.solver.bounds import interior_coordinates, layout_free_bound, lower_bounds
from paramopt.solver.kernel import patch_kernel
from paramopt.solver.problem import Problem
from paramopt.solver.solve import solve_group
from paramopt.solver.structure import ControlStructure
name, p, n = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
steps = [int(s) for s in sys.argv[4].split(",")]
problem = Problem.of(name)
pags = [pag for q, _, pag in generated(problem.b, p, corner_pattern(problem.boundary, "geometry")) if q == p]
pick = np.random.default_rng(0).choice(len(pags), min(n, len(pags)), replace=False)
sample = [pags[j] for j in sorted(pick)]
solutions = solve_group(problem, sample)
f = np.array([s.objective for s in solutions])
regular = [s.objective for s in solutions if s.regular]
best = min(regular) if regular else None
rows = []
for k in steps:
    t = time.process_time()
    lb = lower_bounds(problem, sample, iterations=k)
    ms = 1000 * (time.process_time() - t) / len(sample)
    r = lb / f
    rows.append([k, float(np.median(r)), float(r.max()), None if best is None else int((lb > best).sum()), ms])
# Theorem 5 (c): the Hessian of L at the solved map's own multipliers (μ = D, ν = P), for the best solved
w = problem.settings.weights
k = patch_kernel(problem.space, w, w)
interior = interior_coordinates(k)
hess = []
for j in np.argsort(f)[:int(sys.argv[5])]:
    asm = Assembly(ControlStructure(sample[j], problem.segments, problem.space), interior)
    D, P = k.det_and_dot(k.derivatives(np.asarray(solutions[j].multipatch.nets)))
    mu, nu = D[None], P[None]
    ev = np.linalg.eigvalsh(asm.matrix(multiplier_blocks(k, w.area, w.orthogonality, mu, nu)))
    hess.append([float(f[j]), bool(solutions[j].regular), int((ev < 0).sum()), float(ev[0]), float(ev[-1])])
top = solutions[int(np.argmin(np.where([s.regular for s in solutions], f, np.inf)))] if regular else None
terms = {} if top is None else {t: getattr(w, t) * v for t, v in top.terms.items() if getattr(w, t) > 0}
print(json.dumps({"valid": len(pags), "n": len(sample), "regular": len(regular), "best": best, "rows": rows,
                  "terms": terms, "free": layout_free_bound(problem, p), "hessians": hess}))
"""


def parse_example(spec):
    """``(name, p)`` of ``NAME:P``; anything else stops the script with one line (exit 2)."""
    from paramopt.examples import names

    name, _, p = spec.partition(":")
    if name not in names() or not p.isdigit() or int(p) < 1:
        print(f"bound_gap.py: {spec!r}: expected NAME:P, an example of 'paramopt examples' and a whole number "
              "of patches >= 1", file=sys.stderr)
        raise SystemExit(2)
    return name, int(p)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("examples", nargs="*", default=list(DEFAULT), help="NAME:P (an example and its p)")
    ap.add_argument("--sample", type=int, default=40, help="PAGs solved and bounded per example")
    ap.add_argument("--iterations", type=int, nargs="*", default=[0, 20, 80, 300])
    ap.add_argument("--hessians", type=int, default=8, help="sampled PAGs of the lowest (6) whose Ĥ is examined")
    args = ap.parse_args()
    examples = [parse_example(spec) for spec in args.examples]   # every one checked before any output
    if args.sample < 1 or args.hessians < 0 or not args.iterations or min(args.iterations) < 0:
        ap.error("--sample >= 1, --hessians >= 0 and --iterations: one or more whole numbers >= 0")
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    steps = ",".join(map(str, args.iterations))
    print("| example | p | valid PAGs at p | sampled (regular) | ascent steps | median LB/(6) | max LB/(6) | "
          "LB above the sample's best | ms per bound |")
    print("|---|---|---|---|---|---|---|---|---|")
    splits, hessians = [], []
    for name, p in examples:
        out = run_fresh(ROOT, GAP, name, p, args.sample, steps, args.hessians)
        for k, med, top, above, ms in out["rows"]:
            print(f"| {name} | {p} | {out['valid']} | {out['n']} ({out['regular']}) | {k} | {med:.3f} | {top:.3f} | "
                  f"{'-' if above is None else above} | {ms:.1f} |")
        for f, reg, neg, least, largest in out["hessians"]:
            hessians.append(f"| {name} | {p} | {f:.6g} | {'yes' if reg else 'no'} | {neg} | {least:.3g} | "
                            f"{largest:.3g} |")
        if out["best"] is not None:
            parts = ", ".join(f"{t} {v:.6g}" for t, v in out["terms"].items())
            splits.append(f"* {name}, p = {p}: best sampled (6) = {out['best']:.6g} = {parts} (weighted); "
                          f"layout-free bound λ_a A²/p = {out['free']:.6g}")
    print()
    print("\n".join(splits))
    print("\nThe Hessian Ĥ of L at the solved map's own multipliers (μ = D, ν = P; Theorem 5 of "
          f"proofs/lower_bounds.md), for the {args.hessians} sampled PAGs of the lowest (6) per example:\n")
    print("| example | p | (6) | certified regular | negative eigenvalues of Ĥ | least | largest |")
    print("|---|---|---|---|---|---|---|")
    print("\n".join(hessians))
    print(f"\n(load average {os.getloadavg()[0]:.2f} at the end)")


if __name__ == "__main__":
    main()
