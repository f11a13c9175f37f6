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
is one already placed), so the filling polynomial of a pattern shape
(:func:`~pagenum.generators.filling.pattern_filling`) counts a region's valid
completions exactly: the recursion of the full cell with the gluings that break
condition (2) left out (:func:`glue_constraints`, :func:`grow_constraints`).
Proof: ``proofs/valid_generation.md``.
"""
from __future__ import annotations

from functools import lru_cache

from .regions import capped, closings, patch_classes, relabel


def classes_of(bits, lab):
    """Bit ``lab[t]`` for every patch ``t`` of the bit mask ``bits`` that has a class in ``lab``."""
    out = 0
    t = 0
    while bits:
        if bits & 1 and t in lab:
            out |= 1 << lab[t]
        bits >>= 1
        t += 1
    return out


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
        link = 1 if flags[v] and items[(i + 1) % n] == (v + 1) % b else 0
        cons.append(link | classes_of(forb[i], lab))
    return labels, capped(gaps), tuple(cons)


@lru_cache(maxsize=None)
def relabel_constraints(labels, gaps, cons):
    """:func:`~pagenum.generators.regions.relabel` with the constraints renumbered
    alike (None where none is left: the plain shape)."""
    new, capped_gaps = relabel(labels, gaps)
    if not any(cons):
        return new, capped_gaps, None
    lab = None
    out = [0] * len(cons)
    for i, c in enumerate(cons):
        if c and not labels[i]:
            if c > 1:  # forbidden classes, renumbered
                if lab is None:
                    lab = dict(zip(labels, new))
                c = (c & 1) | classes_of(c & ~1, lab)
            out[i] = c
    return new, capped_gaps, tuple(out) if any(out) else None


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
    return tuple(new)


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
