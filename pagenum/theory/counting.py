"""Exact PAG counts without listing: the substitution (S), solved triangularly.

A PAG of the cell ``(2n, p)`` is a *3-layout*: a quadrangulation of a simple,
rooted ``2n``-gon with ``p`` faces whose interior vertices all have degree
>= 3 (``proofs/counting.md`` §0.2); ``Q3(n, p)`` is their number.  Deleting
interior vertices of degree <= 2 reduces every general layout
(:mod:`pagenum.theory.general_layouts`) to a unique 3-layout, its *core*, and
the general layouts with a given core are exactly the core with a face filler
in each of its ``p'`` faces and an edge filler on each of its ``2p' + n``
edges (:mod:`pagenum.theory.fillers`).  Hence (``proofs/counting.md`` §1)::

    sum_p G(n, p) z^p = sum_p' Q3(n, p') F^p' E^(2p'+n)                (n >= 2)
    sum_p G(1, p) z^p = (E - 1) + sum_p' Q3(1, p') F^p' E^(2p'+1)       (n = 1)   (S)

``F = z + O(z^2)`` and ``E = 1 + O(z)``, so (S) is unitriangular::

    Q3(n, p) = G(n, p) - [n = 1] [z^p] E - sum_{p' < p} Q3(n, p') [z^(p-p')] (F/z)^p' E^(2p'+n)   (S')

In generating-function form ``Q3(x, w) = G(x/E, z) - x (E - 1)/E`` with
``z = z(w)`` the inverse series of ``w = F(z) E(z)^2``.  Odd ``b`` has no PAG
(``proofs/parity.md``) and ``p < b/2 - 1`` none either (``proofs/euler.md``).

Cost: ``O((n + p)^2 p^2)`` for (R), ``O(p^3)`` for (F), ``O(n p^3)`` for (S')
big-integer operations; (12, 10) takes about a millisecond, the whole table
``b <= 40, p <= 30`` a tenth of a second.  The numbers grow with ``p``, so
the time is about ``2.1e-9 p^3.55 (n + p)^0.94`` seconds on one core
(:func:`estimated_seconds`, fitted to cold runs of cells up to (120, 200),
within a factor 1.7; ``python bench/limits.py`` measures it again): (400, 240)
takes about 4 minutes, and the command line asks for ``--yes`` above a minute.  This is the production count
(:func:`pagenum.count`); generator G's filling polynomial
(:func:`pagenum.generators.canonical_growth.count`) and the listings are its independent checks.
"""
from __future__ import annotations

from functools import lru_cache

from ..errors import PagError
from ..model.cells import check_cell
from .fillers import filler_series
from .general_layouts import evaluate_tables, general_count_closed, general_tables
from .series import mul, power, shift_down

COST = (2.1e-9, 3.55, 0.94)
"""``(a, alpha, beta)`` of the time model ``a p^alpha (n + p)^beta`` seconds (see the module docstring)."""
TABLES_SHARE = 0.8
"""The share of (R) in the time of one cell (profiled: (F) and (S') take the rest)."""
METHODS = ("recursion", "closed")
"""Where ``G(n, p)`` comes from: the recursion (R) (default) or Brown's closed form (a check)."""


def substitution_kernels(n: int, N: int):
    """Yield ``(p', [z^d] (F/z)^p' E^(2p'+n) for d = 0..N)`` for ``p' = 1..N``:
    the number of ways ``K(n, p', p' + d)`` to fill a core of ``(n, p')`` with
    ``d`` more faces (the columns of the triangular system (S'))."""
    fill = filler_series(N)
    phi = mul(shift_down(list(fill.F), N), mul(list(fill.E), list(fill.E), N), N)   # (F/z) E^2
    kern = power(list(fill.E), n, N)
    for pp in range(1, N + 1):
        kern = mul(kern, phi, N)
        yield pp, kern


def _general_row(n: int, p_max: int, method: str):
    if method == "recursion":
        t = general_tables(n, p_max)
        return [t.count(n, q) for q in range(p_max + 1)]
    if method == "closed":
        return [int(n == 1) if q == 0 else general_count_closed(n, q) for q in range(p_max + 1)]
    raise PagError(f"unknown method {method!r}: use one of {', '.join(METHODS)}")


