"""Check of proofs/lower_bounds.md: the identities with sympy (Lemma A, completing the square, the Schur
complement, discrete Cauchy–Schwarz, Lagrange, Green for a biquadratic patch and the exactness of the
Gauss rule for det), the area sum over a real layout with the engine's kernel, and Theorem 4 (the stop
rule, and the Remark on adding a layer) by brute force on random instances, ties included."""
import itertools
import random

import numpy as np
import pytest
import sympy as sp

from pagenum.cell import Cell
from paramopt.solver.kernel import patch_kernel
from paramopt.solver.problem import Problem
from paramopt.solver.structure import ControlStructure


def test_lemma_a_pointwise():
    D, mu = sp.symbols("D mu", real=True)
    assert sp.expand(D ** 2 - (2 * mu * D - mu ** 2) - (D - mu) ** 2) == 0


def test_lemma_b_completing_the_square():
    x = sp.Matrix(sp.symbols("x0 x1"))
    a, b_, d, h0, h1, c = sp.symbols("a b d h0 h1 c", real=True)
    H, h = sp.Matrix([[a, b_], [b_, d]]), sp.Matrix([h0, h1])
    xs = -H.inv() * h
    lhs = (x.T * H * x)[0] + 2 * (h.T * x)[0] + c
    rhs = ((x - xs).T * H * (x - xs))[0] + c - (h.T * H.inv() * h)[0]
    assert sp.simplify(lhs - rhs) == 0


def test_lemma_c_condensation():
    """min over the interior y of [z; y]^T H [z; y] is z^T (H_bb - H_bi H_ii^-1 H_ib) z."""
    z, y = sp.symbols("z y", real=True)
    a, b_, d = sp.symbols("a b d", positive=True)
    f = a * z ** 2 + 2 * b_ * z * y + d * y ** 2
    ystar = sp.solve(sp.diff(f, y), y)[0]
    assert sp.simplify(f.subs(y, ystar) - (a - b_ ** 2 / d) * z ** 2) == 0


def test_discrete_cauchy_schwarz():
    w, t = sp.symbols("w0:4", positive=True), sp.symbols("t0:4", real=True)
    lhs = sum(w) * sum(wi * ti ** 2 for wi, ti in zip(w, t)) - sum(wi * ti for wi, ti in zip(w, t)) ** 2
    rhs = sp.Rational(1, 2) * sum(w[i] * w[j] * (t[i] - t[j]) ** 2 for i in range(4) for j in range(4))
    assert sp.expand(lhs - rhs) == 0
    s = sp.symbols("s0:3", real=True)  # and across patches: sum t^2 >= (sum t)^2 / p
    assert sp.expand(3 * sum(si ** 2 for si in s) - sum(s) ** 2
                     - sp.Rational(1, 2) * sum((s[i] - s[j]) ** 2 for i in range(3) for j in range(3))) == 0


def test_lagrange_identity():
    a, b_, c, d = sp.symbols("a b c d", real=True)
    assert sp.expand((a * c + b_ * d) ** 2 + (a * d - b_ * c) ** 2 - (a * a + b_ * b_) * (c * c + d * d)) == 0


def bernstein(i, t):
    return sp.binomial(2, i) * t ** i * (1 - t) ** (2 - i)


@pytest.mark.slow
def test_green_and_gauss_exactness_for_a_biquadratic_patch():
    """∫∫ det = ½ ∮ (x dy - y dx) over the patch boundary, free of the interior control point, and the
    2d = 4 point Gauss rule integrates det exactly."""
    u, v = sp.symbols("u v")
    X = [[sp.Symbol(f"x{i}{j}") for j in range(3)] for i in range(3)]
    Y = [[sp.Symbol(f"y{i}{j}") for j in range(3)] for i in range(3)]
    gx = sum(X[i][j] * bernstein(i, u) * bernstein(j, v) for i in range(3) for j in range(3))
    gy = sum(Y[i][j] * bernstein(i, u) * bernstein(j, v) for i in range(3) for j in range(3))
    det = sp.expand(sp.diff(gx, u) * sp.diff(gy, v) - sp.diff(gx, v) * sp.diff(gy, u))
    area = sp.integrate(det, (u, 0, 1), (v, 0, 1))
    assert sp.diff(area, X[1][1]) == 0 and sp.diff(area, Y[1][1]) == 0

    def edge(pu, pv, a, b_):  # ½ ∫ (x y' - y x') along u = pu(s), v = pv(s), s from a to b_
        s = sp.Symbol("s")
        cx, cy = gx.subs({u: pu(s), v: pv(s)}), gy.subs({u: pu(s), v: pv(s)})
        return sp.Rational(1, 2) * sp.integrate(cx * sp.diff(cy, s) - cy * sp.diff(cx, s), (s, a, b_))
    loop = (edge(lambda s: s, lambda s: 0, 0, 1) + edge(lambda s: 1, lambda s: s, 0, 1)
            + edge(lambda s: s, lambda s: 1, 1, 0) + edge(lambda s: 0, lambda s: s, 1, 0))
    assert sp.expand(area - loop) == 0
    xg, wg = np.polynomial.legendre.leggauss(4)
    xg, wg = (xg + 1) / 2, wg / 2
    rng = np.random.default_rng(0)
    vals = dict(zip([*itertools.chain(*X), *itertools.chain(*Y)], rng.normal(size=18)))
    f = sp.lambdify((u, v), det.subs(vals))
    gauss = sum(wa * wb * f(a, b_) for a, wa in zip(xg, wg) for b_, wb in zip(xg, wg))
    assert abs(gauss - float(area.subs(vals))) < 1e-12


