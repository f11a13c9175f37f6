"""result.json explains itself: validated against its shipped schema with jsonschema directly,
the input digest, the spline space, units and normalisation, the best PAG's record; exit 3 when nothing is
certified regular."""
import hashlib
import json

import pytest
from jsonschema import Draft7Validator

from pagenum.io.jsonio import schema
from pagenum.model.pag import PAG
from paramopt.cli import main
from tests.helpers import run_main

ARROW = "x,y\n0,0\n2,0.9\n4,0\n2,3\n"  # a kite with one reflex corner: its only layout with p <= 5 folds
L_SHAPE = "x,y\n0,0\n2,0\n2,1\n1,1\n1,2\n0,2\n"


def validate(obj, name, package="paramopt"):
    errors = sorted(Draft7Validator(schema(package, name)).iter_errors(obj), key=lambda e: list(e.path))
    assert not errors, [f"{list(e.path)}: {e.message}" for e in errors[:3]]


@pytest.fixture(scope="module")
def l_result(tmp_path_factory):
    folder = tmp_path_factory.mktemp("l")
    geo = folder / "L.csv"
    geo.write_text(L_SHAPE)
    code, out, err = run_main(main, ["-q", "solve", str(geo), "--p-max", "4", "--no-times", "-o", str(folder / "out")])
    assert code == 0, err
    return geo, folder / "out", json.loads((folder / "out" / "result.json").read_text())


def test_result_validates_and_describes_itself(l_result):
    geo, out, res = l_result
    validate(res, "result")
    assert res["input"]["sha256"] == hashlib.sha256(geo.read_bytes()).hexdigest()
    assert res["input"]["format"] == "csv" and res["input"]["given"] == str(geo)
    space = res["spline_space"]
    assert space["degree"] == 2 and space["control_points_per_side"] == 5 and "never bilinear" in space["chosen"]
    assert res["boundary"]["area"] == pytest.approx(3.0) and res["boundary"]["b"] == 6
    best = res["best"]
    assert best["regularity"]["certified_regular"] and res["best_uncertified"] is None
    validate(best["pag"], "catalog-record", "pagenum")
    pag = PAG.from_functions(6, best["pag"]["I"], best["pag"]["E"], best["pag"]["N"], best["pag"]["W"],
                             best["pag"]["S"])
    assert list(pag.code) == best["pag"]["code"] and pag.p == best["p"]
    # the normalised terms are the terms over area^(exponent/2)
    A = res["boundary"]["area"]
    for name, e in res["objective"]["scale_exponents"].items():
        assert best["terms_normalised"][name] == pytest.approx(best["terms"][name] / A ** (e / 2))


@pytest.mark.slow
def test_normalised_terms_do_not_depend_on_the_scale(tmp_path):
    # the linear start (5) is scale-equivariant, so with 0 Gauss-Newton steps the normalised terms agree
    big = "x,y\n" + "\n".join(f"{10 * float(x)},{10 * float(y)}" for x, y in
                              (r.split(",") for r in L_SHAPE.splitlines()[1:])) + "\n"
    runs = []
    for name, text in (("small", L_SHAPE), ("big", big)):
        geo = tmp_path / f"{name}.csv"
        geo.write_text(text)
        code, _, err = run_main(main, ["-q", "solve", str(geo), "--p-max", "2", "--steps", "0", "--no-times",
                                       "-o", str(tmp_path / name)])
        assert code == 0, err
        runs.append(json.loads((tmp_path / name / "result.json").read_text()))
    small, large = (r["candidates"][0] for r in runs)
    assert large["terms"]["area"] == pytest.approx(small["terms"]["area"] * 10 ** 4, rel=1e-9)
    for name in small["terms_normalised"]:
        assert large["terms_normalised"][name] == pytest.approx(small["terms_normalised"][name], rel=1e-7, abs=1e-12)


def test_same_geometry_same_boundary_digest(tmp_path, l_result):
    _, _, res = l_result
    from paramopt.geometry.boundary import Boundary
    from paramopt.io.gismo_curves import write_boundary

    xml = tmp_path / "L.xml"  # the same degree-1 segments, written as G+Smo curves
    write_boundary(xml, Boundary.from_file(l_result[0]))
    code, _, err = run_main(main, ["-q", "solve", str(xml), "--p-max", "4", "--no-times", "-o", str(tmp_path / "o")])
    assert code == 0, err
    other = json.loads((tmp_path / "o" / "result.json").read_text())
    assert other["input"]["boundary_sha256"] == res["input"]["boundary_sha256"]
    assert other["input"]["sha256"] != res["input"]["sha256"]


def test_exit_3_when_nothing_is_certified(tmp_path):
    geo = tmp_path / "arrow.csv"
    geo.write_text(ARROW)
    code, out, err = run_main(main, ["-q", "solve", str(geo), "--p-max", "5", "--no-times", "-o", str(tmp_path / "o")])
    assert code == 3, (out, err)
    assert "none certified regular" in err
    res = json.loads((tmp_path / "o" / "result.json").read_text())
    validate(res, "result")
    assert res["best"] is None and res["best_uncertified"] is not None
    assert res["best_uncertified"]["regularity"]["certified_regular"] is False
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == [".pagtoolkit", "layout.png", "multipatch.vtu",
                                                                 "multipatch.xml", "result.json"]
    code, out, err = run_main(main, ["show", str(tmp_path / "o")])
    assert code == 0 and "NOT certified regular" in out


def test_show_json_and_a_damaged_result(tmp_path, l_result):
    _, out, res = l_result
    code, text, err = run_main(main, ["show", str(out), "--json", "--top", "2"])
    assert code == 0, err
    summary = json.loads(text)
    assert summary["best"] == res["best"] and len(summary["top"]) == 2
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "result.json").write_text(json.dumps({**res, "b": "six"}))
    code, _, err = run_main(main, ["show", str(bad)])
    assert code == 2 and "result.json" in err and "$.b" in err and len(err.strip().splitlines()) == 1
