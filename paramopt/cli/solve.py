"""``paramopt solve GEOMETRY -o DIR``: the best certified parameterization over every valid PAG with
p <= p_max (§3), and the files it writes.

The options are checked before any work (the search's combinations by
:func:`paramopt.cli.search_options.search_request`, the inputs and the space by
:class:`~paramopt.cli.inputs.InputOptions`, the output folder by
:func:`pagenum.io.outputs.check_folder`).  ``DIR/result.json``,
``DIR/multipatch.xml`` (G+Smo), ``DIR/multipatch.vtu`` (ParaView) and
``DIR/layout.png`` are written into a temporary folder beside ``DIR`` and
moved into ``DIR`` only when all of them are complete.  Exit code 3
(:data:`EXIT_NOT_CERTIFIED`) when no layout is certified regular: the best
uncertified one is written and marked so.
"""
from __future__ import annotations

import sys

from pagenum.cli.options import NON_NEGATIVE, POSITIVE, add_force, add_workers, set_command

from ..geometry.units import lengths_note
from ..solver.settings import SCHEMES
from .inputs import InputOptions, add_geometry, add_input_options
from .problem_options import describe_space, problem_and_default_space
from .search_options import add_search_options, search_request
from .space import add_space_options
from .weights import add_weights, merged_weights, parse_weights

EXIT_NOT_CERTIFIED = 3


def cmd_solve(geometry, *, p_max, weights, workers, prune, screen, anytime, local_search, shards, scheduler, scheme,
              steps, no_times, output, force, quiet, **input_options):
    """``paramopt solve``: search, write the folder, print the best PAG (exit 0) or why none is certified (3)."""
    from pagenum.io.outputs import check_folder, output_folder

    inputs = InputOptions.of(geometry, **input_options)
    given = parse_weights(weights) if weights else {}
    files = inputs.files()
    method, execution, budget = search_request(prune=prune, screen=screen, anytime=anytime,
                                               local_search=local_search, workers=workers, shards=shards,
                                               scheduler=scheduler)
    inputs.check()
    inputs.space.given()  # the space options, as 'check' does
    check_folder(output, force, files)  # before any work
    from pagenum.model.corner_pattern import CornerPattern

    from ..layout_search.options import SearchOptions
    from ..layout_search.search import search

    problem, (flags, sources) = prepared_problem(inputs, scheme_of(scheme, steps), given, quiet)
    result = search(problem, p_max, method=method, execution=execution, budget=budget, progress=not quiet,
                    options=SearchOptions(corners=CornerPattern(flags)))
    with output_folder(output, force, files, command="paramopt solve") as tmp:
        write_outputs(tmp, result, geometry, sources, times=not no_times,
                      title=problem.boundary.name or geometry)
    return reported(result, output, times=not no_times)


def scheme_of(scheme, steps):
    """The solver settings ``{scheme, steps}`` of ``--scheme`` and ``--steps`` (§3.3): damped by default,
    ``--steps N`` alone the undamped scheme (as in earlier versions); ``--scheme damped --steps N`` is refused
    by the settings (steps count undamped steps)."""
    if scheme is None:
        scheme = "damped" if steps is None else "undamped"
    return {"scheme": scheme, "steps": steps}


def prepared_problem(inputs, scheme, given, quiet):
    """``(problem, (corner flags, their sources))`` of the options, with the weights ``given`` on top of
    the geometry's; unless ``quiet``, three lines saying what will be solved."""
    from ..geometry.corners import describe
    from ..solver.problem import Problem

    problem, default_space = problem_and_default_space(inputs, **scheme)
    if given:
        problem = Problem.of(problem, problem.settings.but(
            weights=merged_weights(problem.settings.weights, given)))
    B, s = problem.boundary, problem.settings
    chosen = inputs.corners_of(B)
    if not quiet:
        print(f"{B.name or inputs.geometry}: b = {B.b}, {lengths_note(B.meta.get('units'))}; weights of (6): {s.weights}; linear start (5): "
              f"{s.start_weights}; {s.scheme_text}", flush=True)
        print("\n".join(describe_space(problem, default_space)), flush=True)
        print(f"non-convex corners: {', '.join(str(k + 1) for k, f in enumerate(chosen[0]) if f) or 'none'}; "
              + describe(B, chosen=chosen).splitlines()[-1], flush=True)
    return problem, chosen


