"""One boundary, one PAG: the certified multi-patch parameterization (§3).

:func:`solve` runs the three steps of §3 for one PAG -- control structure
(§3.1), linear start (5) (§3.2), Gauss-Newton on (6) (§3.3) -- and then
certifies regularity (:mod:`paramopt.regularity`, beyond the paper).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .functionals import NAMES, Functionals, normalize_weights
from .gauss_newton import PAPER_WEIGHTS, gauss_newton, plain_gauss_newton
from .linear_start import linear_start
from .regularity import certify
from .structure import ControlStructure

START_WEIGHTS = {"length": 1.0, "uniformity": 1.0}
"""The weights of the linear start (5) the authors used (λ_l = λ_u = 1)."""


@dataclass
class MultiPatch:
    """A multi-patch B-spline parameterization: ``nets[j]`` is the control
    net ``C[i, k, xy]`` of patch ``b+1+j`` in ``space`` (both directions)."""

    space: object
    nets: np.ndarray
    interfaces: list
    boundary_sides: list

    @property
    def n_patches(self):
        return len(self.nets)

    def evaluate(self, j, u, v, du=0, dv=0):
        return self.space.evaluate_patch(self.nets[j], u, v, du, dv)


@dataclass
class Solution:
    """What :func:`solve` returns."""

    multipatch: MultiPatch
    terms: dict  # unweighted value of each functional at the result
    objective: float  # value of (6) with the given weights
    start_objective: float  # value of (6) at the linear start
    weights: dict
    start_weights: dict
    certificate: object
    iterations: int
    status: str
    history: list = field(default_factory=list)
    time_s: float = 0.0

    @property
    def regular(self):
        return self.certificate.status == "certified-regular"


def _segments_and_space(boundary):
    if hasattr(boundary, "space") and hasattr(boundary, "control_points"):
        return list(boundary.control_points), boundary.space
    segments, space = boundary
    return [np.asarray(s, dtype=float) for s in segments], space


def solve(boundary, pag, weights=None, start_weights=None, steps=None, method="lm",
          max_iter=100, functionals=None, max_depth=8):
    """Parameterize the domain of ``boundary`` with the layout ``pag``.

    ``boundary``: a :class:`paramopt.boundary.Boundary` in its common spline
    space, or a pair ``(segments, space)``.  ``weights``: of (6) (default the
    paper's §4.1 weights); ``start_weights``: of (5) (default λ_l = λ_u = 1).
    ``steps``: ``None`` for the damped solver (``method`` "lm" or
    "linesearch", at most ``max_iter`` steps), or a number of undamped
    Gauss-Newton steps (25 is what the authors' code does).
    """
    t0 = time.perf_counter()
    segments, space = _segments_and_space(boundary)
    weights = normalize_weights(PAPER_WEIGHTS if weights is None else weights)
    start_weights = normalize_weights(START_WEIGHTS if start_weights is None else start_weights)
    structure = ControlStructure(pag, segments, space)
    fun = functionals if functionals is not None else Functionals(space, pag.p)
    x0 = linear_start(space, structure, start_weights.get("length", 0.0), start_weights.get("uniformity", 0.0))
    start_value = fun.objective(structure.nets(x0), weights, jac=False).value
    if steps is not None:
        result = plain_gauss_newton(fun, structure, x0, weights, steps=steps)
    else:
        result = gauss_newton(fun, structure, x0, weights, method=method, max_iter=max_iter)
    nets = structure.nets(result.x)
    terms = {name: float(fun.value(nets, name)) for name in NAMES}
    objective = float(sum(weights.get(name, 0.0) * terms[name] for name in NAMES))
    certificate = certify(nets, space, max_depth=max_depth)
    mp = MultiPatch(space, nets, list(structure.interfaces), list(structure.boundary_sides))
    return Solution(mp, terms, objective, float(start_value), weights, start_weights, certificate,
                    result.iterations, result.status, list(result.history), time.perf_counter() - t0)
