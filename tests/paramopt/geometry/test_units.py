"""The drawing's own units: SVG coordinates are the user units after the transforms inside
the drawing, never the viewport's scaling; every reader records a unit; --units/--scale convert or name it.

Oracles: the numbers written in the test drawings (and the transforms applied by hand), the CSS unit table."""
import json

import numpy as np
import pytest

from paramopt.cli import main
from paramopt.errors import UsageError
from paramopt.geometry.resolve import load_boundary
from paramopt.geometry.units import LENGTH_UNITS, NOT_GIVEN, USER_UNITS, choose_units, svg_units
from tests.helpers import run_main

D = "M 0 0 L 60 0 L 60 40 L 0 40 Z"  # 60 x 40 in user units, area 2400


def drawing(tmp_path, root, body=f'<path d="{D}"/>', name="d.svg"):
    path = tmp_path / name
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" {root}>{body}</svg>')
    return path


@pytest.mark.parametrize("root,unit", [
    ('width="100mm" height="80mm" viewBox="0 0 100 80"', "mm"),  # Inkscape
    ('width="10cm" height="8cm" viewBox="0 0 100 80"', "mm"),  # 1 user unit = 1 mm, said in cm
    ('width="10cm" height="8cm" viewBox="0 0 10 8"', "cm"),
    ('width="4in" height="3in" viewBox="0 0 4 3"', "in"),
    ('width="72pt" height="72pt" viewBox="0 0 72 72"', "pt"),
    ('width="40" height="30" viewBox="0 0 40 30"', "px"),  # no unit: CSS px
    ('width="40px" height="30px"', "px"),  # no viewBox: user units are px by the SVG rules
])
def test_the_unit_where_the_viewport_maps_one_user_unit_to_one_unit(tmp_path, root, unit):
    B = load_boundary(drawing(tmp_path, root))
    assert B.meta["units"] == unit
    assert B.area == pytest.approx(2400, rel=1e-12)  # the path's own numbers, whatever the viewport
    lo, hi = B.bbox
    np.testing.assert_allclose([lo, hi], [[0, -40], [60, 0]], atol=1e-12)


@pytest.mark.parametrize("root,why", [
    ('width="120mm" height="120mm" viewBox="0 0 13 13"', "9.23077 mm"),  # the 13 units in 120 mm
    ('width="100mm" height="50mm" viewBox="0 0 100 80"', "unequally"),
    ('width="100%" height="100%" viewBox="0 0 100 80"', "no physical size"),
    ("", "no physical size"),
])
def test_otherwise_svg_user_units_with_the_viewport_as_information(tmp_path, root, why):
    B = load_boundary(drawing(tmp_path, root))
    assert B.meta["units"] == USER_UNITS and why in B.meta["units_from"]
    assert B.area == pytest.approx(2400, rel=1e-12)  # not scaled by 120/13 = 9.23 (the old reading: by 34.9)


def test_transforms_inside_the_drawing_apply_the_viewport_does_not(tmp_path):
    root = 'width="200mm" height="100mm" viewBox="50 20 100 50"'  # offset origin and a scale of 2 mm per unit
    body = f'<g transform="translate(10,5)"><g transform="rotate(90)"><path transform="scale(2)" d="{D}"/></g></g>'
    B = load_boundary(drawing(tmp_path, root, body))
    # by hand: scale 2, rotate 90 degrees ((x, y) -> (-y, x)), translate (10, 5), then y flipped
    corners = np.array([[0, 0], [60, 0], [60, 40], [0, 40]], float) * 2
    by_hand = np.c_[-corners[:, 1] + 10, corners[:, 0] + 5] * [1, -1]
    lo, hi = B.bbox
    np.testing.assert_allclose([lo, hi], [by_hand.min(axis=0), by_hand.max(axis=0)], atol=1e-12)
    assert B.meta["units"] == USER_UNITS and B.meta["mm_per_unit"] == pytest.approx(2.0)


def test_svg_units_table():
    assert svg_units("100mm", "80mm", "0 0 100 80")[:2] == ("mm", 1.0)
    assert svg_units("1in", None, "0 0 96 50")[:2] == ("px", pytest.approx(25.4 / 96))
    unit, mm, why = svg_units("120mm", "120mm", "0 0 13 13")
    assert unit == USER_UNITS and mm == pytest.approx(120 / 13) and "120 mm" in why
    assert svg_units(None, None, None)[:2] == (USER_UNITS, None)
    assert svg_units("100mm", "80mm", "0 0 0 80")[0] == "px"  # a broken viewBox is none: px by the SVG rules


def test_choose_units_converts_known_units_and_names_others():
    assert choose_units("mm", "f", units="m").factor == pytest.approx(1e-3)
    assert choose_units("in", "f", units="mm").factor == pytest.approx(25.4)
    c = choose_units(NOT_GIVEN, "f", units="mm")
    assert (c.factor, c.name) == (1.0, "mm") and "no conversion" in c.units_from
    c = choose_units("mm", "f", scale=1e-3)
    assert (c.factor, c.name) == (1e-3, "m")
    c = choose_units(USER_UNITS, "f", mm_per_unit=120 / 13, units="mm")
    assert c.factor == pytest.approx(120 / 13) and c.name == "mm"
    with pytest.raises(UsageError, match="cannot be converted"):
        choose_units("mm", "f", units="furlong")
    assert set(LENGTH_UNITS) >= {"mm", "cm", "m", "in", "pt", "px"}


def test_every_reader_records_a_unit(tmp_path):
    (tmp_path / "p.csv").write_text("0,0\n2,0\n2,1\n0,1\n")
    assert load_boundary(tmp_path / "p.csv").meta["units"] == NOT_GIVEN
    assert load_boundary("hexagon").meta["units"] == NOT_GIVEN
    assert load_boundary("gear_tooth").meta["units"] == "mm"  # its units field
    from tests.paramopt.geometry.test_inputs import quarter_circle_xml

    (tmp_path / "c.xml").write_text(quarter_circle_xml())
    assert load_boundary(tmp_path / "c.xml").meta["units"] == NOT_GIVEN


def check_json(args):
    code, out, err = run_main(main, ["check", *args, "--json"])
    assert code == 0, err
    return json.loads(out)["boundary"]


def test_units_and_scale_through_the_cli(tmp_path):
    path = drawing(tmp_path, 'width="100mm" height="80mm" viewBox="0 0 100 80"')
    mm = check_json([str(path)])
    m = check_json([str(path), "--units", "m"])
    assert (mm["units"], m["units"]) == ("mm", "m")
    assert m["area"] == pytest.approx(mm["area"] * 1e-6) and m["diagonal"] == pytest.approx(mm["diagonal"] * 1e-3)
    half = check_json([str(path), "--scale", "1/2", "--units", "cm"])
    assert half["units"] == "cm" and half["area"] == pytest.approx(600)
    code, out, _ = run_main(main, ["check", str(path), "--units", "m"])
    assert code == 0 and "area 0.0024 m²" in out and "diagonal 0.072111 m" in out


@pytest.mark.parametrize("args,words", [
    (["--scale", "0"], "--scale"), (["--scale", "x"], "--scale"), (["--units", ""], "--units"),
    (["--units", "furlong"], "cannot be converted"),
])
def test_bad_unit_options_are_one_line(tmp_path, args, words):
    path = drawing(tmp_path, 'width="100mm" height="80mm" viewBox="0 0 100 80"')
    code, out, err = run_main(main, ["check", str(path), *args])
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1 and words in err, err
