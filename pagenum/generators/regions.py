"""Regions of a partial PAG and how many ways each can still be filled.

A *region* is a face of a partial map, seen from inside: the cyclic list of
the open darts on its boundary walk (in the order of the walk, face on the
left) and, after each of them, a *gap*: the edges traversed before the next
open dart, packed as ``traversals + 256 * boundary_edges``.  Open darts are
written as in the canonical code (:mod:`pagenum.model.canonical`): ``k - 1`` for
the spoke of boundary segment ``k``, ``b + 4 t + r`` for dart ``r`` of patch
``t``.

:func:`filling_polynomial` counts the ways to complete a region by gluing its
darts in pairs and by new patches, every new face of degree >= 3 with at most
one boundary edge: the coefficient of ``z^q`` is the number of completions
with ``q`` new patches.  The recursion takes the first open dart ``x`` of the
walk; its partner is another open dart ``y`` (the edge ``xy`` splits the
region into two independent ones: the product of their polynomials) or a new
patch (``z`` times the polynomial of the grown region).  Memoised on the
region's shape (which darts belong to the same patch, which are spokes, the
gaps).  Generator G uses it as an exact oracle so that it never enters a dead
branch; :func:`pagenum.generators.g.count_filling` uses it to count a cell without listing it.
"""
from __future__ import annotations

from functools import lru_cache

BOUNDARY_EDGE = 1 << 8


def initial_region(b):
    """The single region after patch 0 is hung at segment 1: its walk meets
    the spoke edge 1-P0, P0's darts 3, 2, 1, the spoke edge and boundary edge
    1->2, spoke 2, boundary edge 2->3, ..., spoke b, boundary edge b->1."""
    items = (b + 3, b + 2, b + 1) + tuple(range(1, b))
    gaps = (0, 0, 2 + BOUNDARY_EDGE) + (1 + BOUNDARY_EDGE,) * (b - 2) + (2 + BOUNDARY_EDGE,)
    return items, gaps


def lower_bound(n, g):
    """Patches a region with ``n`` open darts and summed gap ``g`` still needs.

    Filling it with ``q`` patches adds ``e = n/2 + 2q`` edges and ``n/2 + q + 1``
    faces (Euler); face degrees sum to ``c + 2e`` and are all >= 3, and every
    one of the ``beta`` boundary edges lies in a face of its own.
    """
    c, beta = g & 0xFF, g >> 8
    half = n >> 1
    return max(0, half + 3 - c, beta - 1 - half)


def closes(g):
    """A region with no open dart left is a face: degree >= 3 and at most
    one boundary edge (no loop, no biangle, inner graph connected)."""
    return (g & 0xFF) >= 3 and (g >> 8) <= 1


def split(it, gp, j):
    """Glue the first dart of the walk ``it`` (gaps ``gp``) to dart ``j``.

    Returns the two sides as ``(items, gaps)`` or, for a side that closes,
    ``(None, face_gap)``.
    """
    n = len(it)
    if j == 1:
        first = (None, gp[0] + 1)
    else:
        first = (it[1:j], gp[1:j - 1] + (gp[j - 1] + 1 + gp[0],))
    if j == n - 1:
        second = (None, gp[j] + 1)
    else:
        second = (it[j + 1:], gp[j + 1:n - 1] + (gp[n - 1] + 1 + gp[j],))
    return first, second


def grow(it, gp, new_darts):
    """Hang a new patch on the first dart of the walk; ``new_darts`` are its
    darts 3, 2, 1 (the order in which the walk now meets them)."""
    n = len(it)
    return tuple(new_darts) + it[1:], (0, 0, gp[0] + 1) + gp[1:n - 1] + (gp[n - 1] + 1,)


def cap(g):
    """A gap with its traversals capped at 3 and boundary edges at 2: all a
    face test needs, and :func:`lower_bound` stays valid on capped gaps because
    a face of degree >= 3 needs no more than 3 of its traversals."""
    t, beta = g & 0xFF, g >> 8
    return (t if t < 3 else 3) | (beta if beta < 2 else 2) << 8


_CAP = tuple(cap(g) for g in range(64 << 8))


def patch_classes(items, b):
    """``(labels, classes)``: per open dart its patch class by first appearance
    (0 = spoke), and ``{patch t: class}``."""
    lab = {}
    out = []
    for v in items:
        if v < b:
            out.append(0)
        else:
            t = (v - b) >> 2
            c = lab.get(t)
            if c is None:
                c = lab[t] = len(lab) + 1
            out.append(c)
    return tuple(out), lab


