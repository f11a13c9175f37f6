"""The certified rounding margin of the bounds (paramopt.solver.bound_certificate, proofs/lower_bounds.md §4)
against an independent exact oracle: min L_{μ,ν} evaluated in exact rational arithmetic (Fractions) from
the same data (basis values K, weights W, multipliers, fixed points, H_lin), by min L = L(x̂) − rᵀH⁻¹r with
L(x̂) and r exact and only the ~1e-25 correction rᵀH⁻¹r in floats.  The margin must keep the bound below
the exact minimum (so flipping its sign is caught), and without it the bound at a perturbed point is above
it (so dropping it is caught)."""
import random
from fractions import Fraction

import numpy as np
import pytest

from pagenum.cell import Cell
from paramopt.solver import bound_certificate as C
from paramopt.solver.bounds import Batch, area, dual_values, lower_bounds
from paramopt.solver.kernel import patch_kernel
from paramopt.solver.problem import Problem

L_SHAPE = "0,0\n2,0\n2,1\n1,1\n1,2\n0,2\n"


def exact(a):
    return np.vectorize(Fraction, otypes=[object])(np.asarray(a, dtype=float))


def setup(pr, p, seed):
    w = pr.settings.weights
    k = patch_kernel(pr.space, w, w)
    ij = [i * k.N + j for i in range(1, k.N - 1) for j in range(1, k.N - 1)]
    interior = np.array(ij + [k.N2 + t for t in ij], dtype=int)
    pag = Cell(pr.b, p).random_element(random.Random(seed))
    return k, Batch.of([pag], pr.segments, pr.space, interior), w


def exact_parts(k, asm, lam_a, lam_o, mu, nu, z):
    """L(x̂) and r = H x̂ + h in exact rational arithmetic (the oracle; no code shared with the module)."""
    N2 = k.N2
    Ku, Kv = (exact(M) for M in np.split(k.K, 5)[:2])
    Z, Hl, W = exact(z), exact(k.H_lin), exact(k.W)
    M, V = exact(mu), exact(nu)
    la, lo = Fraction(lam_a), Fraction(lam_o)
    zx, zy = Z[:, :N2], Z[:, N2:]
    ux, vx, uy, vy = zx.dot(Ku.T), zx.dot(Kv.T), zy.dot(Ku.T), zy.dot(Kv.T)
    cm, cn = la * W * M, lo * W * V
    Hz = Z.dot(Hl)
    D, P = ux * vy - uy * vx, ux * vx + uy * vy
    value = (Z * Hz).sum() + (2 * cm * D - cm * M + 2 * cn * P - cn * V).sum()
    gx = Hz[:, :N2] + (cm * vy + cn * vx).dot(Ku) + (cn * ux - cm * uy).dot(Kv)
    gy = Hz[:, N2:] + (cn * vy - cm * vx).dot(Ku) + (cm * ux + cn * uy).dot(Kv)
    g = np.hstack([gx, gy]).ravel()
    r = np.array([Fraction(0)] * asm.n_unknowns, dtype=object)
    for slot, unknown in zip(asm.vector_slots, asm.vector_unknowns):
        r[unknown] += g[slot]
    return value, r


def exact_minimum(k, batch, w, mu, nu, z):
    asm = batch.asms[0]
    value, r = exact_parts(k, asm, w.area, w.orthogonality, mu[0], nu[0], z[0])
    H = asm.matrix(C.multiplier_blocks(k, w.area, w.orthogonality, mu, nu))
    rf = r.astype(float)
    return value - Fraction(float(rf @ np.linalg.solve(H, rf)))


CASES = [("hexagon", 4, 2), ("l_shape", 3, 0)]
WEIGHTS = {"length": 1, "uniformity": 0.5, "orthogonality": 0.2, "area": 1}   # H_lin positive definite


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    out = []
    for name, p, seed in CASES:
        if name == "l_shape":
            path = tmp_path_factory.mktemp("l") / "L.csv"
            path.write_text(L_SHAPE)
            pr = Problem.of(str(path), weights=WEIGHTS)
        else:
            pr = Problem.of(name, weights=WEIGHTS)
        k, batch, w = setup(pr, p, seed)
        n, m2 = 1, k.W.size
        mu, nu = np.full((n, p, m2), area(pr) / p), np.zeros((n, p, m2))
        v, D, P, z = dual_values(k, batch, w.area, w.orthogonality, mu, nu)
        for t in (0.25, 0.1, 0.03, 0.01):                     # one ascent step: μ, ν not constant
            mu1, nu1 = mu + t * (D - mu), nu + t * (P - nu)
            v1, _, _, z1 = dual_values(k, batch, w.area, w.orthogonality, mu1, nu1)
            if np.isfinite(v1[0]):
                break
        mu, nu, v, z = mu1, nu1, v1, z1
        assert np.isfinite(v[0])
        out.append((name, pr, k, batch, w, mu, nu, z, v[0], exact_minimum(k, batch, w, mu, nu, z)))
    return out


