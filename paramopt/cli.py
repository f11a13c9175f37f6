"""Command line ``paramopt``: ``solve``, ``check``, ``show``, ``plot``, ``examples``, ``table1``, ``table2``.

``paramopt solve GEOMETRY -o DIR`` searches every valid PAG with p <= p_max
(§3) and writes ``DIR/result.json``, ``DIR/multipatch.xml`` (G+Smo),
``DIR/multipatch.vtu`` (ParaView) and ``DIR/layout.png``.  The files are
written into a temporary folder beside ``DIR`` and moved into ``DIR`` only when
all of them are complete.  Exit codes: 0 done; 2 bad input (one line naming
the problem, no files; :mod:`pagenum.cli.run`); 3 no layout certified
regular (the best uncertified one is written and marked so).  The heavy
modules are imported inside the commands, so ``--help`` is fast.
"""
from __future__ import annotations

import json
import os
import sys

from pagenum.cli.options import TABLE_FORCE, add_workers, bounded_int
from pagenum.cli.run import command_parser, run_cli
from pagenum.errors import PagError

from .cli_inputs import add_input_options, check_input_options, corners_of
from .cli_search import add_search_options, search_request
from .cli_space import add_space_options, given_space, problem_of
from .errors import ParamoptError, UsageError

positive = bounded_int(1, what="a whole number >= 1")
def parse_weights(text) -> dict:
    """``length=1,area=5`` -> ``{name: value}`` (full names or one-letter
    aliases), each value checked; :func:`merged_weights` combines them with
    the geometry's."""
    from .errors import SettingsError
    from .solver.settings import NAMES, Weights, canonical_name

    out = {}
    for part in filter(None, (t.strip() for t in text.split(","))):
        if "=" not in part:
            raise UsageError(f"--weights {part!r}: write name=value, names {', '.join(NAMES)}")
        name, value = (x.strip() for x in part.split("=", 1))
        try:
            full = canonical_name(name)
            Weights.of({full: value, "area" if full != "area" else "length": 1.0})  # checks the value alone
        except SettingsError as exc:
            raise UsageError(f"--weights {part!r}: {exc}") from None
        out[full] = float(value)
    if not out:
        raise UsageError("--weights is empty: write name=value, e.g. --weights area=2,orthogonality=0.1")
    return out


def merged_weights(base, given):
    """The weights of (6): ``base`` (the geometry's, else the paper's) with the
    names in ``given`` replaced; names not given keep their value."""
    from .errors import SettingsError
    from .solver.settings import Weights

    try:
        return Weights.of({**base.as_dict(), **given})
    except SettingsError as exc:
        raise UsageError(f"--weights: {exc}") from None


EXIT_NOT_CERTIFIED = 3
GEOMETRY_HELP = ("the domain: a file (.json: our geometry schema; .xml: G+Smo BSpline/Nurbs curves or a "
                 "PlanarDomain; .svg: one closed path; .csv: x,y polygon corners or segment,x,y points) or the "
                 "name of a shipped example ('paramopt examples' lists them)")


def _geometry_inputs(spec):
    return [spec] if os.path.exists(spec) else []


def describe_space(problem, default=None):
    """Lines saying which spline space the patches use, what it costs against
    the ``default`` space, and how the segments got there (errors in the unit)."""
    from .geometry.units import length_text

    space, choice = problem.space, problem.space_choice
    unit = problem.boundary.meta.get("units")
    lines = [f"spline space: degree {space.degree}, {space.n + 1} control points per side, knots "
             f"{[round(x, 6) for x in space.knots]} ({choice.how if choice else 'given'})"]
    if default is not None and default.n != space.n:
        n, m = space.n + 1, default.n + 1
        lines.append(f"  cost: {n * n} control points per patch against {m * m} in the default space "
                     f"({(n / m) ** 2:.2g}x the unknowns; the solve's time grows faster)")
    rep = problem.space_report
    if rep is not None and any(e["method"] != "unchanged" for e in rep.entries):
        worst = max(rep.entries, key=lambda e: e["max_error"])
        methods = sorted({e["method"] for e in rep.entries})
        rel = worst["max_error"] / problem.boundary.size
        lines.append(f"  segments brought into it by {', '.join(methods)}; largest error "
                     f"{length_text(worst['max_error'], unit, 3)} ({rel:.2g} of the diagonal, segment "
                     f"{worst['segment']})")
    lines += [f"  {note}" for note in problem.boundary.meta.get("notes", [])]
    if problem.boundary.rational:
        from .solver.rational_kernel import describe_rational

        lines.append(f"  {describe_rational(problem)}")
    if problem.boundary.meta.get("orientation") and not any("reversed" in n for n in lines):
        lines.append(f"  orientation: {problem.boundary.meta['orientation']}")
    return lines


