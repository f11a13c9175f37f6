"""Exact tangents: arcs keep their end points and end tangent directions exactly, fits keep
the tangents the user asks for, tangent joints are non-convex (§2.1), and every corner can be overridden.

Oracles: ellipses built from their centre, radii and angles (the SVG arcs are written from these numbers), the
end tangent of the parameterisation by hand, and the exact directions given to the fits."""
import json
import math

import numpy as np
import pytest

from paramopt.cli import main
from paramopt.errors import UsageError
from paramopt.geometry.corners import ANGLE_TOL, classify_corners, corner_choice
from paramopt.geometry.fitting import end_direction, fit_points, projected
from paramopt.geometry.resolve import load_boundary
from paramopt.geometry.segments import Segment
from paramopt.geometry.spline import SplineSpace
from paramopt.io.svg import APPROX_REL_TOL
from tests.helpers import run_main


def ellipse(c, rx, ry, phi, t):
    """Points of the ellipse (SVG coordinates) at the angles ``t``, and the derivative directions."""
    R = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    t = np.atleast_1d(t)
    p = np.asarray(c) + (R @ np.vstack([rx * np.cos(t), ry * np.sin(t)])).T
    d = (R @ np.vstack([-rx * np.sin(t), ry * np.cos(t)])).T
    return p, d


ARCS = [  # centre, rx, ry, rotation (deg), start and end angle (deg)
    ((50, 50), 30, 30, 0, 200, 340),
    ((50, 50), 30, 30, 0, 340, 200),  # the other way (sweep 0)
    ((40, 60), 35, 15, 25, 100, 320),  # a rotated ellipse, the large arc
    ((40, 60), 10, 25, -60, 10, 80),
]


@pytest.mark.parametrize("c,rx,ry,rot,a0,a1", ARCS)
def test_an_arc_has_exact_ends_and_end_tangents_and_its_error_below_the_tolerance(tmp_path, c, rx, ry, rot, a0, a1):
    phi, t0, t1 = (math.radians(v) for v in (rot, a0, a1))
    (p0, p1), _ = ellipse(c, rx, ry, phi, [t0, t1])
    large, sweep = int(abs(a1 - a0) > 180), int(a1 > a0)
    (mid,), _ = ellipse(c, rx, ry, phi, [(t0 + t1) / 2])
    bulge = mid - (p0 + p1) / 2  # the arc lies on this side of its chord: close it on the other side
    off = -bulge / np.hypot(*bulge) * 2 * max(rx, ry)
    pts = [float(v) for v in (*p0, *p1, *(p1 + off), *(p0 + off))]
    d = "M {!r} {!r} A {} {} {} {} {} {!r} {!r} L {!r} {!r} L {!r} {!r} Z".format(
        *pts[:2], rx, ry, rot, large, sweep, *pts[2:])
    path = tmp_path / "arc.svg"
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg"><path d="{d}"/></svg>')
    B = load_boundary(path)
    (k, info), = [(k, i) for k, i in enumerate(B.meta["segments"]) if i["kind"] == "elliptical arc"]
    seg, err = B.segments[k], info["fit"]["max_error"]
    flip = np.array([1.0, -1.0])
    start, end = (p0, p1) if "orientation" not in B.meta else (p1, p0)
    np.testing.assert_allclose([seg.ctrl[0], seg.ctrl[-1]], [start * flip, end * flip], rtol=0, atol=1e-12)
    sign = 1 if a1 > a0 else -1
    _, (d0, d1) = ellipse(c, rx, ry, phi, [t0, t1])
    want = (sign * d0, sign * d1) if "orientation" not in B.meta else (-sign * d1, -sign * d0)
    for got, w in zip((end_direction(seg.ctrl, False), end_direction(seg.ctrl, True)), want):
        w = w * flip / np.hypot(*w)
        assert abs(math.atan2(got[0] * w[1] - got[1] * w[0], got @ w)) < 1e-12
    from scipy.spatial import cKDTree

    exact, _ = ellipse(c, rx, ry, phi, np.linspace(t0, t1, 400001))
    dist, _ = cKDTree(exact * flip).query(seg(np.linspace(0, 1, 4001)))
    # the distance to the ellipse is at most the reported error (sampled at 2049 parameters: within 0.1 %)
    assert dist.max() <= 1.001 * err and err <= APPROX_REL_TOL * B.size


def fillets(tmp_path, concave_first=True):
    """A plate with a concave and a convex fillet (radii 8 and 10), tangent joints exactly as drawn."""
    d = "M 0,60 H 80 V 35 H 38 A 8,8 0 0 1 30,27 V 0 H 10 A 10,10 0 0 0 0,10 Z"
    path = tmp_path / "fillets.svg"
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="80mm" viewBox="0 0 100 80">'
                    f'<path d="{d}"/></svg>')
    return path


