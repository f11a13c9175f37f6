"""The commands that solve nothing: ``paramopt check GEOMETRY`` (the boundary as read, its corners of
condition (2) and the patches' spline space), ``paramopt examples`` (the shipped domains),
``paramopt show DIR`` (a solve folder's summary) and ``paramopt plot DIR`` (its picture redrawn).
"""
from __future__ import annotations

import json

from pagenum.cli.options import POSITIVE, add_force, add_json, bounded_int, set_command

from ..errors import ParamoptError
from ..geometry.units import lengths_note
from .inputs import InputOptions, add_geometry, add_input_options
from .problem_options import describe_space, problem_and_default_space
from .space import add_space_options

SHOWN_FIELDS = ("format", "schema_version", "upgraded_from", "tool", "input", "geometry", "boundary", "spline_space",
                "b", "p_max", "valid_pags", "solved", "pruning", "time_s", "best", "best_uncertified")
"""The fields of result.json that ``paramopt show --json`` prints (with the ``top`` candidates)."""


def cmd_check(geometry, *, as_json, **input_options):
    """``paramopt check``: the boundary, its corners and its space, as text or JSON."""
    from ..io.check_json import check_json, summary_line, valid_line
    from ..io.result_json import input_description, space_json
    from ..geometry.corners import describe

    inputs = InputOptions.of(geometry, **input_options)
    inputs.check()
    problem, default_space = problem_and_default_space(inputs)
    B, s = problem.boundary, problem.settings
    chosen = inputs.corners_of(B)
    if as_json:
        print(json.dumps(check_json(problem, *chosen, input_description(geometry), space_json(problem)), indent=1))
        return
    print(f"{geometry}: {B.name or '(no name)'}, {summary_line(problem)}")
    print("\n".join(describe_space(problem, default_space)))
    print(describe(B, chosen=chosen))
    print(f"p_max: {B.p_max if B.p_max is not None else '(none: give --p-max to solve)'}; weights of (6): "
          f"{s.weights}; linear start (5): {s.start_weights}")
    line = valid_line(B.b, B.p_max, chosen[0])
    if line:
        print(line)


def example_rows():
    """``{name, b, p_max, description}`` of every shipped example."""
    from pagenum.io.jsonio import loads

    from .. import examples

    rows = []
    for name in examples.names():  # the shipped files are checked by the tests; read only what is listed
        if name in examples.DRAWINGS:  # an SVG, CSV or XML drawing: its b is that of the boundary read
            from ..geometry.resolve import load_boundary

            info = examples.meta(name)
            rows.append({"name": name, "b": load_boundary(name).b, "p_max": info.get("p_max"),
                         "description": info.get("description", "")})
            continue
        data = loads(examples.path(name).read_text(encoding="utf-8"), name, ParamoptError)
        rows.append({"name": name, "b": len(data["segments"]), "p_max": data.get("p_max"),
                     "description": data.get("paper_name") or data.get("description") or ""})
    return rows


def cmd_examples(*, as_json):
    """``paramopt examples``: the shipped domains, as a table or JSON."""
    rows = example_rows()
    if as_json:
        print(json.dumps(rows, indent=1))
        return
    print(f"{'name':<16} {'b':>3} {'p_max':>5}  description")
    for r in rows:
        print(f"{r['name']:<16} {r['b']:>3} {r['p_max'] if r['p_max'] is not None else '-':>5}  {r['description']}")
    print("solve one with: paramopt solve NAME -o OUT")