def write_outputs(folder, result, geometry, corner_sources, *, times, title):
    """``result.json`` and, where a layout was solved, the best one (or the best uncertified one, marked so)
    as ``multipatch.xml``, ``multipatch.vtu`` and ``layout.png`` (titled ``title``) into ``folder``."""
    from ..io.gismo_multipatch import write_multipatch_xml
    from ..io.result_json import write_result_json
    from ..io.vtk import write_vtu
    from ..pictures.plot import save_layout_png

    shown = result.best or result.best_uncertified
    write_result_json(folder / "result.json", result, times=times, given=geometry, corner_sources=corner_sources)
    if shown is not None:
        mp = shown.solution.multipatch
        write_multipatch_xml(folder / "multipatch.xml", mp)
        write_vtu(folder / "multipatch.vtu", mp)
        mark = "best PAG" if shown is result.best else f"NOT certified regular ({shown.solution.regularity}):"
        save_layout_png(folder / "layout.png", shown.solution, pag=shown.pag, title=f"{title}: {mark} {shown.label}")


def reported(result, output, times=True):
    """Print the outcome of the search (files in ``output``; ``times``: the local search's seconds too); the
    exit code."""
    best = result.best
    if best is None:
        shown = result.best_uncertified
        what = (f"the files show the best uncertified layout {shown.label} ({shown.solution.regularity}, "
                f"objective (6) {shown.objective:.4g})" if shown else "no layout could be solved")
        searched = (f"{result.solved} PAGs solved by the local search ({result.status})"
                    if result.method == "local" else f"{result.valid_pags} valid PAGs")
        print(f"{searched}, none certified regular; {what}; files in {output}", file=sys.stderr)
        return EXIT_NOT_CERTIFIED
    if result.method == "local":
        print(f"{result.summary(times)}; files in {output}")
        return 0
    pruned = (f" ({result.solved} solved, the other {result.pruning.unsolved} pruned by their proven lower bounds)"
              if result.pruning is not None else "")
    print(f"best of {result.valid_pags} valid PAGs{pruned}: {best.label}"
          + (f" = authors' {best.authors_id}" if best.authors_id else "")
          + f", objective (6) {best.objective:.4g} ({lengths_note(result.problem.boundary.meta.get('units'))}), "
          f"{best.solution.regularity}{layout_bound_text(result)}; files in {output}")
    return 0


def layout_bound_text(result) -> str:
    """How far the best's (6) can be from its layout's optimum, proven (:attr:`SearchResult.layout_bound`)."""
    bound = result.layout_bound
    return "" if bound is None else ", " + bound_words(bound.gap_relative, bound.at_solved_map)


def bound_words(gap, at_solved_map) -> str:
    """``its layout's optimum is at most X % lower (proven)``, or that it is the optimum (to the gap)."""
    if at_solved_map and gap < 1e-6:
        return f"the optimum of its layout (proven to {max(gap, 0.0):.0e} of (6))"
    return f"its layout's optimum is at most {100 * gap:.1f} % lower (proven)"


def add_solve(sub):
    c = sub.add_parser("solve", help="best certified parameterization over all valid PAGs with p <= p_max",
                       description="Solve every valid PAG with p <= p_max (§3) and write result.json, "
                                   "multipatch.xml, multipatch.vtu and layout.png into the output folder. "
                                   "Exit 3 (files still written, the best uncertified layout marked so) when no "
                                   "layout is certified regular.")
    add_geometry(c)
    c.add_argument("--p-max", type=POSITIVE, default=None,
                   help="largest number of patches, >= 1 (default: the geometry's p_max; required where it names none)")
    add_weights(c)
    add_workers(c, "worker processes (default 1); the result is the same for every number")
    add_search_options(c)
    c.add_argument("--scheme", choices=SCHEMES, default=None,
                   help="the Gauss-Newton scheme for (6) (section 3.3): damped (default: a line search until the "
                        "convergence test) or undamped (the authors': at most --steps steps, default 25)")
    c.add_argument("--steps", type=NON_NEGATIVE, default=None,
                   help="at most this many undamped Gauss-Newton steps (25: the authors' scheme); alone it "
                        "selects --scheme undamped")
    c.add_argument("--no-times", action="store_true", help="write null times (byte-identical reruns)")
    c.add_argument("-o", "--output", required=True, help="output folder (new, or replaced with --force)")
    add_force(c, "output folder (as a whole)")
    add_space_options(c)
    add_input_options(c)
    set_command(c, cmd_solve)


PARSERS = {"solve": add_solve}
