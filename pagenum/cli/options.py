"""The option types and option groups that the commands share (``pagenum`` and ``paramopt``).

The types check a whole number at parse time (one line, exit code 2, before any
work): :func:`bounded_int` and the ranges every command uses, defined once
(:data:`WHOLE`, :data:`POSITIVE`, :data:`NON_NEGATIVE`).  The groups add the
options several commands take, with one help text each: the cell ``B P``
(:func:`add_cell`), ``--workers`` (:func:`add_workers`, bounded by
:func:`pagenum.cli.run.check_workers`), ``--force`` for one output
(:func:`add_force`) and ``--out-dir`` + ``--force`` of a table command
(:func:`add_table_outputs`).  :func:`set_command` makes a function the command of
a sub-parser: it is called with the parsed values as keyword arguments
(:func:`pagenum.cli.run.dispatch`).
"""
from __future__ import annotations

import argparse

from ..processes import MAX_WORKERS

WORKERS_PER_CORE = 4  # --workers above this many times the cores needs --workers-unsafe
TABLE_FORCE = ("a table's own file is rewritten without it; a file of another origin is never replaced (accepted "
               "for old command lines)")


def bounded_int(low=None, high=None, what="a whole number"):
    """An argparse type: a whole number in ``[low, high]``."""
    from ..io.limits import MAX_INT_DIGITS, excerpt

    def parse(text):
        span = (f"at most {MAX_INT_DIGITS} digits" if low is None and high is None else f">= {low}"
                if high is None else f"<= {high}" if low is None else f"in {low}..{high}")
        digits = text.strip().lstrip("+-")
        if not digits.isdigit() or not digits.isascii():
            raise argparse.ArgumentTypeError(f"{excerpt(text)} is not {what}")
        if len(digits) > MAX_INT_DIGITS:
            raise argparse.ArgumentTypeError(f"{excerpt(text)} is out of range: need {span}")
        value = int(text)
        if (low is not None and value < low) or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"{value} is out of range: need {span}")
        return value
    parse.__name__ = "int"
    return parse


WHOLE = bounded_int()  # any whole number (the command checks its meaning, e.g. an even b)
POSITIVE = bounded_int(1, what="a whole number >= 1")
NON_NEGATIVE = bounded_int(0, what="a whole number >= 0")


def set_command(c, function):
    """Make ``function`` the command of the sub-parser ``c``: it gets the parsed
    values as keyword arguments (the sub-parser's options by their ``dest``, and
    ``quiet`` / ``debug`` where it names them)."""
    c.set_defaults(command_function=function)


def add_cell(c):
    """The positional ``B P`` of a cell (checked by :func:`pagenum.model.cells.check_cell`)."""
    c.add_argument("b", type=WHOLE, help="number of boundary segments (even, >= 2)")
    c.add_argument("p", type=WHOLE, help="number of patches (>= 1)")


def add_workers(c, help="worker processes (default 1); the output is the same for every number"):
    """``--workers N`` and ``--workers-unsafe`` on the sub-parser ``c``."""
    c.add_argument("--workers", type=POSITIVE, default=1, help=help)
    c.add_argument("--workers-unsafe", action="store_true",
                   help=f"allow --workers above {WORKERS_PER_CORE} x the cores of this machine, up to {MAX_WORKERS} "
                        "(the hard limit, never exceeded)")


def add_force(c, what="output"):
    """``--force``: replace an existing ``what`` that the tools wrote."""
    c.add_argument("--force", action="store_true", help=f"replace an existing {what} that pagtoolkit wrote (never "
                                                        "anything else)")


def add_json(c, what="the result"):
    """``--json`` (the command gets ``as_json``): print ``what`` as JSON instead."""
    c.add_argument("--json", dest="as_json", action="store_true", help=f"print {what} as JSON instead")


def add_table_outputs(c):
    """``--out-dir`` (default ``tables``) and ``--force`` of a command that regenerates tables."""
    c.add_argument("--out-dir", default="tables", help="folder of the tables (default tables)")
    c.add_argument("--force", action="store_true", help=TABLE_FORCE)
