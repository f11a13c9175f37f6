"""Check of proofs/appendix_a_bounds.md: the three bounds of App. A.2 against
what generator T produces, and the exact numbers behind them."""
from collections import Counter, defaultdict
from functools import lru_cache
from itertools import combinations
from math import comb, factorial, prod

import pytest
import sympy as sp

from pagenum.generators.ternary_trees import count_ternary_trees
from pagenum.generators.tree_gluing import iter_candidates, paper_bounds, tree_stats
from tests.helpers import even_gap_sequences as sequences

CELLS = [(b, p) for b in range(2, 13, 2) for p in range(1, 8)]
CELLS_8 = [(b, 8) for b in range(2, 13, 2)]


# ------------------------------------------------------------ written afresh
def gaps(n, f):
    cuts = (0,) + tuple(f) + (n + 1,)
    return [hi - lo - 1 for lo, hi in zip(cuts, cuts[1:])]


def _crosses(c, d):
    (a, b), (x, y) = sorted(c), sorted(d)
    return a < x < b < y or x < a < y < b


def _perfect(points):
    if not points:
        yield ()
        return
    for i in range(1, len(points)):
        for rest in _perfect(points[1:i] + points[i + 1:]):
            yield ((points[0], points[i]),) + rest


def nc_brute(g):
    """Non-crossing perfect matchings of g points, by filtering all of them."""
    return sum(1 for m in _perfect(tuple(range(g))) if not any(_crosses(c, d) for c, d in combinations(m, 2)))


@lru_cache(maxsize=None)
def nc(g, h=0):
    """Non-crossing perfect matchings of g points in a row, as open/close words
    (a point opens a chord or closes the innermost open one) with h open."""
    if g == 0:
        return int(h == 0)
    return nc(g - 1, h + 1) + (nc(g - 1, h - 1) if h else 0)


def catalan(n):
    return comb(2 * n, n) // (n + 1)


def double_factorial_odd(M):
    """(M-1)!! = M! / (2^(M/2) (M/2)!), the perfect matchings of M points."""
    return prod(range(M - 1, 0, -2))


def leaf_sequence(b, nbr, mate):
    """f of a T candidate, read off its output: patch b+1+u is node u, side 0
    of every node is its parent dart (the root's faces b), so side s of u
    leads to a child exactly when it is glued to a side 0.  f lists the
    planar (depth-first, slots in order) positions of the spokes of 1..b-1
    among the 2p+1 leaves."""
    order = []

    def visit(u):
        for s in (1, 2, 3):
            v = nbr[u][s]
            if v > b and mate[u][s] == 0:
                visit(v - b - 1)
            else:
                order.append(v)

    visit(0)
    pos = {v: i for i, v in enumerate(order, 1) if v <= b}
    return tuple(pos[k] for k in range(1, b))