@lru_cache(maxsize=256)
def core_row(n: int, p_max: int, method: str = "recursion") -> tuple:
    """``(Q3(n, 0), ..., Q3(n, p_max))``: the PAGs of ``(2n, p)``, ``p = 0..p_max``,
    by (S')."""
    if n < 1 or p_max < 0:
        raise PagError(f"need n >= 1 and p_max >= 0, got n = {n}, p_max = {p_max}")
    return tuple(_solve_row(n, _general_row(n, p_max, method), p_max))


def count_cell(b: int, p: int, method: str = "recursion") -> int:
    """The number of PAGs of ``(b, p)`` (``b`` even ``>= 2``, ``p >= 1``, else
    :class:`~pagenum.errors.CellError`); 0 for ``p < b/2 - 1``."""
    check_cell(b, p)
    n = b // 2
    if p < n - 1:
        return 0
    return core_row(n, p, method)[p]


def estimated_seconds(b: int, p: int) -> float:
    """The time model of :func:`count_cell` for ``(b, p)`` on one core, cold (0 where the count is 0)."""
    n = b // 2
    if p < n - 1:
        return 0.0
    a, alpha, beta = COST
    return a * float(p) ** alpha * float(n + p) ** beta


def count_cell_with_progress(b: int, p: int, progress) -> int:
    """:func:`count_cell` (method "recursion", not cached), calling
    ``progress(fraction)`` with the estimated share of the work done, 0..1."""
    check_cell(b, p)
    n = b // 2
    if p < n - 1:
        progress(1.0)
        return 0
    tables = evaluate_tables(n, p, lambda q: progress(TABLES_SHARE * (q / p) ** COST[1]))
    row = _solve_row(n, [tables.count(n, q) for q in range(p + 1)], p)
    progress(1.0)
    return row[p]


def count_table(b_max: int, p_max: int, method: str = "recursion") -> dict:
    """``{(b, p): count}`` for every even ``2 <= b <= b_max`` and ``1 <= p <= p_max``,
    in one pass (the rows share (R) and (F))."""
    if b_max < 2 or p_max < 1:
        raise PagError(f"need b_max >= 2 and p_max >= 1, got {b_max}, {p_max}")
    table = {}
    for b in range(2, b_max + 1, 2):
        row = _row_from_shared(b // 2, b_max // 2, p_max, method)
        for p in range(1, p_max + 1):
            table[(b, p)] = row[p]
    return table


def _row_from_shared(n, n_max, p_max, method):
    """Row ``n`` of (S') with ``G`` read from the shared table of ``(n_max, p_max)``."""
    if method != "recursion":
        return core_row(n, p_max, method)
    t = general_tables(n_max, p_max)
    return _solve_row(n, [t.count(n, q) for q in range(p_max + 1)], p_max)


def _solve_row(n, general, N):
    """Solve (S') for row ``n`` given ``general[q] = G(n, q)``, ``q <= N``."""
    E = filler_series(N).E
    q = [0] * (N + 1)
    acc = [0] * (N + 1)
    for pp, kern in substitution_kernels(n, N):
        c = q[pp] = general[pp] - (E[pp] if n == 1 else 0) - acc[pp]
        if c < 0:
            raise ArithmeticError(f"Q3({n}, {pp}) = {c} < 0: the substitution is broken")
        if c:
            for d in range(N - pp + 1):
                acc[pp + d] += c * kern[d]
    return q


def count_diagonal(i: int, n_max: int) -> list:
    """``[Q3(n, n - 1 + i) for n = 1..n_max]``: the PAGs of the cells
    ``(2n, n - 1 + i)`` with ``i`` interior layout vertices (0 where ``p < 1``)."""
    if i < 0 or n_max < 1:
        raise PagError(f"need i >= 0 and n_max >= 1, got i = {i}, n_max = {n_max}")
    p_max = max(1, n_max - 1 + i)
    table = count_table(2 * n_max, p_max)
    return [table[(2 * n, n - 1 + i)] if n - 1 + i >= 1 else 0 for n in range(1, n_max + 1)]
