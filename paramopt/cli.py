"""Command line ``paramopt``: ``solve``, ``show``, ``table1``, ``table2``.

``paramopt solve GEOMETRY -o DIR`` searches every valid PAG with p <= p_max
(§3) and writes ``DIR/result.json``, ``DIR/multipatch.xml`` (G+Smo),
``DIR/multipatch.vtu`` (ParaView) and ``DIR/layout.png``.  The files are
written into a temporary folder beside ``DIR`` and moved into ``DIR`` only when
all of them are complete.  Bad input: a message naming the problem, exit code
2, no files.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile

from pagenum.cli import run_cli

from .functionals import NAMES, canonical_name

GEOMETRY_EXTENSIONS = (".json", ".xml")


class UsageError(ValueError):
    pass


def load_boundary(spec):
    """A geometry file (our JSON or G+Smo XML), or the name of one of the
    paper's examples in ``../shared/geometries``."""
    from pagenum.shared import shared_dir

    from .boundary import Boundary

    path = spec
    if not os.path.isfile(path):
        root = shared_dir()
        candidate = os.path.join(root, "geometries", f"{spec}.json") if root else None
        if candidate and os.path.isfile(candidate):
            path = candidate
        else:
            raise UsageError(f"no geometry file {spec!r} (give a .json or G+Smo .xml file, or an example name)")
    if path.endswith(".xml"):
        return Boundary.from_gismo_xml(path)
    return Boundary.from_json(path)


def parse_weights(text):
    """``length=1,area=5`` -> dict (full names, see :data:`NAMES`)."""
    out = {}
    for part in filter(None, (t.strip() for t in text.split(","))):
        if "=" not in part:
            raise UsageError(f"weight {part!r}: write name=value, names {', '.join(NAMES)}")
        name, value = part.split("=", 1)
        try:
            out[canonical_name(name.strip())] = float(value)
        except (KeyError, ValueError) as exc:
            raise UsageError(f"weight {part!r}: {exc}; names are {', '.join(NAMES)}") from None
    return out


def candidate_json(c, times=True):
    return {
        "p": c.p, "pag_id": c.id, "authors_id": c.authors_id,
        "objective": c.objective, "start_objective": c.start_objective,
        "terms": {name: c.terms.get(name) for name in NAMES},
        "weights": {name: c.weights.get(name, 0.0) for name in NAMES},
        "regularity": dict(c.regularity), "iterations": c.iterations, "status": c.status,
        "time_s": round(c.time_s, 6) if times else None,
    }


def result_json(boundary, result, times=True):
    return {
        "geometry": boundary.name, "b": boundary.b, "p_max": result.p_max,
        "nonconvex_corners": [k + 1 for k, nc in enumerate(result.nonconvex) if nc],
        "valid_pags": result.valid_pags, "screened": result.screened,
        "time_s": round(result.time_s, 6) if times else None,
        "best": candidate_json(result.best, times) if result.best else None,
        "candidates": [candidate_json(c, times) for c in result.candidates],
    }


def cmd_solve(args):
    from .export_gismo import write_multipatch_xml
    from .export_vtk import write_vtu
    from .plot import save_layout_png
    from .search import search

    boundary = load_boundary(args.geometry)
    weights = parse_weights(args.weights) if args.weights else boundary.meta.get("weights")
    p_max = args.p_max or boundary.meta.get("p_max")
    if not p_max:
        raise UsageError("the geometry names no p_max: give --p-max")
    result = search(boundary, p_max=p_max, weights=weights, start_weights=boundary.meta.get("initial_weights"),
                    corners=args.corners, workers=args.workers, screen=args.screen, steps=args.steps,
                    progress=not args.quiet)
    out = os.path.abspath(args.output)
    parent = os.path.dirname(out)
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=".tmp-paramopt-", dir=parent)
    try:
        with open(os.path.join(tmp, "result.json"), "w", encoding="utf-8") as fh:
            json.dump(result_json(boundary, result, times=not args.no_times), fh, indent=1)
            fh.write("\n")
        if result.best is not None:
            sol = result.best.solution
            write_multipatch_xml(os.path.join(tmp, "multipatch.xml"), sol)
            write_vtu(os.path.join(tmp, "multipatch.vtu"), sol)
            save_layout_png(os.path.join(tmp, "layout.png"), sol, pag=result.best.pag, certificate=sol.certificate,
                            title=f"{boundary.name}: best PAG ({boundary.b}|{result.best.p}|{result.best.id})")
        os.makedirs(out, exist_ok=True)
        for name in sorted(os.listdir(tmp)):
            os.replace(os.path.join(tmp, name), os.path.join(out, name))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    best = result.best
    if best is None:
        print(f"{result.valid_pags} valid PAGs, none certified regular; result.json written to {out}")
    else:
        print(f"best of {result.valid_pags} valid PAGs: ({boundary.b}|{best.p}|{best.id})"
              + (f" = authors' {best.authors_id}" if best.authors_id else "")
              + f", objective (6) {best.objective:.1f}, {best.regularity['status']}; files in {out}")