def cmd_show(folder, *, top, as_json):
    """``paramopt show``: the search, the best layout and the ``top`` candidates of a solve folder."""
    from ..io.result_json import read_result

    res = read_result(folder)
    rows = sorted((c for c in res["candidates"] if c["objective"] is not None),
                  key=lambda c: (c["objective"], c["p"], c["pag_id"] or 0))
    best = res["best"] or res["best_uncertified"]
    if as_json:
        print(json.dumps({**{k: res[k] for k in SHOWN_FIELDS if k in res}, "top": rows[:top]}, indent=1))
        return
    unit = (res.get("boundary") or {}).get("units")
    print(f"geometry {res['geometry']}: b = {res['b']}, p <= {res['p_max']}, {res['valid_pags']} valid PAGs"
          f"{pruned_text(res)}, search time {res['time_s']} s; {lengths_note(unit)}; {space_text(res['spline_space'])}; "
          f"written by {written_by(res)}")
    if best:
        reg = best["regularity"]
        mark = "best" if res["best"] else "best, NOT certified regular"
        print(f"{mark}: {best['label']}  authors {best['authors_id'] or '-'}  objective {best['objective']:.2f}  "
              f"{reg['status']}  min scaled Jacobian {reg['min_scaled_jacobian']:.3f}  code {best['pag']['code']}")
        bound = best.get("layout_bound")
        if bound:
            from .solve import bound_words

            print(f"  (6) >= {bound['lower_bound']:.6g} for every map with this layout: "
                  f"{bound_words(bound['gap_relative'], bound['at_solved_map'])}")
    print(f"{'PAG':>14} {'authors':>12} {'objective':>11} {'regularity':>19} {'min sJ':>7}")
    for c in rows[:top]:
        reg = c["regularity"]
        sj = reg["min_scaled_jacobian"]
        print(f"{'(%d|%d|%s)' % (res['b'], c['p'], c['pag_id'] or '?'):>14} {c['authors_id'] or '-':>12} "
              f"{c['objective']:11.2f} {reg['status']:>19} {float('nan') if sj is None else sj:7.3f}")
    if len(rows) > top:
        print(f"... {len(rows) - top} more (--top)")


def pruned_text(res):
    """`` (N solved, M pruned ...)`` where the search pruned, else empty."""
    return (f" ({res['solved']} solved, {res['pruning']['unsolved']} pruned by proven lower bounds)"
            if res.get("pruning") else "")


def space_text(space):
    """The patches' spline space of a result.json, in a few words."""
    if not space:
        return "spline space not recorded"
    rational = ("; NURBS patches (segments " + ", ".join(map(str, space["rational"]["segments"])) + " rational)"
                if space.get("rational") else "")
    return (f"degree {space['degree']}, {space['control_points_per_side']} control points per side "
            f"({space['chosen']})" + rational)


def written_by(res):
    """Which tool and version wrote a result.json (and the schema it was upgraded from)."""
    tool = res["tool"]
    written = f"{tool['name']} {tool['version']}" if tool["version"] else "an earlier paramopt"
    if res.get("upgraded_from"):
        written += f" (result.json schema version {res['upgraded_from']}, read as {res['schema_version']})"
    return written


def cmd_plot(folder, *, output, force, det, dpi):
    """``paramopt plot``: the picture of a solve folder redrawn from its files."""
    from ..pictures.redraw import redraw

    out = redraw(folder, output, force=force, quantity="det" if det else "scaled", dpi=dpi)
    print(f"wrote {out}")


def add_check(sub):
    c = sub.add_parser("check", help="read and check a geometry, and describe it (no solve)")
    add_geometry(c)
    add_space_options(c)
    add_input_options(c)
    add_json(c, "the boundary as read (units, area, bbox, segments with their origin and fit error, corners "
                "with angle and class, the spline space; schema paramopt/schemas/check.schema.json)")
    set_command(c, cmd_check)


def add_show(sub):
    c = sub.add_parser("show", help="summary of a solve folder")
    add_folder(c)
    c.add_argument("--top", type=POSITIVE, default=15, help="how many candidates to list (default 15)")
    add_json(c, "the summary (the fields of result.json)")
    set_command(c, cmd_show)


def add_plot(sub):
    c = sub.add_parser("plot", help="redraw the picture of a solve folder from result.json and multipatch.xml")
    add_folder(c)
    c.add_argument("-o", "--output", default=None, help="the PNG to write (default DIR/layout.png, with --force)")
    add_force(c, "picture")
    c.add_argument("--det", action="store_true",
                   help="shade det J (robust range: 1st to 99th percentile) instead of the scaled Jacobian")
    c.add_argument("--dpi", type=bounded_int(10, 1000), default=110, help="resolution (default 110)")
    set_command(c, cmd_plot)


def add_folder(c):
    """The positional ``dir``: a solve folder (the command gets it as ``folder``)."""
    c.add_argument("folder", metavar="dir", help="a folder written by 'paramopt solve'")


def add_examples(sub):
    c = sub.add_parser("examples", help="list the example domains shipped with the package")
    add_json(c, "the list")
    set_command(c, cmd_examples)


PARSERS = {"check": add_check, "show": add_show, "plot": add_plot, "examples": add_examples}