def test_fillet_joints_are_tangent_to_rounding_and_non_convex(tmp_path):
    B = load_boundary(fillets(tmp_path))
    corners = classify_corners(B)
    joints = [c for c in corners if abs(c.degrees - 180) < 1]
    assert [c.k for c in joints] == [3, 4, 6, 7]  # both fillets, concave (3, 4) and convex (6, 7)
    assert all(c.nonconvex and c.g1 and abs(c.angle - math.pi) < 1e-12 for c in joints)
    assert all(not c.nonconvex and abs(c.degrees - 90) < 1e-9 for c in corners if c not in joints)
    assert 1e-12 < ANGLE_TOL  # the tolerance is far above the rounding of the exact tangents


def test_a_fit_keeps_the_given_tangents_exactly():
    t = np.linspace(0, math.pi / 2, 30)
    pts = np.c_[np.cos(t), np.sin(t)]
    t0, t1 = np.array([0.0, 1.0]), np.array([-1.0, 0.0])  # the circle's own directions of travel
    free, e_free = fit_points(pts, 3, 5)
    kept, e_kept = fit_points(pts, 3, 5, tangents=(t0, t1))
    for seg, at_end, want in ((kept, False, t0), (kept, True, t1)):
        got = end_direction(seg.ctrl, at_end)
        assert abs(got[0] * want[1] - got[1] * want[0]) < 1e-14 and got @ want > 0
    turn = math.degrees(math.acos(np.clip(end_direction(free.ctrl, False) @ t0, -1, 1)))
    assert turn > 1e-3  # the free fit turns it (so the test can fail)
    assert e_kept < 1e-3 and np.allclose(kept.ctrl[[0, -1]], pts[[0, -1]])


def test_projection_into_the_patches_space_keeps_the_tangents():
    seg = Segment(3, np.array([0, 0, 0, 0, 0.4, 1, 1, 1, 1.0]), np.array([[0, 0], [1, 2], [3, 3], [5, 2], [6, 0.]]))
    new = projected(seg, SplineSpace.uniform(2, 6))
    for at_end in (False, True):
        a, b = end_direction(seg.ctrl, at_end), end_direction(new.ctrl, at_end)
        assert abs(a[0] * b[1] - a[1] * b[0]) < 1e-14 and a @ b > 0
    assert seg.max_deviation(new) < 0.05


def cam_csv(tmp_path):
    """A line, a half circle given as two segments split at its tip, a line back, and a straight side split
    in two: tangent joints at corners 1, 2, 3 (and a straight one at 5), right angles at 4 and 6."""
    lower = [(3 + math.cos(t), 1 + math.sin(t)) for t in np.linspace(-math.pi / 2, 0, 9)[:-1]]
    upper = [(3 + math.cos(t), 1 + math.sin(t)) for t in np.linspace(0, math.pi / 2, 9)[:-1]]
    lists = [[(x, 0.0) for x in np.linspace(0, 3, 7)[:-1]], lower, upper,
             [(x, 2.0) for x in np.linspace(3, 0, 7)[:-1]], [(0.0, y) for y in np.linspace(2, 1, 7)[:-1]],
             [(0.0, y) for y in np.linspace(1, 0, 7)[:-1]]]
    path = tmp_path / "cam.csv"
    rows = [f"s{k},{float(x)!r},{float(y)!r}" for k, P in enumerate(lists) for x, y in P]
    path.write_text("segment,x,y\n" + "\n".join(rows) + "\n")
    return path


def test_tangents_estimate_makes_smooth_joints_exactly_g1_and_given_ones_too(tmp_path):
    from paramopt.geometry.fits import FitChoice

    path = cam_csv(tmp_path)
    free = load_boundary(path, fit=FitChoice(n_ctrl=5))
    est = load_boundary(path, fit=FitChoice(n_ctrl=5, estimate=True))
    smooth = [1, 2, 3]  # line/arc, arc/arc, arc/line: tangent joints of the drawing
    assert any(abs(classify_corners(free)[k - 1].angle - math.pi) > 1e-6 for k in smooth)  # a free fit turns them
    assert all(abs(classify_corners(est)[k - 1].angle - math.pi) < 1e-12 for k in smooth + [5])
    assert [c.k for c in classify_corners(est) if abs(c.degrees - 90) < 0.01] == [4, 6]
    given = load_boundary(path, fit=FitChoice(n_ctrl=5, given=((2, 90.0),)))
    assert abs(classify_corners(given)[1].angle - math.pi) < 1e-12
    d = end_direction(given.segments[1].ctrl, True)
    assert abs(d[0]) < 1e-14 and d[1] > 0  # the direction given: straight up (90 degrees) at the tip
    code, out, err = run_main(main, ["check", str(path), "--ctrl", "5", "--tangents", "estimate,2=90"])
    assert code == 0, err
    assert "end tangents estimated and as given" in out and "end tangents estimated from the points" in out
    code, out, err = run_main(main, ["check", str(path), "--ctrl", "5", "--tangents", "2=90,estimate,2=45"])
    assert code == 2 and "corner 2 is given twice (90 and 45 degrees)" in err and len(err.splitlines()) == 1, err


