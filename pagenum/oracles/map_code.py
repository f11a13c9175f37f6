"""A second canonical form, dart by dart, and generator T de-duplicated by it.

Independent of :mod:`pagenum.model.canonical` (which numbers *patches*
breadth-first from segment 1): here the map is a pair of permutations on its
darts, built directly from ``nbr``/``mate`` (``sigma``: the next dart
counter-clockwise around its vertex; ``alpha``: the other half of its edge),
rooted at the spoke dart of boundary vertex **b**.  Darts are numbered in the
order a breadth-first search meets them, looking at ``sigma(d)`` before
``alpha(d)``; the code lists, for every dart in that order, the numbers of
``sigma(d)`` and ``alpha(d)`` and the boundary label of its vertex (0 at a
patch).  A connected map has no automorphism fixing a dart, so the numbering
depends only on the map and the root: equal codes <=> the same rooted map
(the standard labelling of rooted combinatorial maps).

:func:`count_tree_by_map_code` runs generator T's raw candidates
(:func:`pagenum.generators.tree_gluing.iter_candidates`, every PAG once per spanning
tree) and de-duplicates them with this code instead of G's.  Tests and
``bench/dedup_check.py`` only.
"""
from __future__ import annotations

from collections import deque

from ..generators.tree_gluing import iter_candidates


def darts(b, p, I, nbr, mate):
    """``(sigma, alpha, label)`` of the map: boundary vertex ``k`` (1-based) has
    darts ``3(k-1) + (0: to k+1, 1: spoke, 2: to k-1)``, patch ``j`` (0-based)
    darts ``3b + 4j + s`` for its sides S, E, N, W, counter-clockwise."""
    n = 3 * b + 4 * p
    sigma, alpha, label = [0] * n, [0] * n, [0] * n
    for k in range(b):
        for i in range(3):
            sigma[3 * k + i] = 3 * k + (i + 1) % 3
            label[3 * k + i] = k + 1
        nxt = 3 * ((k + 1) % b) + 2
        alpha[3 * k], alpha[nxt] = nxt, 3 * k
    for j in range(p):
        for s in range(4):
            d = 3 * b + 4 * j + s
            sigma[d] = 3 * b + 4 * j + (s + 1) % 4
            v, m = nbr[j][s], mate[j][s]
            other = 3 * (v - 1) + 1 if v <= b else 3 * b + 4 * (v - b - 1) + m
            alpha[d], alpha[other] = other, d
    if sorted(alpha) != list(range(n)) or any(alpha[alpha[d]] != d for d in range(n)):
        raise ValueError("the sides do not pair up into edges")
    return sigma, alpha, label


def map_code(b, p, I, nbr, mate) -> tuple:
    """The rooted-map code (module docstring); root: the spoke of vertex ``b``."""
    sigma, alpha, label = darts(b, p, I, nbr, mate)
    root = 3 * (b - 1) + 1
    number = {root: 0}
    order = deque([root])
    code = []
    while order:
        d = order.popleft()
        for e in (sigma[d], alpha[d]):
            if e not in number:
                number[e] = len(number)
                order.append(e)
        code.append((number[sigma[d]], number[alpha[d]], label[d]))
    if len(number) != len(sigma):
        raise ValueError("the map is not connected")
    return tuple(code)


def pag_map_code(pag) -> tuple:
    """:func:`map_code` of a :class:`~pagenum.model.pag.PAG`."""
    return map_code(pag.b, pag.p, pag.I, pag.nbr, pag.mate)


def count_tree_by_map_code(b: int, p: int) -> dict:
    """Generator T with the de-duplication by :func:`map_code`:
    ``{"raw": candidates, "distinct": distinct rooted maps}``."""
    seen = set()
    raw = 0
    for _, I, nbr, mate in iter_candidates(b, p, "raw"):
        raw += 1
        seen.add(map_code(b, p, I, nbr, mate))
    return {"raw": raw, "distinct": len(seen)}
