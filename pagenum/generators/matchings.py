"""Non-crossing perfect matchings, the assignment functions ``a_i`` of App. A.2.

Step 2 of App. A.2 pairs the tree leaves of each gap ``f_i + 1 .. f_{i+1} - 1``
by an involution without fixed points whose chords do not cross: a
non-crossing perfect matching of an interval (Catalan many).  Step 1 chooses
the gaps: ``k`` *separators* (the glued leaves ``f_1 < ... < f_k``) among ``n``
points such that every gap has even size.

Both steps together are a left-to-right scan with a stack: a point opens a
chord (push), closes the top chord (pop), or, on an empty stack, is a
separator.  :func:`count_scans` counts the completions of such a scan; the
pruned search of :mod:`pagenum.generators.tree_gluing` uses it to count what it skips.
"""
from __future__ import annotations

from functools import lru_cache
from itertools import combinations
from math import comb


def iter_matchings(points):
    """Yield the non-crossing perfect matchings of the sequence ``points``
    (in this order), each a tuple of pairs ``(x, y)`` with ``x`` before ``y``.
    The first point is paired with each admissible partner in turn."""
    points = tuple(points)
    if len(points) % 2:
        return
    if not points:
        yield ()
        return
    x = points[0]
    for k in range(1, len(points), 2):
        for inner in iter_matchings(points[1:k]):
            for outer in iter_matchings(points[k + 1:]):
                yield ((x, points[k]),) + inner + outer


@lru_cache(maxsize=None)
def count_matchings(n: int) -> int:
    """Number of non-crossing perfect matchings of ``n`` points in a row, by
    the first-point recursion (0 for odd ``n``); the Catalan number
    ``C_{n/2}`` (checked in the tests against the closed form)."""
    if n % 2:
        return 0
    if n == 0:
        return 1
    return sum(count_matchings(k - 1) * count_matchings(n - 1 - k) for k in range(1, n, 2))


def iter_separators(n: int, k: int):
    """Step 1: the strictly increasing ``(f_1, ..., f_k)`` in ``1..n`` with
    ``f_1`` odd, every difference odd and ``n - f_k`` even (every gap even)."""
    for f in combinations(range(1, n + 1), k):
        gaps = [f[0] - 1] + [f[i + 1] - f[i] - 1 for i in range(k - 1)] + [n - f[-1]] if k else [n]
        if all(g % 2 == 0 for g in gaps):
            yield f


def count_separators(n: int, k: int) -> int:
    """Number of step-1 sequences: ``(n - k)/2`` chord pairs spread over
    ``k + 1`` gaps, ``C((n - k)/2 + k, k)``."""
    if (n - k) % 2 or n < k:
        return 0
    return comb((n - k) // 2 + k, k)


def iter_gapped(n: int, k: int):
    """Steps 1 and 2 literally: ``(f, matching)`` for every separator
    sequence ``f`` and every choice of a non-crossing matching in each gap
    (points ``1..n``; pairs of points)."""
    for f in iter_separators(n, k):
        bounds = (0,) + f + (n + 1,)
        per_gap = [list(iter_matchings(range(lo + 1, hi))) for lo, hi in zip(bounds, bounds[1:])]
        yield from _products(f, per_gap, 0, ())


def _products(f, per_gap, i, acc):
    if i == len(per_gap):
        yield f, acc
        return
    for m in per_gap[i]:
        yield from _products(f, per_gap, i + 1, acc + m)


@lru_cache(maxsize=None)
def count_scans(r: int, h: int, s: int) -> int:
    """Ways to finish a scan with ``r`` points left, ``h`` chords open and
    ``s`` separators still to place (separators only at ``h = 0``); ending
    with no chord open and no separator left."""
    if r == 0:
        return 1 if h == 0 and s == 0 else 0
    if h + s > r or (r - h - s) % 2:
        return 0
    total = count_scans(r - 1, h + 1, s)
    if h:
        total += count_scans(r - 1, h - 1, s)
    elif s:
        total += count_scans(r - 1, 0, s - 1)
    return total


def count_gapped(n: int, k: int) -> int:
    """Number of (sequence, matchings) pairs of steps 1 and 2 on ``n`` points
    with ``k`` separators, by the scan recursion."""
    return count_scans(n, 0, k)
