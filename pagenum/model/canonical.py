"""Canonical code of a PAG (see ``proofs/canonical_form.md``).

The root is the dart from boundary vertex 1 into its patch ``I(1)``.  Patches
are numbered ``t = 0, 1, ...`` breadth-first from ``I(1)`` over patch-patch
edges: scanning patch ``t``'s darts counter-clockwise from its *entry* dart
(``r = 0, 1, 2, 3``), every patch met for the first time gets the next number,
and the dart by which it was met becomes its entry dart.  ``I(1)``'s entry dart
is the one facing segment 1.

The code is the tuple of ``4p`` integers ``code[4 t + r]``: the partner of dart
``r`` of patch ``t``, written ``k - 1`` for boundary segment ``k`` and
``b + 4 t' + r'`` for dart ``r'`` of patch ``t'``.

Because the root is fixed by the boundary labels and the map is connected, the
numbering is a function of the map alone, and the map is recovered from the
code (:meth:`pagenum.PAG.from_code`): equal codes <=> the same PAG.  Catalogs
are sorted by this tuple (lexicographically); an id is the 1-based position.

This module reads only the attributes ``b, p, I, nbr, mate`` of its argument,
so generator T can code its candidates without building checked PAGs.
"""
from __future__ import annotations

from ..errors import InvalidPAGError


def canonical_code(pag) -> tuple:
    """The canonical code of ``pag`` (a tuple of ``4p`` ints)."""
    b, p, nbr, mate = pag.b, pag.p, pag.nbr, pag.mate
    root = pag.I[0] - b - 1
    entry_side = nbr[root].index(1)
    number = {root: 0}
    order = [root]
    entry = [entry_side]
    code = []
    t = 0
    while t < len(order):
        j, e = order[t], entry[t]
        for r in range(4):
            s = (e + r) % 4
            v = nbr[j][s]
            if v <= b:
                code.append(v - 1)
                continue
            q, m = v - b - 1, mate[j][s]
            if q not in number:
                number[q] = len(order)
                order.append(q)
                entry.append(m)
            tq = number[q]
            code.append(b + 4 * tq + (m - entry[tq]) % 4)
        t += 1
    if len(order) != p:
        raise InvalidPAGError(f"the patches are not connected: {p - len(order)} of {p} are not reached from I(1)")
    return tuple(code)


def segment_owners(b: int, code) -> list:
    """``owner[k-1]``: the breadth-first number ``t`` of the patch on segment
    ``k``, read off a canonical code (segment ``k`` is ``code[4t + r] = k - 1``)."""
    owner = [0] * b
    for pos, v in enumerate(code):
        if v < b:
            owner[v] = pos >> 2
    return owner
