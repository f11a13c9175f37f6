"""The proven lower bounds of paramopt.solver.bounds (proofs/lower_bounds.md): below the solved (6) on
random layouts of several example domains and weights, below (6) at random control points (folded maps
included), the cheap bound against the reference linear solve, and the layout-free bound below all."""
import random

import numpy as np
import pytest

from pagenum.cell import Cell
from paramopt.reference.linear_start import linear_start
from paramopt.solver.blas import single_threaded
from paramopt.solver.bounds import layout_free_bound, lower_bound, lower_bounds
from paramopt.solver.kernel import patch_kernel
from paramopt.solver.problem import Problem
from paramopt.solver.settings import Weights
from paramopt.solver.solve import solve_group
from paramopt.solver.structure import ControlStructure

WEIGHTS = [None, {"uniformity": 1, "orthogonality": 1, "skewness": 1, "area": 5},
           {"length": 1, "uniformity": 0.5, "orthogonality": 0.2, "area": 1}]


def random_layouts(b, ps, k, seed):
    rng = random.Random(seed)
    return [Cell(b, rng.choice(ps)).random_element(rng) for _ in range(k)]


def problem(name, weights):
    return Problem.of(name) if weights is None else Problem.of(name, weights=weights)


@pytest.mark.parametrize("name,ps", [("hexagon", (4, 5, 6)), ("puzzle_piece_1", (5, 6)), ("flow_passage", (8, 9))])
@pytest.mark.parametrize("w", range(len(WEIGHTS)))
def test_bound_below_the_solved_objective(name, ps, w):
    pr = problem(name, WEIGHTS[w])
    pags = random_layouts(pr.b, ps, 4, seed=100 * w + len(name))
    with single_threaded():
        lb = lower_bounds(pr, pags)
        sols = solve_group(pr, pags)
    for pag, bound, sol in zip(pags, lb, sols):
        assert np.isfinite(bound) and bound <= sol.objective, (pag.code, bound, sol.objective)
        assert layout_free_bound(pr, pag.p) <= bound
    assert lower_bound(pr, pags[0]) == pytest.approx(lb[0], rel=1e-12)  # alone or batched: rounding only


@pytest.mark.parametrize("name", ["hexagon", "flow_passage"])
def test_bound_below_every_map_with_the_layout(name):
    """(6) at random free control points (folded, tangled maps included) is never below LB."""
    pr = problem(name, WEIGHTS[1])
    w = pr.settings.weights
    kernel = patch_kernel(pr.space, w, pr.settings.start_weights)
    rng = np.random.default_rng(5)
    for pag in random_layouts(pr.b, (pr.b // 2 + 2, pr.b // 2 + 3), 3, seed=7):
        S = ControlStructure(pag, pr.segments, pr.space)
        lb = lower_bound(pr, pag)
        lo, hi = pr.boundary.bbox
        for scale in (0.05, 0.3, 1.0):
            x = rng.uniform(lo - scale * (hi - lo), hi + scale * (hi - lo), size=(S.n_free, 2)).ravel()
            terms = kernel.terms(S.nets(x))
            assert w.combine({**terms, "skewness": np.nan_to_num(terms["skewness"])}) >= lb


def test_cheap_bound_is_the_reference_minimum_plus_the_area_term():
    """No ascent: LB = min of λ_l Q_l + λ_u Q_u (the sparse reference solve, an independent oracle)
    + λ_a A²/p."""
    lam = Weights(length=1.0, uniformity=0.5, orthogonality=0.2, area=3.0)
    pr = Problem.of("jet", weights=lam, start_weights={"length": 1.0, "uniformity": 0.5})
    kernel = patch_kernel(pr.space, lam, pr.settings.start_weights)
    for pag in random_layouts(6, (4, 6, 7), 4, seed=3):
        S = ControlStructure(pag, pr.segments, pr.space)
        x = linear_start(pr.space, S, 1.0, 0.5)
        t = kernel.terms(S.nets(x))
        expected = t["length"] + 0.5 * t["uniformity"] + 3.0 * pr.boundary.area ** 2 / pag.p
        assert lower_bounds(pr, [pag], iterations=0)[0] == pytest.approx(expected, rel=1e-8)


def test_ascent_only_raises_the_bound_and_stops_above():
    pr = Problem.of("flow_passage")
    pags = random_layouts(12, (9,), 6, seed=11)
    cheap, full = lower_bounds(pr, pags, iterations=0), lower_bounds(pr, pags)
    assert np.all(full >= cheap * (1 - 1e-12)) and np.any(full > 1.02 * cheap)
    stop = float(np.median(cheap))
    early = lower_bounds(pr, pags, above=stop)
    assert np.all((early > stop) | (early == full))


def test_layout_free_bound_formula():
    pr = Problem.of("muffin")
    A, lam = pr.boundary.area, pr.settings.weights.area
    for p in (6, 7, 8):
        assert layout_free_bound(pr, p) == pytest.approx(lam * A * A / p, rel=1e-8)
