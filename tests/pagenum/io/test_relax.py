"""The flip-free relaxation of pagenum.io.relax: its derivatives against finite differences, its step bound
against the areas themselves, and a squeezed drawing opened up without a triangle ever turning over."""
import numpy as np
import pytest

from pagenum.io.relax import areas, energy, gradients_and_hessians, max_step, relax


def _mesh(n=5, squeeze=1e-6):
    """A triangulated square, n x n points, the interior squeezed into a corner (positively oriented)."""
    xs = np.linspace(0, 1, n)
    pts = np.array([(x, y) for y in xs for x in xs])
    tri = []
    for i in range(n - 1):
        for j in range(n - 1):
            a, b, c, d = i * n + j, i * n + j + 1, (i + 1) * n + j, (i + 1) * n + j + 1
            tri += [(a, b, d), (a, d, c)]
    tri = np.array(tri)
    boundary = [v for v in range(n * n) if v % n in (0, n - 1) or v // n in (0, n - 1)]
    free = [v for v in range(n * n) if v not in boundary]
    squeezed = pts.copy()
    squeezed[free] = squeeze * pts[free]  # every interior point next to the corner (0, 0)
    return pts, squeezed, tri, free


def test_gradient_and_hessian_match_finite_differences():
    rng = np.random.default_rng(7)
    pts = np.array([[0.0, 0.0], [1.0, 0.1], [0.3, 0.9]]) + 0.05 * rng.random((3, 2))
    tri, target = np.array([[0, 1, 2]]), np.array([0.3])
    grad, _ = gradients_and_hessians(pts, tri, target)
    h = 1e-6
    num = np.zeros(6)
    for k in range(6):
        up, down = pts.copy(), pts.copy()
        up[k // 2, k % 2] += h
        down[k // 2, k % 2] -= h
        num[k] = (energy(up, tri, target) - energy(down, tri, target)) / (2 * h)
    assert np.allclose(grad[0], num, rtol=1e-6, atol=1e-7)
    _, hess = gradients_and_hessians(pts, tri, target)
    assert np.allclose(hess[0], hess[0].T) and np.linalg.eigvalsh(hess[0]).min() >= -1e-12  # projected: PSD


def test_energy_is_infinite_for_a_turned_triangle():
    pts, tri = np.array([[0.0, 0], [1, 0], [0, 1]]), np.array([[0, 2, 1]])
    assert energy(pts, tri, np.array([0.5])) == np.inf


@pytest.mark.parametrize("seed", range(5))
def test_max_step_is_where_an_area_reaches_zero(seed):
    rng = np.random.default_rng(seed)
    pts, _, tri, _ = _mesh(4, 1.0)
    direction = rng.normal(size=pts.shape)
    alpha = max_step(pts, tri, direction)
    assert np.isfinite(alpha) and alpha > 0
    assert areas(pts + 0.999 * alpha * direction, tri).min() > 0
    assert abs(areas(pts + alpha * direction, tri).min()) < 1e-9
    assert areas(pts + 1.001 * alpha * direction, tri).min() < 0


def test_relax_opens_a_squeezed_drawing_without_turning_a_triangle():
    pts, squeezed, tri, free = _mesh()
    assert areas(squeezed, tri).min() > 0  # a proper, if squeezed, start
    out = relax(squeezed, tri, free)
    fixed = [v for v in range(len(pts)) if v not in free]
    assert np.array_equal(out[fixed], squeezed[fixed])
    a = areas(out, tri)
    assert a.min() > 0.2 * a.mean()  # from 1e-12 of the mean to a fair share
    assert np.isclose(a.sum(), 1.0)


def test_relax_leaves_an_improper_start_alone():
    pts, _, tri, free = _mesh(4, 1.0)
    bad = pts.copy()
    bad[free[0]] = (5.0, 5.0)
    assert np.array_equal(relax(bad, tri, free), bad)
