"""A PAG's Solution is the same bits in any group of solve_group (alone, with others, in any order):
what lets the pruned search solve PAGs in other groups than the exhaustive one and still give its result."""
import random

import numpy as np

from pagenum.cell import Cell
from paramopt.solver.blas import single_threaded
from paramopt.solver.problem import Problem
from paramopt.solver.solve import solve_group


def test_solutions_do_not_depend_on_the_group():
    pr = Problem.of("flow_passage")
    rng = random.Random(4)
    pags = [Cell(12, rng.choice((8, 9))).random_element(rng) for _ in range(9)]
    with single_threaded():
        together = solve_group(pr, pags)
        order = [4, 0, 8, 2, 6]
        shuffled = dict(zip(order, solve_group(pr, [pags[j] for j in order])))
        alone = {j: solve_group(pr, [pags[j]])[0] for j in (1, 3, 7)}
    for j, sol in {**shuffled, **alone}.items():
        ref = together[j]
        assert sol.objective == ref.objective and sol.history == ref.history and sol.status == ref.status
        assert np.array_equal(sol.multipatch.nets, ref.multipatch.nets)
