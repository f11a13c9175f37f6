"""pagenum.theory.counting: the substitution count against independent computations
(generator G's listing, generator T, G's filling polynomial, Brown's closed form of the
general layouts, the diagonal closed forms), never against itself."""
import time

import pytest

import pagenum
from pagenum import CellError, PagError, iter_codes
from pagenum.generators.canonical_growth import count_filling
from pagenum.generators.tree_gluing import count_tree
from pagenum.theory import counting, fillers, general_layouts
from pagenum.theory.diagonals import closed_form
from tests.helpers import slow_params

TABLE = counting.count_table(16, 12)


def test_recursion_R_equals_browns_closed_form():
    t = general_layouts.general_tables(20, 30)
    for n in range(1, 21):
        for p in range(1, 31):
            assert t.count(n, p) == general_layouts.general_count_closed(n, p), (n, p)
    assert t.count(1, 0) == 1 and all(t.count(n, 0) == 0 for n in range(2, 21))


def test_the_table_is_the_same_from_the_closed_form_of_G():
    # the two sources of G(n, p) are independent; the substitution is the same code
    assert counting.count_table(40, 30) == counting.count_table(40, 30, method="closed")


def test_count_cell_is_the_table_entry():
    table = counting.count_table(40, 30)
    for b in (2, 4, 10, 22, 40):
        for p in (1, 6, 17, 30):
            assert counting.count_cell(b, p) == table[(b, p)]


@pytest.mark.parametrize("b,p", slow_params([(b, p) for (b, p), v in sorted(TABLE.items()) if 0 < v <= 3000 or
                                              (v == 0 and p <= 8 and b <= 12)], [(2, 11), (2, 12), (4, 10), (4, 11)]))
def test_against_generator_G_small(b, p):
    assert counting.count_cell(b, p) == sum(1 for _ in iter_codes(b, p))


@pytest.mark.slow
def test_against_generator_G_every_cell_b12_p10():
    # every cell of b <= 12, p <= 10 (190306 PAGs listed) and the b = 2, 4 rows further
    cells = [(b, p) for b in range(2, 13, 2) for p in range(1, 11)] + [(2, p) for p in range(11, 14)] \
        + [(4, 11), (4, 12)]
    for b, p in cells:
        assert counting.count_cell(b, p) == sum(1 for _ in iter_codes(b, p)), (b, p)


@pytest.mark.slow
def test_against_generator_T():
    for (b, p), v in sorted(TABLE.items()):
        if 0 < v <= 400 and p <= 8:
            assert count_tree(b, p) == v, (b, p)


@pytest.mark.slow
def test_against_the_filling_polynomial_beyond_the_listings():
    for b, p in [(14, 10), (2, 14)]:
        assert count_filling(b, p) == counting.count_cell(b, p), (b, p)


def test_diagonal_closed_forms_far_out():
    # i = 0..3 are proved by hand in proofs/diagonals.md, i = 4, 5 from the kernels there
    table = counting.count_table(80, 44)
    for i in range(6):
        for n in range(1 if i else 2, 41):
            assert table[(2 * n, n - 1 + i)] == closed_form(i, n), (i, n)
    assert counting.count_diagonal(3, 6) == [closed_form(3, n) for n in range(1, 7)]


def test_facts_given_in_the_issues():
    assert pagenum.count(2, 6) == 1 and pagenum.count(12, 8) == 8190 and pagenum.count(12, 10) == 88998
    assert [pagenum.count(2, p) for p in range(6, 16)] == [1, 4, 15, 52, 180, 624, 2182, 7696, 27378, 98168]


def test_filler_numbers():
    f = fillers.filler_series(8)
    assert f.E[:8] == (1, 2, 9, 54, 378, 2916, 24056, 208452)
    assert f.F[:6] == (0, 1, 2, 14, 114, 1002)
    # every 2-gon layout with p <= 5 faces reduces away; at p = 6 all but the cube cut open
    for p in range(1, 7):
        assert f.E[p] == general_layouts.general_count_closed(1, p) - (p == 6)


def test_empty_and_bad_cells():
    assert counting.count_cell(12, 4) == 0 and counting.count_cell(4, 2) == 0
    for b, p in [(3, 2), (0, 1), (4, 0), (4.0, 1), (True, 1)]:
        with pytest.raises(CellError):
            counting.count_cell(b, p)
    with pytest.raises(PagError):
        counting.count_table(1, 3)
    with pytest.raises(PagError):
        counting.core_row(3, 5, method="guess")


def test_targets_cold():
    # targets: (12, 10) in < 1 s; (30, 25) and (40, 30) exact in seconds (caches emptied first)
    for cached in (general_layouts.general_tables, fillers.filler_series, counting.core_row):
        cached.cache_clear()
    t0 = time.perf_counter()
    assert counting.count_cell(12, 10) == 88998
    assert time.perf_counter() - t0 < 1.0
    t0 = time.perf_counter()
    assert counting.count_cell(30, 25) == 199752599537872704
    assert counting.count_cell(40, 30) == 12497285939503429869420
    assert time.perf_counter() - t0 < 10.0