def test_area_sum_over_a_layout_is_the_domain_area():
    """Σ_patches Σ_a W_a det at the Gauss points = A for any free control points (Corollary 2)."""
    pr = Problem.of("flow_passage")
    k = patch_kernel(pr.space, pr.settings.weights, pr.settings.start_weights)
    rng = random.Random(2)
    for _ in range(3):
        S = ControlStructure(Cell(12, 9).random_element(rng), pr.segments, pr.space)
        x = np.random.default_rng(1).normal(scale=5.0, size=2 * S.n_free)
        G = k.derivatives(S.nets(x))
        det = G[0][..., 0] * G[1][..., 1] - G[0][..., 1] * G[1][..., 0]
        assert abs((det @ k.W).sum() - pr.boundary.area) < 1e-9 * pr.boundary.area


def choose(objs, regular, keys, tol):
    """The exhaustive rule: smallest objective among the regular, ties within tol by key."""
    reg = [j for j in range(len(objs)) if regular[j]]
    if not reg:
        return None
    low = min(objs[j] for j in reg)
    return min((j for j in reg if objs[j] <= low + tol * abs(low)), key=lambda j: keys[j])


def test_theorem_4_stop_rule_brute_force():
    rng = random.Random(9)
    tol = 1e-3
    for _ in range(3000):
        n = rng.randint(1, 9)
        objs = [rng.choice([1.0, 1.0005, 1.002, 2.0, 3.0]) * rng.choice([1, 1, 1.0001]) for _ in range(n)]
        regular = [rng.random() < 0.7 for _ in range(n)]
        lbs = [o * rng.choice([1.0, 0.999, 0.9, 0.5]) for o in objs]
        keys = list(range(n))
        solved, best = [], None
        for j in sorted(range(n), key=lambda j: (lbs[j], keys[j])):
            if best is not None and lbs[j] > best + tol * abs(best):
                break
            solved.append(j)
            if regular[j]:
                best = objs[j] if best is None else min(best, objs[j])
        mine = choose([objs[j] for j in solved], [regular[j] for j in solved], [keys[j] for j in solved], tol)
        expect = choose(objs, regular, keys, tol)
        assert (None if mine is None else solved[mine]) == expect


def test_remark_one_more_layer_brute_force():
    """The Remark after Theorem 4: a pruned run on p <= P - 1 joined with the whole layer P solved
    chooses what the exhaustive search over p <= P chooses (ties by (p, id) across the layers)."""
    rng = random.Random(11)
    tol = 1e-3
    for _ in range(3000):
        n = rng.randint(1, 10)
        ps = [rng.randint(1, 3) for _ in range(n)]
        objs = [rng.choice([1.0, 1.0005, 1.002, 2.0, 3.0]) * rng.choice([1, 1, 1.0001]) for _ in range(n)]
        regular = [rng.random() < 0.6 for _ in range(n)]
        lbs = [o * rng.choice([1.0, 0.999, 0.9, 0.5]) for o in objs]
        keys = list(zip(ps, range(n)))
        solved, best = [], None
        for j in sorted((j for j in range(n) if ps[j] < 3), key=lambda j: (lbs[j], keys[j])):
            if best is not None and lbs[j] > best + tol * abs(best):
                break
            solved.append(j)
            if regular[j]:
                best = objs[j] if best is None else min(best, objs[j])
        solved += [j for j in range(n) if ps[j] == 3]
        mine = choose([objs[j] for j in solved], [regular[j] for j in solved], [keys[j] for j in solved], tol)
        expect = choose(objs, regular, keys, tol)
        assert (None if mine is None else solved[mine]) == expect


def test_residual_identity_of_the_certificate():
    """§4.1: for any x̂ and r = H x̂ + h, L(x̂) − rᵀH⁻¹r = c − hᵀH⁻¹h (the exact minimum), symbolically."""
    a, b_, d, h0, h1, c, y0, y1 = sp.symbols("a b d h0 h1 c y0 y1", real=True)
    H, h, xh = sp.Matrix([[a, b_], [b_, d]]), sp.Matrix([h0, h1]), sp.Matrix([y0, y1])
    r = H * xh + h
    L = (xh.T * H * xh)[0] + 2 * (h.T * xh)[0] + c
    assert sp.simplify(L - (r.T * H.inv() * r)[0] - (c - (h.T * H.inv() * h)[0])) == 0


def test_shifted_factor_lemma_f():
    """§4.3 Lemma F: H = sI + RRᵀ + E ⇒ λ_min(H) ≥ s − ‖E‖_F (Weyl), on random instances, E of both signs."""
    rng = np.random.default_rng(8)
    for _ in range(200):
        n = int(rng.integers(2, 9))
        R, E = rng.normal(size=(n, n)), rng.normal(scale=rng.uniform(1e-3, 1), size=(n, n))
        E = (E + E.T) / 2
        s = float(rng.uniform(0, 3))
        H = s * np.eye(n) + R @ R.T + E
        assert np.linalg.eigvalsh(H)[0] >= s - np.linalg.norm(E) - 1e-12