def cmd_show(args):
    path = os.path.join(args.dir, "result.json")
    try:
        with open(path, encoding="utf-8") as fh:
            res = json.load(fh)
    except (OSError, ValueError) as exc:
        raise UsageError(f"cannot read {path}: {exc}") from None
    print(f"geometry {res.get('geometry')}: b = {res['b']}, p <= {res['p_max']}, "
          f"{res['valid_pags']} valid PAGs, search time {res.get('time_s')} s")
    best = res.get("best")
    if best:
        print(f"best: ({res['b']}|{best['p']}|{best['pag_id']})  authors {best['authors_id'] or '-'}  "
              f"objective {best['objective']:.2f}  {best['regularity']['status']}  "
              f"min scaled Jacobian {best['regularity'].get('min_scaled_jacobian'):.3f}")
    rows = sorted((c for c in res["candidates"] if c["objective"] is not None), key=lambda c: c["objective"])
    print(f"{'PAG':>14} {'authors':>12} {'objective':>11} {'regularity':>19} {'min sJ':>7}")
    for c in rows[:args.top]:
        reg = c["regularity"]
        print(f"{'(%d|%d|%d)' % (res['b'], c['p'], c['pag_id']):>14} {c['authors_id'] or '-':>12} "
              f"{c['objective']:11.2f} {reg.get('status', ''):>19} {reg.get('min_scaled_jacobian', float('nan')):7.3f}")
    if len(rows) > args.top:
        print(f"... {len(rows) - args.top} more (--top)")


def cmd_table1(args):
    from .table1 import write_table1

    print(f"wrote {write_table1(args.out_dir, quiet=args.quiet)}")


def cmd_table2(args):
    from .table2 import write_table2

    print(f"wrote {write_table2(args.out_dir, workers=args.workers, quiet=args.quiet)}")


def build_parser():
    ap = argparse.ArgumentParser(prog="paramopt", description="Multi-patch parameterization over PAGs (§3).")
    ap.add_argument("-q", "--quiet", action="store_true", help="no progress bars")
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("solve", help="best certified parameterization over all valid PAGs with p <= p_max")
    c.add_argument("geometry", help="geometry file (.json as in ../shared/geometries, or G+Smo .xml) or example name")
    c.add_argument("--p-max", type=int, default=None)
    c.add_argument("--weights", default=None, help="length=..,uniformity=..,orthogonality=..,skewness=..,area=..")
    c.add_argument("--corners", choices=["geometry", "groups"], default="geometry")
    c.add_argument("--workers", type=int, default=1)
    c.add_argument("--screen", type=int, default=None, help="Gauss-Newton only on the K best linear starts")
    c.add_argument("--steps", type=int, default=None, help="undamped Gauss-Newton steps (25: the authors' scheme)")
    c.add_argument("--no-times", action="store_true", help="write null times (byte-identical reruns)")
    c.add_argument("-o", "--output", required=True)
    c.set_defaults(func=cmd_solve)
    c = sub.add_parser("show", help="summary of a solve directory")
    c.add_argument("dir")
    c.add_argument("--top", type=int, default=15)
    c.set_defaults(func=cmd_show)
    c = sub.add_parser("table1", help="regenerate tables/table1.md (Table 1 of the paper)")
    c.add_argument("--out-dir", default="tables")
    c.set_defaults(func=cmd_table1)
    c = sub.add_parser("table2", help="regenerate tables/table2.md (Table 2 of the paper)")
    c.add_argument("--out-dir", default="tables")
    c.add_argument("--workers", type=int, default=1)
    c.set_defaults(func=cmd_table2)
    return ap


def main(argv=None):
    return run_cli("paramopt", build_parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
