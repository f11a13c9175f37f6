"""Generator G: order, uniqueness, canonicity, closed forms, sharding."""
from math import comb

import pytest

from pagenum import canonical_code, count, from_code, iter_codes, iter_pags
from pagenum.generators.canonical_growth import count_filling
from pagenum.generators.parallel_listing import iter_codes_sharded

CELLS = [(b, p) for b in range(2, 13, 2) for p in range(1, 7)]


@pytest.mark.parametrize("b,p", CELLS)
def test_codes_sorted_unique_and_canonical(b, p):
    codes = list(iter_codes(b, p))
    assert codes == sorted(codes)
    assert len(set(codes)) == len(codes)
    for code in codes:
        # the canonical form module (independent BFS) must read back the same code
        assert canonical_code(from_code(b, code)) == code


@pytest.mark.parametrize("p", range(1, 6))
def test_fuss_catalan_diagonal(p):
    # b = 2p + 2: no interior layout vertex, quadrangulations of a polygon <-> ternary trees
    assert sum(1 for _ in iter_codes(2 * p + 2, p)) == comb(3 * p, p) // (2 * p + 1)


@pytest.mark.parametrize("b", range(4, 15, 2))
def test_empty_below_euler_bound(b):
    # i = p - b/2 + 1 >= 0 (Euler), so p < b/2 - 1 has no PAG
    for p in range(1, b // 2 - 1):
        assert next(iter_codes(b, p), None) is None


@pytest.mark.slow
def test_facts_from_independent_computation():
    # given in the issue, computed independently of this project
    assert sum(1 for _ in iter_codes(2, 6)) == 1  # the cube cut open along one edge
    assert sum(1 for _ in iter_codes(12, 8)) == 8190


@pytest.mark.parametrize("b,p", [(2, 7), (4, 6), (6, 6), (8, 6), (10, 6), (12, 6), (6, 7)])
def test_count_polynomial_matches_listing(b, p):
    listed = sum(1 for _ in iter_codes(b, p))
    assert count_filling(b, p) == listed  # G's own filling polynomial
    assert count(b, p) == listed          # the substitution count (proofs/counting.md)


@pytest.mark.parametrize("b,p", [(6, 6), (8, 6), (4, 7)])
def test_sharded_output_identical(b, p):
    serial = list(iter_codes(b, p))
    for workers in (2, 3):
        assert list(iter_codes_sharded(b, p, workers=workers)) == serial
    for depth in (1, 3, 5):
        plan = list(iter_codes(b, p, split_depth=depth))
        joined = []
        for kind, value in plan:
            joined.extend([value] if kind == "code" else iter_codes(b, p, prefix=value))
        assert joined == serial


def test_pags_are_consistent_maps():
    for pag in iter_pags(8, 5):
        assert pag.darts.euler_characteristic == 2


@pytest.mark.parametrize("b,p", [(3, 2), (0, 1), (-2, 3), (4, 0)])
def test_bad_cells_raise(b, p):
    with pytest.raises(ValueError):
        next(iter_codes(b, p), None)
