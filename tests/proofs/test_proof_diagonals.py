"""Checks of proofs/diagonals.md: closed forms along the diagonals i = p - b/2 + 1."""
import csv
from fractions import Fraction
from math import comb

import pytest
import sympy as sp

from pagenum import iter_codes, iter_pags
from pagenum.tables import diagonals_table as T
from pagenum.theory import diagonals as D
from pagenum.theory import kernels as kernels_mod


def binom(a, k):
    return comb(a, k) if 0 <= k <= a else 0


# ---- the statement ---------------------------------------------------------------------------


def test_closed_forms_are_the_stated_ones():
    # as given in the issue, with X = C(3n-3, n-2)
    for n in range(2, 60):
        X = binom(3 * n - 3, n - 2)
        assert D.closed_form(0, n) == comb(3 * (n - 1), n - 1) // (2 * n - 1)
        assert D.closed_form(1, n) == Fraction(n - 2, n) * X
        assert D.closed_form(2, n) == Fraction(n - 2, 2) * X
        assert D.closed_form(3, n) == Fraction((n - 2) * (n + 3), 6) * X
    for i in range(1, 6):
        assert D.closed_form(i, 1) == 0  # b = 2 has no PAG with fewer than 6 interior vertices


def test_closed_form_rejects_what_it_does_not_cover():
    with pytest.raises(ValueError):
        D.closed_form(6, 5)
    with pytest.raises(ValueError):
        D.closed_form(0, 1)


# ---- against generator G (small cells; the table goes further) --------------------------------


@pytest.mark.slow
def test_against_generator_G():
    rows = T.diagonal_rows(6, 3)
    assert {(r["i"], r["n"]) for r in rows} == {(i, n) for i in range(4) for n in range(1, 7)} - {(0, 1)}
    for r in rows:
        assert r["generator_G"] == r["closed_form"] == r["cores"], r
        assert r["agree"] == "yes"
    more = T.diagonal_rows(5, 5, i_min=4, list_limit=3000)
    assert all(r["agree"] == "yes" for r in more)
    assert {(r["i"], r["n"]) for r in more if r["generator_G"] != ""} == {
        (4, n) for n in range(1, 6)} | {(5, n) for n in range(1, 5)}


# ---- section 1: bridges and cores -------------------------------------------------------------


@pytest.mark.parametrize("j,k_max", [(0, 5), (1, 6), (2, 6), (3, 5), (4, 5), pytest.param(5, 4, marks=pytest.mark.slow)])
def test_core_counts_are_the_bridgeless_PAGs(j, k_max):
    # a core with 2k stubs and j bounded faces, its stubs made spokes, is a PAG of
    # (2k, k - 1 + j) whose inner graph has no bridge, and conversely
    for k in range(1, k_max + 1):
        b, p = 2 * k, k - 1 + j
        if p < 1:
            continue
        got = sum(1 for g in iter_pags(b, p) if kernels_mod.inner_bridges(g) == 0)
        assert got == kernels_mod.core_count(k, j), (k, j)


def test_bridge_count_on_the_ternary_diagonal():
    # i = 0: the inner graph is a tree, every inner edge a bridge
    for g in iter_pags(10, 4):
        assert kernels_mod.inner_bridges(g) == 3


@pytest.mark.slow
def test_decomposition_matches_lagrange_numerically():
    # Lemma 2 checked directly: [s^(n-1) u^i] (1 - C(s,u))^-(2n-1) / (2n-1) against the
    # functional equation B = 1 + B C(t B^2) evaluated by independent_counts
    s, u = sp.symbols("s u")
    K = 8
    C = sum(kernels_mod.core_count(k, j) * u ** j * s ** (k - 1) for k in range(1, K + 1) for j in range(4))
    indep = kernels_mod.independent_counts(K, 3)
    for n in range(2, K + 1):
        N = 2 * n - 1
        series = sp.series((1 - C) ** (-N), s, 0, n).removeO().coeff(s, n - 1)
        poly = sp.Poly(sp.expand(series), u)
        for i in range(4):
            assert poly.coeff_monomial(u ** i) / N == indep[(i, n)], (i, n)


