"""How many ways a region can still be filled: its filling polynomial (``proofs/generator_g.md``).

The filling polynomial of a region (:mod:`pagenum.generators.regions`) counts
the ways to complete it by gluing its open darts in pairs and by new patches,
every new face of degree >= 3 with at most one boundary edge: the coefficient
of ``z^q`` is the number of completions with ``q`` new patches.  The recursion
takes the first open dart ``x`` of the walk; its partner is another open dart
``y`` (the edge ``xy`` splits the region into two independent ones: the
product of their polynomials) or a new patch (``z`` times the polynomial of
the grown region).  Memoised on the region's shape.

Under a corner pattern the same recursion runs on a pattern shape
(:mod:`pagenum.generators.pattern_regions`) and leaves out the gluings that
break condition (2) of §3 (``proofs/valid_generation.md``, Lemma 3): one
recursion, :func:`filling_polynomial` and :func:`pattern_filling` are its two
entries.  Generator G's filling oracle (:mod:`pagenum.generators.feasibility`)
reads its low coefficients, :func:`pagenum.generators.canonical_growth.count_filling`
counts a whole cell with it, and :func:`product_coefficient` the completions of
several regions at once (ranks, :mod:`pagenum.generators.ranking`).
"""
from __future__ import annotations

from functools import lru_cache
from itertools import accumulate

from .pattern_regions import glue_constraints, grow_constraints, relabel_constraints
from .regions import closes, grow, lower_bound, relabel, side_bounds, split

_PLAIN = (None, None)  # the sides' constraints in the full cell


def add_product(res, polys, shift=0):
    """Add ``z**shift`` times the product of the coefficient tuples ``polys``
    (none, one or two) to the coefficients ``res``, up to its degree."""
    if not polys:
        res[shift] += 1
    elif len(polys) == 1:
        for q, c in enumerate(polys[0]):
            res[q + shift] += c
    else:
        p1, p2 = polys
        qmax = len(res) - 1
        for q1, c1 in enumerate(p1):
            if c1:
                for q2 in range(min(qmax + 1 - q1, len(p2))):
                    res[q1 + q2] += c1 * p2[q2]


def filling_polynomial(labels, gaps, qmax):
    """Coefficients ``0..qmax`` of the filling polynomial of a region shape
    (``labels`` and gaps from :func:`~pagenum.generators.regions.shape`; ``0`` marks a spoke)."""
    return _filling(labels, gaps, None, qmax)


def pattern_filling(labels, gaps, cons, qmax):
    """Coefficients ``0..qmax`` of the filling polynomial of a pattern shape
    (:func:`~pagenum.generators.pattern_regions.pattern_shape`): the completions
    with ``q`` new patches that keep condition (2)."""
    return _filling(labels, gaps, cons, qmax)


@lru_cache(maxsize=None)
def _filling(labels, gaps, cons, qmax):
    """The recursion; ``cons`` None: no constraint (the full cell)."""
    n = len(labels)
    res = [0] * (qmax + 1)
    if lower_bound(n, sum(gaps)) > qmax or max(labels) == 0 or max(gaps) >> 8 > 1:
        return tuple(res)
    x, g0 = labels[0], gaps[0]
    before = list(accumulate(gaps, initial=0))  # before[k]: the gaps of positions < k, summed
    for j in range(1, n, 2):  # an odd side never closes
        if labels[j] == x:
            continue  # a loop (same patch), or two spokes (both 0)
        lb1, lb2 = side_bounds(n, gaps, before, g0, j)
        spare = qmax - lb1 - lb2
        if spare < 0:
            continue  # the two sides need more patches than there are (known before building them)
        if cons is None:
            side_cons = _PLAIN
        else:
            new = glue_constraints(labels, cons, j)
            if new is None:
                continue  # condition (2)
            side_cons = (new[1:j], new[j + 1:])
        sides = []
        for (it, g), cs, lb in zip(split(labels, gaps, j), side_cons, (lb1, lb2)):
            if it is None:
                if not closes(g):
                    break
            else:
                sides.append((it, g, cs, lb))
        else:
            if len(sides) == 2 and len(sides[1][0]) < len(sides[0][0]):
                sides.reverse()  # the cheaper side first
            polys = []
            for it, g, cs, lb in sides:
                side = relabel(it, g) + (None,) if cs is None else relabel_constraints(it, g, cs)
                f = _filling(*side, spare + lb)  # a side's higher terms meet the other's zeros below its bound
                if not any(f):
                    break
                polys.append(f)
            else:
                add_product(res, polys)
    if qmax >= 1:
        fresh = max(labels) + 1
        it, gp = grow(labels, gaps, (fresh, fresh, fresh))
        if cons is None:
            sub = _filling(*relabel(it, gp), None, qmax - 1)
        else:
            sub = _filling(*relabel_constraints(it, gp, grow_constraints(labels, cons, fresh)), qmax - 1)
        add_product(res, [sub], 1)
    return tuple(res)


@lru_cache(maxsize=1 << 20)
def product_coefficient(shapes, q):
    """``[z^q]`` of the product of the filling polynomials of region ``shapes``
    (a sorted tuple): the completions of those regions with ``q`` new patches in
    the full cell, each polynomial taken only to the degree the others' Euler bounds leave."""
    bounds = [lower_bound(len(labels), sum(gaps)) for labels, gaps in shapes]
    total = sum(bounds)
    if total > q:
        return 0
    acc = [1] + [0] * q
    for (labels, gaps), lb in zip(shapes, bounds):
        f = filling_polynomial(labels, gaps, q - total + lb)
        nxt = [0] * (q + 1)
        for i, a in enumerate(acc):
            if a:
                for j in range(min(q - i, len(f) - 1) + 1):
                    nxt[i + j] += a * f[j]
        acc = nxt
    return acc[q]
