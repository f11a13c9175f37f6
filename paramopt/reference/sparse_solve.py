"""Reference implementation (the tests' independent oracle): one PAG solved
by the sparse functionals, the sparse linear start and the sparse Gauss–Newton
of this package, certified and returned as a :class:`~paramopt.solver.solution.Solution`.

It shares with :func:`paramopt.solve` only the control structure (§3.1),
the settings and the certificate, so the tests can hold the production
engine (:mod:`paramopt.solver`) against it: objective, terms, iterations and
status must agree.  A rational boundary (NURBS patches with fixed weights)
is solved with the reference's own rational basis and, on every patch, the
number of Gauss points the solver uses on its NURBS patches (``quad``).
"""
from __future__ import annotations

import time

from ..geometry.multipatch import MultiPatch
from ..regularity import certify
from ..solver.problem import Problem
from ..solver.settings import NAMES, Status
from ..solver.solution import Solution
from ..solver.structure import ControlStructure
from .functionals import Functionals
from .gauss_newton import gauss_newton, plain_gauss_newton
from .linear_start import linear_start
from ..solver.rational_kernel import rational_points


def solve_reference(boundary, pag, settings=None, quad=None, **overrides) -> Solution:
    """:func:`paramopt.solve` computed the reference way (same arguments; ``quad``: Gauss
    points per knot span, default 2d, for a rational boundary the solver's rule on NURBS patches)."""
    t0 = time.perf_counter()
    problem = Problem.of(boundary, settings, **overrides)
    s, space = problem.settings, problem.space
    structure = ControlStructure(pag, problem.segments, space, weights=problem.weights)
    weights = structure.patch_weights
    if weights is not None and quad is None:
        quad = rational_points(space)  # the number the solver uses on NURBS patches
    fun = Functionals(space, pag.p, quad, weights)
    x0 = linear_start(space, structure, s.start_weights.length, s.start_weights.uniformity,
                      functionals=None if weights is None else fun)
    start = fun.objective(structure.nets(x0), s.weights, jac=False).value
    if not s.damped:
        run = plain_gauss_newton(fun, structure, x0, s.weights, steps=s.steps, settings=s)
    else:
        run = gauss_newton(fun, structure, x0, s.weights, method="lm", max_iter=s.max_iter, settings=s)
    nets = structure.nets(run.x)
    terms = {name: fun.value(nets, name) for name in NAMES}
    mp = MultiPatch(space, nets, list(structure.interfaces), list(structure.boundary_sides), weights)
    return Solution(pag, mp, terms, s.weights.combine(terms), float(start), s,
                    certify(nets, space, max_depth=s.max_depth, weights=weights), Status(run.status), run.iterations,
                    list(run.history), time.perf_counter() - t0)
