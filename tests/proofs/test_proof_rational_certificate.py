"""Check of proofs/rational_certificate.md: the identity det J = N / W^3 and its translation invariance with
sympy, the degrees of N, the code's exact Bernstein coefficients against sympy's N, the float error bound
against exact rationals, and the certificate on a regular and a folded NURBS patch."""
import random
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp

from paramopt.geometry.spline import SplineSpace
from paramopt.regularity import REGULAR, SINGULAR, certify, det_bernstein

u, v = sp.symbols("u v", real=True)


def numerator(P1, P2, W):
    det = lambda a, b: a[0] * b[1] - a[1] * b[0]  # noqa: E731
    P, Pu, Pv = (P1, P2), (sp.diff(P1, u), sp.diff(P2, u)), (sp.diff(P1, v), sp.diff(P2, v))
    return W * det(Pu, Pv) - sp.diff(W, u) * det(P, Pv) - sp.diff(W, v) * det(Pu, P)


def test_lemma_1_identity():
    P1, P2, W = (sp.Function(n)(u, v) for n in ("P1", "P2", "W"))
    g1, g2 = P1 / W, P2 / W
    detJ = sp.diff(g1, u) * sp.diff(g2, v) - sp.diff(g1, v) * sp.diff(g2, u)
    assert sp.simplify(detJ - numerator(P1, P2, W) / W ** 3) == 0


def test_lemma_2_translation():
    P1, P2, W = (sp.Function(n)(u, v) for n in ("P1", "P2", "W"))
    c1, c2 = sp.symbols("c1 c2", real=True)
    assert sp.expand(numerator(P1 - c1 * W, P2 - c2 * W, W) - numerator(P1, P2, W)) == 0


@pytest.mark.parametrize("d", [1, 2, pytest.param(3, marks=pytest.mark.slow)])
def test_degrees(d):
    rng = random.Random(d)
    poly = lambda: sum(rng.randint(-9, 9) * u ** i * v ** j for i in range(d + 1) for j in range(d + 1))  # noqa: E731
    P1, P2, W = poly(), poly(), poly() + 50
    N = sp.Poly(sp.expand(numerator(P1, P2, W)), u, v)
    # at most 3d - 1 by counting; the top coefficient cancels (N = det(H, H_u, H_v), H = (P1, P2, W)): 3d - 2
    assert max(m[0] for m in N.monoms()) == 3 * d - 2 and max(m[1] for m in N.monoms()) == 3 * d - 2
    H = sp.Matrix([[P1, P2, W]])
    assert sp.expand(sp.Matrix.vstack(H, H.diff(u), H.diff(v)).det() - N.as_expr()) == 0


def bspline_patch_sympy(space, C, w):
    """P1, P2, W of one element [0, 1]^2 as sympy polynomials (single-element spaces: Bernstein)."""
    d = space.degree
    B = lambda i, t: sp.binomial(d, i) * t ** i * (1 - t) ** (d - i)  # noqa: E731
    N = [[B(i, u) * B(j, v) for j in range(d + 1)] for i in range(d + 1)]
    W = sum(sp.Rational(w[i][j]) * N[i][j] for i in range(d + 1) for j in range(d + 1))
    P = [sum(sp.Rational(w[i][j]) * sp.Rational(C[i][j][k]) * N[i][j] for i in range(d + 1) for j in range(d + 1))
         for k in (0, 1)]
    return P[0], P[1], W


@pytest.mark.parametrize("d", [1, 2, pytest.param(3, marks=pytest.mark.slow)])
def test_exact_coefficients_equal_sympy(d):
    space = SplineSpace.uniform(d, d + 1)  # one element: the net is the Bezier net
    rng = np.random.default_rng(d)
    C = rng.integers(-8, 9, (d + 1, d + 1, 2)) / 4.0
    w = rng.integers(1, 9, (d + 1, d + 1)) / 4.0
    c = det_bernstein(C, space, exact=True, weights=w)[0, 0]
    m = 3 * d - 1
    Nsym = sp.expand(numerator(*bspline_patch_sympy(space, C.tolist(), w.tolist())))
    for s, t in [(Fraction(1, 3), Fraction(2, 7)), (Fraction(0), Fraction(1)), (Fraction(5, 11), Fraction(1, 2))]:
        bern = lambda k, x: sp.binomial(m, k) * x ** k * (1 - x) ** (m - k)  # noqa: E731
        ours = sum(sp.Rational(c[K, L]) * bern(K, sp.Rational(s)) * bern(L, sp.Rational(t))
                   for K in range(m + 1) for L in range(m + 1))
        assert ours == Nsym.subs({u: sp.Rational(s), v: sp.Rational(t)})


