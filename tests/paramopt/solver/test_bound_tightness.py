"""Check of proofs/lower_bounds.md §5: the bound is at most the value M(X) of every random map (Lemma G);
at a solved map x̂ with μ̂ = D(x̂), ν̂ = P(x̂) the bound's quadratic touches F₀ (Theorem 5 (a)), is tight where
its Hessian Ĥ is positive definite (b), and where Ĥ has a negative direction the two-point map x̂ ± tδ has
M below F₀(x̂), so no multiplier reaches (6) (c); and ``layout_bound``, the best's bound in ``paramopt solve``.

The functionals here are evaluated from the kernel's basis derivatives at the Gauss points (D, P and the
quadratic part q), and Ĥ as the bilinear form of L_{μ̂,ν̂}'s quadratic part on the derivatives of the unit
vectors (checked against values of L): independent of paramopt.solver.bounds, whose ``dual_values``,
``lower_bound``, ``bound_at_map`` and ``layout_bound`` are what is checked."""
import random

import numpy as np
import pytest
import sympy as sp

from pagenum.cell import Cell
from paramopt.layout_search.candidates import generated
from paramopt.layout_search.search import corner_pattern
from paramopt.solver.blas import single_threaded
from paramopt.solver.bounds import (Batch, bound_at_map, dual_values, interior_coordinates, layout_bound,
                                    lower_bound)
from paramopt.solver.kernel import patch_kernel
from paramopt.solver.problem import Problem
from paramopt.solver.solve import solve_group
from paramopt.solver.structure import ControlStructure

LENGTH = {"length": 1, "uniformity": 0.5, "orthogonality": 0.2, "area": 1}   # no skewness: F = F₀


class Layout:
    """One PAG of a problem: q, D, P at the Gauss points of every patch as functions of the free coordinates."""

    def __init__(self, problem, pag):
        self.problem, self.pag = problem, pag
        self.w = problem.settings.weights
        self.k = patch_kernel(problem.space, self.w, problem.settings.start_weights)
        self.S = ControlStructure(pag, problem.segments, problem.space)

    def parts(self, x):
        nets = self.S.nets(x)
        G = self.k.derivatives(nets)
        (ux, uy), (vx, vy) = np.moveaxis(G[0], -1, 0), np.moveaxis(G[1], -1, 0)
        t = self.k.terms(nets)
        return self.w.length * t["length"] + self.w.uniformity * t["uniformity"], ux * vy - uy * vx, ux * vx + uy * vy

    def squares(self, D, P):
        return float(((self.w.area * D ** 2 + self.w.orthogonality * P ** 2) @ self.k.W).sum())

    def F0(self, x):
        q, D, P = self.parts(x)
        return q + self.squares(D, P)

    def mixture(self, x, d):
        """M(X) of Lemma G for X = x ± d, probability ½ each."""
        (qa, Da, Pa), (qb, Db, Pb) = self.parts(x + d), self.parts(x - d)
        return (qa + qb) / 2 + self.squares((Da + Db) / 2, (Pa + Pb) / 2)

    def L(self, x, mu, nu):
        q, D, P = self.parts(x)
        w = self.w
        per_point = w.area * (2 * mu * D - mu ** 2) + w.orthogonality * (2 * nu * P - nu ** 2)
        return q + float((per_point @ self.k.W).sum())

    def quadratic(self, mu, nu):
        """L_{μ,ν}(x) = c + gᵀx + xᵀBx: (B, g, c).  The derivatives at the Gauss points are affine in x, so B is
        L's quadratic part as a bilinear form on the derivatives of the unit vectors; g, c from values of L."""
        n, w, W = 2 * self.S.n_free, self.w, self.k.W
        E = np.eye(n)
        G0 = self.k.derivatives(self.S.nets(np.zeros(n)))
        G = np.stack([self.k.derivatives(self.S.nets(e)) - G0 for e in E])      # (n, 5, p, m², 2)
        flat = lambda a: a.reshape(n, -1)  # noqa: E731

        def dot(i, j, f=None):  # Σ_patches Σ_a W_a (derivative i of e_a) · (derivative j of e_b) [· f's weight]
            if f is None:
                return flat(G[:, i]) @ flat(G[:, j] * W[:, None]).T
            ci, cj = (0 if c == "x" else 1 for c in f[:2])
            return flat(G[:, i, ..., ci]) @ flat(G[:, j, ..., cj] * f[2] * W).T

        B = w.length * (dot(0, 0) + dot(1, 1)) + w.uniformity * (dot(2, 2) + 2 * dot(3, 3) + dot(4, 4))
        B = B + 2 * w.area * (dot(0, 1, ("x", "y", mu)) - dot(0, 1, ("y", "x", mu)))      # 2μD: D = u_x v_y − u_y v_x
        B = B + 2 * w.orthogonality * (dot(0, 1, ("x", "x", nu)) + dot(0, 1, ("y", "y", nu)))  # 2νP: P = u·v
        B = (B + B.T) / 2
        c = self.L(np.zeros(n), mu, nu)
        g = np.array([(self.L(e, mu, nu) - self.L(-e, mu, nu)) / 2 for e in E])
        x = np.random.default_rng(0).normal(size=n)
        assert self.L(x, mu, nu) == pytest.approx(c + g @ x + x @ B @ x, rel=1e-9)   # the form is L's
        return B, g, c

    def solved(self):
        with single_threaded():
            sol = solve_group(self.problem, [self.pag])[0]
        return self.S.x_from_nets(np.asarray(sol.multipatch.nets))

    def engine_dual(self, mu, nu):
        """paramopt.solver.bounds.dual_values at (μ, ν): min L_{μ,ν} as computed, NaN if not positive definite."""
        batch = Batch.of([self.pag], self.problem.segments, self.problem.space, interior_coordinates(self.k))
        value = dual_values(self.k, batch, self.w.area, self.w.orthogonality, mu[None], nu[None])[0]
        return float(value[0])


