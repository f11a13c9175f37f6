"""pagenum.theory.diagonal_ratios: the diagonals from the substitution, against the kernel
closed forms (an independent construction) and the numeric counts."""
import pytest
import sympy as sp

from pagenum import PagError
from pagenum.theory import diagonal_ratios as DR
from pagenum.theory.counting import count_cell, count_table
from pagenum.theory.diagonals import stated_ratio

n = sp.Symbol("n")


@pytest.mark.parametrize("i", range(6))
def test_the_kernel_closed_forms_again(i):
    # proofs/diagonals.md derives R_0..R_5 from bridge cores and kernel lists; here they come
    # from the substitution (S) and Brown's formula
    assert sp.simplify(DR.diagonal_ratio(i) - stated_ratio(i)) == 0


@pytest.mark.slow
def test_values_are_the_counts():
    table = count_table(40, 29)
    for i in range(10):
        for m in range(2, 21):
            assert DR.diagonal_value(i, m) == table[(2 * m, m - 1 + i)], (i, m)


def test_R6_is_not_a_polynomial():
    facts = DR.ratio_facts(6)
    assert not facts["polynomial"] and facts["degree"] == 5
    num, den = sp.fraction(sp.cancel(facts["ratio"]))
    assert sp.expand(den - 720 * (n - 1)) == 0 and num.subs(n, 1) == 720  # a genuine pole at n = 1


@pytest.mark.parametrize("i", range(2, 6))
def test_R2_to_R5_are_polynomials_of_degree_i_minus_1(i):
    facts = DR.ratio_facts(i)
    assert facts["polynomial"] and facts["degree"] == i - 1


def test_what_holds_beyond():
    for i in range(1, 11):
        facts = DR.ratio_facts(i)
        assert facts["degree"] == i - 1 and facts["lead_times_factorial"] == 1
    for i in range(6, 11):
        P = sp.cancel((n - 1) * sp.factorial(i) * DR.diagonal_ratio(i))
        poly = sp.Poly(P, n)
        assert poly.degree() == i and poly.LC() == 1 and all(c.is_Integer for c in poly.coeffs())
        assert poly.eval(1) / sp.factorial(i) == count_cell(2, i)  # the b = 2 row, from the same formula


def test_pi_polynomial_is_the_series_coefficient():
    from pagenum.theory.fillers import filler_series
    from pagenum.theory.series import mul, power, shift_down

    f = filler_series(8)
    for a, c in [(0, 0), (3, 5), (7, 2)]:
        series = mul(power(shift_down(list(f.F), 7), a, 7), power(list(f.E), c, 7), 7)
        for k in range(6):
            assert DR.pi_polynomial(k, a, c) == series[k]


def test_bad_input():
    with pytest.raises(PagError):
        DR.diagonal_ratio(-1)
    with pytest.raises(PagError):
        DR.diagonal_value(3, 1)
