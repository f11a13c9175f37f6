"""pagenum.theory.asymptotics: the certified singularity of the fillers, their values at
1/12, the row growth constant, and the diagonal constant, against numerics of the counts."""
import math
from fractions import Fraction

import pytest
import sympy as sp

from pagenum.theory import asymptotics as A
from pagenum.theory.counting import core_row
from pagenum.theory.fillers import filler_series


def test_filler_singularity_is_beyond_one_twelfth():
    poly, roots, clear = A.filler_discriminant()
    assert clear and len(roots) == 1
    assert 1 / 12 < float(roots[0]) < 0.0865
    # and the coefficients of E grow like rho^-p: their ratio tends to about 11.56 < 12
    f = filler_series(160)
    assert 11.3 < f.E[160] / f.E[159] < 1 / float(roots[0])


@pytest.mark.slow
def test_values_at_one_twelfth_against_partial_sums():
    Estar, Fstar = A.fillers_at_twelfth()
    f = filler_series(200)
    for value, series in ((Estar, f.E), (Fstar, f.F)):
        partial = float(sum(Fraction(c, 12 ** p) for p, c in enumerate(series)))
        assert 0 < float(value) - partial < 1e-3


@pytest.mark.slow
def test_row_growth_constant():
    g = A.row_growth()
    mu = float(g["mu"])
    assert abs(mu - 4.1373851008) < 1e-9
    w = sp.Symbol("w")
    assert abs(float(g["mu_poly"].subs(w, g["mu"]))) < 1e-20
    # the rows: Q3(n, p)/Q3(n, p-1) -> mu from below, about mu (1 - 5/(2p))
    for n in (1, 3):
        row = core_row(n, 100)
        ratios = [row[p] / row[p - 1] for p in (40, 70, 100)]
        assert ratios == sorted(ratios) and ratios[-1] < mu
        assert abs(ratios[-1] / mu - (1 - 2.5 / 100)) < 0.01


def test_diagonal_constant():
    kappa = float(A.diagonal_constant())
    for m in (400, 1600):
        log_x = math.lgamma(3 * m - 2) - math.lgamma(m - 1) - math.lgamma(2 * m)
        ratio = math.exp(log_x - m * math.log(27 / 4) + 0.5 * math.log(m))
        assert abs(ratio / kappa - 1) < 2 / m
