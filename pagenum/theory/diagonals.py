"""Closed forms along the diagonals ``i = p - b/2 + 1`` (App. A).

Write ``b = 2n``, so a PAG of the diagonal ``i`` has ``p = n - 1 + i`` patches
and ``i`` interior layout vertices.  With ``X(n) = C(3n-3, n-2)``:

====  ==========================================  =========
 i    number of PAGs of ``(2n, n - 1 + i)``       status
====  ==========================================  =========
 0    ``C(3n-3, n-1) / (2n-1)`` (Fuss-Catalan)    proved
 1    ``(n-2)/n * X(n)``  (``= 2 C(3n-3, n-3)``)  proved
 2    ``(n-2)/2 * X(n)``  (``= n C(3n-3, n-3)``)  proved
 3    ``(n-2)(n+3)/6 * X(n)``                     proved (four kernels)
 4    ``(n+2)(n^2+5n-8)/24 * X(n)``               computer-assisted, twice
 5    ``(n^4+16n^3+71n^2+116n-180)/120 * X(n)``   computer-assisted, twice
====  ==========================================  =========

for every ``n >= 2`` (``n = 1``, ``b = 2``, gives 0 for ``i = 1..5``).  Proof:
``proofs/diagonals.md`` (kernels); ``i = 4, 5`` again without kernels in
``proofs/counting.md`` §8 (:mod:`pagenum.theory.diagonal_ratios`, which gives
every ``i``; ``R_6`` is not a polynomial).  The method, implemented here independently of
generator G (:mod:`pagenum.theory.kernels`):

1. **Bridge decomposition.**  The bridges of the inner graph cut a PAG into
   *cores* (2-edge-connected pieces, or single patches) carrying ``2k``
   *stubs* (spokes or bridge ends).  With ``c(k, j)`` the number of cores with
   ``2k`` stubs and ``j`` bounded faces, rooted at a stub, the generating
   function ``B(t, u) = 1 + B * C(t B^2)``, ``C(s) = sum c(k,j) u^j s^(k-1)``,
   has ``[t^(n-1) u^i] B`` = number of PAGs of ``(2n, n-1+i)``
   (:func:`independent_counts`), and by Lagrange inversion
   ``= [s^(n-1) u^i] (1 - C(s))^-(2n-1) / (2n-1)`` (:func:`derived_ratio`).
2. **Cores by kernels.**  ``j = 0``: one patch (``c(2,0) = 1``); ``j = 1``: a
   cycle (``c(k,1) = 2``, ``k >= 3``); ``j >= 2``: suppressing the degree-2
   patches leaves a plane *kernel* with degrees 3 and 4 and
   ``V3 + 2 V4 = 2j - 2``.  :func:`rooted_kernel_maps` lists every rooted plane
   map of that kind (canonical construction, all genera, then Euler's
   formula); :func:`kernel_series` counts the ways to subdivide its outer
   edges, which gives ``Omega_j(s) = sum_k c(k,j) s^k / k`` as an exact
   rational function (:func:`omega_terms`).

:mod:`pagenum.tables.diagonals_table` puts the closed forms beside the counts of
generator G (listing every PAG) and of the core decomposition and writes
``tables/diagonals.{md,csv}`` (``pagenum diagonals``).
"""
from __future__ import annotations

from fractions import Fraction
from math import comb

from ..errors import PagError
from .kernels import I_PROVED

_ONE = Fraction(1)
# R_i(n), the count divided by C(3n-3, n-2): exact Fractions for an integer n,
# sympy expressions for a sympy symbol n (:func:`stated_ratio`)
_RATIO = {
    0: lambda n: _ONE / (n - 1),
    1: lambda n: (n - 2) * _ONE / n,
    2: lambda n: (n - 2) * _ONE / 2,
    3: lambda n: (n - 2) * (n + 3) * _ONE / 6,
    4: lambda n: (n + 2) * (n * n + 5 * n - 8) * _ONE / 24,
    5: lambda n: (n ** 4 + 16 * n ** 3 + 71 * n ** 2 + 116 * n - 180) * _ONE / 120,
}

FORMULAS = {
    0: "C(3n-3, n-1)/(2n-1)  (Fuss-Catalan, = C(3n-3, n-2)/(n-1))",
    1: "(n-2)/n * C(3n-3, n-2)  (= 2 C(3n-3, n-3))",
    2: "(n-2)/2 * C(3n-3, n-2)  (= n C(3n-3, n-3))",
    3: "(n-2)(n+3)/6 * C(3n-3, n-2)",
    4: "(n+2)(n^2+5n-8)/24 * C(3n-3, n-2)",
    5: "(n^4+16n^3+71n^2+116n-180)/120 * C(3n-3, n-2)",
}


def diagonal_cell(i: int, n: int):
    """The cell ``(b, p)`` of diagonal ``i`` with ``b = 2n``."""
    return 2 * n, n - 1 + i


def fuss_catalan(p: int) -> int:
    """Ternary trees with ``p`` nodes: ``C(3p, p) / (2p + 1)``."""
    return comb(3 * p, p) // (2 * p + 1)


def _binom(a, k):
    return comb(a, k) if 0 <= k <= a else 0


def closed_form(i: int, n: int) -> int:
    """The closed form of diagonal ``i`` at ``b = 2n`` (``0 <= i <= 5``, ``n >= 1``,
    and ``n >= 2`` for ``i = 0`` where ``p = n - 1`` must be positive)."""
    if i not in _RATIO:
        raise PagError(f"i = {i}: closed forms are known for i = 0..{I_PROVED} only")
    if n < 1 or (i == 0 and n < 2):
        raise PagError(f"n = {n}: the cell (2n, n-1+i) needs b >= 2 and p >= 1")
    if i == 0:
        return fuss_catalan(n - 1)
    x = _binom(3 * n - 3, n - 2)
    if x == 0:
        return 0
    value = _RATIO[i](n) * x
    if value.denominator != 1:
        raise ArithmeticError(f"closed form of diagonal {i} not an integer at n = {n}: {value}")
    return int(value)


def stated_ratio(i: int):
    """The closed form's ratio ``R_i(n)`` (count / ``C(3n-3, n-2)``) as a sympy
    expression in the symbol ``n`` (the same table as :func:`closed_form`)."""
    import sympy as sp

    return sp.nsimplify(_RATIO[i](sp.Symbol("n")))
