"""Check of proofs/euler.md: (4p+b)/2 layout edges, p - b/2 + 1 interior
layout vertices, hence p >= b/2 - 1."""
import pytest
import sympy as sp

from pagenum import count, iter_codes, iter_pags, quad_layout
from pagenum.generators.canonical_growth import count_filling
from pagenum.oracles.check import check_pag
from pagenum.generators.tree_gluing import iter_candidates

CELLS = [(b, p) for b in range(2, 13, 2) for p in range(1, 8)]


def test_euler_algebra():
    b, p, F = sp.symbols("b p F")
    V, E = b + p, (3 * b + 4 * p) / 2
    (faces,) = sp.solve(sp.Eq(V - E + F, 2), F)
    assert sp.simplify(faces - (p + b / 2 + 2)) == 0
    i = faces - 1 - b  # minus the outer face and the b corner faces
    assert sp.simplify(i - (p - b / 2 + 1)) == 0
    e_layout = E - b  # every PAG edge but the boundary edges crosses a layout edge
    assert sp.simplify(e_layout - (4 * p + b) / 2) == 0
    # the layout alone: b + i vertices, p quads and the outer face
    assert sp.simplify((b + i) - e_layout + (p + 1) - 2) == 0
    # quad sides: the b segments once, the interior edges twice
    assert sp.simplify(b + 2 * (e_layout - b) - 4 * p) == 0
    M = 2 * p - b + 2
    assert sp.simplify(M - 2 * i) == 0
    # i = 0 exactly at p = b/2 - 1, and i grows with p: i >= 0 is p >= b/2 - 1
    assert sp.solve(sp.Eq(i, 0), p) == [b / 2 - 1]
    assert sp.diff(i, p) == 1


@pytest.mark.slow
@pytest.mark.parametrize("b,p", CELLS)
def test_layout_counts_on_every_pag(b, p):
    i = p - b // 2 + 1
    pags = list(iter_pags(b, p))
    assert len(pags) == count(b, p)
    for pag in pags:
        assert len(pag.darts.faces) == p + b // 2 + 2
        lay = quad_layout(pag)
        assert 2 * lay.n_edges == 4 * p + b == sum(lay.valence)
        assert lay.vertices == b + i and len(lay.interior) == i
        assert all(v >= 3 for v in lay.interior_valences)
        assert len(lay.quads) == p
        assert lay.vertices - lay.n_edges + (p + 1) == 2
        rep = check_pag(pag)
        assert rep.ok, str(rep)
        assert rep.n_layout_edges == (4 * p + b) // 2
        assert rep.n_interior_vertices == i
        assert rep.n_faces == p + b // 2 + 2 and rep.n_edges == (3 * b + 4 * p) // 2


def test_cells_below_the_bound_are_empty():
    for b in range(2, 21, 2):
        for p in range(1, b // 2 - 1):
            assert next(iter(iter_codes(b, p)), None) is None
            assert count(b, p) == 0 == count_filling(b, p)
            assert next(iter(iter_candidates(b, p, "raw")), None) is None


def test_bound_is_reached():
    for b in range(4, 15, 2):
        assert count(b, b // 2 - 1) == count_filling(b, b // 2 - 1) > 0
