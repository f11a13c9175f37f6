"""Property test: random members of random cells satisfy G1-G3 by
the independent checker, and their dual layout is a quadrangulation of the
b-gon with the Euler numbers of proofs/euler.md."""
from functools import lru_cache

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pagenum import from_code, iter_codes, quad_layout
from pagenum.oracles.check import check_pag

CELLS = [(b, p) for b in range(2, 13, 2) for p in range(max(1, b // 2 - 1), 9)
         if (b, p) not in {(2, 1), (2, 2), (2, 3), (2, 4), (2, 5), (4, 2), (4, 3), (4, 4)}]


@lru_cache(maxsize=None)
def cell(b, p):
    return tuple(iter_codes(b, p))


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(st.sampled_from(CELLS), st.data())
def test_random_member_is_a_pag_with_the_euler_numbers(bp, data):
    b, p = bp
    codes = cell(b, p)
    assert codes, f"cell {bp} should not be empty"
    pag = from_code(b, data.draw(st.sampled_from(codes)))
    report = check_pag(pag)
    assert report.ok, report.problems
    layout = quad_layout(pag)
    # a quadrangulation of the b-gon: p quads, corners first, every quad with 4 corners
    assert len(layout.quads) == p and all(len(q) == 4 for q in layout.quads)
    assert layout.vertices == b + (p - b // 2 + 1)
    assert layout.n_edges == (4 * p + b) // 2
    assert all(v >= 3 for v in layout.interior_valences)
    # V - E + F = 1 for the closed disc (F = p quads)
    assert layout.vertices - layout.n_edges + p == 1
