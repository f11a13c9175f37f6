"""Benchmark: our solve (§3) against G+Smo's gsBarrierPatch (pygismo), same layout.

    python bench/barrier.py [CASE ...] [--start linear|ours|both] [--repeat N]

``CASE`` is a geometry of ``../shared/geometries`` with an optional PAG label,
``hexagon`` (the paper's best PAG of that geometry) or ``hexagon:6|6|19``
(row 19 of the authors' catalog of (b, p) = (6, 6)); default ``hexagon``.

For every case, in the same run:

* ours: :func:`paramopt.solve` with the geometry's weights of (6)
  (wall time of the whole call: control structure, linear start (5),
  Gauss-Newton, certification);
* G+Smo: the same multipatch (same boundary, same PAG, its interfaces, the
  start ``--start``: our linear start (5), default, or our result) written by
  :func:`paramopt.io.gismo_multipatch.write_multipatch_xml`, read by
  ``pygismo.io.gsFileData`` and handed to ``pygismo.modelling.gsBarrierPatch2``
  in both of its modes: ``global`` (``patchWise=False``: boundary fixed,
  interface control points shared and free) and ``patchwise``
  (``patchWise=True``: every patch alone with all four sides fixed, so the
  interfaces stay where the start put them).  Wall time of constructor +
  ``compute()``.  G+Smo's console output goes to ``--log``.

pygismo 26.9 returns ``gsBarrierPatch2.options()`` by value, so the options
(``ParamMethod`` etc.) cannot be changed from Python: G+Smo runs its default,
``ParamMethod = 0``, which in this version is the PDE-based method solved by
preconditioned Anderson acceleration (its console says so), not the barrier
(foldover elimination + quality improvement) variant.

Every result is certified with :func:`paramopt.regularity.certify`, and (6) is
evaluated with :class:`paramopt.reference.functionals.Functionals`; the table also shows
how far the boundary control points moved and the largest gap between the
two copies of an interface's control points (0 up to rounding when the
result is a conforming multipatch with the given boundary).
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import tempfile
import time

import numpy as np

from paramopt.geometry.boundary import Boundary
from paramopt.io.gismo_multipatch import coefs_to_net, write_multipatch_xml
from paramopt.geometry.multipatch import MultiPatch
from paramopt.geometry.spline import side_indices
from paramopt.reference.functionals import Functionals
from paramopt.regularity import certify
from paramopt.solver.problem import Problem
from paramopt.solver.solve import solve, solve_group
from pagenum.io.gismo_xml import read_gismo_catalog
from pagenum.shared import shared_dir


def parse_case(text, geometries):
    """``name`` or ``name:b|p|id`` -> (name, path, (b, p, id))."""
    name, _, label = text.partition(":")
    path = geometries / f"{name}.json"
    if not path.is_file():
        raise SystemExit(f"no geometry {name!r} in {geometries}")
    if not label:
        label = json.loads(path.read_text())["paper_result"]["best_pag"]
    try:
        b, p, row = (int(v) for v in label.strip("()").split("|"))
    except ValueError:
        raise SystemExit(f"PAG label {label!r}: expected b|p|id") from None
    return name, path, (b, p, row)


@contextlib.contextmanager
def redirected_fds(log):
    """Send the C++ side's stdout and stderr (file descriptors 1, 2) to ``log``."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    try:
        os.dup2(log.fileno(), 1)
        os.dup2(log.fileno(), 2)
        yield
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in saved:
            os.close(fd)


def conformity(mp, start):
    """(max boundary control point movement, max interface gap) of ``mp``
    against the boundary of ``start``."""
    n = mp.space.n
    moved = max(float(np.abs(mp.nets[j][side_indices(n, s)] - start.nets[j][side_indices(n, s)]).max())
                for j, s, _ in start.boundary_sides)
    gap = 0.0
    for a, sa, q, sq, _ in start.interfaces:
        gap = max(gap, float(np.abs(mp.nets[a][side_indices(n, sa)]
                                    - mp.nets[q][side_indices(n, sq)][::-1]).max()))
    return moved, gap


def measure(name, label, method, start, nets, seconds, space, weights, fun, error=None):
    """One table row: ``nets`` (the result) measured against the boundary and
    interfaces of the MultiPatch ``start``."""
    row = {"geometry": name, "pag": label, "method": method, "time_s": seconds}
    if error is not None:
        return {**row, "status": f"error: {error}"}
    mp = MultiPatch(space, nets, start.interfaces, start.boundary_sides)
    cert = certify(nets, space)
    moved, gap = conformity(mp, start)
    value = fun.objective(nets, weights, jac=False).value
    return {**row, "status": cert.status, "min_sj": cert.min_scaled_jacobian,
            "det_lb": cert.min_det_lower_bound, "objective": float(value), "moved": moved, "gap": gap}


