"""The certificate and the sampled Jacobian of NURBS patches, against independent computations:
finite differences of the rational map, W^3 det J from the sampler, exact rationals."""
from fractions import Fraction
from math import comb

import numpy as np
import pytest

from paramopt.geometry.jacobian import sample_jacobian
from paramopt.geometry.multipatch import MultiPatch
from paramopt.geometry.spline import SplineSpace
from paramopt.regularity import REGULAR, SINGULAR, certify, det_bernstein


def random_patch(space, seed, noise=0.08):
    rng = np.random.default_rng(seed)
    g = np.linspace(0, 1, space.n + 1)
    C = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1) + rng.normal(0, noise, (space.n + 1, space.n + 1, 2))
    return C, rng.uniform(0.3, 3.0, (space.n + 1, space.n + 1))


def test_sampled_jacobian_is_the_rational_map():
    space = SplineSpace.uniform(2, 4)
    C, w = random_patch(space, 1)
    mp = MultiPatch(space, C[None], [], [], w[None])
    t = np.array([0.07, 0.21, 0.33, 0.46, 0.61, 0.77, 0.93])  # off the knot 1/2 (finite differences)
    samples = sample_jacobian(space, C[None], t, weights=w[None])
    W = space.basis(t) @ w @ space.basis(t).T
    P = np.einsum("ai,bj,ijk->abk", space.basis(t), space.basis(t), C * w[..., None])
    assert np.allclose(samples.xy[0], P / W[..., None], rtol=0, atol=1e-14)  # the map, by its definition
    h = 1e-6
    gu = (mp.evaluate(0, t + h, t) - mp.evaluate(0, t - h, t)) / (2 * h)
    gv = (mp.evaluate(0, t, t + h) - mp.evaluate(0, t, t - h)) / (2 * h)
    det = gu[..., 0] * gv[..., 1] - gu[..., 1] * gv[..., 0]
    assert np.allclose(samples.det[0], det, rtol=1e-7, atol=1e-8)
    assert np.allclose(mp.evaluate(0, t, t, du=1), gu, rtol=1e-7, atol=1e-8)


@pytest.mark.parametrize("seed", [2, 3])
def test_numerator_is_w_cubed_det(seed):
    """The certificate's Bernstein coefficients, evaluated, against W^3 times the sampler's det J."""
    space = SplineSpace.uniform(2, 4)
    C, w = random_patch(space, seed)
    c = det_bernstein(C, space, weights=w)                         # (ne, ne, 3d, 3d)
    m = c.shape[-1] - 1
    s = np.linspace(0, 1, 5)
    bern = np.array([[comb(m, k) * x ** k * (1 - x) ** (m - k) for k in range(m + 1)] for x in s])
    br = space.breaks
    for e in range(len(br) - 1):
        for f in range(len(br) - 1):
            u, v = br[e] + (br[e + 1] - br[e]) * s, br[f] + (br[f + 1] - br[f]) * s
            grid = sample_jacobian(space, C[None], np.union1d(u, v), positions=False, weights=w[None])
            det = grid.det[0][np.ix_(np.searchsorted(grid.t, u), np.searchsorted(grid.t, v))]
            W = space.basis(u) @ w @ space.basis(v).T
            assert np.allclose(bern @ c[e, f] @ bern.T, W ** 3 * det, rtol=1e-11, atol=1e-12)


def test_certificate_of_nurbs_patches():
    space = SplineSpace.uniform(2, 4)
    C, w = random_patch(space, 4, noise=0.03)
    cert = certify(C, space, weights=w)
    assert cert.status == REGULAR and 0 < cert.min_det_lower_bound <= cert.min_det
    assert certify(C, space, weights=w, exact=True).status == REGULAR
    folded = C.copy()
    folded[2, 2] = [3.0, 3.0]
    bad = certify(folded, space, weights=w)
    assert bad.status == SINGULAR
    patch, u, v, value = bad.witness
    assert value <= 0 and bad.min_det < 0
    assert sample_jacobian(space, folded[None], np.linspace(0, 1, 101), positions=False,
                           weights=w[None]).det.min() < 0


def test_corner_exactly_singular_is_found_in_rationals():
    """A patch whose corner control points make det J = 0 there exactly: singular, proven by the exact corner."""
    space = SplineSpace.uniform(2, 3)
    C, w = random_patch(space, 5, noise=0.0)
    C[1, 0] = C[0, 0]  # g_u = 0 at (0, 0): det J = 0 there
    cert = certify(C, space, weights=w)
    assert cert.status == SINGULAR and cert.witness[1:3] == (0.0, 0.0) and cert.witness[3] == 0
    exact = det_bernstein(C, space, exact=True, weights=w)
    assert exact[0, 0, 0, 0] == Fraction(0)
