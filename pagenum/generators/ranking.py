"""Rank, unrank and uniform sampling in generator G's catalog order.

Generator G (:mod:`pagenum.generators.canonical_growth`) takes its decisions in the order of
the canonical code: at the next open dart it tries the partners in increasing
value, a new patch last.  The PAGs below a partial map are the ways to fill
its regions with the patches still to place, counted exactly by the product
of the regions' filling polynomials (:func:`~pagenum.generators.filling.product_coefficient`;
:func:`~pagenum.generators.canonical_growth.count_filling` counts a whole cell so).
So the ``k``-th code (0-based) is found by walking the decisions once, at
each choosing the option whose block of completions contains ``k``, and the
rank of a code by adding up the blocks of the options it passes by; no PAG is
listed.  A uniform random PAG is the unranking of a uniform ``k``.
"""
from __future__ import annotations

import random as _random

from ..errors import CellError, InvalidPAGError
from ..model.cells import check_cell
from .canonical_growth import count_filling, rules_for
from .filling import product_coefficient


def _walk(b, p, choose):
    """Walk G's decisions from the root; ``choose(pos, options)`` gets the
    code position decided and its options as ``[(partner value, completions),
    ...]`` in G's order, and returns the index taken.  Returns the code reached."""
    rules = rules_for(b, p)

    def completions(regions, spare):
        return product_coefficient(tuple(sorted(r.full_shape() for r in regions)), spare)

    code = [-1] * (4 * p)
    code[0] = 0
    regions = [rules.initial()]
    placed, pos = 1, 1
    while True:
        while pos < 4 * placed and code[pos] >= 0:
            pos += 1
        if pos == 4 * placed:
            if placed == p and not regions:
                return tuple(code)
            raise AssertionError("the walk reached a dead end")  # the counts rule this out
        x = b + pos
        ri = next(i for i, reg in enumerate(regions) if x in reg.darts)
        entry = rules.entry(regions[ri], x)
        others = regions[:ri] + regions[ri + 1:]
        spare = p - placed
        sides = [rules.side_regions(entry, k) for k in range(len(entry.moves))]
        options = [(move.partner, new, completions(others + new, spare)) for move, new in zip(entry.moves, sides)]
        v0 = b + 4 * placed
        if spare > 0:
            succ = rules.grown(entry, v0)
            options.append((v0, [succ], completions(others + [succ], spare - 1)))
        k = choose(pos, [(y, n) for y, _, n in options])
        y, new, _ = options[k]
        code[pos] = y
        if y == v0:
            code[4 * placed] = x
            placed += 1
        elif y >= b:
            code[y - b] = x
        regions[ri:ri + 1] = new


def unrank_code(b: int, p: int, k: int) -> tuple:
    """The canonical code at 0-based position ``k`` of the catalog of ``(b, p)``."""
    total = count_filling(b, p)
    if not isinstance(k, int) or isinstance(k, bool) or not 0 <= k < total:
        raise CellError(f"rank {k!r} is outside 0..{total - 1}: the cell ({b}, {p}) has {total} PAGs")
    left = [k]

    def choose(pos, options):
        for i, (_, n) in enumerate(options):
            if left[0] < n:
                return i
            left[0] -= n
        raise AssertionError("the completions do not add up to the count")

    return _walk(b, p, choose)


def rank_code(b: int, p: int, code) -> int:
    """0-based position of ``code`` in the catalog of ``(b, p)``; raises
    :class:`~pagenum.errors.InvalidPAGError` if it is not a canonical code of the cell."""
    check_cell(b, p)
    code = tuple(int(c) for c in code)
    if len(code) != 4 * p:
        raise InvalidPAGError(f"a code of the cell ({b}, {p}) has {4 * p} entries, not {len(code)}")
    before = [0]

    def choose(pos, options):
        for i, (y, n) in enumerate(options):
            if y == code[pos]:
                if n == 0:
                    break
                return i
            before[0] += n
        raise InvalidPAGError(f"entry {pos} ({code[pos]}) of the code is not a choice generator G can make there: "
                       "not a canonical code of this cell")

    reached = _walk(b, p, choose)
    if reached != code:
        raise InvalidPAGError("the code is not canonical for this cell")
    return before[0]


def random_code(b: int, p: int, rng=None) -> tuple:
    """A uniformly random canonical code of ``(b, p)`` (``rng``: a
    :class:`random.Random`, a seed, or None for a fresh one)."""
    rng = rng if isinstance(rng, _random.Random) else _random.Random(rng)
    total = count_filling(b, p)
    if total == 0:
        raise CellError(f"the cell ({b}, {p}) holds no PAG")
    return unrank_code(b, p, rng.randrange(total))
