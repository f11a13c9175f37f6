"""``paramopt check --json``: the boundary as read, validated against the shipped schema
(jsonschema directly) for every input format, with what a user needs to trust it.

Oracles: the schema file itself, the shapes' areas and corners computed here by hand."""
import json
import math

import pytest
from jsonschema import Draft7Validator

from pagenum.io.jsonio import schema
from paramopt.cli import main
from tests.helpers import run_main
from tests.paramopt.geometry.test_inputs import quarter_circle_xml


def checked(args):
    code, out, err = run_main(main, ["check", *args, "--json"])
    assert code == 0, err
    obj = json.loads(out)
    errors = list(Draft7Validator(schema("paramopt", "check")).iter_errors(obj))
    assert not errors, [f"{list(e.path)}: {e.message}" for e in errors[:3]]
    return obj


def test_the_schema_refuses_what_it_should():
    obj = checked(["hexagon"])
    validator = Draft7Validator(schema("paramopt", "check"))
    bad = json.loads(json.dumps(obj))
    bad["boundary"]["segments"][0]["fit"] = {"method": "x"}  # a fit without its error
    assert list(validator.iter_errors(bad))
    bad = json.loads(json.dumps(obj))
    bad["boundary"]["corners"][0]["used"] = "maybe"
    assert list(validator.iter_errors(bad))


@pytest.mark.parametrize("kind", ["svg", "csv-points", "csv-polygon", "json", "xml"])
def test_check_json_for_every_format(tmp_path, kind):
    if kind == "svg":
        path = tmp_path / "d.svg"
        path.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="80mm" viewBox="0 0 100 80">'
                        '<path id="outline" d="M 0 0 L 60 0 A 10 10 0 0 1 70 10 L 70 40 L 35 40 L 0 40 Z"/></svg>')
        area, units, b = 70 * 40 - 100 + math.pi * 25, "mm", 6  # a corner rounded by a quarter circle
    elif kind == "csv-points":
        path = tmp_path / "p.csv"
        pts = [f"{s},{x},{y}" for s, P in (("a", [(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (5, 0)]),
                                             ("b", [(6, 0), (6, 1), (6, 2), (6, 3), (6, 4), (6, 5)]),
                                             ("c", [(6, 6), (5, 6), (4, 6), (3, 6), (2, 6), (1, 6)]),
                                             ("d", [(0, 6), (0, 5), (0, 4), (0, 3), (0, 2), (0, 1)])) for x, y in P]
        path.write_text("segment,x,y\n" + "\n".join(pts) + "\n")
        area, units, b = 36, "not given", 4
    elif kind == "csv-polygon":
        path = tmp_path / "q.csv"
        path.write_text("x,y\n0,0\n2,0\n2,1\n1,1\n1,2\n0,2\n")
        area, units, b = 3, "not given", 6
    elif kind == "json":
        path, area, units, b = "gear_tooth", None, "mm", 16
    else:
        path = tmp_path / "c.xml"
        path.write_text(quarter_circle_xml())
        area, units, b = math.pi, "not given", 4
    obj = checked([str(path)])
    B = obj["boundary"]
    assert B["units"] == units and B["b"] == b and len(B["segments"]) == len(B["corners"]) == b
    if area is not None:
        assert B["area"] == pytest.approx(area, rel=1e-4)
    assert all(s["origin"]["file_segment"] >= 1 for s in B["segments"])
    assert B["diagonal"] == pytest.approx(math.dist(*B["bbox"]))
    assert obj["spline_space"]["control_points_per_side"] >= 3 and obj["input"]["format"] in (
        "svg", "csv", "xml", "example")
    if kind == "svg":  # clockwise once y is flipped: solved segment k is the file's piece 7 - k
        assert B["file_order"]["reversed"] and [s["origin"]["file_segment"] for s in B["segments"]] == [6, 5, 4, 3,
                                                                                                         2, 1]
        arc = B["segments"][4]
        assert arc["kind"] == "elliptical arc" and arc["origin"]["where"] == "<path id='outline'>, piece 2 (A)"
        assert arc["origin"]["line"] == 1 and arc["fit"]["tangents"] == "exact"
        assert arc["fit"]["relative_error"] < 1e-5 and not arc["exact"]
        assert [c["geometry"] for c in B["corners"]] == ["convex", "non-convex (G1)", "convex", "non-convex (G1)",
                                                         "non-convex (G1)", "convex"]
    if kind == "csv-polygon":
        assert [round(c["angle_deg"], 9) for c in B["corners"]] == [90, 90, 270, 90, 90, 90]
        assert B["nonconvex_corners"] == [3] and B["segments"][0]["origin"]["line"] == 2


def test_the_spline_space_is_described_alike_in_check_and_result():
    """``check --json`` and ``result.json`` share one description of the spline space (no drift)."""
    import json
    from pathlib import Path

    folder = Path(__file__).resolve().parents[3] / "paramopt" / "schemas"
    check = json.loads((folder / "check.schema.json").read_text())["properties"]["spline_space"]
    result = json.loads((folder / "result.schema.json").read_text())
    spaces = []

    def walk(o):
        if isinstance(o, dict):
            if "spline_space" in o.get("properties", {}):
                spaces.append(o["properties"]["spline_space"])
            for v in o.values():
                walk(v)
        elif isinstance(o, list):
            for v in o:
                walk(v)

    walk(result)
    assert spaces and all(s == check for s in spaces)


def test_check_counts_the_valid_pags_of_the_domain():
    """``check`` (text and JSON) reports the valid PAGs per p without listing; the oracle is generator G's
    listing of every cell filtered by condition (2) for the domain's corners as ``check`` reads them."""
    from pagenum.generators.canonical_growth import iter_codes
    from pagenum.model.corner_pattern import CornerPattern

    obj = checked(["puzzle_piece_1"])
    b, p_max = obj["boundary"]["b"], obj["p_max"]
    flags = [k + 1 in obj["boundary"]["nonconvex_corners"] for k in range(b)]
    pattern = CornerPattern(tuple(flags))
    listed = {p: sum(1 for c in iter_codes(b, p) if pattern.admits_code(c)) for p in range(1, p_max + 1)}
    want = {str(p): n for p, n in listed.items() if n}
    assert obj["valid_pags"] == {"per_p": want, "total": sum(listed.values())} and want
    code, out, err = run_main(main, ["check", "puzzle_piece_1"])
    assert code == 0 and f"{sum(listed.values()):,} with p <= {p_max}" in out.splitlines()[-1]
