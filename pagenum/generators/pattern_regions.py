"""Regions under a corner pattern: what condition (2) of §3 still allows.

Generator G's regions (:mod:`pagenum.generators.regions`) forget which spokes
they hold.  Under a corner pattern a region must also know, for every open
spoke ``s`` on its walk,

* the patches it may no longer be glued to: a neighbour spoke ``s - 1`` or
  ``s + 1`` across a non-convex corner already glued to patch ``t`` forbids
  ``t`` (that patch would hold both segments of the corner, ``I(k) = I(k+1)``);
* whether the next open dart of the walk is the spoke ``s + 1`` across a
  non-convex corner (both still open: then they are consecutive on the walk,
  joined by the boundary edge between them, and must get different patches).

A *pattern shape* adds one number per walk position to the shape of
:func:`~pagenum.generators.regions.shape`: ``cons = link + sum(2**c)`` over the
forbidden patch classes ``c >= 1`` (``0`` for patch darts).  Classes absent
from a region are dropped: no dart of theirs can ever be glued there.  The
regions of a partial map stay independent under the pattern (both spokes of a
non-convex corner that are still open lie in one region, and a forbidden patch
is one already placed), so :func:`pattern_filling` counts a region's valid
completions exactly, by the recursion of
:func:`~pagenum.generators.regions.filling_polynomial` with the gluings that
break condition (2) left out.  Proof: ``proofs/valid_generation.md``.
"""
from __future__ import annotations

from functools import lru_cache

from .regions import capped, closes, closings, filling_polynomial, grow, lower_bound, patch_classes, split

def pattern_shape(items, gaps, forb, b, flags):
    """Memo key of a region under ``flags`` (non-convex corner ``k + 1`` at
    ``flags[k]``): labels and capped gaps as in :func:`~pagenum.generators.regions.shape`
    and the constraints ``cons``; ``forb[i]``: bit ``t`` set where the spoke
    at walk position ``i`` may not go to patch ``t``."""
    labels, lab = patch_classes(items, b)
    n = len(items)
    cons = []
    for i, v in enumerate(items):
        if v >= b:
            cons.append(0)
            continue
        c = 1 if flags[v] and items[(i + 1) % n] == (v + 1) % b else 0
        f = forb[i]
        t = 0
        while f:
            if f & 1 and t in lab:
                c |= 1 << lab[t]
            f >>= 1
            t += 1
        cons.append(c)
    return labels, capped(gaps), tuple(cons)


def _relabel(labels, gaps, cons):
    lab = {0: 0}
    new = tuple([lab.setdefault(v, len(lab)) for v in labels])
    if not any(cons):
        return new, capped(gaps), None
    out = []
    for v, c in zip(labels, cons):
        if v or not c:
            out.append(0)
            continue
        r = c & 1
        c >>= 1
        k = 1
        while c:
            if c & 1 and k in lab:
                r |= 1 << lab[k]
            c >>= 1
            k += 1
        out.append(r)
    return new, capped(gaps), tuple(out) if any(out) else None


def _filling(labels, gaps, cons, qmax):
    """:func:`pattern_filling`, or the plain (shared) filling polynomial where no constraint is left."""
    if cons is None:
        return filling_polynomial(labels, gaps, qmax)
    return pattern_filling(labels, gaps, cons, qmax)


def glue_constraints(labels, cons, j):
    """The constraints after gluing walk position 0 to position ``j``, or None
    where the gluing breaks condition (2).  The spoke glued to patch class
    ``c`` passes ``c`` on to its linked neighbours as a forbidden class; the
    last darts of the two sides lose their links (their next dart is gone)."""
    n = len(labels)
    x, y = labels[0], labels[j]
    new = list(cons)
    if x == 0 or y == 0:
        s, c = (0, y) if x == 0 else (j, x)
        if cons[s] >> c & 1:
            return None
        if cons[s] & 1:
            new[(s + 1) % n] |= 1 << c
        if cons[s - 1] & 1:
            new[s - 1] |= 1 << c
    new[j - 1] &= ~1
    new[n - 1] &= ~1
    return new