def test_theorem_5c_expansion_of_the_two_point_map():
    """½(f(x+tδ) + f(x−tδ)) = f(x) + t² f₂(δ) for a quadratic f; hence M(x̂ ± tδ) = F₀(x̂) + t²δᵀĤδ + t⁴(...)."""
    x0, x1, d0, d1, t, lam, lo = sp.symbols("x0 x1 d0 d1 t lam lo", real=True)
    coeffs = sp.symbols("a0:6 b0:6 c0:6", real=True)
    quad = lambda c, u, v: c[0] * u * u + c[1] * u * v + c[2] * v * v + c[3] * u + c[4] * v + c[5]  # noqa: E731
    part2 = lambda c, u, v: c[0] * u * u + c[1] * u * v + c[2] * v * v  # noqa: E731
    q, D, P = (lambda u, v, c=coeffs[6 * i:6 * i + 6]: quad(c, u, v) for i in range(3))
    q2, D2, P2 = (lambda u, v, c=coeffs[6 * i:6 * i + 6]: part2(c, u, v) for i in range(3))
    mean = lambda f: (f(x0 + t * d0, x1 + t * d1) + f(x0 - t * d0, x1 - t * d1)) / 2  # noqa: E731
    M = mean(q) + lam * mean(D) ** 2 + lo * mean(P) ** 2
    F0 = q(x0, x1) + lam * D(x0, x1) ** 2 + lo * P(x0, x1) ** 2
    mu, nu = D(x0, x1), P(x0, x1)
    hess = q2(d0, d1) + 2 * lam * mu * D2(d0, d1) + 2 * lo * nu * P2(d0, d1)   # δᵀĤδ: L's quadratic part
    assert sp.expand(M - F0 - t ** 2 * hess - t ** 4 * (lam * D2(d0, d1) ** 2 + lo * P2(d0, d1) ** 2)) == 0


