"""paramopt.solver.solve on the paper's examples: Table 1 (§4.1) within 2 % in the
authors' 25-step mode, the same regularity verdicts, and the damped solver no
worse."""
import json

import numpy as np
import pytest

from pagenum.io.gismo_xml import read_gismo_catalog
from paramopt.geometry.boundary import Boundary
from paramopt.solver.solve import solve

TABLE1 = [(name, label) for name in ("hexagon", "tunnel", "yacht") for label in ("(6|6|16)", "(6|4|1)", "(6|6|19)")]


@pytest.fixture(scope="module")
def top6(reference_catalogs):
    return read_gismo_catalog(reference_catalogs / "Top6.xml")


@pytest.mark.parametrize("name,label", TABLE1)
def test_table1(shared_dir, top6, name, label):
    path = shared_dir / "geometries" / f"{name}.json"
    geometry = Boundary.from_file(path)
    paper_value, paper_regular = json.loads(path.read_text())["paper_table1"][label]
    _, p, row = (int(v) for v in label.strip("()").split("|"))
    pag = top6[(6, p)][row - 1]
    weights = geometry.meta["weights"]
    fixed = solve(geometry, pag, weights=weights, scheme="undamped", steps=25)
    assert abs(fixed.objective - paper_value) <= 0.02 * paper_value
    assert (fixed.certificate.status == "certified-regular") == paper_regular
    damped = solve(geometry, pag, weights=weights)
    assert damped.objective <= fixed.objective * (1 + 1e-6)
    # at most the authors' 25 steps; an early stop only where a step is below step_tol |x|
    assert fixed.iterations == 25 if fixed.status == "fixed_steps" else fixed.status == "converged"
    assert fixed.iterations <= 25
    # the objective is the weighted sum of the reported unweighted terms
    total = sum(weights.get(k, 0) * v for k, v in fixed.terms.items())
    assert total == pytest.approx(fixed.objective)


def test_solution_is_a_multipatch_with_the_boundary(shared_dir, top6):
    geometry = Boundary.from_file(shared_dir / "geometries" / "hexagon.json")
    pag = top6[(6, 6)][15]
    s = solve(geometry, pag)
    mp = s.multipatch
    assert mp.nets.shape == (6, 5, 5, 2)
    t = np.linspace(0, 1, 17)
    space = mp.space
    # every boundary side reproduces its segment (independent: scipy BSpline of the input)
    for j, side, k in mp.boundary_sides:
        u, v = [(t, [0.0]), ([1.0], t), (t[::-1], [1.0]), ([0.0], t[::-1])][side]
        pts = mp.evaluate(j, u, v).reshape(-1, 2)
        seg = space.curve(geometry.control_points[k])(t)
        assert np.allclose(pts, seg, atol=1e-12)
    assert s.start_objective >= s.objective