def test_exact_coefficients_on_a_multi_element_space_match_sympy_per_element():
    """Two elements per direction: element (1, 0)'s coefficients, in its local parameters, against sympy's N of
    the B-spline patch (global parameters) at points of [1/2, 1] x [0, 1/2]."""
    space = SplineSpace.uniform(2, 4)  # knots 0, 0, 0, 1/2, 1, 1, 1
    rng = np.random.default_rng(7)
    C = rng.integers(-8, 9, (4, 4, 2)) / 2.0
    w = rng.integers(1, 6, (4, 4)) / 2.0
    c = det_bernstein(C, space, exact=True, weights=w)[1, 0]
    t = tuple(sp.Rational(x, 2) for x in (0, 0, 0, 1, 2, 2, 2))
    Nu = [sp.bspline_basis(2, t, i, u) for i in range(4)]
    Nv = [sp.bspline_basis(2, t, i, v) for i in range(4)]
    W = sum(sp.Rational(w[i, j]) * Nu[i] * Nv[j] for i in range(4) for j in range(4))
    P1, P2 = (sum(sp.Rational(w[i, j]) * sp.Rational(C[i, j, k]) * Nu[i] * Nv[j] for i in range(4) for j in range(4))
              for k in (0, 1))
    N = numerator(P1, P2, W)
    bern = lambda k, x: sp.binomial(5, k) * x ** k * (1 - x) ** (5 - k)  # noqa: E731
    for s, r in [(sp.Rational(1, 3), sp.Rational(3, 5)), (sp.Rational(7, 9), sp.Rational(1, 8))]:
        value = N.subs({u: sp.Rational(1, 2) + s / 2, v: r / 2})
        ours = sum(sp.Rational(c[K, L]) * bern(K, s) * bern(L, r) for K in range(6) for L in range(6))
        assert ours == value


@pytest.mark.slow
def test_float_bound_contains_the_exact_coefficients():
    space = SplineSpace.uniform(2, 5)
    rng = np.random.default_rng(11)
    worst = 0.0
    for trial in range(6):
        base = np.stack(np.meshgrid(np.linspace(0, 1, 5), np.linspace(0, 1, 5), indexing="ij"), axis=-1)
        C = 1e6 * (trial + 1) + (base + rng.normal(0, 0.05, base.shape)) * 10.0 ** (trial - 3)
        w = np.exp(rng.uniform(np.log(0.1), np.log(10), (5, 5)))
        c, bound = det_bernstein(C, space, with_error=True, weights=w)
        exact = det_bernstein(C, space, exact=True, weights=w)
        err = np.abs(np.vectorize(Fraction)(c) - exact).astype(float)
        assert np.all(err <= bound), trial
        worst = max(worst, float((err / bound).max()))
    assert worst > 1e-6  # the bound is not vacuous: within 10^6 of the actual error somewhere


def annulus_patch():
    """The exact quarter annulus 1 <= r <= 2: linear (elevated) in r along u, quadratic in the angle along v
    (counter-clockwise: det J > 0)."""
    s = np.sqrt(0.5)
    C = np.zeros((3, 3, 2))
    w = np.ones((3, 3))
    for i, r in enumerate((1.0, 1.5, 2.0)):
        C[i] = [[r, 0], [r, r], [0, r]]
        w[i, 1] = s
    return C, w


def test_certificate_regular_annulus_and_folded_patch():
    space = SplineSpace.uniform(2, 3)
    C, w = annulus_patch()
    cert = certify(C, space, weights=w)
    assert cert.status == REGULAR and 0 < cert.min_det_lower_bound <= cert.min_det
    exact = certify(C, space, weights=w, exact=True)
    assert exact.status == REGULAR
    folded = C.copy()
    folded[1, 1] = [-3.0, -3.0]  # the middle control point pulled through the hole
    bad = certify(folded, space, weights=w)
    assert bad.status == SINGULAR and bad.witness[3] <= 0
    with pytest.raises(ValueError, match="positive"):
        certify(C, space, weights=np.where(w < 1, -w, w))
