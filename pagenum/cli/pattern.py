"""The ``--pattern`` option of ``pagenum count`` and ``pagenum catalog``: only the
PAGs valid for a corner pattern (condition (2) of §3): counted without listing by
the ear recursion (``--method formula``, the default, :mod:`pagenum.theory.valid_counting`), or listed by
generator G under the pattern (:mod:`pagenum.generators.pattern_rules`), so no
invalid PAG is built.

A catalog of the valid PAGs keeps each one's id in the FULL cell (its 1-based
catalog position, from :func:`pagenum.generators.canonical_growth.iter_ranked_codes`) and
records the pattern in its header (:mod:`pagenum.io.catalog`).
"""
from __future__ import annotations

import json

from ..errors import UsageError
from .listing import announce_formula, check_listable, check_stats, progress, search_counter


def add_pattern(c, what):
    """Add ``--pattern`` to the sub-parser ``c``."""
    c.add_argument("--pattern", metavar="NC...", default=None,
                   help=f"a corner pattern, one letter per corner (N non-convex, C convex; letter k is the corner "
                        f"between segments k and k+1): {what} (condition (2))")


def parse_pattern(text, b):
    """The corner pattern ``text`` of ``--pattern``, checked for ``b`` corners (None if not given)."""
    if text is None:
        return None
    from ..model.corner_pattern import CornerPattern

    return CornerPattern.parse(text, b)


def print_valid_count(b, p, pattern, *, method, workers, as_json, quiet, yes=False, stats=False):
    """``pagenum count B P --pattern NC...``: the count is the last line (or one JSON object).
    ``method`` formula: the ear recursion, nothing listed
    (:func:`pagenum.theory.valid_counting.count_valid_cell`; a run estimated above
    :data:`pagenum.cli.listing.FORMULA_LIMIT` seconds needs ``yes``); G: every valid PAG listed by
    generator G under the pattern, ``stats``: its search reported on stderr
    (:func:`pagenum.cli.listing.search_counter`)."""
    if method == "T":
        raise UsageError("--pattern counts with the formula or generator G under the pattern; leave out --method T")
    check_stats(stats, method)
    if method == "formula":
        from ..model.cells import check_cell
        from ..theory.valid_counting import count_valid_cell, estimated_seconds

        check_cell(b, p)
        announce_formula(estimated_seconds(b, p), yes, f"'pagenum count {b} {p} --pattern ...'",
                         "the ear recursion (an upper estimate from b and p: bench/valid_count.py)")
        n = count_valid_cell(b, p, pattern)
        how = "the ear recursion, no listing"
    else:
        from ..generators.parallel_listing import iter_codes_sharded
        from ..theory.valid_counting import count_valid_cell, quick

        check_listable(b, p)
        total = count_valid_cell(b, p, pattern) if quick(b, p) else None  # the bar's total, from the ear recursion
        with search_counter(stats, f"generator G on ({b}, {p}) under {pattern}") as counted, \
                progress(f"G b={b} p={p} {pattern}", quiet, total) as bar:
            n = sum(1 for _ in iter_codes_sharded(b, p, workers, progress=bar.update, pattern=pattern,
                                                  stats=counted))
        how = "generator G under the pattern, condition (2) during the construction"
    if as_json:
        print(json.dumps({"b": b, "p": p, "count": n, "method": method, "pattern": str(pattern)}))
        return
    print(f"PAGs with b = {b} boundary segments and p = {p} patches valid for the corner pattern "
          f"{pattern} ({how}):")
    print(n)


def valid_ids(b, p, pattern, workers, update, stats=None, encode=None):
    """``(full-cell id, code)`` of the PAGs of ``(b, p)`` valid for ``pattern``, in
    catalog order; ``update`` advances a bar by the full-cell positions passed;
    ``stats``: a :class:`~pagenum.generators.search_stats.SearchStats` for G's search;
    ``encode``: as :func:`~pagenum.generators.parallel_listing.iter_codes_sharded`'s (the code encoded)."""
    from ..generators.parallel_listing import iter_codes_sharded
    from ..theory.counting import count_cell

    done = 0
    for rank, code in iter_codes_sharded(b, p, workers, pattern=pattern, ranked=True, stats=stats, encode=encode):
        update(rank + 1 - done)
        done = rank + 1
        yield rank + 1, code
    update(count_cell(b, p) - done)
