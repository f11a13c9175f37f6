"""Tests of the MPP control point structure (§3.1, eqs. (3), (4))."""
import json

import numpy as np
import pytest

from pagenum.model.darts import quad_layout
from pagenum.generators.canonical_growth import iter_pags
from paramopt.geometry.spline import SplineSpace, side_indices
from paramopt.solver.structure import ControlStructure
from paramopt.errors import StructureError

T = np.linspace(0.0, 1.0, 23)


# ----------------------------------------------------------------- geometry
def polygon_segments(space, corners):
    """Straight segments between consecutive ``corners`` (CCW), control points
    at the Greville abscissae (so each segment is linearly parameterized)."""
    d, t = space.degree, space.t
    g = np.array([t[i + 1:i + d + 1].mean() for i in range(space.n + 1)])
    corners = np.asarray(corners, dtype=float)
    return [corners[k] + g[:, None] * (corners[(k + 1) % len(corners)] - corners[k]) for k in range(len(corners))]


def ellipse_halves():
    """b = 2: upper and lower half of an ellipse (convex loop, CCW), degree 2, 5 points."""
    space = SplineSpace.uniform(2, 5)
    upper = np.array([[2, 0], [2, 1.2], [0, 1.5], [-2, 1.2], [-2, 0]], dtype=float)
    lower = -upper
    return space, [upper, lower]


def load_geometry(shared_dir, name):
    path = shared_dir / "geometries" / f"{name}.json"
    if not path.is_file():
        pytest.skip(f"{path} not found")
    d = json.loads(path.read_text())
    return SplineSpace.from_strings(d["degree"], d["knots"]), [np.array(s, dtype=float) for s in d["segments"]]


def square4():
    """b = 4: unit square, cubic, symmetric non-uniform knots (n = 5)."""
    space = SplineSpace(3, (0, 0, 0, 0, 0.3, 0.7, 1, 1, 1, 1))
    return space, polygon_segments(space, [(0, 0), (1, 0), (1, 1), (0, 1)])


# ------------------------------------------------------------------ helpers
def side_curve(space, C, s, t):
    """Points of side ``s`` of the patch with net ``C`` at CCW parameters ``t``,
    evaluated at the parameter square's boundary (independent of side_indices)."""
    one, zero = np.ones(1), np.zeros(1)
    if s == 0:
        return space.evaluate_patch(C, t, zero)[:, 0]
    if s == 1:
        return space.evaluate_patch(C, one, t)[0]
    if s == 2:
        return space.evaluate_patch(C, 1 - t, one)[:, 0]
    return space.evaluate_patch(C, zero, 1 - t)[0]


def mismatch(cs, nets):
    """Largest deviation over all interfaces and boundary sides."""
    sp, err = cs.space, 0.0
    for a, s, q, m, _ in cs.interfaces:
        err = max(err, np.abs(side_curve(sp, nets[a], s, T) - side_curve(sp, nets[q], m, 1 - T)).max())
    for j, s, k in cs.boundary_sides:
        err = max(err, np.abs(side_curve(sp, nets[j], s, T) - sp.curve(cs.segments[k])(T)).max())
    return err


def expected_free(b, p, n):
    """Patch interiors + interface edge interiors + interior layout vertices."""
    assert (4 * p - b) % 2 == 0
    return p * (n - 1) ** 2 + (4 * p - b) // 2 * (n - 1) + (p - b // 2 + 1)


def check_pag(pag, space, segs, rng):
    cs = ControlStructure(pag, segs, space)
    b, p, n = pag.b, pag.p, space.n
    assert cs.index.shape == (p, n + 1, n + 1)
    assert cs.n_free == expected_free(b, p, n)
    assert cs.n_points == cs.n_free + b * n
    assert cs.fixed.sum() == b * n
    assert len(cs.interfaces) == (4 * p - b) // 2 and len(cs.boundary_sides) == b
    # corners <-> the dual quad layout's vertices, a bijection
    lay = quad_layout(pag)
    pairs = set(zip(np.ravel(lay.quads).tolist(), cs.corner_ids().ravel().tolist()))
    assert len(pairs) == lay.vertices == len({g for _, g in pairs})
    for (j, s, k), (j2, s2, k2) in zip(cs.boundary_sides, cs.boundary_sides[1:] + cs.boundary_sides[:1]):
        corner = cs.side_ids(j, s)[-1]
        assert corner == cs.side_ids(j2, s2)[0]
        assert (k, corner) in pairs  # layout vertex k: corner between segments k and k+1 (0-based)
    # random free coordinates: the union is watertight and bounded by the input
    x = rng.normal(size=2 * cs.n_free)
    nets = cs.nets(x)
    assert nets.shape == (p, n + 1, n + 1, 2)
    assert mismatch(cs, nets) < 1e-12
    assert np.allclose(cs.A @ x + cs.c, nets.ravel(), atol=1e-14, rtol=0)
    assert cs.A.shape == (p * (n + 1) ** 2 * 2, 2 * cs.n_free)
    assert np.allclose(cs.x_from_nets(nets), x, atol=1e-14, rtol=0)
    return cs


# -------------------------------------------------------------------- cells
@pytest.mark.parametrize("p", [1, 5, 6])
def test_b4_square(p):
    space, segs = square4()
    rng = np.random.default_rng(p)
    for pag in iter_pags(4, p):
        check_pag(pag, space, segs, rng)


