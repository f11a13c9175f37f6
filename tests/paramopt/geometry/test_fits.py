"""Visible fits and the solved numbers: a fit follows --degree/--ctrl/--fit, its
largest error is printed and stored beside the segment, the numbers are the solved ones with the file's own
order said, and what enlarges the spline space says so.

Oracles: the chord-length parameter and the fitted curve evaluated here (the reported error recomputed), the
file order written by the test (the arcs' pieces), the uniform knots of N control points."""
import json
import math

import numpy as np
import pytest

from paramopt.cli import main
from paramopt.errors import BoundaryError
from paramopt.geometry.fits import FitChoice
from paramopt.geometry.resolve import load_boundary
from tests.helpers import run_main

from .test_units import check_json


def rounded_square(tmp_path, n=12, clockwise=False):
    """Four sides bulging outwards, ``n`` points each (the last is the next side's first)."""
    rows = ["segment,x,y"]
    names = ["bottom", "right", "top", "left"]
    corners = [(0, 0), (3, 0), (3, 2), (0, 2)]
    sides = []
    for k in range(4):
        a, b = np.array(corners[k], float), np.array(corners[(k + 1) % 4], float)
        s = np.linspace(0, 1, n + 1)[:-1]
        normal = np.array([(b - a)[1], -(b - a)[0]]) / np.hypot(*(b - a))
        sides.append((names[k], a + np.outer(s, b - a) + 0.2 * np.outer(np.sin(math.pi * s), normal)))
    if clockwise:
        closed = [np.vstack([P, sides[(k + 1) % 4][1][:1]]) for k, (_, P) in enumerate(sides)]
        sides = [(name, P[::-1][:-1]) for (name, _), P in zip(sides[::-1], closed[::-1])]
    rows += [f"{name},{float(x)!r},{float(y)!r}" for name, P in sides for x, y in P]
    path = tmp_path / "square.csv"
    path.write_text("\n".join(rows) + "\n")
    return path


def chord_error(seg, P):
    """The largest distance of the points from the curve at their chord-length parameters, recomputed."""
    chord = np.r_[0, np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))]
    return float(np.max(np.linalg.norm(seg(chord / chord[-1]) - P, axis=1)))


def test_points_fit_follows_ctrl_degree_and_fit_and_reports_its_error(tmp_path):
    path = rounded_square(tmp_path)
    default = check_json([str(path)])
    assert {(s["fit"]["degree"], s["fit"]["control_points"]) for s in default["segments"]} == {(3, 6)}
    b = check_json([str(path), "--ctrl", "8", "--degree", "2"])
    assert {(s["fit"]["degree"], s["fit"]["control_points"]) for s in b["segments"]} == {(2, 8)}
    assert all(s["space"]["method"] == "unchanged" for s in b["segments"])  # the fits lie in the patches' space
    c = check_json([str(path), "--fit", "2=9,top=7:2"])
    got = [(s["fit"]["degree"], s["fit"]["control_points"]) for s in c["segments"]]
    assert got == [(3, 6), (3, 9), (2, 7), (3, 6)]
    B = load_boundary(path, fit=FitChoice(per_segment=(("2", 9, None),)))
    data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=(1, 2))
    right = np.vstack([data[12:24], data[24:25]])
    assert B.segments[1].degree == 3 and len(B.segments[1].ctrl) == 9
    assert c["segments"][1]["fit"]["max_error"] == pytest.approx(chord_error(B.segments[1], right), rel=1e-9)
    assert c["segments"][1]["fit"]["relative_error"] == pytest.approx(
        c["segments"][1]["fit"]["max_error"] / c["diagonal"])
    assert 0 < c["segments"][1]["fit"]["max_error"] < default["segments"][1]["fit"]["max_error"]


def test_fit_errors_are_printed_by_check_and_solve_and_stored_beside_the_segment(tmp_path):
    path = rounded_square(tmp_path)
    code, out, err = run_main(main, ["check", str(path), "--units", "mm"])
    assert code == 0, err
    for name in ("bottom", "right", "top", "left"):
        line = next(x for x in out.splitlines() if f"segment {name!r}" in x)
        assert "control points" in line and "max error" in line and " mm (" in line and "of the diagonal" in line
    code, out, err = run_main(main, ["solve", str(path), "--p-max", "1", "--no-times", "--units", "mm",
                                     "-o", str(tmp_path / "out")])
    assert code == 0, err
    assert sum("max error" in x and "segment 'right'" in x for x in out.splitlines()) == 1
    res = json.loads((tmp_path / "out" / "result.json").read_text())
    from tests.paramopt.io.test_result_file import validate

    validate(res, "result")
    seg = res["boundary"]["segments"][1]
    assert seg["origin"]["label"] == "right" and seg["fit"]["control_points"] == 6
    assert res["boundary"]["units"] == "mm" and seg["fit"]["max_error"] > 0


