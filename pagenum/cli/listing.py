"""How large a listing the commands start: every PAG of a cell is built one by one
(generator G or T, §2.2 and Appendix A.2), so ``count --method G|T``, ``catalog``
and ``table`` check the cells first.

A cell past :data:`P_LIMIT` patches is refused; a listing of more than
:data:`LISTING_LIMIT` PAGs (the exact count, :func:`pagenum.count`, before
anything is listed) is refused with its estimated time unless ``--yes``; a
listing shows a progress bar of PAGs with the total.
"""
from __future__ import annotations

import os

from ..errors import UsageError
from ..model.cells import check_cell

P_LIMIT = 14  # cells beyond this many patches are out of reach of a listing
LISTING_LIMIT = 1_000_000  # larger listings need --yes
FORMULA_LIMIT = 60.0  # seconds: a counting-formula run estimated longer needs --yes (a listing at the limit: ~67 s)
RATE = {"G": 15_000, "T": 300}  # PAGs listed a second on one core, measured (bench/enumerate.py)


def duration(seconds):
    """``seconds`` in the unit a reader takes in at a glance (s, min, h, days, years)."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    if seconds < 3 * 86400:
        return f"{seconds / 3600:.1f} h"
    if seconds < 3e7:
        return f"{seconds / 86400:.0f} days"
    return f"{seconds / 3.15e7:.2g} years"


def announce_formula(eta, yes, what, how):
    """A counting-formula run estimated at ``eta`` seconds (from b and p: ``how`` names the recursion and its
    benchmark) above :data:`FORMULA_LIMIT` is refused with its estimate unless ``yes``."""
    if eta > FORMULA_LIMIT and not yes:
        raise UsageError(f"{what} takes about {duration(eta)} with {how} on one core; add --yes to go ahead")


def check_stats(stats, method):
    """``--stats`` reports generator G's search: only with ``--method G``."""
    if stats and method != "G":
        raise UsageError(f"--stats reports generator G's search: add --method G (not {method})")


def check_listable(b, p):
    """A cell ``(b, p)`` that exists and is small enough to list (at most :data:`P_LIMIT` patches)."""
    check_cell(b, p)
    if p > P_LIMIT:
        raise UsageError(f"p = {p} is too large to list (limit {P_LIMIT}); choose a smaller p")


def announce(cells, yes, what, method="G", workers=1, catalog=False):
    """The number of PAGs a listing of ``cells`` emits (the exact count, from
    :func:`pagenum.count`, before anything is listed); above
    :data:`LISTING_LIMIT` it refuses, with the estimated time (and size of a
    catalog file), unless ``yes``."""
    from .. import count

    total = sum(count(b, p) for b, p in cells)
    if total > LISTING_LIMIT and not yes:
        eta = duration(total / RATE[method] / max(1, min(workers, os.cpu_count() or 1)))
        disk = ""
        if catalog:
            size = sum(count(b, p) * (60 + 6 * b + 40 * p) for b, p in cells)
            disk = f", and the catalog file about {size / 1e9:.1f} GB" if size >= 1e8 else f", and about " \
                   f"{size / 1e6:.0f} MB"
        raise UsageError(f"{what} lists {total:,} PAGs (the exact count): about {eta} with generator {method} "
                         f"on {workers} worker{'s' if workers > 1 else ''}{disk}; add --yes to go ahead")
    return total


def progress(desc, disable, total=None):
    """The progress bar of a listing (tqdm, counting PAGs; ``disable`` with ``-q``)."""
    from tqdm import tqdm

    return tqdm(desc=desc, unit=" PAG", total=total, disable=disable, leave=False, mininterval=0.5)


def add_stats(c):
    """``--stats``: report generator G's search on stderr (:func:`search_counter`)."""
    c.add_argument("--stats", action="store_true",
                   help="print one line on stderr: the branches generator G entered, the dead ones (no PAG below), "
                        "their share, the PAGs and the seconds (the output is unchanged)")


class search_counter:
    """``with search_counter(wanted) as stats:`` a
    :class:`~pagenum.generators.search_stats.SearchStats` for the listing (None unless
    ``wanted``), timed, and its line printed on stderr when the listing has finished."""

    def __init__(self, wanted, what="generator G"):
        self.wanted, self.what = wanted, what

    def __enter__(self):
        import time

        from ..generators.search_stats import SearchStats

        self.t0 = time.perf_counter()
        self.stats = SearchStats() if self.wanted else None
        return self.stats

    def __exit__(self, kind, *_):
        import sys
        import time

        if self.stats is not None and kind is None:
            self.stats.seconds = time.perf_counter() - self.t0
            print(self.stats.line(self.what), file=sys.stderr)


def add_yes(c, help=None):
    """``--yes``: go ahead with a listing above :data:`LISTING_LIMIT` (``help``: where it allows more)."""
    c.add_argument("--yes", action="store_true",
                   help=help or f"go ahead with a listing of more than {LISTING_LIMIT:,} PAGs (refused otherwise, "
                                "with an estimate of its time)")
