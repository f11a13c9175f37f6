"""PAGs valid for a corner pattern, counted without listing: the ear recursion.

Proof: ``proofs/valid_counting.md``.  For ``b >= 4`` a PAG of ``(b, p)`` is valid for a
corner pattern (condition (2) of §3) iff in its quad layout (a 3-layout of the b-gon,
``proofs/pag_quadrangulation.md``) every non-convex corner has degree >= 3, i.e. is the end
of an interior layout edge (§1 of the proof); for ``b = 2`` iff both corners have, as soon as
one corner is non-convex (§1).  ``V_w(z) = sum_p V(w, p) z^p`` counts the 3-layouts of the
polygon whose *cyclic word* ``w`` marks the corners that must have degree >= 3.  For a
marked corner ``k`` (§2)::

    V_w = V_{w - k} - z V_{w'} - z sum_j A_j B_j                                   (E)

``w - k`` unmarks ``k``; the other two terms count the layouts where ``k`` has degree 2,
so that one quad ``f = (c_{k-1}, c_k, c_{k+1}, x)`` holds both its segments: ``x`` an
interior vertex (remove ``f``: ``x`` becomes the corner ``k`` of ``w'``, marked, and the two
neighbours ``k +- 1`` are unmarked, their degrees drop by one), or ``x`` the corner ``c_j``
(``f`` cuts the polygon into two pieces ``A_j``, ``B_j`` with their own words, a
one-edge piece allowed where its corner may have degree 2).  If ``w' = w`` the term moves to
the left: ``V_w = (V_{w - k} - z sum_j A_j B_j) / (1 + z)``.  Unmarked words are the plain
counts ``Q3`` of :mod:`pagenum.theory.counting`.

Every word met is, up to rotation, a marked corner, one more letter, an arc of the
pattern and a run of unmarked corners (§3), so at most ``2 b^3`` words, each
``O(b p^2)`` big-integer products: polynomial in ``b`` and ``p``, milliseconds for the
b = 20 ship up to ``p = 14``.  This is the production count
(:meth:`pagenum.ValidCell.cardinality`); the pattern filling polynomial of generator G
(:func:`pagenum.generators.pattern_rules.count_valid`) and the listings are its
independent checks.
"""
from __future__ import annotations

import sys
from functools import lru_cache

from ..errors import PagError
from .counting import core_row
from .fewest import lemma1_patches

COST = (3.0e-8, 3.0, 2.0)
"""``(a, alpha, beta)``: the time is about ``a min(b, 2p + 2)^alpha p^beta`` seconds on one core or less
(:func:`estimated_seconds`; fitted to cold runs up to (100, 60) with all-N, alternating and random patterns:
17.7 / 10.6 / 46.5 s there against the estimate's 108 s; ``python bench/valid_count.py --limits`` measures
it again, ``docs/benchmarks.md``)."""


def _rotated(w: tuple) -> tuple:
    """``w`` turned to start at its first marked corner (``V`` is rotation invariant)."""
    if True in w:
        k = w.index(True)
        return w[k:] + w[:k]
    return w


