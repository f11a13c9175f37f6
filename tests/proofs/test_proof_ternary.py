"""Check of proofs/ternary_trees.md: t_p = C(3p, p)/(2p+1) from T = 1 + x T^3,
and the recursion exactly as App. A.2 prints it."""
from collections import Counter
from functools import lru_cache

import pytest
import sympy as sp

from pagenum.generators.ternary_trees import (
    count_by_recursion, count_ternary_trees, iter_ternary_trees, paper_recursion, parse,
)

P_MAX = 15


def closed(p):
    return sp.binomial(3 * p, p) / (2 * p + 1)


def test_series_solution_of_the_functional_equation():
    x = sp.Symbol("x")
    T = sp.Poly(1, x)
    for _ in range(P_MAX + 1):  # each step fixes one more coefficient
        T = sp.Poly(1, x) + sp.Poly(x, x) * T**3
        T = sp.Poly.from_list(T.all_coeffs()[-(P_MAX + 1):], x)  # truncate below x^16
    for p in range(P_MAX + 1):
        assert T.coeff_monomial(x**p) == closed(p)
    rest = sp.Poly(1, x) + sp.Poly(x, x) * T**3 - T  # T solves the equation up to x^15
    assert all(rest.coeff_monomial(x**n) == 0 for n in range(P_MAX + 1))
    assert rest.coeff_monomial(x ** (P_MAX + 1)) != 0  # and the truncation is visible


def test_lagrange_inversion_term():
    p = sp.Symbol("p", integer=True, positive=True)
    assert sp.simplify(sp.combsimp(sp.binomial(3 * p, p - 1) / p - closed(p))) == 0
    u = sp.Symbol("u")
    for n in range(1, P_MAX + 1):
        assert sp.Poly((1 + u) ** (3 * n), u).coeff_monomial(u ** (n - 1)) / n == closed(n)


def test_split_by_empty_slots_is_a_polynomial_identity():
    t = [sp.Integer(1)] + list(sp.symbols("t1:15"))  # generic t_1..t_14, t_0 = 1
    for p in range(2, 15):
        n = p - 1
        full = sum(t[i] * t[j] * t[n - i - j] for i in range(n + 1) for j in range(n + 1 - i))
        triple = sum(t[i] * t[j] * t[n - i - j] for i in range(1, n) for j in range(1, n - i))
        double = sum(t[i] * t[n - i] for i in range(1, n))
        assert sp.expand(full - (triple + 3 * double + 3 * t[n])) == 0


@lru_cache(maxsize=None)
def printed(p):
    """App. A.2 as printed: t_1 = 1, indices >= 1."""
    if p == 1:
        return 1
    n = p - 1
    triple = 0
    for i in range(1, n + 1):
        for j in range(1, n + 1):
            k = n - i - j
            if k >= 1:
                triple += printed(i) * printed(j) * printed(k)
    double = sum(printed(i) * printed(j) for i in range(1, n + 1) for j in range(1, n + 1) if i + j == n)
    return triple + 3 * double + 3 * printed(n)


def test_printed_recursion():
    assert [printed(p) for p in range(1, 6)] == [1, 3, 12, 55, 273]  # the paper's numbers
    for p in range(1, P_MAX + 1):
        assert printed(p) == closed(p) == count_ternary_trees(p) == paper_recursion(p) == count_by_recursion(p)


def _sizes(word):
    """Node counts of the root's three subtrees."""
    parent, pslot, _ = parse(word)
    sizes = [0, 0, 0]
    for u in range(1, len(parent)):
        v = u
        while parent[v] != 0:
            v = parent[v]
        sizes[pslot[v] - 1] += 1
    return tuple(sizes)


@pytest.mark.parametrize("p", range(1, 8))
def test_iteration(p):
    words = list(iter_ternary_trees(p))
    assert len(words) == len(set(words)) == closed(p)
    for w in words:
        parent, _, child = parse(w)
        assert len(w) == 3 * p and len(parent) == p
        assert sum(c is None for row in child for c in row) == 2 * p + 1
    by_sizes = Counter(_sizes(w) for w in words)
    for (i, j, k), m in by_sizes.items():
        assert i + j + k == p - 1 and m == closed(i) * closed(j) * closed(k)
    assert len(by_sizes) == (p + 1) * p // 2  # every (i, j, k) occurs
    if p >= 2:
        empties = Counter(sum(s == 0 for s in _sizes(w)) for w in words)  # empty root slots
        n = p - 1
        triple = sum(printed(i) * printed(j) * printed(n - i - j) for i in range(1, n) for j in range(1, n - i))
        double = sum(printed(i) * printed(n - i) for i in range(1, n))
        assert empties[0] == triple and empties[1] == 3 * double and empties[2] == 3 * printed(n)
        assert empties[3] == 0