# ------------------------------------------------------------------ identities
def test_formulas_symbolically():
    n, b, h = sp.symbols("n b h", integer=True, positive=True)
    # Lagrange: [x^n] C(x)^b = (b/n) C(2n+b-1, n-1) = b/(2n+b) C(2n+b, n)
    assert sp.simplify(sp.combsimp(b / n * sp.binomial(2 * n + b - 1, n - 1)
                                   - b / (2 * n + b) * sp.binomial(2 * n + b, n))) == 0
    # the Catalan series solves C = 1 + x C^2, and its powers have those coefficients
    x = sp.Symbol("x")
    C = (1 - sp.sqrt(1 - 4 * x)) / (2 * x)
    assert sp.simplify(1 + x * C**2 - C) == 0
    series = sp.Poly(sp.series(C, x, 0, 9).removeO(), x)
    assert [series.coeff_monomial(x**nn) for nn in range(9)] == [catalan(nn) for nn in range(9)]
    power = sp.Poly(1, x)
    for bb in range(1, 13):
        power = sp.Poly.from_list((power * series).all_coeffs()[-9:], x)  # C^bb below x^9
        for nn in range(9):
            assert power.coeff_monomial(x**nn) == sp.Rational(bb, 2 * nn + bb) * sp.binomial(2 * nn + bb, nn)
    # M!/(2^(M/2)(M/2)!) = (M-1)!!, and Catalan(h) <= it
    for M in range(0, 30, 2):
        assert factorial(M) // (2 ** (M // 2) * factorial(M // 2)) == double_factorial_odd(M)
        assert catalan(M // 2) <= double_factorial_odd(M)
        assert (catalan(M // 2) == double_factorial_odd(M)) == (M <= 2)


def test_matching_counts():
    for g in range(0, 11):
        assert nc(g) == nc_brute(g) == (catalan(g // 2) if g % 2 == 0 else 0)
    for g in range(0, 40, 2):
        assert nc(g) == catalan(g // 2)


def test_paper_bounds_are_the_printed_formulas():
    for b, p in CELLS + CELLS_8:
        M = 2 * p - b + 2
        pb = paper_bounds(b, p)
        assert pb["M"] == M and pb["sequences"] == comb(2 * p + 1, b - 1)
        if M >= 0:
            assert pb["pairings"] == factorial(M) // (2 ** (M // 2) * factorial(M // 2))
            assert pb["duplicates"] == comb(p - 1 + M // 2, M // 2)


# ----------------------------------------------- step 1 and step 2, exactly
@pytest.mark.parametrize("b,p", CELLS + CELLS_8)
def test_exact_numbers_and_the_first_two_bounds(b, p):
    L, M = 2 * p + 1, 2 * p - b + 2
    seqs = sequences(L, b - 1)
    if M < 0:
        assert seqs == [] and comb(L, b - 1) == 0
        return
    h = M // 2
    assert len(seqs) == comb(h + b - 1, b - 1) <= comb(L, b - 1)
    assert (len(seqs) == comb(L, b - 1)) == (M == 0)
    pairings = [prod(nc(g) for g in gaps(L, f)) for f in seqs]
    assert max(pairings) == catalan(h) <= double_factorial_odd(M)
    assert pairings[0] == catalan(h)  # f = (1, ..., b-1): every pair in the last gap
    per_tree = sum(pairings)
    assert per_tree * (M + b) == b * comb(M + b, h)
    t = count_ternary_trees(p)
    assert t * per_tree <= t * comb(L, b - 1) * double_factorial_odd(M)  # the paper's product
    if M == 2:  # read as a bound on all pairings of a tree it would fail
        assert per_tree > double_factorial_odd(M)


# ------------------------------------------------------ against generator T
@pytest.mark.parametrize("b,p", [pytest.param(b, p, marks=pytest.mark.slow) if p == 7 and b > 2 else (b, p)
                                 for b, p in CELLS])
def test_tree_stats_against_exact_numbers_and_bounds(b, p):
    st = tree_stats(b, p)
    L, M = 2 * p + 1, 2 * p - b + 2
    t = count_ternary_trees(p)
    assert st["trees"] == t
    if M < 0:
        assert st["raw"] == st["candidates"] == st["sequences_per_tree"] == 0
        return
    h = M // 2
    bounds = paper_bounds(b, p)
    assert st["sequences_per_tree"] == len(sequences(L, b - 1)) == comb(h + b - 1, b - 1) <= bounds["sequences"]
    assert st["max_pairings_per_sequence"] == catalan(h) <= bounds["pairings"]
    assert st["candidates"] * (M + b) == t * b * comb(M + b, h)
    assert st["raw"] <= st["candidates"] <= t * bounds["sequences"] * bounds["pairings"]
    if st["raw"]:
        assert st["max_multiplicity"] <= bounds["duplicates"]
        assert (st["max_multiplicity"] == bounds["duplicates"]) == (M <= 2)
        assert st["max_repeats_within_tree"] == 1


@pytest.mark.parametrize("b,p", [(b, p) for b, p in CELLS if p <= 6])
def test_produced_per_tree_and_sequence(b, p):
    """T's surviving candidates, split by tree and by leaf sequence f read off
    the candidate: no more sequences per tree, nor pairings per sequence, than
    the exact numbers (and the bounds) allow."""
    M = 2 * p - b + 2
    per = defaultdict(Counter)
    allowed = set(sequences(2 * p + 1, b - 1))
    for t, I, nbr, mate in iter_candidates(b, p, "raw"):
        f = leaf_sequence(b, nbr, mate)
        assert f in allowed
        per[t][f] += 1
    if M < 0:
        assert not per
        return
    h = M // 2
    for t, by_f in per.items():
        assert len(by_f) <= comb(h + b - 1, b - 1) <= comb(2 * p + 1, b - 1)
        assert max(by_f.values()) <= catalan(h) <= double_factorial_odd(M)
