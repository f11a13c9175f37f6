"""Benchmark: the search of §3 (paramopt.search) on the paper's examples, beside Table 2.

    python bench/search.py [NAME ...] [--workers 2] [--modes 25,damped] [--profile]

Per geometry (``../shared/geometries``, the authors' ``corner_groups`` as in
Table 2): the number of valid PAGs, the wall time of the whole search (PAGs
generated on the fly; the generation alone is timed separately, the paper's
times exclude it), the CPU time of all processes, CPU per solve, the best
PAG and its (6), beside the paper's numbers (time on an Intel i7-4500U).
Every search and every generation runs in a fresh interpreter (cold caches).
Mode ``25``: the authors' scheme (25 undamped Gauss-Newton steps, stopping
early once a step is below 1e-12 |x|); ``damped``: our Levenberg-Marquardt.
``--profile``: cProfile of an in-process Flow Passage search of the p = 9 PAGs
that come first.  Prints Markdown.
"""
from __future__ import annotations

import argparse
import cProfile
import io
import itertools
import multiprocessing
import os
import pstats
import time
from concurrent.futures import ProcessPoolExecutor

from paramopt.corners import corner_flags
from paramopt.search import _generated, search
from paramopt.validity import load_geometry

NAMES = ("hexagon", "tunnel", "yacht", "jet", "hammer", "muffin", "car", "puzzle_piece_1", "puzzle_piece_2",
         "flow_passage")


def cpu():
    t = os.times()
    return t.user + t.system, t.children_user + t.children_system


def fresh(fn, *args):
    """``fn(*args)`` in a new interpreter: no caches (e.g. generator G's regions) from earlier runs."""
    with ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as ex:
        return ex.submit(fn, *args).result()


def generation_time(name):
    B = load_geometry(name)
    t0 = time.perf_counter()
    n = sum(1 for _ in _generated(B.b, B.p_max, corner_flags(B, "groups")))
    return n, time.perf_counter() - t0


def timed_search(name, mode, workers):
    (m0, c0), t0 = cpu(), time.perf_counter()
    r = search(name, corners="groups", steps=25 if mode == "25" else None, workers=workers, progress=False)
    wall = time.perf_counter() - t0
    m1, c1 = cpu()
    return r, wall, (m1 - m0) + (c1 - c0)


def run(name, mode, workers):
    B = load_geometry(name)
    r, wall, cpu_s = fresh(timed_search, name, mode, workers)
    n_gen, t_gen = fresh(generation_time, name)
    assert n_gen == r.valid_pags
    paper = B.meta.get("paper_result") or {}
    n = (B.space.n + 1) ** 2
    best = r.best
    return {
        "name": B.meta.get("paper_name", name), "b": B.b, "p_max": B.p_max, "cps": n, "mode": mode,
        "valid": r.valid_pags, "paper_valid": paper.get("valid_pags"),
        "best": "-" if best is None else best.label + (f" = {best.authors_id}" if best.authors_id else ""),
        "paper_best": paper.get("best_pag"), "objective": None if best is None else best.objective,
        "paper_objective": paper.get("objective"), "wall": wall, "generation": t_gen,
        "cpu": cpu_s, "paper_time": paper.get("time_s"),
        "regular": sum(c.regular for c in r.candidates),
        "iterations": sum(c.iterations for c in r.candidates) / max(1, r.valid_pags),
    }


def table(rows):
    out = ["| example | b | p_max | cps | mode | # valid (paper) | best PAG (paper) | (6) (paper) | "
           "regular | mean GN steps | search wall s | of it generation s | CPU s | CPU ms / solve | paper s |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        obj = "-" if r["objective"] is None else f"{r['objective']:.1f}"
        out.append(
            f"| {r['name']} | {r['b']} | {r['p_max']} | {r['cps']} | {r['mode']} | {r['valid']} ({r['paper_valid']}) | "
            f"{_escape(r['best'])} ({_escape(r['paper_best'])}) | {obj} ({r['paper_objective']}) | {r['regular']} | "
            f"{r['iterations']:.1f} | {r['wall']:.2f} | {r['generation']:.2f} | {r['cpu']:.2f} | "
            f"{1e3 * r['cpu'] / max(1, r['valid']):.1f} | {r['paper_time'] if r['paper_time'] is not None else '-'} |")
    return "\n".join(out)


def _escape(s):
    return str(s).replace("|", "\\|")


def profile(count=320):
    from paramopt.search import _run_group, blas_threads
    from paramopt.functionals import normalize_weights

    B = load_geometry("flow_passage")
    flags = corner_flags(B, "groups")
    items = [(k, g) for k, (p, _, g) in enumerate(itertools.islice(
        ((p, i, g) for p, i, g in _generated(B.b, 9, flags) if p == 9), count))]
    s = {"weights": normalize_weights(B.meta["weights"]), "start_weights": normalize_weights(B.meta["initial_weights"]),
         "steps": 25, "method": "lm", "engine": "fast", "max_iter": 100, "max_depth": 8, "step_tol": 1e-12}
    blas_threads(1)
    prof = cProfile.Profile()
    t0 = time.process_time()
    prof.enable()
    for j in range(0, len(items), 16):
        _run_group(B.control_points, B.space, s, items[j:j + 16], False, worker=False)
    prof.disable()
    dt = time.process_time() - t0
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("tottime").print_stats(15)
    return f"Flow Passage, {len(items)} PAGs with p = 9, 25-step mode, in-process: " \
           f"{1e3 * dt / len(items):.1f} ms CPU a PAG (under the profiler)\n\n```\n{buf.getvalue()}```"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", default=list(NAMES))
    ap.add_argument("--workers", type=int, default=os.cpu_count())
    ap.add_argument("--modes", default="25,damped")
    ap.add_argument("--profile", action="store_true")
    args = ap.parse_args()
    rows = []
    for name in args.names:
        for mode in args.modes.split(","):
            rows.append(run(name, mode, args.workers))
            print(f"{name} {mode}: {rows[-1]['valid']} PAGs, {rows[-1]['wall']:.2f} s", flush=True)
    print(f"\n{args.workers} workers, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at the end\n")
    print(table(rows))
    if args.profile:
        print("\n" + profile())


if __name__ == "__main__":
    main()
