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
asks only which coefficients are non-zero: :func:`fillable` decides one by the same
recursion, stopped at the first completion found (:func:`support`: the non-zero
ones as a bit mask); :func:`pagenum.generators.canonical_growth.count_filling`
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


def _gluings(labels, gaps, cons, q):
    """The gluings of walk position 0 that may leave a completion with ``q`` new
    patches: per gluing, its open sides as ``(items, gaps, constraints, Euler bound)``
    (none, one or two; the one of fewer open darts first; :func:`_side_key` makes a
    side's shape key, only once it is needed) and the patches ``spare`` beyond the
    sides' bounds.  ``cons`` None: the full cell; else the gluings that break
    condition (2) are left out."""
    n = len(labels)
    x, g0 = labels[0], gaps[0]
    before = list(accumulate(gaps, initial=0))  # before[k]: the gaps of positions < k, summed
    for j in range(1, n, 2):  # an odd side never closes
        if labels[j] == x:
            continue  # a loop (same patch), or two spokes (both 0)
        lb1, lb2 = side_bounds(n, gaps, before, g0, j)
        spare = q - lb1 - lb2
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
            yield sides, spare


def _side_key(it, g, cs) -> tuple:
    """The shape key of a side of a gluing (its classes renumbered, its constraints too)."""
    return relabel(it, g) + (None,) if cs is None else relabel_constraints(it, g, cs)


def _grown(labels, gaps, cons):
    """The shape key after a new patch is hung on walk position 0."""
    fresh = max(labels) + 1
    it, gp = grow(labels, gaps, (fresh, fresh, fresh))
    if cons is None:
        return relabel(it, gp) + (None,)
    return relabel_constraints(it, gp, grow_constraints(labels, cons, fresh))


def _unfillable(labels, gaps, q) -> bool:
    """No completion with ``q`` new patches: the Euler bound needs more, every open dart
    is a spoke, or one gap holds two boundary edges (``proofs/generator_g.md``, *Pruning*)."""
    return lower_bound(len(labels), sum(gaps)) > q or max(labels) == 0 or max(gaps) >> 8 > 1


@lru_cache(maxsize=None)
def _filling(labels, gaps, cons, qmax):
    """The recursion; ``cons`` None: no constraint (the full cell)."""
    res = [0] * (qmax + 1)
    if _unfillable(labels, gaps, qmax):
        return tuple(res)
    for sides, spare in _gluings(labels, gaps, cons, qmax):
        polys = []
        for it, g, cs, lb in sides:
            # a side's higher terms meet the other's zeros below its bound:
            f = _filling(*_side_key(it, g, cs), spare + lb)
            if not any(f):
                break
            polys.append(f)
        else:
            add_product(res, polys)
    if qmax >= 1:
        add_product(res, [_filling(*_grown(labels, gaps, cons), qmax - 1)], 1)
    return tuple(res)


@lru_cache(maxsize=None)
def fillable(labels, gaps, cons, q) -> bool:
    """Whether a region shape (``cons``: its constraints under a corner pattern, or None)
    has a completion with exactly ``q`` new patches: ``[z^q]`` of its filling
    polynomial is non-zero.  The same recursion as the polynomial's, in the Boolean
    semiring, stopped at the first completion found (a witness), so a feasible ``q``
    costs one path of the recursion and only an infeasible one all of it
    (``proofs/generator_g.md``, *The exact filling oracle*).  Generator G's oracle
    (:mod:`pagenum.generators.feasibility`) asks this; the tests check it against
    the polynomial."""
    if _unfillable(labels, gaps, q):
        return False
    for sides, _ in _gluings(labels, gaps, cons, q):
        if not sides:
            if q == 0:
                return True
        elif len(sides) == 1:
            it, g, cs, _ = sides[0]
            if fillable(*_side_key(it, g, cs), q):
                return True
        else:
            (it, g, cs, lb1), (it2, g2, cs2, lb2) = sides
            first, second = _side_key(it, g, cs), None
            for q1 in range(lb1, q - lb2 + 1):
                if fillable(*first, q1):
                    second = second or _side_key(it2, g2, cs2)  # built only once the first side fits
                    if fillable(*second, q - q1):
                        return True
    return q >= 1 and fillable(*_grown(labels, gaps, cons), q - 1)


def support(labels, gaps, cons, qmax, above=-1) -> int:
    """Bit ``q`` for every ``above < q <= qmax`` with :func:`fillable` (the support of the
    filling polynomial there, as a bit mask)."""
    mask = 0
    for q in range(max(above + 1, lower_bound(len(labels), sum(gaps))), qmax + 1):
        if fillable(labels, gaps, cons, q):
            mask |= 1 << q
    return mask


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
