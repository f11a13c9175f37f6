"""The solver engine (paramopt.solver: batched kernel, condensed solves) against the
independent sparse reference (paramopt.reference) and against scipy's least_squares.

Both Gauss-Newton schemes must give the same objective, the same number of
iterations and the same status, PAG by PAG, whether a PAG is solved alone or
inside a group."""
import numpy as np
import pytest
from scipy.optimize import least_squares

from pagenum import iter_pags
from paramopt.reference.functionals import Functionals
from paramopt.reference.gauss_newton import LeastSquaresProblem
from paramopt.reference.sparse_solve import solve_reference
from paramopt.solver.problem import Problem
from paramopt.solver.solve import solve, solve_group
from paramopt.solver.structure import ControlStructure


@pytest.fixture(scope="module")
def hexagon_pags():
    return [g for p in range(2, 7) for g in iter_pags(6, p)]


@pytest.fixture(scope="module", params=["undamped", "damped"], ids=["undamped-25", "damped"])
def problem(request, shared_dir):
    return Problem.of(shared_dir / "geometries" / "hexagon.json", scheme=request.param)


@pytest.mark.slow
def test_engine_equals_reference_on_every_hexagon_pag(problem, hexagon_pags):
    group = solve_group(problem, hexagon_pags)
    assert len(group) == 34
    for pag, got in zip(hexagon_pags, group):
        ref = solve_reference(problem, pag)
        assert got.objective == pytest.approx(ref.objective, rel=1e-9)
        assert got.start_objective == pytest.approx(ref.start_objective, rel=1e-9)
        assert (got.status, got.iterations) == (ref.status, ref.iterations), pag.code
        assert got.regularity == ref.regularity
        for name, value in ref.terms.items():
            assert got.terms[name] == pytest.approx(value, rel=1e-8, abs=1e-9)


def test_alone_equals_in_a_group(problem, hexagon_pags):
    few = hexagon_pags[::7]
    group = solve_group(problem, few)
    for pag, in_group in zip(few, group):
        alone = solve(problem, pag)
        assert alone.objective == pytest.approx(in_group.objective, rel=1e-12)
        assert (alone.status, alone.iterations) == (in_group.status, in_group.iterations)


@pytest.mark.slow
def test_damped_optimum_agrees_with_scipy_least_squares(shared_dir, hexagon_pags):
    problem = Problem.of(shared_dir / "geometries" / "hexagon.json")
    for pag in hexagon_pags[::11]:
        got = solve(problem, pag)
        structure = ControlStructure(pag, problem.segments, problem.space)
        lsq = LeastSquaresProblem(Functionals(problem.space, pag.p), structure, problem.settings.weights)
        x0 = structure.x_from_nets(got.multipatch.nets)
        ref = least_squares(lsq.fun, x0 + 1e-3 * np.random.default_rng(1).standard_normal(x0.size), jac=lsq.jac,
                            method="trf", x_scale="jac", ftol=1e-14, xtol=1e-14, gtol=1e-14, max_nfev=500)
        assert got.objective == pytest.approx(2 * ref.cost, rel=1e-7)
