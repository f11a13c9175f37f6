"""The command line ``pagenum`` (exact enumeration of PAGs, §2.2 and Appendix A).

=============================================  ============================================================
``pagenum count B P [--method] [--pattern]``   the number of PAGs of a cell
``pagenum catalog B P -o FILE``                the catalog of cells (b, p_min..p) as JSON Lines
``pagenum show FILE ID [--png]``               one PAG of a catalog, as text and drawn
``pagenum verify FILE``                        a catalog checked completely, .jsonl or G+Smo .xml
``pagenum convert INPUT OUTPUT``               G+Smo XML <-> JSON Lines
``pagenum export CATALOG FORMAT -o OUT``       GraphML, GML, planar_code or layout JSON
``pagenum table``                              ``tables/table_a3.{md,csv}``, Table A.3 corrected
``pagenum fewest``                             ``tables/fewest_patches.md``
``pagenum diagonals``                          ``tables/diagonals.{md,csv}``
``pagenum random B P [--seed] [--count]``      uniform random PAGs of a cell, without listing it
``pagenum counts``                             ``tables/counts_large.{md,csv}``
``pagenum asymptotics``                        ``tables/asymptotics.md``
``pagenum symmetry``                           ``tables/table_a3_symmetry.{md,csv}``
``pagenum definitions``                        ``tables/definitions.{md,csv}``
=============================================  ============================================================

``count`` and ``random`` are in :mod:`pagenum.cli.count`, ``catalog`` ..
``export`` in :mod:`pagenum.cli.catalogs`, the commands that regenerate
``tables/`` in :mod:`pagenum.cli.tables`, ``--pattern`` in :mod:`pagenum.cli.pattern`.

Bad input (odd ``b``, ``b < 2``, ``p < 1``, a missing or damaged file, an
option out of range) gets a one-line message naming the problem and exit code
2, and no output file; outputs are checked before any work and never
overwritten without ``--force`` (:mod:`pagenum.cli.run`,
:mod:`pagenum.io.outputs`).  The shared option types are in
:mod:`pagenum.cli.options`, the limits of a listing in :mod:`pagenum.cli.listing`.
Every command is a function of the parsed values (``cmd_*`` of its module),
called by :func:`pagenum.cli.run.dispatch`.
"""
from __future__ import annotations

from . import catalogs, count, tables
from .run import command_parser, run_cli

COMMANDS = ("count", "catalog", "show", "verify", "convert", "export", "table", "fewest", "diagonals", "random",
            "counts", "asymptotics", "symmetry", "definitions")  # the order of ``pagenum --help``


def build_parser():
    """The parser of ``pagenum`` with every command of :data:`COMMANDS`."""
    ap, sub = command_parser("pagenum", "Exact enumeration of patch adjacency graphs (PAGs).")
    adders = {**count.PARSERS, **catalogs.PARSERS, **tables.PARSERS}
    for name in COMMANDS:
        adders[name](sub)
    return ap


def main(argv=None):
    """Run ``pagenum`` on ``argv`` (default: the command line); returns the exit code."""
    return run_cli("pagenum", build_parser(), argv)