def cmd_solve(args):
    from pagenum.io.outputs import check_folder

    given = parse_weights(args.weights) if args.weights else {}
    inputs = _geometry_inputs(args.geometry)
    request = search_request(prune=args.prune, screen=args.screen, anytime=args.anytime,
                             local_search=args.local_search, workers=args.workers, shards=args.shards,
                             scheduler=args.scheduler)
    check_input_options(args)
    given_space(args)  # the space options, as 'check' does
    check_folder(args.output, args.force, inputs)  # before any work
    return solved(args, given, inputs, request)


def solved(args, given, inputs, request):
    """``paramopt solve`` once its options and the output folder are checked."""
    from pagenum.io.outputs import output_folder

    from .export.gismo import write_multipatch_xml
    from .export.plot import save_layout_png
    from .export.result import write_result_json
    from .export.vtk import write_vtu
    from .geometry.corners import describe
    from pagenum.model.corner_pattern import CornerPattern

    from .layout_search.search import search
    from .layout_search.options import SearchOptions
    from .solver.problem import Problem

    problem = problem_of(args, steps=args.steps)
    if given:
        problem = Problem.of(problem, problem.settings.but(
            weights=merged_weights(problem.settings.weights, given)))
    B, s = problem.boundary, problem.settings
    chosen = corners_of(args, B)
    if not args.quiet:
        print(f"{B.name or args.geometry}: b = {B.b}; weights of (6): {s.weights}; linear start (5): "
              f"{s.start_weights}; {s.scheme}", flush=True)
        print("\n".join(describe_space(problem, args.default_space)), flush=True)
        print(f"non-convex corners: {', '.join(str(k + 1) for k, f in enumerate(chosen[0]) if f) or 'none'}; "
              + describe(B, chosen=chosen).splitlines()[-1], flush=True)
    method, execution, budget = request
    result = search(problem, args.p_max, method=method, execution=execution, budget=budget,
                    progress=not args.quiet, options=SearchOptions(corners=CornerPattern(chosen[0])))
    shown = result.best or result.best_uncertified
    with output_folder(args.output, args.force, inputs, command="paramopt solve") as tmp:
        write_result_json(tmp / "result.json", result, times=not args.no_times, given=args.geometry,
                          corner_sources=chosen[1])
        if shown is not None:
            mp = shown.solution.multipatch
            write_multipatch_xml(tmp / "multipatch.xml", mp)
            write_vtu(tmp / "multipatch.vtu", mp)
            mark = "best PAG" if shown is result.best else f"NOT certified regular ({shown.solution.regularity}):"
            save_layout_png(tmp / "layout.png", shown.solution, pag=shown.pag,
                            title=f"{B.name or args.geometry}: {mark} {shown.label}")
    best = result.best
    if best is None:
        what = (f"the files show the best uncertified layout {shown.label} ({shown.solution.regularity}, "
                f"objective (6) {shown.objective:.4g})" if shown else "no layout could be solved")
        searched = (f"{result.solved} PAGs solved by the local search ({result.status})"
                    if result.method == "local" else f"{result.valid_pags} valid PAGs")
        print(f"{searched}, none certified regular; {what}; files in {args.output}", file=sys.stderr)
        return EXIT_NOT_CERTIFIED
    if result.method == "local":
        print(f"{result}; files in {args.output}")
        return 0
    pruned = (f" ({result.solved} solved, the other {result.pruning.unsolved} pruned by their proven lower bounds)"
              if result.pruning is not None else "")
    print(f"best of {result.valid_pags} valid PAGs{pruned}: {best.label}"
          + (f" = authors' {best.authors_id}" if best.authors_id else "")
          + f", objective (6) {best.objective:.4g}, {best.solution.regularity}; files in {args.output}")
    return 0


def cmd_check(args):
    from .export.boundary_report import check_json, summary_line
    from .export.result import input_description, space_json
    from .geometry.corners import describe

    check_input_options(args)
    problem = problem_of(args)
    B, s = problem.boundary, problem.settings
    chosen = corners_of(args, B)
    if args.json:
        print(json.dumps(check_json(problem, *chosen, input_description(args.geometry), space_json(problem)), indent=1))
        return
    print(f"{args.geometry}: {B.name or '(no name)'}, {summary_line(problem)}")
    print("\n".join(describe_space(problem, args.default_space)))
    print(describe(B, chosen=chosen))
    print(f"p_max: {B.p_max if B.p_max is not None else '(none: give --p-max to solve)'}; weights of (6): "
          f"{s.weights}; linear start (5): {s.start_weights}")


