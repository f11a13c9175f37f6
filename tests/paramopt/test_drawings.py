"""The packaged drawings: an Inkscape-style SVG in mm with fillets is solved in mm, its tangent
joints non-convex, its boundary within 1e-4 of the diagonal of the exact shape; a points CSV whose fits report
their error and follow --ctrl.

Oracle of the shape: the bracket written down here from its dimensions (lines and circles, the layer's
translate(10, 10) and the y flip by hand), independent of the SVG reader; distances to it computed exactly."""
import json
import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from paramopt import examples
from paramopt.cli import main
from paramopt.solver.problem import Problem
from tests.helpers import run_main

# the bracket in mm as drawn (y up), before the layer's translate(10, 10) and the flip: (x, y) -> (x + 10, y - 70)
LINES = [((0, 0), (80, 0)), ((80, 0), (80, 25)), ((80, 25), (38, 25)), ((30, 33), (30, 60)), ((30, 60), (10, 60)),
         ((0, 50), (0, 0))]
ARCS = [((38, 33), 8, -math.pi / 2, -math.pi), ((10, 50), 10, math.pi / 2, math.pi)]  # concave R 8, convex R 10
SHIFT = np.array([10.0, -70.0])
DIAGONAL = math.hypot(80, 60)


def exact_distance(q):
    """Distance of the points ``q`` (n, 2) from the exact bracket."""
    q = np.asarray(q, float) - SHIFT
    best = np.full(len(q), np.inf)
    for a, b in LINES:
        a, b = np.array(a, float), np.array(b, float)
        t = np.clip((q - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
        best = np.minimum(best, np.linalg.norm(q - (a + t[:, None] * (b - a)), axis=1))
    for c, r, t0, t1 in ARCS:
        ang = np.arctan2(q[:, 1] - c[1], q[:, 0] - c[0])
        lo, hi = min(t0, t1), max(t0, t1)
        inside = ((ang - lo) % (2 * math.pi)) <= (hi - lo)
        radial = np.abs(np.linalg.norm(q - c, axis=1) - r)
        ends = np.min([np.linalg.norm(q - (np.array(c) + r * np.array([math.cos(t), math.sin(t)])), axis=1)
                       for t in (t0, t1)], axis=0)
        best = np.minimum(best, np.where(inside, radial, ends))
    return best


def exact_samples(n=4000):
    pts = [np.array(a) + np.outer(np.linspace(0, 1, n), np.subtract(b, a)) for a, b in LINES]
    pts += [np.array(c) + r * np.c_[np.cos(t), np.sin(t)] for c, r, t0, t1 in ARCS for t in [np.linspace(t0, t1, n)]]
    return np.vstack(pts) + SHIFT


def test_the_bracket_as_read_is_the_exact_shape_within_1e_4_of_the_diagonal():
    P = Problem.of("fillet_bracket_mm")  # in the patches' space, as solved
    B = P.boundary
    assert B.meta["units"] == "mm" and B.size == pytest.approx(DIAGONAL, rel=1e-9)
    ours = np.vstack([s(np.linspace(0, 1, 20001)) for s in B.segments])  # at most 0.004 mm apart
    assert exact_distance(ours).max() <= 1e-4 * DIAGONAL
    back, _ = cKDTree(ours).query(exact_samples())  # and every point of the exact shape is near ours
    assert back.max() <= 1e-4 * DIAGONAL
    assert exact_distance(ours).max() > 1e-9  # the arcs are approximated (the oracle can see it)


def test_the_packaged_drawings_are_listed_and_read():
    assert {"fillet_bracket_mm", "cam_points"} <= set(examples.names())
    code, out, err = run_main(main, ["examples", "--json"])
    rows = {r["name"]: r for r in json.loads(out)}
    assert rows["fillet_bracket_mm"]["b"] == 8 and rows["fillet_bracket_mm"]["p_max"] == 5
    assert rows["cam_points"]["b"] == 6


@pytest.mark.slow  # about 5 s: 3 valid PAGs of degree 3 with 7 control points per side
def test_the_bracket_is_solved_in_mm_with_its_tangent_joints_non_convex(tmp_path):
    from paramopt.io.gismo_multipatch import read_multipatch_xml
    from tests.paramopt.io.test_result_file import validate

    code, out, err = run_main(main, ["-q", "solve", "fillet_bracket_mm", "--no-times", "-o", str(tmp_path / "o")])
    assert code == 0, err
    res = json.loads((tmp_path / "o" / "result.json").read_text())
    validate(res, "result")
    b = res["boundary"]
    assert b["units"] == "mm" and res["best"]["regularity"]["certified_regular"]
    assert b["nonconvex_corners"] == [3, 4, 6, 7]
    assert all(c["geometry"] == "non-convex (G1)" and abs(c["angle_deg"] - 180) < 1e-9
               for c in b["corners"] if c["corner"] in (3, 4, 6, 7))
    assert [s["kind"] for s in b["segments"]].count("elliptical arc") == 2
    mp = read_multipatch_xml(tmp_path / "o" / "multipatch.xml")
    t = np.linspace(0, 1, 801)
    sides = []
    for j, side, _ in mp.boundary_sides:
        u, v = [(t, [0.0]), ([1.0], t), (t, [1.0]), ([0.0], t)][side]
        sides.append(mp.evaluate(j, u, v).reshape(-1, 2))
    ours = np.vstack(sides)
    assert exact_distance(ours).max() <= 1e-4 * DIAGONAL  # the solved patches' boundary, against the exact shape


def test_the_points_example_reports_its_errors_and_follows_ctrl():
    code, out, err = run_main(main, ["check", "cam_points", "--json"])
    assert code == 0, err
    b = json.loads(out)["boundary"]
    assert all(s["fit"]["control_points"] == 6 and s["fit"]["max_error"] >= 0 for s in b["segments"])
    nose = b["segments"][1]["fit"]
    assert 1e-4 < nose["max_error"] < 1e-2 and nose["tangents"] == "free" and nose["tangent_deviation_deg"] > 0
    code, out, err = run_main(main, ["check", "cam_points", "--json", "--ctrl", "8", "--tangents", "estimate"])
    b = json.loads(out)["boundary"]
    assert {s["fit"]["control_points"] for s in b["segments"]} == {8}
    assert b["segments"][1]["fit"]["max_error"] < nose["max_error"]
    assert b["corners"][1]["geometry"] == "non-convex (G1)"  # the nose's tip: exactly tangent once kept