def capped(gaps):
    """The gaps capped by :func:`cap`."""
    return tuple(map(_CAP.__getitem__, gaps))


def shape(items, gaps, b):
    """Memo key of a region: patch classes by first appearance (0 = spoke)
    and capped gaps."""
    return patch_classes(items, b)[0], capped(gaps)


@lru_cache(maxsize=None)
def filling_polynomial(labels, gaps, qmax):
    """Coefficients ``0..qmax`` of the filling polynomial of a region shape
    (``labels`` from :func:`shape`; ``0`` marks a spoke)."""
    n = len(labels)
    res = [0] * (qmax + 1)
    if lower_bound(n, sum(gaps)) > qmax or max(labels) == 0 or max(gaps) >> 8 > 1:
        return tuple(res)
    x = labels[0]
    for j in range(1, n):
        y = labels[j]
        if y == x:
            continue  # a loop (same patch), or two spokes (both 0)
        if (j - 1) & 1:
            continue  # an odd side never closes
        (it1, g1), (it2, g2) = split(labels, gaps, j)
        if it1 is None:
            if not closes(g1):
                continue
            p1 = None
        else:
            p1 = filling_polynomial(*_relabel(it1, g1), qmax)
            if not any(p1):
                continue
        if it2 is None:
            if not closes(g2):
                continue
            p2 = None
        else:
            p2 = filling_polynomial(*_relabel(it2, g2), qmax)
        if p1 is None and p2 is None:
            res[0] += 1
        elif p1 is None or p2 is None:
            for q, c in enumerate(p1 or p2):
                res[q] += c
        else:
            for q1, c1 in enumerate(p1):
                if c1:
                    for q2 in range(qmax + 1 - q1):
                        res[q1 + q2] += c1 * p2[q2]
    if qmax >= 1:
        fresh = max(labels) + 1
        it, gp = grow(labels, gaps, (fresh, fresh, fresh))
        sub = filling_polynomial(*_relabel(it, gp), qmax - 1)
        for q in range(qmax):
            res[q + 1] += sub[q]
    return tuple(res)


@lru_cache(maxsize=None)
def closings(labels, gaps):
    """Every way to close a region shape by gluing its open darts in pairs,
    with no new patch: a tuple of matchings, each a tuple of index pairs
    ``(i, j)`` into the walk (non-crossing; every new face of degree >= 3 with
    at most one boundary edge; no dart glued to its own patch, no two spokes)."""
    n = len(labels)
    if n & 1 or max(gaps) >> 8 > 1:
        return ()
    x = labels[0]
    out = []
    for j in range(1, n, 2):
        if labels[j] == x:
            continue
        sides = []
        for offset, (it, g) in zip((1, j + 1), split(labels, gaps, j)):
            if it is None:
                sides.append(((),) if closes(g) else ())
            else:
                sides.append(tuple(tuple((a + offset, c + offset) for a, c in m)
                                   for m in closings(*_relabel(it, g))))
        for m1 in sides[0]:
            for m2 in sides[1]:
                out.append(((0, j),) + m1 + m2)
    return tuple(out)


def _relabel(labels, gaps):
    lab = {0: 0}
    return tuple([lab.setdefault(v, len(lab)) for v in labels]), tuple(map(_CAP.__getitem__, gaps))


def feasible_mask(items, gaps, b, exact, qmax):
    """Bit ``q`` (``q <= qmax``) set where the region might be completed with
    exactly ``q`` new patches: decided exactly for ``q <= exact`` by the
    filling polynomial, and by :func:`lower_bound` above (an over-estimate,
    so nothing that can be completed is ever cut)."""
    lb = lower_bound(len(items), sum(gaps))
    mask = 0
    if lb <= exact:
        for q, c in enumerate(filling_polynomial(*shape(items, gaps, b), exact)):
            if c:
                mask |= 1 << q
    if qmax > exact:
        lb = max(lb, exact + 1)
        if lb <= qmax:
            mask |= ((2 << qmax) - 1) & ~((1 << lb) - 1)
    return mask


def sumset(a, b, qmax):
    """Bit masks: ``{x + y : x in a, y in b}`` up to ``qmax``."""
    if a == 1:
        return b
    if b == 1:
        return a
    out = 0
    q = 0
    while a:
        if a & 1:
            out |= b << q
        a >>= 1
        q += 1
    return out & ((2 << qmax) - 1)
