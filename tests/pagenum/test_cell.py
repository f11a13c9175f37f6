"""pagenum.Cell: iteration, count, rank/unrank and random elements agree with
each other and with listings by generator G and by the independent generator T."""
import random
from collections import Counter

import pytest
from scipy.stats import chisquare

from pagenum import Cell, CellError, CornerPattern, InvalidPAGError, PagError
from pagenum.generators.tree_gluing import iter_codes_tree
from tests.helpers import slow_params

SMALL = [(4, 1), (6, 3), (6, 4), (8, 5), (2, 7), (10, 6), (12, 6)]


@pytest.mark.parametrize("b,p", slow_params(SMALL, [(2, 7), (10, 6), (12, 6)]))
def test_unrank_is_the_listing_and_rank_inverts_it(b, p):
    cell = Cell(b, p)
    listed = list(cell.codes())
    assert cell.cardinality() == len(listed) == len(set(listed))
    assert listed == sorted(iter_codes_tree(b, p))  # generator T, sorted, is the same catalog
    stride = 1 if len(listed) <= 200 else 13  # every position of the small cells, a spread of the others
    for k in list(range(0, len(listed), stride)) + [len(listed) - 1]:
        assert cell.unrank(k).code == listed[k]
        assert cell.rank(listed[k]) == k
    assert [g.code for g in cell] == listed


def test_rank_of_a_pag_and_membership():
    cell = Cell(8, 6)
    pag = cell.unrank(41)
    assert pag in cell and cell.rank(pag) == 41 and pag not in Cell(8, 5)
    with pytest.raises(InvalidPAGError):
        Cell(8, 5).rank(pag)


@pytest.mark.parametrize("k", [-1, 84, 1.0, True])
def test_unrank_outside_the_cell_is_an_error(k):
    with pytest.raises(CellError, match="0..83"):
        Cell(8, 6).unrank(k)


def test_rank_of_a_code_that_is_not_canonical():
    code = list(Cell(8, 6).unrank(3).code)
    code[1], code[2] = code[2], code[1]
    with pytest.raises(InvalidPAGError):
        Cell(8, 6).rank(code)


@pytest.mark.parametrize("b,p", [(3, 2), (0, 1), (4, 0), (4.0, 1), ("6", 2)])
def test_bad_cells(b, p):
    with pytest.raises(PagError):
        Cell(b, p)


@pytest.mark.parametrize("b,p,method,draws", slow_params([(10, 5, "counting", 1056), (6, 6, "unrank", 2000)],
                                                        [(6, 6, "unrank", 2000)]))
def test_random_element_is_uniform(b, p, method, draws):
    cell = Cell(b, p)
    n = cell.cardinality()
    rank = {code: k for k, code in enumerate(cell.codes())}
    rng = random.Random(7)
    got = Counter(rank[cell.random_element(rng, method=method).code] for _ in range(draws))
    assert set(got) == set(range(n))
    assert chisquare([got[k] for k in range(n)]).pvalue > 1e-3
    assert cell.random_element(5, method=method).code == cell.random_element(5, method=method).code


@pytest.mark.parametrize("method", slow_params(["rejection", "unrank", None], ["rejection"]))
def test_valid_random_element_is_uniform(method):
    """Every valid PAG of (8, 6) under a pattern, about equally often (chi-square), and only valid ones; the
    oracle is the filtered listing of the full cell."""
    pattern = "NCCNCCNC"
    valid = Cell(8, 6).valid_for(pattern)
    members = [c for c in Cell(8, 6).codes() if CornerPattern.parse(pattern).admits_code(c)]
    rank = {code: k for k, code in enumerate(members)}
    rng = random.Random(3)
    draws = 12 * len(members)
    got = Counter(rank[valid.random_element(rng, method=method).code] for _ in range(draws))
    assert set(got) == set(range(len(members)))
    assert chisquare([got[k] for k in range(len(members))]).pvalue > 1e-3
    assert valid.random_element(5, method=method).code == valid.random_element(5, method=method).code
    with pytest.raises(CellError, match="unknown sampler"):
        valid.random_element(5, method="listing")


def test_valid_random_element_by_rejection_is_valid_and_repeatable():
    valid = Cell(8, 6).valid_for("NCCNCCNC")
    rng = random.Random(4)
    pags = [valid.random_element(rng, method="rejection") for _ in range(20)]
    assert all(g in valid for g in pags) and len({g.code for g in pags}) > 5
    assert valid.random_element(9, method="rejection").code == valid.random_element(9, method="rejection").code


@pytest.mark.slow
def test_valid_random_element_of_the_ship_without_listing():
    """(20, 14) under the ship's corners: rejection from the full cell, valid, in seconds."""
    import time

    ship = "NNNCCNNCCNNCCNCNCCNC"
    start = time.perf_counter()
    pag = Cell(20, 14).valid_for(ship).random_element(1)
    assert pag.is_valid_for(CornerPattern.parse(ship).flags) and time.perf_counter() - start < 60


@pytest.mark.parametrize("pattern", ["NCNCNC", "NNNCCC", "CCCCCC", [True, False] * 3])
def test_valid_for_is_the_filter(pattern):
    cell = Cell(6, 5)
    valid = cell.valid_for(pattern)
    assert [g.code for g in valid] == [g.code for g in cell if g.is_valid_for(pattern)]
    assert valid.cardinality() == sum(1 for _ in valid)
