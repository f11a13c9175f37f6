"""Peak memory of a search as the number of PAGs grows: the current search beside the sharded one.

Every run is a fresh interpreter (``--child``).  Measured there: the parent's peak RSS
(``resource.getrusage``), the largest worker's peak RSS (``RUSAGE_CHILDREN`` after the pool is shut down),
the peak RSS of parent + workers together (psutil, sampled every 0.2 s), and, with ``tracemalloc`` on in the
parent, the peak of its Python objects and what the result keeps per valid PAG.

* ``solve``: the Flow Passage (corner groups, the authors' 25 steps), p_max 7, 8, 9, 2 workers:
  ``search(..., execution=Execution(workers=2))`` against ``Execution(workers=2, shards=True)``.
* ``map``: a regular 14-gon (all corners convex, so every PAG of every cell is valid), p_max 8, 9, 10, a cheap
  stand-in for a bound pass (``f(problem, pags)``: one number per PAG): the current way (the search's
  candidate list: every valid PAG built in the parent, then ``f``) against
  :func:`paramopt.layout_search.shards.map_valid` with 2 workers.

    python bench/search_memory.py [--quick]     # --quick: p_max 7, 8 and 8, 9 only
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def stand_in(problem, pags):
    """A stand-in for lower_bounds(problem, pags): cheap, one number per PAG."""
    return [sum(g.code) for g in pags]


def polygon14():
    import numpy as np

    from paramopt.geometry.boundary import polygon
    from paramopt.solver.problem import Problem

    k = np.arange(14)
    return Problem.of(polygon(np.c_[np.cos(2 * np.pi * k / 14), np.sin(2 * np.pi * k / 14)]))


class TreePeak:
    """Peak RSS of this process and its children together, sampled (psutil)."""

    def __init__(self, every=0.2):
        import psutil

        self.me, self.every, self.peak, self.stop = psutil.Process(), every, 0, threading.Event()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop.is_set():
            try:
                procs = [self.me] + self.me.children(recursive=True)
                self.peak = max(self.peak, sum(p.memory_info().rss for p in procs if p.is_running()))
            except Exception:  # a worker ended between the listing and the reading
                pass
            self.stop.wait(self.every)

    def close(self):
        self.stop.set()
        self.thread.join()
        return self.peak


def child(spec):
    import tracemalloc

    from paramopt import Execution, SearchOptions, search
    from paramopt.layout_search.candidates import generated
    from paramopt.layout_search.search import corner_pattern
    from paramopt.layout_search.shards import map_valid

    traced = spec["kind"] == "solve"
    tree = TreePeak()
    if traced:
        tracemalloc.start()
    t0 = time.perf_counter()
    if spec["kind"] == "solve":
        res = search("flow_passage", spec["p_max"], settings={"scheme": "undamped", "steps": 25}, options=SearchOptions(corners="groups"),
                     execution=Execution(workers=2, shards=spec["mode"] == "sharded"))
        n, best = res.valid_pags, f"{res.best.label} {res.best.objective:.6f}"
    else:
        problem = polygon14()
        pattern = corner_pattern(problem.boundary, "geometry")
        if spec["mode"] == "sharded":
            res = map_valid(problem, pattern, spec["p_max"], stand_in, execution=Execution(workers=2))
            values = res.value
        else:
            res = [pag for _, _, pag in generated(problem.boundary.b, spec["p_max"], pattern)]
            values = stand_in(problem, res)
        n, best = len(values), f"sum {int(sum(values))}"
    wall = time.perf_counter() - t0
    out = {"n": n, "best": best, "wall": wall, "tree": tree.close(),
           "parent": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
           "worker": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024}
    if traced:
        kept, peak = tracemalloc.get_traced_memory()
        out.update(traced_peak=peak, kept=kept)
    print(json.dumps(out))


def run(spec):
    cmd = [sys.executable, os.path.abspath(__file__), "--child", json.dumps(spec)]
    env = {**os.environ, "PYTHONPATH": ROOT}
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    ap.add_argument("--quick", action="store_true", help="the two smaller sizes of each case only")
    args = ap.parse_args()
    if args.child:
        return child(json.loads(args.child))
    cases = [("solve", p) for p in ((7, 8) if args.quick else (7, 8, 9))]
    cases += [("map", p) for p in ((8, 9) if args.quick else (8, 9, 10))]
    mb = 1 / 2 ** 20
    print(f"load average at the start: {os.getloadavg()[0]:.1f} ({os.cpu_count()} cores)\n")
    print("| case | valid PAGs | search | wall s | parent peak RSS MB | largest worker MB | parent + workers MB "
          "| parent Python peak MB | kept per PAG kB | result |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for kind, p_max in cases:
        for mode in ("current", "sharded"):
            r = run({"kind": kind, "p_max": p_max, "mode": mode})
            what = (f"Flow Passage, solve, p ≤ {p_max}" if kind == "solve" else f"14-gon, map pass, p ≤ {p_max}")
            traced = (f"{r['traced_peak'] * mb:.1f} | {r['kept'] / r['n'] / 1024:.2f}" if "kept" in r else "- | -")
            worker = f"{r['worker'] * mb:.0f}" if r["worker"] else "-"
            print(f"| {what} | {r['n']} | {mode} | {r['wall']:.1f} | {r['parent'] * mb:.0f} | {worker} | "
                  f"{r['tree'] * mb:.0f} | {traced} | {r['best']} |", flush=True)
    print(f"\nload average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
