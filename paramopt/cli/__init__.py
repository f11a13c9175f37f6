"""The command line ``paramopt`` (multi-patch parameterization over PAGs, §3).

=============================================  ============================================================
``paramopt solve GEOMETRY -o DIR``             the best certified parameterization over every valid PAG with
                                               p <= p_max: ``result.json``, ``multipatch.xml``,
                                               ``multipatch.vtu``, ``layout.png``
``paramopt check GEOMETRY [--json]``           the boundary as read, its corners and spline space (no solve)
``paramopt show DIR [--top] [--json]``         the summary of a solve folder
``paramopt plot DIR [-o PNG]``                 the picture of a solve folder redrawn
``paramopt examples [--json]``                 the example domains shipped with the package
``paramopt table1``                            ``tables/table1.md`` (Table 1 of the paper)
``paramopt table2``                            ``tables/table2.md`` (Table 2 of the paper)
=============================================  ============================================================

``solve`` is in :mod:`paramopt.cli.solve`, ``check``, ``show``, ``plot`` and
``examples`` in :mod:`paramopt.cli.report`, ``table1`` and ``table2`` in
:mod:`paramopt.cli.tables`.  The option groups are modules of their own:
the geometry and how to read it (:mod:`paramopt.cli.inputs`), the patches'
spline space (:mod:`paramopt.cli.space`), the search (:mod:`paramopt.cli.search_options`),
``--weights`` (:mod:`paramopt.cli.weights`); the problem they describe is
:func:`paramopt.cli.problem_options.problem_and_default_space`'s.  The option types shared with
``pagenum`` are in :mod:`pagenum.cli.options`.

Exit codes: 0 done; 2 bad input (one line naming the problem, no files;
:mod:`pagenum.cli.run`); 3 no layout certified regular (the best uncertified
one is written and marked so).  Every command is a function of the parsed
values (``cmd_*`` of its module), called by :func:`pagenum.cli.run.dispatch`.
The heavy modules are imported inside the commands, so ``--help`` is fast.
"""
from __future__ import annotations

from pagenum.cli.run import command_parser, run_cli
from pagenum.errors import PagError

from ..errors import ParamoptError
from . import report, solve, tables

COMMANDS = ("solve", "check", "show", "plot", "examples", "table1", "table2")  # the order of ``paramopt --help``


def build_parser():
    """The parser of ``paramopt`` with every command of :data:`COMMANDS`."""
    ap, sub = command_parser("paramopt", "Multi-patch parameterization over PAGs (§3). Exit codes: 0 done, "
                                         "2 bad input, 3 no layout certified regular.")
    adders = {**solve.PARSERS, **report.PARSERS, **tables.PARSERS}
    for name in COMMANDS:
        adders[name](sub)
    return ap


def main(argv=None):
    """Run ``paramopt`` on ``argv`` (default: the command line); returns the exit code."""
    return run_cli("paramopt", build_parser(), argv, domain_errors=(PagError, ParamoptError))
