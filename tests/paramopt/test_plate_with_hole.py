"""The packaged quarter plate with a hole: `paramopt solve plate_with_hole` gives a certified
regular NURBS multipatch whose hole is the exact circle and whose corners are right angles, and the files
(multipatch.xml, result.json, multipatch.vtu, layout.png) say so; checked against the circle itself."""
import json
import math

import meshio
import numpy as np
import pytest

from paramopt import examples
from paramopt.cli import main
from paramopt.geometry.resolve import load_boundary
from paramopt.io.gismo_multipatch import read_multipatch_xml
from paramopt.io.result_json import read_result
from tests.helpers import run_main

L, R = 4.0, 1.0
T = np.linspace(0.0, 1.0, 2001)
START = {0: (0, 0), 1: (1, 0), 2: (1, 1), 3: (0, 1)}   # where a side's CCW parameter starts (u, v)
END = {0: (1, 0), 1: (1, 1), 2: (0, 1), 3: (0, 0)}


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    out = tmp_path_factory.mktemp("plate") / "out"
    code, stdout, err = run_main(main, ["solve", "plate_with_hole", "-o", str(out), "-q", "--no-times"])
    assert code == 0, err
    return out, stdout


def side_points(mp, j, side):
    uv = {0: (T, [0.0]), 1: ([1.0], T), 2: (T, [1.0]), 3: ([0.0], T)}[side]
    return mp.evaluate(j, *uv).reshape(-1, 2)


def tangent(mp, j, side, at):
    """The CCW tangent of ``side`` of patch ``j`` at the parameter point ``at``."""
    u, v = at
    du, dv, sign = {0: (1, 0, 1), 1: (0, 1, 1), 2: (1, 0, -1), 3: (0, 1, -1)}[side]
    return sign * mp.evaluate(j, [u], [v], du=du, dv=dv)[0, 0]


def test_the_example_file_is_the_benchmark():
    assert "plate_with_hole" in examples.names()
    B = load_boundary("plate_with_hole")
    assert B.b == examples.DRAWINGS["plate_with_hole"]["b"] and B.p_max == 6
    assert [s.rational for s in B.segments] == [False] * 4 + [True] * 2
    for seg in B.segments[4:]:
        assert np.abs(np.hypot(*seg(T).T) - R).max() <= 1e-15 * R
    assert B.area == pytest.approx(L * L - math.pi * R * R / 4, rel=1e-15)
    corners = [s.ctrl[0].tolist() for s in B.segments]
    assert corners == [[R, 0], [L, 0], [L, L], [0, L], [0, R], [math.sqrt(0.5), math.sqrt(0.5)]]


def test_solved_multipatch_is_nurbs_with_the_exact_circle(solved):
    out, stdout = solved
    assert "certified-regular" in stdout
    mp = read_multipatch_xml(out / "multipatch.xml")
    assert mp.rational and "TensorNurbs2" in (out / "multipatch.xml").read_text()
    assert mp.certify().regular
    hole = [(j, s) for j, s, k in mp.boundary_sides if k in (4, 5)]
    assert len(hole) == 2
    for j, s in hole:
        assert np.abs(np.hypot(*side_points(mp, j, s).T) - R).max() <= 1e-12 * R
    by_segment = {k: (j, s) for j, s, k in mp.boundary_sides}
    for k in range(6):  # the corner between segment k and k + 1: 90 degrees, the arc's joint 180
        (j, s), (q, r) = by_segment[k], by_segment[(k + 1) % 6]
        a, b = tangent(mp, j, s, END[s]), tangent(mp, q, r, START[r])
        cos = float(a @ b) / float(np.linalg.norm(a) * np.linalg.norm(b))
        if k == 4:
            assert cos == pytest.approx(1.0, abs=1e-12)
        else:
            assert abs(cos) <= 1e-12, (k, cos)


def test_result_records_the_rational_patches(solved):
    out, _ = solved
    res = read_result(out)
    rational = res["spline_space"]["rational"]
    assert rational["segments"] == [5, 6] and rational["exact"] is True
    assert rational["quadrature"] == {"nurbs_patches": 8, "bspline_patches": 4}
    assert res["best"]["regularity"]["certified_regular"]
    raw = json.loads((out / "result.json").read_text())
    assert raw["schema_version"] == 4


def test_vtu_samples_the_rational_map(solved):
    out, _ = solved
    mesh = meshio.read(out / "multipatch.vtu")
    mp = read_multipatch_xml(out / "multipatch.xml")
    grid = mp.sample(21)
    assert np.allclose(mesh.points[:, :2], grid.xy.reshape(-1, 2), rtol=0, atol=1e-12)
    assert mesh.point_data["det_J"].min() > 0
    r = np.hypot(mesh.points[:, 0], mesh.points[:, 1])
    assert r.min() >= R * (1 - 1e-12)  # nothing inside the hole


def test_plot_redraws_the_nurbs_multipatch(solved, tmp_path):
    out, _ = solved
    code, _, err = run_main(main, ["plot", str(out), "-o", str(tmp_path / "again.png")])
    assert code == 0, err
    assert (tmp_path / "again.png").stat().st_size > 0


def test_prune_is_refused_in_one_line(tmp_path):
    code, _, err = run_main(main, ["solve", "plate_with_hole", "-o", str(tmp_path / "o"), "--prune", "-q"])
    assert code == 2 and len(err.strip().splitlines()) == 1 and "NURBS" in err
    assert not (tmp_path / "o").exists()
