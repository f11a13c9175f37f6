"""NURBS patches with fixed weights in the engine: the rational basis, the control structure's
weights, the engine against the independent reference oracle, finite differences, group independence,
and the lower bounds refused."""
import numpy as np
import pytest

from pagenum import iter_pags
from paramopt.errors import SearchError
from paramopt.geometry.rational import rational_basis
from paramopt.geometry.spline import SplineSpace, side_indices
from paramopt.layout_search.options import Budget, Execution
from paramopt.layout_search.search import search
from paramopt.reference.functionals import Functionals
from paramopt.reference.sparse_solve import solve_reference
from paramopt.solver.blas import single_threaded
from paramopt.solver.bounds import layout_free_bound, lower_bounds
from paramopt.solver.kernel import DERIVATIVES, patch_kernel
from paramopt.solver.problem import Problem
from paramopt.solver.rational_kernel import (
    MixedKernel,
    RationalPatchKernel,
    rational_points,
)
from paramopt.solver.solve import solve, solve_group
from paramopt.solver.structure import ControlStructure

PLATE = "plate_with_hole"


@pytest.fixture(scope="module")
def plate():
    """(problem, the valid PAGs with p <= 4)."""
    r = search(PLATE, p_max=4, execution=Execution(workers=1))
    return r.problem, [c.pag for c in r.candidates]


def random_weights(space, seed):
    return np.random.default_rng(seed).uniform(0.5, 2.0, (space.n + 1, space.n + 1))


def test_rational_basis_against_the_reference_derivation():
    """The Leibniz quotient rule of the geometry against the reference's term-by-term formulas."""
    space = SplineSpace.uniform(2, 5)
    w = random_weights(space, 1)
    fun = Functionals(space, 1, quad=7, weights=w[None])
    R = rational_basis(space, w, fun.points, DERIVATIVES + ((0, 0),))
    loc = fun.first[:, None] + np.arange(space.degree + 1)        # the basis functions that do not vanish
    for dd in DERIVATIVES + ((0, 0),):
        ours = np.take_along_axis(np.take_along_axis(R[dd], loc[:, None, :, None], axis=2), loc[None, :, None, :],
                                  axis=3)
        assert np.allclose(ours, fun.rational[dd][0], rtol=1e-12, atol=1e-12), dd
    assert np.allclose(R[0, 0].sum(axis=(2, 3)), 1.0) and np.allclose(R[1, 0].sum(axis=(2, 3)), 0, atol=1e-12)


def test_unit_weights_give_the_bspline_kernel():
    space = SplineSpace.uniform(2, 5)
    from paramopt.solver.settings import PAPER_WEIGHTS as w
    poly = patch_kernel(space, w, w)
    rat = RationalPatchKernel(space, w, w, np.ones((5, 5)), per_element=2 * space.degree)
    assert np.allclose(rat.K, poly.K, rtol=0, atol=1e-11 * np.abs(poly.K).max())
    nets = np.random.default_rng(3).random((2, 5, 5, 2))
    Fp, Hp, gp = poly.system(nets)
    Fr, Hr, gr = rat.system(nets)
    assert np.allclose(Fr, Fp, rtol=1e-12) and np.allclose(Hr, Hp, rtol=1e-10, atol=1e-10 * np.abs(Hp).max())
    assert np.allclose(gr, gp, rtol=1e-10, atol=1e-10 * np.abs(gp).max())


def test_structure_weights(plate):
    problem, pags = plate
    S = ControlStructure(pags[-1], problem.segments, problem.space, weights=problem.weights)
    n = S.n
    pw = S.patch_weights
    for j, s, k in S.boundary_sides:
        assert np.array_equal(pw[j][side_indices(n, s)], problem.weights[k])
    assert np.all(pw[:, [0, 0, n, n], [0, n, 0, n]] == 1)       # corners: standard form
    for a, sa, q, sq, _ in S.interfaces:                         # glued homogeneous points
        assert np.array_equal(pw[a][side_indices(n, sa)], pw[q][side_indices(n, sq)][::-1])
    interior = np.ones_like(pw, dtype=bool)
    for j, s, _ in S.boundary_sides:
        interior[j][side_indices(n, s)] = False
    assert np.all(pw[interior] == 1) and np.any(pw < 1)


@pytest.mark.parametrize("mode", [{}, {"scheme": "undamped"}, pytest.param({"n_ctrl": 5}, marks=pytest.mark.slow)])
def test_engine_agrees_with_the_reference_oracle(plate, mode):
    problem, pags = plate
    for pag in pags:
        ours, ref = solve(PLATE, pag, **mode), solve_reference(PLATE, pag, **mode)
        assert ours.multipatch.rational and ref.multipatch.rational
        assert ours.iterations == ref.iterations and ours.status == ref.status
        assert ours.objective == pytest.approx(ref.objective, rel=1e-11)
        assert ours.start_objective == pytest.approx(ref.start_objective, rel=1e-11)
        for name in ("length", "uniformity", "orthogonality", "area"):  # Q_s: the engine's B-spline patches use 2d
            assert ours.terms[name] == pytest.approx(ref.terms[name], rel=1e-10), name
        assert np.allclose(ours.multipatch.nets, ref.multipatch.nets, rtol=0, atol=1e-8)
        assert ours.regularity == ref.regularity


def test_gauss_newton_gradient_matches_finite_differences(plate):
    problem, pags = plate
    s, space = problem.settings, problem.space
    S = ControlStructure(pags[-1], problem.segments, space, weights=problem.weights)
    from paramopt.solver.assembly import Group

    kernel = MixedKernel(patch_kernel(space, s.weights, s.start_weights), space, s.weights, s.start_weights)
    group = Group(kernel, [S])
    x = group.start(0) + np.random.default_rng(5).normal(0, 0.05, 2 * S.n_free)
    (F,), ((H, g),) = group.evaluate([0], [x])
    h = 1e-6
    fd = np.array([(group.evaluate([0], [x + h * e], jac=False)[0] - group.evaluate([0], [x - h * e], jac=False)[0])
                   / (2 * h) for e in np.eye(len(x))])
    assert np.allclose(2 * g, fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())


def test_rational_solutions_do_not_depend_on_the_group(plate):
    problem, pags = plate
    with single_threaded():
        together = solve_group(problem, pags)
        alone = [solve_group(problem, [pag])[0] for pag in pags[::-1]][::-1]
    for a, b in zip(together, alone):
        assert a.objective == b.objective and a.history == b.history
        assert np.array_equal(a.multipatch.nets, b.multipatch.nets)


def test_no_lower_bound_for_nurbs_patches(plate):
    problem, pags = plate
    with pytest.raises(SearchError, match="--prune .* segments 5, 6 are NURBS"):
        search(PLATE, p_max=4, method="prune", execution=Execution(workers=1))
    with pytest.raises(SearchError, match="NURBS"):
        lower_bounds(problem, pags)
    with pytest.raises(SearchError, match="NURBS"):
        layout_free_bound(problem, 3)
    r = search(PLATE, p_max=4, method="local", budget=Budget(solves=3), execution=Execution(workers=1), progress=False)
    assert r.lower_bound == 0.0 and "NURBS" in r.bound_source


def test_rational_quadrature_rule():
    assert rational_points(SplineSpace.uniform(2, 3)) == 8 and rational_points(SplineSpace.uniform(3, 4)) == 10


def test_bspline_problem_keeps_the_shared_kernel():
    problem = Problem.of("hexagon")
    assert problem.weights is None
    pag = next(iter(iter_pags(6, 2)))
    sol = solve(problem, pag)
    assert not sol.multipatch.rational and sol.multipatch.weights is None
