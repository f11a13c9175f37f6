"""A boundary with non-uniform, non-symmetric knot vectors made by knot insertion
into a paper example (the same curves) is solved, certified regular, and its objective is no larger than
the original's: the spline spaces are nested and the boundary is the same, so the finer space can only do
as well or better."""
import pytest

from paramopt import search, solve
from tests.paramopt.geometry.test_spaces import refined_hexagon


@pytest.fixture(scope="module")
def hexagons():
    H, R = refined_hexagon()
    return H, R, search(H, progress=False)


def test_refined_solve_of_the_original_best_layout(hexagons):
    H, R, base = hexagons
    best = base.best
    fine = solve(R, best.pag)
    assert fine.regular, fine.regularity
    assert fine.objective <= best.objective * (1 + 1e-9), (fine.objective, best.objective)
    assert fine.multipatch.space.n > best.solution.multipatch.space.n


@pytest.mark.slow
def test_refined_search_is_no_worse(hexagons):
    H, R, base = hexagons
    fine = search(R, progress=False)
    assert fine.best is not None and fine.best.solution.regular
    assert fine.best.objective <= base.best.objective * (1 + 1e-9)
    assert fine.valid_pags == base.valid_pags