def test_corner_choice_patterns_and_overrides(tmp_path):
    B = load_boundary(fillets(tmp_path))
    geo = corner_choice(B)[0]
    assert geo == (False, False, True, True, False, True, True, False)
    assert corner_choice(B, "NCNCNCNC") == ((True, False) * 4, ["pattern"] * 8)
    flags, sources = corner_choice(B, "3=convex,8=N")
    assert flags == (False, False, False, True, False, True, True, True)
    assert sources[2] == sources[7] == "given" and sources[0] == "geometry"
    for bad in ("NCN", "3=maybe", "9=C", "x", "3"):
        with pytest.raises(UsageError, match="--corners"):
            corner_choice(B, bad)
    with pytest.raises(UsageError, match="corner 3 is given twice, as convex and as non-convex"):
        corner_choice(B, "3=convex,8=N,3=nonconvex")  # a typo: the later one used to win silently
    assert corner_choice(B, "3=C,3=convex")[0] == corner_choice(B, "3=C")[0]  # the same twice is no conflict


def test_check_lists_the_corners_near_180_and_the_override_is_used(tmp_path):
    path = fillets(tmp_path)
    code, out, err = run_main(main, ["check", str(path), "--corners", "3=convex"])
    assert code == 0, err
    assert "corner 3 (3/4):  180.000 deg, non-convex (G1); used: convex (given)" in out
    near = next(line for line in out.splitlines() if line.startswith("corners: "))
    assert "1e-05 rad" in near and all(f"{k} (180.0000 deg" in near for k in (3, 4, 6, 7))
    code, _, err = run_main(main, ["check", str(path), "--tangents", "estimate"])
    assert code == 2 and "--tangents applies to CSV points" in err
    code, out, err = run_main(main, ["check", str(path), "--corners", "3=convex", "--json"])
    b = json.loads(out)["boundary"]
    assert b["nonconvex_corners"] == [4, 6, 7] and b["corners"][2]["source"] == "given"
    assert [c["corner"] for c in b["corners"] if c["near_180"]] == [3, 4, 6, 7]


def notched_square_csv(tmp_path):
    """A 10 x 10 square less a quarter disc of radius 4 at (10, 10), the arc as two point lists that meet
    tangentially (corner 3), the points to 4 decimals, as a user exports them."""
    def line(a, b, n):
        return [tuple(np.add(a, np.subtract(b, a) * t)) for t in np.linspace(0, 1, n)]

    def arc(t0, t1):
        return [(10 + 4 * math.cos(t), 10 + 4 * math.sin(t)) for t in np.linspace(t0, t1, 7)]

    lists = [line((0, 0), (10, 0), 6), line((10, 0), (10, 6), 7), arc(-math.pi / 2, -3 * math.pi / 4),
             arc(-3 * math.pi / 4, -math.pi), line((6, 10), (0, 10), 7), line((0, 10), (0, 0), 6)]
    path = tmp_path / "notched.csv"
    path.write_text("segment,x,y\n" + "".join(f"s{k},{x:.4f},{y:.4f}\n" for k, P in enumerate(lists) for x, y in P))
    return path


def test_a_free_fit_keeps_a_tangent_joint_of_the_points_non_convex(tmp_path):
    """The fit turns the joint's tangents by ~0.02 deg (far above 1e-5 rad); the tolerance there is the
    fits' measured deviation, so the joint is non-convex by default, and check says so."""
    path = notched_square_csv(tmp_path)
    corners = classify_corners(load_boundary(path))
    joint = corners[2]
    assert abs(joint.degrees - 180) > math.degrees(ANGLE_TOL)  # the fit did turn it ...
    assert joint.nonconvex and joint.g1 and joint.tol > ANGLE_TOL  # ... and it is still the points' tangent joint
    assert [c.nonconvex for c in corners] == [False, False, True, False, False, False]
    assert all(c.tol == ANGLE_TOL for c in corners if c.k in (1, 5, 6))  # no free fit beside them turns a tangent
    code, out, err = run_main(main, ["check", str(path), "--json"])
    assert code == 0, err
    rows = json.loads(out)["boundary"]["corners"]
    assert rows[2]["used"] == "non-convex" and rows[2]["tolerance_deg"] == pytest.approx(math.degrees(joint.tol))
    code, out, err = run_main(main, ["check", str(path)])
    assert "by the fits' measured tangent deviation (" in out and f"3: {math.degrees(joint.tol):.2g} deg" in out