def cmd_examples(args):
    from pagenum.io.jsonio import loads

    from . import examples

    rows = []
    for name in examples.names():  # the shipped files are checked by the tests; read only what is listed
        if name in examples.DRAWINGS:  # an SVG, CSV or XML drawing: its b is that of the boundary read
            from .geometry.resolve import load_boundary

            info = examples.meta(name)
            rows.append({"name": name, "b": load_boundary(name).b, "p_max": info.get("p_max"),
                         "description": info.get("description", "")})
            continue
        data = loads(examples.path(name).read_text(encoding="utf-8"), name, ParamoptError)
        rows.append({"name": name, "b": len(data["segments"]), "p_max": data.get("p_max"),
                     "description": data.get("paper_name") or data.get("description") or ""})
    if args.json:
        print(json.dumps(rows, indent=1))
        return
    print(f"{'name':<16} {'b':>3} {'p_max':>5}  description")
    for r in rows:
        print(f"{r['name']:<16} {r['b']:>3} {r['p_max'] if r['p_max'] is not None else '-':>5}  {r['description']}")
    print("solve one with: paramopt solve NAME -o OUT")


def cmd_show(args):
    from .export.result import read_result

    res = read_result(args.dir)
    rows = sorted((c for c in res["candidates"] if c["objective"] is not None),
                  key=lambda c: (c["objective"], c["p"], c["pag_id"] or 0))
    best = res["best"] or res["best_uncertified"]
    if args.json:
        keep = ("format", "schema_version", "upgraded_from", "tool", "input", "geometry", "boundary", "spline_space",
                "b", "p_max", "valid_pags", "solved", "pruning", "time_s", "best", "best_uncertified")
        print(json.dumps({**{k: res[k] for k in keep if k in res}, "top": rows[:args.top]}, indent=1))
        return
    space = res["spline_space"]
    pruned = (f" ({res['solved']} solved, {res['pruning']['unsolved']} pruned by proven lower bounds)"
              if res.get("pruning") else "")
    space_text = (f"degree {space['degree']}, {space['control_points_per_side']} control points per side "
                  f"({space['chosen']})" + ("; NURBS patches (segments " + ", ".join(
                      map(str, space["rational"]["segments"])) + " rational)" if space.get("rational") else "")
                  if space else "spline space not recorded")
    tool = res["tool"]
    written = f"{tool['name']} {tool['version']}" if tool["version"] else "an earlier paramopt"
    if res.get("upgraded_from"):
        written += f" (result.json schema version {res['upgraded_from']}, read as {res['schema_version']})"
    print(f"geometry {res['geometry']}: b = {res['b']}, p <= {res['p_max']}, {res['valid_pags']} valid PAGs{pruned}, "
          f"search time {res['time_s']} s; {space_text}; written by {written}")
    if best:
        reg = best["regularity"]
        mark = "best" if res["best"] else "best, NOT certified regular"
        print(f"{mark}: {best['label']}  authors {best['authors_id'] or '-'}  objective {best['objective']:.2f}  "
              f"{reg['status']}  min scaled Jacobian {reg['min_scaled_jacobian']:.3f}  code {best['pag']['code']}")
    print(f"{'PAG':>14} {'authors':>12} {'objective':>11} {'regularity':>19} {'min sJ':>7}")
    for c in rows[:args.top]:
        reg = c["regularity"]
        sj = reg["min_scaled_jacobian"]
        print(f"{'(%d|%d|%s)' % (res['b'], c['p'], c['pag_id'] or '?'):>14} {c['authors_id'] or '-':>12} "
              f"{c['objective']:11.2f} {reg['status']:>19} {float('nan') if sj is None else sj:7.3f}")
    if len(rows) > args.top:
        print(f"... {len(rows) - args.top} more (--top)")


def cmd_plot(args):
    from .export.redraw import redraw

    out = redraw(args.dir, args.output, force=args.force, quantity="det" if args.det else "scaled", dpi=args.dpi)
    print(f"wrote {out}")


def cmd_table1(args):
    from .paper.table1 import write_table1

    print(f"wrote {write_table1(args.out_dir, quiet=args.quiet, force=args.force)}")