# ---- section 2: kernels -----------------------------------------------------------------------


def test_kernel_census():
    # rooted plane maps with degrees 3/4, V3 + 2 V4 = 2j - 2, and how many carry cores
    assert kernels_mod.kernel_census(2) == (6, 2)
    assert kernels_mod.kernel_census(3) == (101, 11)
    assert kernels_mod.kernel_census(4) == (2234, 80)


@pytest.mark.slow
def test_kernel_census_j5():
    assert kernels_mod.kernel_census(5) == (57098, 656)


def _omega(j):
    s = sp.Symbol("s")
    return sp.factor(sum(sp.Rational(a.numerator, a.denominator) * s ** m / (1 - s) ** r
                         for (m, r), a in kernels_mod.omega_terms(j).items()))


def test_j2_by_hand():
    s = sp.Symbol("s")
    theta = s ** 3 / (1 - s) ** 2  # 2/|Aut| = 1, V3 = 2, two outer paths of length >= 2
    eight = s ** 4 / (1 - s) ** 2  # 2/|Aut| = 1, two loops of length >= 3
    assert sp.simplify(_omega(2) - (theta + eight)) == 0
    for k in range(1, 40):
        assert kernels_mod.core_count(k, 2) == (k * (2 * k - 5) if k >= 3 else 0)


def test_j3_by_hand():
    s = sp.Symbol("s")
    row = s ** 4 / (1 - s) ** 4                     # three faces in a row (necklace kernel), |Aut| = 2
    theta_cycle = 2 * s ** 4 / (1 - s) ** 4         # theta with a cycle on an outer path
    fan = 2 * s ** 3 / (1 - s) ** 3                 # three faces around one patch
    chain = s ** 5 * (2 - s) / (1 - s) ** 4         # chain of three cycles, |Aut| = 2
    assert sp.simplify(_omega(3) - (row + theta_cycle + fan + chain)) == 0
    assert sp.simplify(_omega(3) - s ** 3 * (2 + s + 2 * s ** 2 - s ** 3) / (1 - s) ** 4) == 0
    C3 = kernels_mod.core_series_symbolic(3)
    assert sp.simplify(C3 - 2 * s ** 2 * (3 + 3 * s + 5 * s ** 2 - 4 * s ** 3 + s ** 4) / (1 - s) ** 5) == 0


def test_rooted_kernel_maps_are_plane_and_distinct():
    for j in (2, 3, 4):
        maps = kernels_mod.rooted_kernel_maps(j)
        assert len(set(maps)) == len(maps)
        for vert, sigma, alpha in maps:
            _, faces = kernels_mod.map_faces(sigma, alpha)
            assert vert[-1] + 1 - len(alpha) // 2 + len(faces) == 2
            deg = [vert.count(v) for v in range(vert[-1] + 1)]
            assert sum(1 if d == 3 else 2 for d in deg) == 2 * j - 2


# ---- section 3: the closed forms --------------------------------------------------------------


@pytest.mark.parametrize("i", [*range(5), pytest.param(5, marks=pytest.mark.slow)])
def test_symbolic_closed_forms(i):
    R, n0 = kernels_mod.derived_ratio(i)
    assert sp.simplify(R - D.stated_ratio(i)) == 0
    assert n0 <= 11


@pytest.mark.slow
def test_small_n_and_far_n_exactly():
    # below n0 the symbolic coefficient extraction is not used: compare exactly, and far beyond
    indep = kernels_mod.independent_counts(40, 5)
    for (i, n), value in indep.items():
        assert value == D.closed_form(i, n), (i, n)


