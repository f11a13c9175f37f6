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
code (:func:`from_code`): equal codes <=> the same PAG.  Catalogs are sorted
by this tuple (lexicographically); an id is the 1-based position.
"""
from __future__ import annotations

from .pag import BOUNDARY, PAG, PAGError


def canonical_code(pag: PAG) -> tuple:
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
        raise PAGError(f"the patches are not connected: {p - len(order)} of {p} are not reached from I(1)")
    return tuple(code)


def from_code(b: int, code) -> PAG:
    """The PAG of a canonical code, in canonical labelling: patch ``b+1+t`` is
    the ``t``-th patch of the breadth-first order and its entry side is S."""
    code = tuple(int(c) for c in code)
    if len(code) % 4:
        raise PAGError(f"a code has 4p entries, got {len(code)}")
    p = len(code) // 4
    I = [0] * b
    nbr, mate = [], []
    for t in range(p):
        rn, rm = [], []
        for r in range(4):
            c = code[4 * t + r]
            if c < 0 or c >= b + 4 * p:
                raise PAGError(f"code entry {c} at position {4 * t + r} is out of range")
            if c < b:
                rn.append(c + 1)
                rm.append(BOUNDARY)
                I[c] = b + 1 + t
            else:
                rn.append(b + 1 + (c - b) // 4)
                rm.append((c - b) % 4)
        nbr.append(tuple(rn))
        mate.append(tuple(rm))
    if 0 in I:
        raise PAGError(f"code leaves boundary segments {[k + 1 for k, v in enumerate(I) if v == 0]} unmatched")
    return PAG(b, p, tuple(I), tuple(nbr), tuple(mate))


def canonical_form(pag: PAG) -> PAG:
    """``pag`` renumbered canonically (same map, canonical labels)."""
    return from_code(pag.b, canonical_code(pag))


def orbit_size(pag: PAG) -> int:
    """Size of the orbit of ``pag`` under rotating the boundary labels
    (``k -> k+1 mod b``): the smallest ``j > 0`` with the same code."""
    code = canonical_code(pag)
    for j in range(1, pag.b + 1):
        if pag.b % j == 0 and canonical_code(pag.relabel_boundary(j)) == code:
            return j
    return pag.b  # not reached: j = b always matches
