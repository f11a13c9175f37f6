"""pagenum.theory.sampling: uniform random PAGs without listing, checked by chi-square
tests against generator G's catalogs (and the general sampler against the exhaustive
list of general layouts)."""
import random
from collections import Counter
from fractions import Fraction

import pytest
from scipy.stats import binomtest, chisquare

from pagenum import Cell, CellError, iter_codes
from pagenum.theory import sampling
from pagenum.theory.core import layout_to_pag, reduce_layout
from pagenum.theory.layouts import all_layouts
from tests.helpers import slow_params


def _chi2(draws, support):
    assert set(draws) == set(support), "a member of the cell was never drawn, or a stranger was"
    return chisquare([draws[x] for x in support]).pvalue


def test_general_layouts_are_uniform():
    # every general layout of (3, 3) (56) and (4, 3) (12), by its rooted-map code
    for n, P, draws in [(3, 3, 1680), (4, 3, 600)]:
        support = [layout_to_pag(x).code for x in all_layouts(n, P)]
        assert len(set(support)) == len(support)
        rng = random.Random(1)
        got = Counter(layout_to_pag(sampling.random_general_layout(n, P, rng)).code for _ in range(draws))
        assert _chi2(got, support) > 1e-3


@pytest.mark.parametrize("b,p,per_pag", slow_params([(6, 4, 60), (6, 5, 30), (10, 5, 8)], [(6, 5, 30), (10, 5, 8)]))
def test_random_pags_are_uniform(b, p, per_pag):
    support = list(iter_codes(b, p))
    rng = random.Random(2)
    got = Counter(sampling.random_pag(b, p, rng).code for _ in range(per_pag * len(support)))
    assert _chi2(got, support) > 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("b,p,per_pag", [(2, 7, 50), (4, 6, 60), (6, 6, 40), (8, 5, 40), (8, 6, 15)])
def test_random_pags_are_uniform_more_cells(b, p, per_pag):
    support = list(iter_codes(b, p))
    rng = random.Random(3)
    got = Counter(sampling.random_pag(b, p, rng).code for _ in range(per_pag * len(support)))
    assert _chi2(got, support) > 1e-3


@pytest.mark.slow
def test_acceptance_is_the_exact_rate():
    # the number of layouts drawn per accepted one is geometric with the exact rate
    b, p = 8, 5
    P = sampling.sample_size(b, p)
    rate = sampling.acceptance(b, p, P)
    assert isinstance(rate, Fraction) and 0.05 < rate < 0.2
    rng = random.Random(4)
    trials = []
    for _ in range(300):
        sampling.random_pag(b, p, rng, trials=trials)
    assert binomtest(300, sum(trials), float(rate)).pvalue > 1e-3


def test_acceptance_by_exhaustion():
    # the rate is the fraction of general layouts of (n, P) whose core has p faces
    n, P, p = 3, 5, 4
    layouts = all_layouts(n, P)
    hits = sum(1 for x in layouts if (c := reduce_layout(x)) is not None and c.p == p)
    assert sampling.acceptance(2 * n, p, P) == Fraction(hits, len(layouts))


def test_seeds_and_cell_random_element():
    assert sampling.random_pag(12, 10, 5) == sampling.random_pag(12, 10, 5)
    cell = Cell(8, 6)
    pag = cell.random_element(11)
    assert pag in cell and pag.code in set(cell.codes()) and pag == pag.canonical_form()
    assert pag.to_text() == cell.random_element(11).to_text()  # byte-identical for a seed
    assert cell.random_element(3, method="unrank") in cell
    with pytest.raises(CellError):
        cell.random_element(1, method="magic")


@pytest.mark.parametrize("b,p", [(20, 16), pytest.param(40, 30, marks=pytest.mark.slow)])
def test_large_cells_without_listing(b, p):
    pag = Cell(b, p).random_element(1)
    assert (pag.b, pag.p) == (b, p) and pag.layout_problem() is None
    assert min(pag.layout().valence[b:]) >= 3


def test_empty_cells_are_refused():
    with pytest.raises(CellError, match="no PAG"):
        sampling.random_pag(4, 2, 1)
    with pytest.raises(CellError):
        sampling.random_pag(5, 2, 1)
    with pytest.raises(CellError):
        sampling.random_pag(8, 6, 1, P=5)