@pytest.mark.parametrize("p", [2, 3, 4, 5, 6])
def test_b6_hexagon(shared_dir, p):
    space, segs = load_geometry(shared_dir, "hexagon")
    rng = np.random.default_rng(10 + p)
    for pag in iter_pags(6, p):
        check_pag(pag, space, segs, rng)


def test_b8_puzzle_piece(shared_dir):
    space, segs = load_geometry(shared_dir, "puzzle_piece_1")
    assert len(segs) == 8
    rng = np.random.default_rng(8)
    for pag in iter_pags(8, 5):
        check_pag(pag, space, segs, rng)


def test_b2_pinched_patches():
    space, segs = ellipse_halves()
    rng = np.random.default_rng(7)
    pinched = 0
    for pag in iter_pags(2, 7):
        cs = check_pag(pag, space, segs, rng)
        for j in quad_layout(pag).pinched_patches():
            assert len(set(cs.corner_ids()[j].tolist())) < 4
            pinched += 1
    assert pinched > 0, "the cell was meant to contain pinched patches"


def test_b2_multi_edges():
    space, segs = ellipse_halves()
    rng = np.random.default_rng(8)
    multi = 0
    for pag in iter_pags(2, 8):
        cs = check_pag(pag, space, segs, rng)
        if pag.has_multi_edge:
            multi += 1
            pairs = [(a, q) for a, _, q, _, _ in cs.interfaces]
            assert len(pairs) > len(set(pairs))
    assert multi > 0, "the cell was meant to contain multi-edges"


# ------------------------------------------------------- eq. (3) orientation
def test_single_patch_square_orientation():
    space, segs = square4()
    (pag,) = list(iter_pags(4, 1))
    cs = ControlStructure(pag, segs, space)
    n = space.n
    C = cs.nets(np.zeros(2 * cs.n_free))[0]
    # discrete Coons (bilinearly blended) interior from the fixed boundary
    s = np.linspace(0, 1, n + 1)
    S, U = s[:, None, None], s[None, :, None]
    coons = ((1 - U) * C[:, :1] + U * C[:, -1:] + (1 - S) * C[:1, :] + S * C[-1:, :]
             - ((1 - S) * (1 - U) * C[0, 0] + S * (1 - U) * C[-1, 0] + (1 - S) * U * C[0, -1] + S * U * C[-1, -1]))
    net = cs.nets(cs.x_from_nets(coons[None]))
    assert np.allclose(net[0][[0, -1]], C[[0, -1]]) and np.allclose(net[0][:, [0, -1]], C[:, [0, -1]])
    u = np.linspace(0, 1, 9)
    gu, gv = space.evaluate_patch(net[0], u, u, du=1), space.evaluate_patch(net[0], u, u, dv=1)
    det = gu[..., 0] * gv[..., 1] - gu[..., 1] * gv[..., 0]
    assert det.min() > 0
    # the union's boundary is the input, side by side
    assert mismatch(cs, net) < 1e-12
    assert {s for _, s, _ in cs.boundary_sides} == {0, 1, 2, 3}


def test_interfaces_orientation_flag():
    space, segs = square4()
    for pag in iter_pags(4, 6):
        cs = ControlStructure(pag, segs, space)
        for a, s, q, m, same in cs.interfaces:
            assert same == ((s in (0, 1)) != (m in (0, 1)))
            assert (a, s) < (q, m)


# ----------------------------------------------------------- the checks bite
def test_mismatch_detects_broken_interface():
    space, segs = square4()
    pag = next(iter(iter_pags(4, 5)))
    cs = ControlStructure(pag, segs, space)
    nets = cs.nets(np.random.default_rng(0).normal(size=2 * cs.n_free))
    a, s, *_ = cs.interfaces[0]
    i, k = side_indices(space.n, s)
    nets[a, i[1], k[1]] += 0.01
    assert mismatch(cs, nets) > 1e-4


def test_wrong_segment_count():
    space, segs = square4()
    (pag,) = list(iter_pags(4, 1))
    with pytest.raises(StructureError, match="b = 4"):
        ControlStructure(pag, segs[:3], space)
    with pytest.raises(StructureError, match="shape"):
        ControlStructure(pag, [s[:-1] for s in segs], space)


def test_corner_mismatch_is_reported():
    space, segs = square4()
    segs = [s.copy() for s in segs]
    segs[2][0] += 1e-3  # segment 3 no longer starts where segment 2 ends
    for pag in iter_pags(4, 6):
        with pytest.raises(StructureError, match="segment 3|segment 2"):
            ControlStructure(pag, segs, space)


def test_asymmetric_knots_rejected():
    space = SplineSpace(2, (0, 0, 0, 0.2, 1, 1, 1))
    segs = polygon_segments(space, [(0, 0), (1, 0), (1, 1), (0, 1)])
    (pag,) = list(iter_pags(4, 1))
    with pytest.raises(StructureError, match="symmetric"):
        ControlStructure(pag, segs, space)


def test_x_from_nets_least_squares():
    space, segs = ellipse_halves()
    pag = next(iter(iter_pags(2, 8)))
    cs = ControlStructure(pag, segs, space)
    rng = np.random.default_rng(3)
    nets = rng.normal(size=(pag.p, space.n + 1, space.n + 1, 2))
    x = cs.x_from_nets(nets)
    ref = np.linalg.lstsq(cs.A.toarray(), nets.ravel() - cs.c, rcond=None)[0]
    assert np.allclose(x, ref)