def test_the_message_for_too_few_points_says_how_to_choose(tmp_path):
    path = rounded_square(tmp_path, n=4)
    code, out, err = run_main(main, ["check", str(path)])
    assert code == 2 and out == ""
    assert "5 points cannot determine 6 control points" in err and "--ctrl N" in err and "--fit K=N" in err
    code, _, err = run_main(main, ["check", str(path), "--ctrl", "5"])
    assert code == 0, err
    code, _, err = run_main(main, ["check", str(path), "--ctrl", "5", "--fit", "2=5,2=5"])  # the same twice
    assert code == 0, err
    for bad, words in (("7=5", "no segment '7'"), ("2=x", "write K=N"), ("2=3", "need 4..1000"),
                       ("2=8,3=6,2=9", "segment 2 is given twice (8 and 9)"), ("2=8,2=8:3", "(8 and 8:3)")):
        code, _, err = run_main(main, ["check", str(path), "--fit", bad])
        assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err


def test_a_clockwise_file_is_numbered_as_solved_and_says_how(tmp_path):
    # the case: arcs as pieces 3 and 7 of a clockwise path of 8 are segments 6 and 2 when solved
    d = "M 0,0 H 20 H 40 A 10,10 0 0 1 50,10 V 50 L 45,55 H 10 A 10,10 0 0 1 0,45 Z"
    path = tmp_path / "cw.svg"
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" width="60mm" height="60mm" viewBox="0 0 60 60">'
                    f'<path d="{d}"/></svg>')  # right, then down on the screen: clockwise once y is flipped
    B = load_boundary(path)
    assert B.b == 8 and "clockwise" in B.meta["orientation"]
    arcs = [k + 1 for k, s in enumerate(B.segments) if s.degree == 3]
    assert arcs == [2, 6]
    notes = [n for n in B.meta["notes"] if "elliptical arc" in n]
    assert notes[0].startswith("segment 2 (<path>, piece 7 (A)") and notes[1].startswith("segment 6 (<path>, piece 3")
    assert any("segment k here is the file's segment 9 - k" in n for n in B.meta["notes"])
    b = check_json([str(path)])
    assert [s["origin"]["file_segment"] for s in b["segments"]] == [9 - k for k in range(1, 9)]
    assert b["file_order"]["reversed"] and [s["segment"] for s in b["segments"] if s["fit"]] == [2, 6]
    assert check_json([str(path), "--fit", "2=9"])["segments"][1]["fit"]["control_points"] == 9  # solved numbers
    code, _, err = run_main(main, ["check", str(path), "--fit", "3=9"])
    assert code == 2 and "segment 3 is read exactly" in err


def test_a_clockwise_csv_is_reversed_before_the_fit(tmp_path):
    ccw = load_boundary(rounded_square(tmp_path))
    cw_path = rounded_square(tmp_path, clockwise=True)
    cw = load_boundary(cw_path)
    assert "clockwise" in cw.meta["orientation"] and cw.area == pytest.approx(ccw.area, rel=1e-12)
    assert [i["origin"]["label"] for i in cw.meta["segments"]] == ["bottom", "right", "top", "left"]
    assert [i["origin"]["file_segment"] for i in cw.meta["segments"]] == [4, 3, 2, 1]
    for seg, info in zip(cw.segments, cw.meta["segments"]):
        twin = ccw.segments[["bottom", "right", "top", "left"].index(info["origin"]["label"])]
        assert seg.max_deviation(twin) < 1e-12  # the same fit as of the counter-clockwise points
    with pytest.raises(BoundaryError, match="no segment 'middle'"):
        load_boundary(cw_path, fit=FitChoice(per_segment=(("middle", 8, None),)))


def test_options_that_enlarge_the_space_say_what_they_cost(tmp_path):
    d = "M 0 0 L 50 0 C 77.6 0 100 22.4 100 50 L 100 100 L 50 120 L 0 100 Z"  # two tangent joints
    path = tmp_path / "j.svg"
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" width="100" height="120"><path d="{d}"/></svg>')
    code, out, err = run_main(main, ["check", str(path), "--join-smooth"])
    assert code == 0, err
    assert ("--join-smooth: 2 G1 joints joined inside segments; each joint's knot of multiplicity 3 enters every "
            "patch in both directions: the default space has 10 control points per side instead of 4") in out
    code, out, err = run_main(main, ["check", str(path), "--ctrl", "8"])
    assert code == 0 and "cost: 64 control points per patch against 16 in the default space (4x the unknowns" in out
    code, out, err = run_main(main, ["check", str(rounded_square(tmp_path)), "--fit", "2=8"])
    assert code == 0 and "control points per patch against 36 in the default space" in out, err  # 6 per side
    code, _, err = run_main(main, ["check", "fillet_bracket_mm", "--join-smooth"])
    assert code == 2 and "leave out --join-smooth" in err