def certify(case, z=None, sign=-1.0):
    name, pr, k, batch, w, mu, nu, z0, *_ = case
    return C.certified_bounds(k, batch.asms, w.area, w.orthogonality, mu, nu, z0 if z is None else z, sign)[0]


@pytest.mark.parametrize("j", range(len(CASES)))
def test_certified_bound_below_the_exact_minimum_and_the_flipped_sign_above(cases, j):
    case = cases[j]
    exact_min = case[-1]
    lb = certify(case)
    assert np.isfinite(lb) and Fraction(lb) <= exact_min, (case[0], lb, float(exact_min))
    assert float(exact_min - Fraction(lb)) <= 1e-9 * abs(float(exact_min))   # tighter than the old 1e-9 guess
    flipped = certify(case, sign=+1.0)
    assert Fraction(flipped) > exact_min                                      # a flipped sign is caught


@pytest.mark.parametrize("j", range(len(CASES)))
def test_margin_needed_at_a_perturbed_point(cases, j):
    """At x̂ + δ, L(x̂ + δ) > min L: the bound stays below only by its residual term ‖r‖²/σ; without the
    margin (sign 0) it is above the exact minimum, so dropping the margin is caught."""
    case = cases[j]
    name, pr, k, batch, w, mu, nu, z, value, exact_min = case
    asm = batch.asms[0]
    delta = np.random.default_rng(1).normal(scale=1e-4, size=asm.n_unknowns)
    zp = z.copy()
    zp.reshape(-1)[asm.vector_slots] += delta[asm.vector_unknowns]
    assert Fraction(certify(case, zp)) <= exact_min
    assert Fraction(certify(case, zp, sign=0.0)) > exact_min


def test_lower_bounds_use_the_certificate(cases, monkeypatch):
    """lower_bounds returns the certified value: with the margin's sign flipped inside the certificate,
    the returned bound rises (and the hexagon's bound stays below the engine's solved (6), tested elsewhere)."""
    name, pr, k, batch, w, *_ = cases[0]
    pags = [Cell(pr.b, 4).random_element(random.Random(2))]
    lb = lower_bounds(pr, pags, iterations=3)
    real = C.certified_bounds
    monkeypatch.setattr("paramopt.solver.bounds.certified_bounds",
                        lambda *a: real(*a, sign=+1.0))
    assert lower_bounds(pr, pags, iterations=3)[0] > lb[0]


def test_lambda_min_certificate():
    rng = np.random.default_rng(0)
    A = rng.normal(size=(40, 40))
    H = A @ A.T + 1e-3 * np.eye(40)
    sigma = C.lambda_min_below(H[None], [np.linalg.norm(H)], 10)[0]
    assert 0 < sigma <= np.linalg.eigvalsh(H)[0]
    bad = H.copy()
    bad[0, 0] = -1.0                                  # indefinite: nothing certified, the other one still is
    both = C.lambda_min_below(np.stack([bad, H]), [np.linalg.norm(bad), np.linalg.norm(H)], 10)
    assert np.isnan(both[0]) and both[1] == sigma


def test_dot_product_rounding_bound():
    """The bound used throughout: |fl(Σ a_i b_i) − Σ a_i b_i| ≤ γ_n Σ |a_i b_i|, checked exactly on
    ill-conditioned random dot products (numpy's order of summation, whatever it is)."""
    rng = np.random.default_rng(3)
    for n in (10, 100, 1000):
        for _ in range(20):
            a = rng.normal(size=n) * np.exp(rng.uniform(-20, 20, size=n))
            b = rng.normal(size=n)
            b[-1] = -float(sum(Fraction(x) * Fraction(y) for x, y in zip(a[:-1], b[:-1])) / Fraction(a[-1]))
            err = abs(Fraction(float(a @ b)) - sum(Fraction(x) * Fraction(y) for x, y in zip(a, b)))
            assert err <= Fraction(C.gamma(n)) * sum(abs(Fraction(x) * Fraction(y)) for x, y in zip(a, b))


@pytest.mark.parametrize("j", range(len(CASES)))
def test_evaluation_error_within_its_a_priori_bound(cases, j):
    """|fl(L(x̂)) − L(x̂)| ≤ γ_d · (the computation on absolute values), d from depths(), against the exact
    rational L(x̂); and the rounding error is not zero (the term has something to cover)."""
    name, pr, k, batch, w, mu, nu, z, value, exact_min = cases[j]
    p = batch.p
    val, bar, _, _ = C._values_and_residuals(k, w.area, w.orthogonality, mu, nu, z.reshape(p, -1))
    exact_value, _ = exact_parts(k, batch.asms[0], w.area, w.orthogonality, mu[0], nu[0], z[0])
    d_value = C.depths(k.N2, k.W.size, k.m, p)[0]
    err = abs(Fraction(float(np.sum(val))) - exact_value)
    assert 0 < err <= Fraction(C.gamma(d_value)) * Fraction(float(np.sum(bar)))
