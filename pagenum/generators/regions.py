"""Regions of a partial PAG: their walks, how they split, grow and close.

A *region* is a face of a partial map, seen from inside: the cyclic list of
the open darts on its boundary walk (in the order of the walk, face on the
left) and, after each of them, a *gap*: the edges traversed before the next
open dart, packed as ``traversals + 256 * boundary_edges``.  Open darts are
written as in the canonical code (:mod:`pagenum.model.canonical`): ``k - 1`` for
the spoke of boundary segment ``k``, ``b + 4 t + r`` for dart ``r`` of patch
``t``.

A gluing of two open darts of a region splits it in two (:func:`split`), a
new patch hung on an open dart grows it (:func:`grow`), a region with no
open dart left is a face (:func:`closes`); :func:`closings` lists the ways to
close a region by gluings alone.  Memo keys forget the dart numbers and keep
the region's *shape* (:func:`shape`: which darts belong to the same patch,
which are spokes, the gaps capped).  How many ways a region can still be
filled is :mod:`pagenum.generators.filling`.
"""
from __future__ import annotations

from functools import lru_cache
from itertools import accumulate

BOUNDARY_EDGE = 1 << 8


def initial_region(b):
    """The single region after patch 0 is hung at segment 1: its walk meets
    the spoke edge 1-P0, P0's darts 3, 2, 1, the spoke edge and boundary edge
    1->2, spoke 2, boundary edge 2->3, ..., spoke b, boundary edge b->1."""
    items = (b + 3, b + 2, b + 1) + tuple(range(1, b))
    gaps = (0, 0, 2 + BOUNDARY_EDGE) + (1 + BOUNDARY_EDGE,) * (b - 2) + (2 + BOUNDARY_EDGE,)
    return items, gaps


@lru_cache(maxsize=None)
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
    ``(None, face_gap)``; the gaps the gluing makes are capped (:func:`cap`), so
    the sides of capped gaps have capped gaps.
    """
    n = len(it)
    if j == 1:
        first = (None, _CAP[gp[0] + 1])
    else:
        first = (it[1:j], gp[1:j - 1] + (_CAP[gp[j - 1] + 1 + gp[0]],))
    if j == n - 1:
        second = (None, _CAP[gp[j] + 1])
    else:
        second = (it[j + 1:], gp[j + 1:n - 1] + (_CAP[gp[n - 1] + 1 + gp[j]],))
    return first, second


def grow(it, gp, new_darts):
    """Hang a new patch on the first dart of the walk; ``new_darts`` are its
    darts 3, 2, 1 (the order in which the walk now meets them); the gaps it
    changes are capped (:func:`cap`)."""
    n = len(it)
    return tuple(new_darts) + it[1:], (0, 0, _CAP[gp[0] + 1]) + gp[1:n - 1] + (_CAP[gp[n - 1] + 1],)


def side_bounds(n, gaps, before, g0, j):
    """The Euler bounds of the two sides of gluing walk position 0 to ``j`` (0 for a side
    that closes), from the summed gaps ``before`` (``before[k]``: of positions < k): what
    :func:`split` and :func:`relabel` would give, without building the sides."""
    first = lower_bound(j - 1, before[j - 1] - before[1] + _CAP[gaps[j - 1] + 1 + g0]) if j > 1 else 0
    if j == n - 1:
        return first, 0
    return first, lower_bound(n - j - 1, before[n - 1] - before[j + 1] + _CAP[gaps[n - 1] + 1 + gaps[j]])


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
def closings(labels, gaps):
    """Every way to close a region shape by gluing its open darts in pairs,
    with no new patch: a tuple of matchings, each a tuple of index pairs
    ``(i, j)`` into the walk (non-crossing; every new face of degree >= 3 with
    at most one boundary edge; no dart glued to its own patch, no two spokes)."""
    n = len(labels)
    if n & 1 or max(gaps) >> 8 > 1 or lower_bound(n, sum(gaps)) > 0:
        return ()
    x, g0 = labels[0], gaps[0]
    before = list(accumulate(gaps, initial=0))
    out = []
    for j in range(1, n, 2):
        if labels[j] == x or any(side_bounds(n, gaps, before, g0, j)):
            continue
        sides = []
        for offset, (it, g) in zip((1, j + 1), split(labels, gaps, j)):
            if it is None:
                sides.append(((),) if closes(g) else ())
            else:
                sides.append(tuple(tuple((a + offset, c + offset) for a, c in m)
                                   for m in closings(*relabel(it, g))))
        for m1 in sides[0]:
            for m2 in sides[1]:
                out.append(((0, j),) + m1 + m2)
    return tuple(out)


def relabel(labels, gaps):
    """A walk's patch classes renumbered by first appearance (0 stays the spoke), its gaps
    (capped already: those of a region's shape, and what :func:`split` and :func:`grow` make) kept."""
    return _renumbered(labels), gaps


@lru_cache(maxsize=1 << 18)
def _renumbered(labels):
    lab = {0: 0}
    return tuple([lab.setdefault(v, len(lab)) for v in labels])


@lru_cache(maxsize=None)
def sumset(a, b, qmax):
    """Bit masks: ``{x + y : x in a, y in b}`` up to ``qmax``.  Most masks are
    runs ``l..qmax`` (the Euler bound's, :mod:`pagenum.generators.feasibility`),
    and a run plus any set ``B`` is the run from ``l + min B``."""
    if a == 1:
        return b
    if b == 1:
        return a
    full = (2 << qmax) - 1
    low_a, low_b = a & -a, b & -b
    if a == full & -low_a or b == full & -low_b:
        return full & -(low_a * low_b)
    out = 0
    q = 0
    while a:
        if a & 1:
            out |= b << q
        a >>= 1
        q += 1
    return out & full
