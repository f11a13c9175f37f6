"""Rank, unrank and uniform sampling in generator G's catalog order.

Generator G (:mod:`pagenum.generators.g`) takes its decisions in the order of
the canonical code: at the next open dart it tries the partners in increasing
value, a new patch last.  The PAGs below a partial map are the ways to fill
its regions with the patches still to place, counted exactly by the product
of the regions' filling polynomials (:func:`~pagenum.generators.regions.filling_polynomial`,
the same count :func:`~pagenum.generators.g.count_filling` uses for a whole cell).
So the ``k``-th code (0-based) is found by walking the decisions once, at
each choosing the option whose block of completions contains ``k``, and the
rank of a code by adding up the blocks of the options it passes by; no PAG is
listed.  A uniform random PAG is the unranking of a uniform ``k``.
"""
from __future__ import annotations

import random as _random

from ..errors import CellError, PAGError
from ..model.cells import check_cell
from .g import count_filling, gluing_moves, region_memo
from .regions import filling_polynomial, grow, initial_region, shape


def _product(polys, spare):
    """``[z^spare]`` of the product of coefficient tuples (truncated)."""
    acc = [1] + [0] * spare
    for f in polys:
        nxt = [0] * (spare + 1)
        for i, a in enumerate(acc):
            if a:
                for j in range(spare + 1 - i):
                    nxt[i + j] += a * f[j]
        acc = nxt
    return acc[spare]


def _walk(b, p, choose):
    """Walk G's decisions from the root; ``choose(pos, options)`` gets the
    code position decided and its options as ``[(partner value, completions),
    ...]`` in G's order, and returns the index taken.  Returns the code reached."""
    Q, region_of = region_memo(b, p)
    qmax = p - 1

    def poly(region):
        return filling_polynomial(*shape(region[0], region[1], b), qmax)

    code = [-1] * (4 * p)
    code[0] = 0
    regions = [region_of(*initial_region(b))]
    placed, pos = 1, 1
    while True:
        while pos < 4 * placed and code[pos] >= 0:
            pos += 1
        if pos == 4 * placed:
            if placed == p and not regions:
                return tuple(code)
            raise AssertionError("the walk reached a dead end")  # the counts rule this out
        x = b + pos
        ri = next(i for i, reg in enumerate(regions) if x in reg[0])
        items, gaps = regions[ri][0], regions[ri][1]
        i = items.index(x)
        it, gp = items[i:] + items[:i], gaps[i:] + gaps[:i]
        others = [poly(r) for j, r in enumerate(regions) if j != ri]
        spare = p - placed
        options = [(y, new, _product(others + [poly(r) for r in new], spare))
                   for y, new, _ in gluing_moves(it, gp, b, Q, region_of)]
        v0 = b + 4 * placed
        if spare > 0:
            succ = region_of(*grow(it, gp, (v0 + 3, v0 + 2, v0 + 1)))
            options.append((v0, [succ], _product(others + [poly(succ)], spare - 1)))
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
    :class:`~pagenum.errors.PAGError` if it is not a canonical code of the cell."""
    check_cell(b, p)
    code = tuple(int(c) for c in code)
    if len(code) != 4 * p:
        raise PAGError(f"a code of the cell ({b}, {p}) has {4 * p} entries, not {len(code)}")
    before = [0]

    def choose(pos, options):
        for i, (y, n) in enumerate(options):
            if y == code[pos]:
                if n == 0:
                    break
                return i
            before[0] += n
        raise PAGError(f"entry {pos} ({code[pos]}) of the code is not a choice generator G can make there: "
                       "not a canonical code of this cell")

    reached = _walk(b, p, choose)
    if reached != code:
        raise PAGError("the code is not canonical for this cell")
    return before[0]


def random_code(b: int, p: int, rng=None) -> tuple:
    """A uniformly random canonical code of ``(b, p)`` (``rng``: a
    :class:`random.Random`, a seed, or None for a fresh one)."""
    rng = rng if isinstance(rng, _random.Random) else _random.Random(rng)
    total = count_filling(b, p)
    if total == 0:
        raise CellError(f"the cell ({b}, {p}) holds no PAG")
    return unrank_code(b, p, rng.randrange(total))