def run_gismo(xml_path, space, patch_wise, log, repeat):
    """Load ``xml_path`` in pygismo, run gsBarrierPatch2; (nets, seconds)."""
    import pygismo as gs

    best, nets = np.inf, None
    for _ in range(repeat):
        fd = gs.io.gsFileData(str(xml_path))
        mp = gs.core.gsMultiPatch()
        if not fd.getAnyFirst(mp):
            raise RuntimeError(f"pygismo found no gsMultiPatch in {xml_path}")
        with redirected_fds(log):
            t0 = time.perf_counter()
            barrier = gs.modelling.gsBarrierPatch2(mp, patch_wise)
            barrier.compute()
            seconds = time.perf_counter() - t0
        result = barrier.result()
        if seconds < best:
            best = seconds
            nets = np.array([coefs_to_net(result.patch(k).coefs(), space.n + 1)
                             for k in range(result.nPatches())])
    return nets, best


def bench_case(name, path, key, catalogs, start_mode, repeat, log):
    b, p, row = key
    label = f"({b}|{p}|{row})"
    catalog = catalogs / f"Top{b}.xml"
    if not catalog.is_file():
        print(f"skipping {name} {label}: no authors' catalog {catalog}", file=sys.stderr)
        return []
    pag = read_gismo_catalog(catalog)[(b, p)][row - 1]
    geometry = Boundary.from_file(path)
    weights = geometry.meta["weights"]
    space = geometry.space
    fun = Functionals(space, pag.p)
    best, ours = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        s = solve(geometry, pag, weights=weights)
        seconds = time.perf_counter() - t0
        if seconds < best:
            best, ours = seconds, s
    mp_ours = ours.multipatch
    mp_lin = solve_group(Problem.of(geometry), [pag], screen_only=True)[0].multipatch  # the linear start (5)
    rows = [measure(name, label, "ours: linear start (5)", mp_lin, mp_lin.nets, None, space,
                    weights, fun),
            measure(name, label, f"ours: solve ({ours.iterations} it., {ours.status})", mp_lin, mp_ours.nets,
                    best, space, weights, fun)]
    starts = {"linear": [("linear", mp_lin)], "ours": [("ours", mp_ours)],
              "both": [("linear", mp_lin), ("ours", mp_ours)]}[start_mode]
    with tempfile.TemporaryDirectory(prefix="bench-barrier-") as tmp:
        for start_name, start in starts:
            xml = os.path.join(tmp, f"{name}-{start_name}.xml")
            write_multipatch_xml(xml, start)
            for patch_wise in (False, True):
                method = f"G+Smo gsBarrierPatch2 {'patchwise' if patch_wise else 'global'}, from {start_name}"
                try:
                    nets, seconds = run_gismo(xml, space, patch_wise, log, repeat)
                except Exception as e:  # noqa: BLE001 - report, keep benchmarking
                    rows.append(measure(name, label, method, start, None, None, space, weights, fun,
                                        error=f"{type(e).__name__}: {e}"))
                    continue
                rows.append(measure(name, label, method, start, nets, seconds, space, weights, fun))
    return rows


def _g(x, fmt):
    return "-" if x is None or (isinstance(x, float) and np.isnan(x)) else format(x, fmt)


def markdown(rows):
    out = ["| geometry | PAG | method | time (s) | certificate | min scaled Jacobian | objective (6) "
           "| boundary moved | interface gap |",
           "|---|---|---|---:|---|---:|---:|---:|---:|"]
    for r in rows:
        out.append(f"| {r['geometry']} | {r['pag'].replace('|', chr(92) + '|')} | {r['method']} | {_g(r['time_s'], '.3f')} | {r['status']} "
                   f"| {_g(r.get('min_sj'), '.4f')} | {_g(r.get('objective'), '.6g')} "
                   f"| {_g(r.get('moved'), '.1e')} | {_g(r.get('gap'), '.1e')} |")
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cases", nargs="*", default=["hexagon"], help="geometry[:b|p|id] (default: hexagon)")
    ap.add_argument("--start", choices=("linear", "ours", "both"), default="linear",
                    help="start handed to G+Smo: our linear start (5) (default), our result, or both")
    ap.add_argument("--repeat", type=int, default=3, help="runs per method, the fastest is reported")
    ap.add_argument("--log", default=None, help="file for G+Smo's console output (default: a temp file)")
    ap.add_argument("--json", default=None, help="also write the rows as JSON here")
    args = ap.parse_args(argv)
    root = shared_dir()
    if root is None:
        raise SystemExit("../shared (geometries, authors' catalogs) not found; set PAG_SHARED")
    try:
        import pygismo  # noqa: F401
    except ImportError as e:
        raise SystemExit(f"pygismo is not importable: {e}") from None
    cases = [parse_case(c, root / "geometries") for c in args.cases]
    log_path = args.log or os.path.join(tempfile.gettempdir(), f"bench-barrier-{os.getpid()}.log")
    rows = []
    with open(log_path, "w") as log:
        for name, path, key in cases:
            rows += bench_case(name, path, key, root / "reference-catalogs", args.start, max(1, args.repeat), log)
    print(markdown(rows))
    print(f"\nG+Smo console output: {log_path}", file=sys.stderr)
    if args.json:
        from pagenum.io.files import atomic_output

        with atomic_output(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    return rows


if __name__ == "__main__":
    main()
