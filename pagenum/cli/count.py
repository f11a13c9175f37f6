"""The commands about one cell that write no file: ``pagenum count B P`` (the
number of PAGs, by the counting formula or by listing them) and ``pagenum random
B P`` (uniform random PAGs, without listing the cell).

``count`` is exact by every method: the counting formula (the substitution over
general layouts, ``proofs/counting.md``), generator G or the paper's generator T
(Appendix A.2); with ``--pattern`` only the PAGs valid for a corner pattern
(condition (2), :mod:`pagenum.cli.pattern`).
"""
from __future__ import annotations

import json

from ..errors import UsageError
from ..model.cells import check_cell
from .listing import (FORMULA_LIMIT, LISTING_LIMIT, add_stats, add_yes, announce, announce_formula, check_listable,
                      check_stats, duration, progress, search_counter)
from .options import NON_NEGATIVE, add_cell, add_json, add_workers, bounded_int, set_command
from .pattern import add_pattern, parse_pattern, print_valid_count

FORMULA_BAR = 2.0  # seconds: a formula run estimated longer shows a progress bar
METHOD_NAMES = {"formula": "the counting formula, no listing", "G": "generator G, every PAG listed",
                "T": "generator T, the paper's method, every PAG listed"}


def formula_count(b, p, yes, quiet):
    """The count of ``(b, p)`` by the counting formula; a run estimated
    (:func:`pagenum.theory.counting.estimated_seconds`) above
    :data:`FORMULA_LIMIT` is refused with its estimate unless ``yes``, and
    one above :data:`FORMULA_BAR` shows a bar of the estimated share done."""
    from ..theory.counting import count_cell, count_cell_with_progress, estimated_seconds

    check_cell(b, p)
    eta = estimated_seconds(b, p)
    announce_formula(eta, yes, f"'pagenum count {b} {p}'", "the counting formula (estimated from b and p: "
                                                           "bench/limits.py)")
    if eta <= FORMULA_BAR:
        return count_cell(b, p)
    from tqdm import tqdm

    with tqdm(total=100, desc=f"formula b={b} p={p}, about {duration(eta)}", unit="%", disable=quiet, leave=False,
              mininterval=0.5, bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}") as bar:
        return count_cell_with_progress(b, p, lambda f: bar.update(100 * f - bar.n))


def cmd_count(b, p, *, method, workers, yes, as_json, pattern, quiet, stats=False):
    """``pagenum count B P``: the count is the last line (or one JSON object); ``stats``:
    generator G's search reported on stderr."""
    check_cell(b, p)
    if pattern is not None:
        return print_valid_count(b, p, parse_pattern(pattern, b), method=method, workers=workers, as_json=as_json,
                                 quiet=quiet, yes=yes, stats=stats)
    check_stats(stats, method)
    if method == "formula":
        n = formula_count(b, p, yes, quiet)
    else:
        check_listable(b, p)
        total = announce([(b, p)], yes, f"'pagenum count {b} {p} --method {method}'", method, workers)
        if method == "T":
            from ..generators.tree_gluing import count_tree

            n = count_tree(b, p)
        else:
            from ..generators.parallel_listing import iter_codes_sharded

            with search_counter(stats, f"generator G on ({b}, {p})") as counted, \
                    progress(f"G b={b} p={p}", quiet, total) as bar:
                n = sum(1 for _ in iter_codes_sharded(b, p, workers, progress=bar.update, stats=counted))
    if as_json:
        print(json.dumps({"b": b, "p": p, "count": n, "method": method}))
        return
    print(f"PAGs with b = {b} boundary segments and p = {p} patches ({METHOD_NAMES[method]}):")
    print(n)


RANDOM_LIMIT = 1_000_000  # PAGs one 'pagenum random' prints


def cmd_random(b, p, *, seed, count, yes):
    """``pagenum random B P [--seed S] [--count K]``: K uniform random PAGs of the
    cell (without listing it), each as the five functions and the mates; the same
    seed gives byte-identical output.  The sampler draws from the counting
    formula's tables: a cell whose count is estimated above :data:`FORMULA_LIMIT`
    seconds needs ``yes``."""
    import random

    from ..cell import Cell
    from ..theory.counting import estimated_seconds

    check_cell(b, p)
    announce_formula(estimated_seconds(b, p), yes, f"'pagenum random {b} {p}'",
                     "the counting formula's tables the sampler draws from (estimated from b and p)")
    cell = Cell(b, p)
    if cell.cardinality() == 0:
        raise UsageError(f"the cell ({b}, {p}) holds no PAG")
    rng = random.Random(seed)
    for k in range(count):
        pag = cell.random_element(rng)
        if k:
            print()
        print(f"# random PAG {k + 1} of {count} (seed {seed}), uniform over {cell.cardinality()}")
        print(pag.to_text())


def add_count(sub):
    c = sub.add_parser("count", help="number of PAGs of a cell (b, p); the count is the last line")
    add_cell(c)
    c.add_argument("--method", choices=["formula", "G", "T"], default="formula",
                   help="formula (default: the exact count without listing, proofs/counting.md; with --pattern "
                        "the ear recursion, proofs/valid_counting.md), or list every PAG with generator G or with "
                        "the paper's method T")
    add_workers(c)
    add_yes(c, f"go ahead with a listing of more than {LISTING_LIMIT:,} PAGs, or a formula run estimated above "
               f"{FORMULA_LIMIT:.0f} s (refused otherwise, with the estimate)")
    add_json(c, "one object")
    add_pattern(c, "count only the PAGs valid for it, without listing (the ear recursion; --method G lists them)")
    add_stats(c)
    set_command(c, cmd_count)


def add_random(sub):
    c = sub.add_parser("random", help="uniform random PAGs of a cell, without listing it")
    add_cell(c)
    c.add_argument("--seed", type=NON_NEGATIVE, default=None,
                   help="seed of the random generator (the same seed gives the same output)")
    c.add_argument("--count", type=bounded_int(1, RANDOM_LIMIT, "a whole number of PAGs"), default=1,
                   help=f"how many PAGs (default 1, at most {RANDOM_LIMIT:,})")
    add_yes(c, f"go ahead with a cell whose counting tables are estimated to take more than {FORMULA_LIMIT:.0f} s")
    set_command(c, cmd_random)


PARSERS = {"count": add_count, "random": add_random}
