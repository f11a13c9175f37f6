"""One boundary, a group of PAGs: the three steps of §3 and the certificate.

:func:`solve_group` runs, for PAGs of one problem in lockstep, the control
structure (§3.1, :class:`~paramopt.solver.structure.ControlStructure`), the
linear start (5) (§3.2), one of the two Gauss–Newton schemes on (6) (§3.3,
:mod:`paramopt.solver.schemes`) and the regularity certificate
(:mod:`paramopt.regularity`, beyond the paper).  :func:`solve` is a group of
one; the search (:mod:`paramopt.layout_search`) calls :func:`solve_group` with
groups of many, so the Python API and the command line run the same engine.
"""
from __future__ import annotations

import time

from ..geometry.multipatch import MultiPatch
from ..regularity import certify
from .assembly import Group
from .blas import single_threaded
from .kernel import patch_kernel
from .problem import Problem
from .rational_kernel import MixedKernel
from .schemes import damped, undamped
from .settings import Status
from .solution import Solution
from .structure import ControlStructure


def solve_group(problem: Problem, pags, screen_only: bool = False):
    """The :class:`Solution` of every PAG in ``pags`` (in order).

    ``screen_only``: stop after the linear start; each Solution then holds
    the start, status ``screened-out`` and no certificate."""
    t0 = time.perf_counter()
    s, space, segments = problem.settings, problem.space, problem.segments
    kernel = patch_kernel(space, s.weights, s.start_weights)
    weights = problem.weights  # None, or a rational boundary: NURBS patches with fixed weights
    if weights is not None:
        kernel = MixedKernel(kernel, space, s.weights, s.start_weights)
    structures = [ControlStructure(pag, segments, space, weights=weights) for pag in pags]
    group = Group(kernel, structures)
    xs = [group.start(j) for j in range(len(pags))]

    def result(j, x, start_objective, status, iterations, history, seconds, certified=True):
        S, a = structures[j], group.asms[j]
        nets = a.nets(x)
        terms = group.terms(j, nets)
        cert = certify(nets, space, max_depth=s.max_depth, weights=S.patch_weights) if certified else None
        mp = MultiPatch(space, nets, list(S.interfaces), list(S.boundary_sides), S.patch_weights)
        objective = s.weights.combine(terms)
        return Solution(pags[j], mp, terms, objective, objective if start_objective is None else start_objective,
                        s, cert, status, iterations, history, seconds)

    if screen_only:
        dt = (time.perf_counter() - t0) / max(1, len(pags))
        return [result(j, x, None, Status.SCREENED_OUT, 0, [], dt, certified=False) for j, x in enumerate(xs)]
    starts = [s.weights.combine(group.terms(j, a.nets(x))) for j, (x, a) in enumerate(zip(xs, group.asms))]
    runs = damped(group, xs, s) if s.damped else undamped(group, xs, s)
    share = (time.perf_counter() - t0) / max(1, len(pags))
    out = []
    for j, r in enumerate(runs):
        t1 = time.perf_counter()
        sol = result(j, r.x, starts[j], r.status, r.iterations, list(r.history), 0.0)
        sol.time_s = share + time.perf_counter() - t1
        out.append(sol)
    return out


def solve(boundary, pag, settings=None, **overrides) -> Solution:
    """Parameterize the domain of ``boundary`` with the layout ``pag`` (§3).

    ``boundary``: a :class:`~paramopt.solver.problem.Problem`, a Boundary, a
    geometry file or an example name; ``settings``: a
    :class:`~paramopt.solver.settings.Settings` (default: the weights the
    geometry names, else the paper's, and the damped solver); ``overrides``:
    Settings fields, e.g. ``scheme="undamped"`` for the authors' 25 undamped steps or
    ``weights={"area": 2, "orthogonality": 0.1}``, and the patches' spline
    space: ``space=SplineSpace(...)`` or ``degree=``, ``n_ctrl=`` (control
    points per side), see :func:`paramopt.geometry.spaces.choose_space`.
    """
    problem = Problem.of(boundary, settings, **overrides)
    with single_threaded():
        return solve_group(problem, [pag])[0]