def grow_constraints(labels, cons, fresh):
    """The constraints after hanging a new patch (class ``fresh``) on walk position 0."""
    n = len(labels)
    new = list(cons)
    if labels[0] == 0 and n > 1:
        if cons[0] & 1:
            new[1] |= 1 << fresh
        if cons[n - 1] & 1:
            new[n - 1] |= 1 << fresh
    new[n - 1] &= ~1
    return (0, 0, 0) + tuple(new[1:])


@lru_cache(maxsize=None)
def pattern_filling(labels, gaps, cons, qmax):
    """Coefficients ``0..qmax`` of the filling polynomial of a pattern shape:
    the completions with ``q`` new patches that keep condition (2)."""
    n = len(labels)
    res = [0] * (qmax + 1)
    if lower_bound(n, sum(gaps)) > qmax or max(labels) == 0 or max(gaps) >> 8 > 1:
        return tuple(res)
    x = labels[0]
    for j in range(1, n, 2):
        if labels[j] == x:
            continue  # a loop, or two spokes
        new = glue_constraints(labels, cons, j)
        if new is None:
            continue  # condition (2)
        polys = []
        for (it, g), cs in zip(split(labels, gaps, j), (new[1:j], new[j + 1:])):
            if it is None:
                if not closes(g):
                    break
            else:
                f = _filling(*_relabel(it, g, cs), qmax)
                if not any(f):
                    break
                polys.append(f)
        else:
            if not polys:
                res[0] += 1
            elif len(polys) == 1:
                for q, c in enumerate(polys[0]):
                    res[q] += c
            else:
                p1, p2 = polys
                for q1, c1 in enumerate(p1):
                    if c1:
                        for q2 in range(qmax + 1 - q1):
                            res[q1 + q2] += c1 * p2[q2]
    if qmax >= 1:
        fresh = max(labels) + 1
        it, gp = grow(labels, gaps, (fresh, fresh, fresh))
        sub = _filling(*_relabel(it, gp, grow_constraints(labels, cons, fresh)), qmax - 1)
        for q in range(qmax):
            res[q + 1] += sub[q]
    return tuple(res)


def admissible(labels, cons, matching):
    """Whether a closing (index pairs into the walk) keeps condition (2)."""
    n = len(labels)
    partner = [0] * n
    for i, j in matching:
        partner[i], partner[j] = labels[j], labels[i]
    for i in range(n):
        c = cons[i]
        if labels[i] == 0 and c and (c >> partner[i] & 1 or (c & 1 and partner[(i + 1) % n] == partner[i])):
            return False
    return True


@lru_cache(maxsize=None)
def pattern_closings(labels, gaps, cons):
    """The closings of :func:`~pagenum.generators.regions.closings` that keep
    condition (2), in the same order."""
    return tuple(m for m in closings(labels, gaps) if admissible(labels, cons, m))


def pattern_mask(key, exact, qmax, plain=None):
    """Feasibility mask of a pattern shape: bit ``q`` exact for ``q <= exact``
    (:func:`pattern_filling`), from the plain filling polynomial for
    ``exact < q <= plain`` (condition (2) ignored: an over-estimate), the Euler
    bound above (an over-estimate)."""
    labels, gaps, cons = key
    plain = exact if plain is None else max(plain, exact)
    lb = lower_bound(len(labels), sum(gaps))
    mask = 0
    if lb <= exact:
        for q, c in enumerate(_filling(labels, gaps, cons if any(cons) else None, exact)):
            if c:
                mask |= 1 << q
    if lb <= plain and plain > exact:
        for q, c in enumerate(filling_polynomial(labels, gaps, plain)):
            if c and q > exact:
                mask |= 1 << q
    if qmax > plain:
        lb = max(lb, plain + 1)
        if lb <= qmax:
            mask |= ((2 << qmax) - 1) & ~((1 << lb) - 1)
    return mask