class EarRecursion:
    """``V_w(z)`` up to ``z^p_max`` for cyclic words ``w`` (tuples of bools, True where the
    corner must have degree >= 3), memoised over the words met (at most ``2 b^3``, §3)."""

    def __init__(self, p_max: int):
        self.p_max = p_max
        self.memo: dict[tuple, list] = {}

    def series(self, w: tuple) -> list:
        """``[V(w, 0), ..., V(w, p_max)]`` (§2; ``w`` of even length >= 2)."""
        w = _rotated(tuple(w))
        if len(w) // 2 - 1 > self.p_max:   # fewer than b/2 - 1 patches: no layout (proofs/euler.md)
            return [0] * (self.p_max + 1)
        if w not in self.memo:
            self.memo[w] = self._solve(w) if True in w else list(core_row(len(w) // 2, self.p_max))
        return self.memo[w]

    def _solve(self, w: tuple) -> list:
        N, m = self.p_max, len(w)          # w[0] is marked (rotated)
        rest = list(self.series((False,) + w[1:]))                  # V_{w - k}
        cut = self._apex_on_boundary(w)
        for q in range(1, N + 1):
            rest[q] -= cut[q - 1]
        w_ear = (True, False) + w[2:m - 1] + (False,) if m > 2 else (True, False)
        if _rotated(w_ear) == w:           # (1 + z) V_w = rest
            out = [0] * (N + 1)
            for q in range(N + 1):
                out[q] = rest[q] - (out[q - 1] if q else 0)
            return out
        ear = self.series(w_ear)                                    # apex interior
        return [rest[0]] + [rest[q] - ear[q - 1] for q in range(1, N + 1)]

    def _apex_on_boundary(self, w: tuple) -> list:
        """``sum_j A_j B_j`` (§2, case x = c_j): the quad ``(c_{m-1}, c_0, c_1, c_j)`` cuts the
        polygon into the piece over corners ``1..j`` and the piece over ``j..m-1``."""
        N, m = self.p_max, len(w)
        total = [0] * N
        for j in range(2, m - 1, 2):
            a = list(self.series((False,) + w[2:j] + (False,)))     # corners c_1 .. c_j, ends free
            b = list(self.series((False,) + w[j + 1:m - 1] + (False,)))
            a[0] = int(j == 2 and not w[1])                         # one edge: c_1 keeps degree 2
            b[0] = int(j == m - 2 and not w[m - 1])
            for s, x in enumerate(a[:N]):
                if x:
                    for t, y in enumerate(b[:N - s]):
                        if y and not (s == t == 0 and w[j]):        # f alone (m = 4): c_j has degree 2
                            total[s + t] += x * y
        return total


@lru_cache(maxsize=128)
def valid_row(flags: tuple, p_max: int) -> tuple:
    """``(V(0), ..., V(p_max))``: the PAGs of ``(len(flags), p)`` valid for the corner
    pattern ``flags`` (True = non-convex), ``p = 0..p_max`` (§1: the degree word)."""
    b = len(flags)
    if b < 2 or b % 2 or p_max < 0:
        raise PagError(f"need an even b >= 2 and p_max >= 0, got b = {b}, p_max = {p_max}")
    word = tuple(bool(f) for f in flags)
    if b == 2 and any(word):               # b = 2: one patch on both segments iff a corner has degree 2
        word = (True, True)
    depth = sys.getrecursionlimit()
    sys.setrecursionlimit(max(depth, 8 * b + 1000))  # the words nest about 2 b deep (one mark or arc a level)
    try:
        row = EarRecursion(p_max).series(word)
    finally:
        sys.setrecursionlimit(depth)
    return (0,) + tuple(row[1:])


def count_valid_cell(b: int, p: int, pattern) -> int:
    """The number of PAGs of ``(b, p)`` valid for ``pattern`` (a
    :class:`~pagenum.model.corner_pattern.CornerPattern` of ``b`` corners), exact, without
    listing: the ear recursion (E)."""
    if b % 2 or p < 1:
        return 0
    return valid_row(tuple(pattern.flags), p)[p]


def count_valid_up_to(pattern, p_max: int) -> int:
    """The PAGs with ``p <= p_max`` valid for ``pattern`` (a corner pattern of b corners), all cells
    together (0 for odd b)."""
    flags = tuple(pattern.flags)
    return 0 if len(flags) % 2 or p_max < 1 else sum(valid_row(flags, p_max))


def least_valid_p(pattern, p_max: int | None = None) -> int | None:
    """The least p for which a PAG of ``(b, p)`` is valid for ``pattern`` (b even), read off the counts:
    at most Lemma 1's ``b + b/2`` (6 and 5 for b = 2, 4; ``proofs/lemma1.md``); with ``p_max``, None if
    it is above ``p_max`` (then only the cells up to ``p_max`` are counted, nothing for ``p_max < b/2 - 1``).
    The same number as :func:`pagenum.theory.fewest.fewest_patches` (an independent algorithm that also
    gives a witness; both are tested against each other), in polynomial time."""
    flags = tuple(pattern.flags)
    b = len(flags)
    if b % 2 or b < 2:
        raise PagError(f"b = {b}: a PAG needs an even b >= 2 (proofs/parity.md)")
    lemma1 = lemma1_patches(b)
    caps = sorted({min(b // 2 + 3, lemma1), lemma1} if p_max is None else {min(p_max, lemma1)})
    for cap in caps:
        row = valid_row(flags, cap) if cap >= b // 2 - 1 else (0,) * (cap + 1)
        found = [p for p in range(1, cap + 1) if row[p]]
        if found:
            return found[0]
    if p_max is None:
        raise AssertionError(f"Lemma 1 promises a valid PAG with {lemma1} patches for b = {b}")
    return None


QUICK_SECONDS = 10.0
"""What reports and messages may spend on a count they add (``paramopt check``, a search's summary and refusal)."""


def quick(b: int, p: int) -> bool:
    """Whether counting the cells up to ``(b, p)`` is estimated to take at most :data:`QUICK_SECONDS`."""
    return estimated_seconds(b, p) <= QUICK_SECONDS


def estimated_seconds(b: int, p: int) -> float:
    """An upper estimate of :func:`count_valid_cell`'s time in seconds (``COST``; words longer than
    ``2p + 2`` corners are cut at once, so a cell with ``p < b/2 - 1`` costs nothing)."""
    if p < b // 2 - 1:
        return 0.0
    a, alpha, beta = COST
    return a * min(b, 2 * p + 2) ** alpha * max(p, 1) ** beta