def test_i1_hand_identity():
    n = sp.Symbol("n", integer=True, positive=True)
    lhs = 2 * sp.binomial(3 * n - 3, n - 3)
    rhs = (n - 2) / n * sp.binomial(3 * n - 3, n - 2)
    assert sp.simplify(sp.gammasimp(sp.expand_func(lhs / rhs))) == 1
    for m in range(3, 80):
        assert 2 * binom(3 * m - 3, m - 3) == D.closed_form(1, m)


def test_i1_by_vertex_removal():
    # second proof (remark): remove the interior vertex of degree d, leaving a dissection of the
    # 2n-gon into quadrilaterals and one 2d-gon; D(n, d) = 2n/(3n-d) C(3n-d, n-d), two colours
    for m in range(2, 80):
        total = sum(Fraction(2 * m, 3 * m - d) * binom(3 * m - d, m - d) for d in range(3, m + 1))
        assert 2 * total == D.closed_form(1, m)


def test_i2_hand_identity():
    for m in range(2, 120):
        three_terms = 3 * binom(3 * m - 1, m - 3) + 3 * binom(3 * m - 2, m - 4) + (4 * m - 2) * binom(3 * m - 3, m - 5)
        assert three_terms == m * binom(3 * m - 3, m - 3) == D.closed_form(2, m)


def test_i3_hand_expression():
    # Q_3(n) = [s^(n-1)] s^2 P_n(s) (1-s)^-(2n+5),
    # P_n = 2(3+3s+5s^2-4s^3+s^4) + 4n s^2 (3+3s-2s^2) + 8n(2n+1)/3 s^4
    s = sp.Symbol("s")
    C1, C2, C3 = (kernels_mod.core_series_symbolic(j) for j in (1, 2, 3))
    for m in (3, 5, 8):
        lhs = C3 * (1 - s) ** (-2 * m) + 2 * m * C1 * C2 * (1 - s) ** (-2 * m - 1) \
            + sp.Rational(m * (2 * m + 1), 3) * C1 ** 3 * (1 - s) ** (-2 * m - 2)
        P = 2 * (3 + 3 * s + 5 * s ** 2 - 4 * s ** 3 + s ** 4) + 4 * m * s ** 2 * (3 + 3 * s - 2 * s ** 2) \
            + sp.Rational(8 * m * (2 * m + 1), 3) * s ** 4
        assert sp.simplify(lhs - s ** 2 * P * (1 - s) ** (-2 * m - 5)) == 0
    for m in range(2, 150):
        value = (6 * binom(3 * m + 1, m - 3) + 6 * binom(3 * m, m - 4) + (12 * m + 10) * binom(3 * m - 1, m - 5)
                 + (12 * m - 8) * binom(3 * m - 2, m - 6)
                 + Fraction(6 - 24 * m + 8 * m * (2 * m + 1), 3) * binom(3 * m - 3, m - 7))
        assert value == D.closed_form(3, m)


# ---- the table --------------------------------------------------------------------------------


def test_write_diagonal_table(tmp_path):
    paths = T.write_diagonal_table(tmp_path, 4, n_ext=6, quiet=True)
    assert [str(x) for x in paths] == [str(tmp_path / "diagonals.md"), str(tmp_path / "diagonals.csv")]
    md = (tmp_path / "diagonals.md").read_text()
    assert "Generated by `pagenum diagonals --n-max 4`" in md
    assert "disagreements: 0." in md
    with open(tmp_path / "diagonals.csv", newline="") as fh:
        table = list(csv.DictReader(fh))
    assert list(table[0]) == T.COLUMNS
    assert all(r["agree"] == "yes" for r in table)
    cells = {(int(r["i"]), int(r["n"])) for r in table}
    assert cells == {(i, n) for i in range(6) for n in range(1, 7)} - {(0, 1)}
    listed = {(int(r["i"]), int(r["n"])): int(r["generator_G"]) for r in table if r["generator_G"]}
    assert listed[(3, 4)] == sum(1 for _ in iter_codes(8, 6)) == 84
    assert sorted(p.name for p in tmp_path.iterdir()) == ["diagonals.csv", "diagonals.md"]