@pytest.mark.parametrize("name,p,weights", [("hexagon", 5, None), ("hexagon", 5, LENGTH),
                                            ("flow_passage", 7, None)])
def test_lemma_g_bound_below_every_two_point_map(name, p, weights):
    pr = Problem.of(name) if weights is None else Problem.of(name, weights=weights)
    rng = np.random.default_rng(11)
    lo, hi = pr.boundary.bbox
    size = float(np.max(np.asarray(hi) - np.asarray(lo)))
    for pag in [Cell(pr.b, p).random_element(random.Random(s)) for s in (1, 2)]:
        lay = Layout(pr, pag)
        lb = lower_bound(pr, pag)
        x = lay.solved()
        for scale in (1e-3, 1e-2, 0.1, 0.5):
            d = rng.normal(size=x.size) * scale * size
            m = lay.mixture(x, d)
            assert lb <= m, (pag.code, scale, lb, m)


@pytest.mark.parametrize("name,weights", [("hexagon", LENGTH), ("flow_passage", None)])
def test_theorem_5a_the_quadratic_touches_F0_at_the_solved_map(name, weights):
    pr = Problem.of(name) if weights is None else Problem.of(name, weights=weights)
    pag = Cell(pr.b, 6).random_element(random.Random(4))
    lay = Layout(pr, pag)
    x = lay.solved() + np.random.default_rng(2).normal(size=2 * lay.S.n_free) * 0.01   # any x̂
    _, mu, nu = lay.parts(x)
    assert lay.L(x, mu, nu) == pytest.approx(lay.F0(x), rel=1e-12)
    h = 1e-5 * float(np.max(np.abs(x)))
    for i in np.random.default_rng(3).choice(x.size, 6, replace=False):
        e = np.zeros(x.size)
        e[i] = h
        gL = (lay.L(x + e, mu, nu) - lay.L(x - e, mu, nu)) / (2 * h)
        gF = (lay.F0(x + e) - lay.F0(x - e)) / (2 * h)
        assert gL == pytest.approx(gF, rel=1e-6, abs=1e-9 * abs(lay.F0(x)) / h)   # rounding of the quotients


def test_theorem_5b_tight_where_the_hessian_is_definite():
    """The hexagon with a length weight: at the solved map Ĥ is positive definite and the bound at (μ̂, ν̂), by
    the engine's dual_values and by polarization, is the solved (6) (x̂ stationary to the solver's tolerance),
    above the search's ascent."""
    pr = Problem.of("hexagon", weights=LENGTH)
    for seed in (3, 5):
        pag = Cell(pr.b, 6).random_element(random.Random(seed))
        lay = Layout(pr, pag)
        x = lay.solved()
        _, mu, nu = lay.parts(x)
        B, g, c = lay.quadratic(mu, nu)
        assert np.linalg.eigvalsh(B)[0] > 0
        exact_min = c - g @ np.linalg.solve(B, g) / 4
        f0 = lay.F0(x)
        assert exact_min <= f0 * (1 + 1e-12)
        assert exact_min == pytest.approx(f0, rel=1e-8)
        assert lay.engine_dual(mu, nu) == pytest.approx(f0, rel=1e-8)
        assert lower_bound(pr, pag) <= exact_min