def cmd_table2(args):
    from .paper.table2 import write_table2

    print(f"wrote {write_table2(args.out_dir, workers=args.workers, quiet=args.quiet, force=args.force)}")


def build_parser():
    ap, sub = command_parser("paramopt", "Multi-patch parameterization over PAGs (§3). Exit codes: 0 done, "
                                         "2 bad input, 3 no layout certified regular.")
    c = sub.add_parser("solve", help="best certified parameterization over all valid PAGs with p <= p_max",
                       description="Solve every valid PAG with p <= p_max (§3) and write result.json, "
                                   "multipatch.xml, multipatch.vtu and layout.png into the output folder. "
                                   "Exit 3 (files still written, the best uncertified layout marked so) when no "
                                   "layout is certified regular.")
    c.add_argument("geometry", help=GEOMETRY_HELP)
    c.add_argument("--p-max", type=positive, default=None,
                   help="largest number of patches, >= 1 (default: the geometry's p_max; required where it names none)")
    c.add_argument("--weights", default=None,
                   help="weights of (6), e.g. area=2,orthogonality=0.1 (names length, uniformity, orthogonality, "
                        "skewness, area, or l, u, o, s, a): the names given replace the geometry's values, the "
                        "others keep them (the paper's weights where the geometry names none); the weights used "
                        "are printed")
    add_workers(c, "worker processes (default 1); the result is the same for every number")
    add_search_options(c)
    c.add_argument("--steps", type=bounded_int(0), default=None,
                   help="at most this many undamped Gauss-Newton steps (25: the authors' scheme); "
                        "default: the damped solver")
    c.add_argument("--no-times", action="store_true", help="write null times (byte-identical reruns)")
    c.add_argument("-o", "--output", required=True, help="output folder (new, or replaced with --force)")
    c.add_argument("--force", action="store_true",
                   help="replace an output folder that paramopt wrote, as a whole (never a folder of other files)")
    add_space_options(c)
    add_input_options(c)
    c.set_defaults(func=cmd_solve)
    c = sub.add_parser("check", help="read and check a geometry, and describe it (no solve)")
    c.add_argument("geometry", help=GEOMETRY_HELP)
    add_space_options(c)
    add_input_options(c)
    c.add_argument("--json", action="store_true", help="print the boundary as read as JSON (units, area, bbox, "
                   "segments with their origin and fit error, corners with angle and class, the spline space; "
                   "schema paramopt/schemas/check.schema.json)")
    c.set_defaults(func=cmd_check)
    c = sub.add_parser("show", help="summary of a solve folder")
    c.add_argument("dir", help="a folder written by 'paramopt solve'")
    c.add_argument("--top", type=positive, default=15, help="how many candidates to list (default 15)")
    c.add_argument("--json", action="store_true", help="print the summary as JSON (the fields of result.json)")
    c.set_defaults(func=cmd_show)
    c = sub.add_parser("plot", help="redraw the picture of a solve folder from result.json and multipatch.xml")
    c.add_argument("dir", help="a folder written by 'paramopt solve'")
    c.add_argument("-o", "--output", default=None, help="the PNG to write (default DIR/layout.png, with --force)")
    c.add_argument("--force", action="store_true", help="replace an existing picture that paramopt drew")
    c.add_argument("--det", action="store_true",
                   help="shade det J (robust range: 1st to 99th percentile) instead of the scaled Jacobian")
    c.add_argument("--dpi", type=bounded_int(10, 1000), default=110, help="resolution (default 110)")
    c.set_defaults(func=cmd_plot)
    c = sub.add_parser("examples", help="list the example domains shipped with the package")
    c.add_argument("--json", action="store_true", help="print the list as JSON")
    c.set_defaults(func=cmd_examples)
    c = sub.add_parser("table1", help="regenerate tables/table1.md (Table 1 of the paper)")
    c.add_argument("--out-dir", default="tables", help="folder of the tables (default tables)")
    c.add_argument("--force", action="store_true", help=TABLE_FORCE)
    c.set_defaults(func=cmd_table1)
    c = sub.add_parser("table2", help="regenerate tables/table2.md (Table 2 of the paper)")
    c.add_argument("--out-dir", default="tables", help="folder of the tables (default tables)")
    add_workers(c, "worker processes (default 1)")
    c.add_argument("--force", action="store_true", help=TABLE_FORCE)
    c.set_defaults(func=cmd_table2)
    return ap


def main(argv=None):
    return run_cli("paramopt", build_parser(), argv, domain_errors=(PagError, ParamoptError))


if __name__ == "__main__":
    sys.exit(main())
