"""General layouts: quadrangulations of a simple ``2n``-gon, any interior degrees.

A *general layout* of ``(n, p)`` is a rooted quadrangulation of a disk whose
boundary is a simple cycle of ``2n`` edges, with ``p`` faces; multiple edges
and interior vertices of any degree are allowed (``proofs/counting.md`` §0).
``G(n, p)`` is their number.  The PAGs are the layouts whose interior vertices
all have degree >= 3; :mod:`pagenum.theory.counting` gets them from ``G`` by
the substitution (S).

Deleting the root edge cuts a layout into one, two or three smaller pieces
(``proofs/counting.md`` §2, the four *types*); with ``s_1(0) = 1`` for the
degenerate 2-gon (a single edge) and ``s_k(q) = G(k, q)`` otherwise::

    s_n(p) = s_{n+1}(p-1) + 2 T2_{n+1}(p-1) + T3_{n+1}(p-1)                 (R)

    T2_m(q) = sum_{k1+k2=m, a1+a2=q} s_k1(a1) s_k2(a2)
    T3_m(q) = sum_{k1+k2+k3=m, a1+a2+a3=q} s_k1(a1) s_k2(a2) s_k3(a3)   (all k >= 1)

The terms are the types 1 (``s``), 2 and 3 (``T2`` each) and 4 (``T3``); the
sampler (:mod:`pagenum.theory.sampling`) uses them as the probabilities of the
types.  :func:`general_count_closed` is the closed form of Brown (1965), in
the form of Bouttier and Guitter (2009).  The counts never use it: it checks
(R), tunes the sampler's size parameter (any choice is correct), and is the
theorem behind the symbolic diagonals (:mod:`pagenum.theory.diagonal_ratios`)
and the row asymptotics (:mod:`pagenum.theory.asymptotics`).
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from math import factorial


@dataclass(frozen=True)
class GeneralTables:
    """The tables of (R): ``s[k][q]``, ``T2[m][q]``, ``T3[m][q]`` for
    ``k, m <= n_max + p_max + 1`` and ``q <= p_max`` (enough for every cell
    ``(n, p)`` with ``n <= n_max``, ``p <= p_max``: each step of (R) lengthens
    the boundary by at most one)."""

    n_max: int
    p_max: int
    s: tuple
    T2: tuple
    T3: tuple

    def count(self, n: int, p: int) -> int:
        """``G(n, p)`` (``0 <= p <= p_max``; ``G(1, 0) = 1`` is the degenerate 2-gon)."""
        return self.s[n][p]


@lru_cache(maxsize=16)
def general_tables(n_max: int, p_max: int) -> GeneralTables:
    """Evaluate (R) up to ``(n_max, p_max)`` (cached; :func:`evaluate_tables`)."""
    return evaluate_tables(n_max, p_max)


def evaluate_tables(n_max: int, p_max: int, progress=None) -> GeneralTables:
    """Evaluate (R) up to ``(n_max, p_max)``; ``progress(p)`` is called after
    each level ``p = 1..p_max`` (the levels cost more as ``p`` grows).

    Level by level in the number of faces ``q``: with the boundary polynomials
    ``S_a(y) = sum_k s_k(a) y^k``, ``T2`` at level ``q`` is ``sum_a S_a S_{q-a}``
    and ``T3`` is ``sum_a S_a T2_{q-a}``.  The products of polynomials in ``y``
    are done as products of integers (Kronecker substitution: coefficient ``k``
    in bits ``k w .. (k+1) w - 1``, ``w`` larger than any sum met), which is
    exact and lets CPython's big-integer multiplication do the convolutions.
    """
    K = n_max + p_max + 1
    s = [[0] * (p_max + 1) for _ in range(K + 1)]
    T2 = [[0] * (p_max + 1) for _ in range(K + 1)]
    T3 = [[0] * (p_max + 1) for _ in range(K + 1)]
    s[1][0] = 1
    bits = 1           # bits of the largest entry of s and T2 so far
    width = 0          # slot width of the packed polynomials (a multiple of 8)
    packed_s, packed_t2 = [], []
    for p in range(1, p_max + 1):
        q = p - 1
        top = n_max + p_max - q  # the largest m = n + 1 for which s_n(p) is still needed
        need = 2 * bits + (K + 1).bit_length() + (q + 2).bit_length() + 2
        if need > width:   # repack everything with headroom, so this happens every few levels only
            width = 8 * ((need + 64 + 7) // 8)
            packed_s = [_pack([s[k][a] for k in range(K + 1)], width) for a in range(q)]
            packed_t2 = [_pack([T2[k][a] for k in range(K + 1)], width) for a in range(q)]
        packed_s.append(_pack([s[k][q] for k in range(K + 1)], width))
        mask = (1 << (width * top)) - 1   # only y-degrees < top matter in a factor (the other has k >= 1)
        low = [x & mask for x in packed_s]
        half = sum(low[a] * low[q - a] for a in range((q + 1) // 2))
        middle = low[q // 2] ** 2 if q % 2 == 0 else 0
        T2q = _unpack(2 * half + middle, width, top + 1)
        for m in range(2, top + 1):
            T2[m][q] = T2q[m]
        packed_t2.append(_pack([T2[k][q] for k in range(K + 1)], width))
        T3q = _unpack(sum(low[a] * (packed_t2[q - a] & mask) for a in range(q + 1)), width, top + 1)
        for m in range(3, top + 1):
            T3[m][q] = T3q[m]
        for n in range(1, top):
            s[n][p] = s[n + 1][q] + 2 * T2[n + 1][q] + T3[n + 1][q]
        bits = max(bits, max(max(T2q), max(s[n][p] for n in range(1, top))).bit_length())
        if progress is not None:
            progress(p)
    freeze = lambda rows: tuple(tuple(r) for r in rows)  # noqa: E731
    return GeneralTables(n_max, p_max, freeze(s), freeze(T2), freeze(T3))


def _pack(coefficients, width):
    """``sum_k c_k 2^(k width)`` for non-negative ``c_k < 2^width``."""
    nbytes = width // 8
    return int.from_bytes(b"".join(c.to_bytes(nbytes, "little") for c in coefficients), "little")


def _unpack(value, width, count):
    """The first ``count`` coefficients of a packed polynomial."""
    nbytes = width // 8
    raw = value.to_bytes(max(1, (value.bit_length() + 7) // 8), "little").ljust(count * nbytes, b"\0")
    return [int.from_bytes(raw[k * nbytes:(k + 1) * nbytes], "little") for k in range(count)]


def general_count(n: int, p: int) -> int:
    """``G(n, p)`` by the recursion (R)."""
    if n < 1 or p < 0:
        return 0
    return general_tables(n, max(p, 1)).count(n, p)


def general_count_closed(n: int, p: int) -> int:
    """Brown's closed form for ``G(n, p)``, ``n >= 1``, ``p >= 1``::

        G(n, p) = 3^(p-n) (3n)! (2p+n-1)! / (n! (2n-1)! (p-n+1)! (p+2n)!)

    (0 for ``p < n - 1``).  Never used by the counts (module docstring)."""
    if n < 1 or p < max(1, n - 1):
        return 0
    value = (Fraction(3) ** (p - n) * factorial(3 * n) * factorial(2 * p + n - 1)
             / (factorial(n) * factorial(2 * n - 1) * factorial(p - n + 1) * factorial(p + 2 * n)))
    if value.denominator != 1:
        raise ArithmeticError(f"Brown's formula is not an integer at (n, p) = ({n}, {p})")
    return int(value)