def test_theorem_5c_no_multiplier_reaches_the_solved_objective():
    """The first puzzle piece's p = 6 layout (default weights, λ_s = 0): Ĥ has negative directions, the engine finds
    L_{μ̂,ν̂} not positive definite, and x̂ ± tδ along the most negative one has M < F₀(x̂) = (6), with M − F₀ as (c)
    says; the search's bound is below that M (Lemma G)."""
    pr = Problem.of("puzzle_piece_1")
    assert pr.settings.weights.skewness == 0
    pags = [pag for q, _, pag in generated(pr.b, 6, corner_pattern(pr.boundary, "geometry")) if q == 6]
    assert pags
    lay = Layout(pr, pags[0])
    x = lay.solved()
    _, mu, nu = lay.parts(x)
    B, _, _ = lay.quadratic(mu, nu)
    ev, V = np.linalg.eigh(B)
    assert ev[0] < 0
    assert np.isnan(lay.engine_dual(mu, nu))
    f0, d = lay.F0(x), V[:, 0]
    t = 1e-2 * float(np.max(np.abs(x)))
    m = lay.mixture(x, t * d)
    assert m < f0
    quartic = lay.mixture(x, 2 * t * d) - f0 - 4 * t * t * ev[0]        # the t⁴ term at 2t: 16 times that at t
    assert m - f0 == pytest.approx(t * t * ev[0] + quartic / 16, rel=1e-6)
    assert lower_bound(pr, pags[0]) <= m


def test_layout_bound_meets_the_objective_where_the_map_is_the_layouts_optimum():
    """paramopt.solver.bounds.layout_bound: on the hexagon with a length weight the bound at the solved map
    is taken, below (6) and equal to it to the solver's stationarity, and equal to the independent minimum."""
    pr = Problem.of("hexagon", weights=LENGTH)
    pag = Cell(pr.b, 6).random_element(random.Random(3))
    with single_threaded():
        sol = solve_group(pr, [pag])[0]
    bound = layout_bound(pr, sol)
    assert bound.at_solved_map and bound.objective == sol.objective
    assert bound.value <= sol.objective and 0 <= bound.gap_relative < 1e-8
    lay = Layout(pr, pag)
    _, mu, nu = lay.parts(np.asarray(lay.S.x_from_nets(np.asarray(sol.multipatch.nets))))
    B, g, c = lay.quadratic(mu, nu)
    assert bound.value == pytest.approx(c - g @ np.linalg.solve(B, g) / 4, rel=1e-9)
    assert bound.value >= lower_bound(pr, pag)


def test_layout_bound_falls_back_to_the_ascent_where_the_hessian_is_indefinite():
    pr = Problem.of("puzzle_piece_1")
    pag = next(pag for q, _, pag in generated(pr.b, 6, corner_pattern(pr.boundary, "geometry")) if q == 6)
    with single_threaded():
        sol = solve_group(pr, [pag])[0]
    bound = layout_bound(pr, sol)
    assert not bound.at_solved_map and bound.value == lower_bound(pr, pag) < sol.objective
    assert np.isnan(bound_at_map(pr, pag, sol.multipatch.nets))
    assert bound.gap_relative == pytest.approx((sol.objective - bound.value) / sol.objective)


def test_no_layout_bound_for_nurbs_patches():
    pr = Problem.of("plate_with_hole")
    with single_threaded():
        sol = solve_group(pr, [Cell(pr.b, 2).random_element(random.Random(1))])[0]
    assert layout_bound(pr, sol) is None


def test_solve_reports_the_layout_bound(tmp_path, capsys):
    """`paramopt solve` and `show`: the best's layout_bound in result.json (schema-valid: read_result checks it),
    on stdout, and its meaning."""
    from paramopt.cli import main
    from paramopt.io.result_json import read_result

    out = tmp_path / "hex"
    weights = ",".join(f"{k}={v}" for k, v in LENGTH.items())
    assert main(["-q", "solve", "hexagon", "--p-max", "4", "--weights", weights, "--no-times", "-o", str(out)]) == 0
    assert "the optimum of its layout (proven to" in capsys.readouterr().out
    best = read_result(out)["best"]
    lb = best["layout_bound"]
    assert lb["at_solved_map"] and lb["lower_bound"] <= best["objective"] and lb["gap_relative"] < 1e-8
    assert main(["show", str(out)]) == 0
    assert f"(6) >= {lb['lower_bound']:.6g} for every map with this layout" in capsys.readouterr().out
