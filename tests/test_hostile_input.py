"""Extreme and hostile input through the real command line.

Every case must end in exit code 2 and exactly one line on stderr that names
the file or option and the place, is at most :data:`LINE` characters once the
user's path is taken out (the path is the user's and may be long), shows no
traceback, writes nothing and leaves no numpy warning (warnings are errors
here).  The cases: oversized options (--degree, --ctrl, --knots), integers of
hundreds or thousands of digits in every JSON reader, coordinates out of the
sound range in every geometry format, catalog lines without bound, deep or
DTD-carrying XML in every XML reader, and misleading messages of the past
(a truncated catalog, a bad SVG matrix, a 2 MB token).
"""
import json
import os
import subprocess
import sys
import warnings

import pytest

from pagenum.cli import main as pagenum_main
from paramopt.cli import main as paramopt_main
from tests.helpers import reseal, run_main, snapshot

LINE = 200
SQUARE = {"name": "square", "degree": 2, "knots": [0, 0, 0, 1, 1, 1], "p_max": 1,
          "segments": [[[0, 0], [1, 0], [2, 0]], [[2, 0], [2, 1], [2, 2]], [[2, 2], [1, 2], [0, 2]],
                       [[0, 2], [0, 1], [0, 0]]]}
CURVES = """<?xml version="1.0"?>
<xml>
 <Geometry type="BSpline" id="0">
  <Basis type="BSplineBasis"><KnotVector degree="{degree}">0 0 1 1</KnotVector></Basis>
  <coefs geoDim="2">0 0
{x} 0</coefs>
 </Geometry>
 <Geometry type="BSpline" id="1">
  <Basis type="BSplineBasis"><KnotVector degree="2">0 0 0 1 1 1</KnotVector></Basis>
  <coefs geoDim="2">{x} 0
{x} {x}
0 0</coefs>
 </Geometry>
</xml>
"""
SVG = '<svg xmlns="http://www.w3.org/2000/svg">{}</svg>\n'
SVG_SQUARE = '<path {}d="M 0 0 L {x} 0 L {x} {x} L 0 {x} Z"/>'
LAUGHS = ('<?xml version="1.0"?>\n<!DOCTYPE xml [\n <!ENTITY a "aaaaaaaaaa">\n <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;">\n'
          ' <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;">\n]>\n<xml>&c;</xml>\n')


def refused(tmp_path, main, args, *words):
    """Run ``main(args)`` with warnings as errors: exit 2, one short line with ``words``, nothing written."""
    before = snapshot(tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code, out, err = run_main(main, [str(a) for a in args])
    assert code == 2, (code, out, err[-500:])
    lines = err.strip().splitlines()
    assert len(lines) == 1, err[-2000:]
    line = lines[0]
    assert "Traceback" not in err and "Error:" not in line.split(": error: ", 1)[-1][:12], line
    short = line.replace(str(tmp_path), "")
    assert len(short) <= LINE, (len(short), short)
    for w in words:
        assert w in line, (w, line)
    assert snapshot(tmp_path) == before
    return line


def run(main, args):
    return run_main(main, [str(a) for a in args])


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text) if isinstance(text, str) else path.write_bytes(text)
    return path


def geometry(tmp_path, data, name="geo.json"):
    return write(tmp_path, name, data if isinstance(data, str) else json.dumps(data))


# ------------------------------------------------------------------ the spline-space options
@pytest.mark.parametrize("options, words", [
    (["--degree", "5000"], ["--degree", "need 1..6"]),
    (["--degree", "7"], ["--degree", "need 1..6", "GB"]),
    (["--degree", "9" * 5000], ["--degree", "a number of 5000 digits is out of range"]),
    (["--ctrl", "100000000"], ["--ctrl", "need 2..47"]),
    (["--ctrl", "35"], ["--ctrl 35: 35 control points per side at degree 2", "at most 34", "GiB"]),
    (["--ctrl", "29", "--degree", "3"], ["--ctrl 29 --degree 3", "at most 28"]),
    (["--knots", "1e999"], ["--knots", "'1e999' is not a finite number"]),
    (["--knots", "0,0,0,nan,1,1,1"], ["--knots", "knot 4", "'nan'"]),
    (["--knots", "0,0,0,inf,1,1,1"], ["--knots", "knot 4", "'inf'"]),
    (["--knots", "0,0,0,1/0,1,1,1"], ["--knots", "'1/0'"]),
    (["--knots", "0,0,0,0.5,0.5,0.5,1,1,1"], ["multiplicity 3, more than the degree 2"]),
    (["--degree", "3", "--knots", "0,0,0,0,0.5,0.5,0.5,0.5,1,1,1,1"], ["multiplicity 4, more than the degree 3"]),
    (["--knots", "0,0,0,1e-99999999999,1,1,1"], ["repeated more than d+1 = 3 times"]),
    (["--knots", ",".join(["0"] * 3 + ["0.5"] * 1005 + ["1"] * 3)], ["--knots", "at most 1007"]),
    (["--knots", ",".join(["0"] * 3 + [str(k / 40) for k in range(1, 40)] + ["1"] * 3)], ["(45 knots) with degree 2", "at most 34 fit"]),
])
@pytest.mark.parametrize("command", ["check", "solve"])
def test_space_options_out_of_range(tmp_path, command, options, words):
    geo = geometry(tmp_path, SQUARE)
    out = ["-o", tmp_path / "out"] if command == "solve" else []
    refused(tmp_path, paramopt_main, [command, geo, *options, *out], *words)


# ------------------------------------------------------------------ huge integers in JSON
def test_huge_integers_in_geometry_json(tmp_path):
    text = json.dumps(SQUARE)
    geo = geometry(tmp_path, text.replace("[2, 0]", "[2" + "0" * 5000 + ", 0]", 1))
    refused(tmp_path, paramopt_main, ["check", geo], "column", "5001 digits", "at most 40")
    geo = geometry(tmp_path, text.replace('"p_max": 1', '"p_max": ' + "9" * 400), "p.json")
    refused(tmp_path, paramopt_main, ["check", geo], "p.json", "400 digits")


def test_huge_integer_in_result_json(tmp_path):
    out = tmp_path / "out"
    assert run(paramopt_main, ["-q", "solve", geometry(tmp_path, SQUARE), "-o", out, "--no-times"])[0] == 0
    res = out / "result.json"
    text = res.read_text()
    assert '"valid_pags": 1' in text
    res.write_text(text.replace('"valid_pags": 1', '"valid_pags": 1' + "0" * 5000))
    refused(tmp_path, paramopt_main, ["show", out], "result.json", "line", "5001 digits")


@pytest.fixture
def catalog(tmp_path):
    path = tmp_path / "c.jsonl"
    assert run(pagenum_main, ["-q", "catalog", "6", "4", "-o", path])[0] == 0
    return path


def test_huge_integers_in_catalogs(tmp_path, catalog):
    head, *body = catalog.read_text().splitlines(keepends=True)
    bad = tmp_path / "count.jsonl"
    header = json.loads(head)
    bad.write_text(head.replace(f'"count":{header["count"]}', '"count":' + "9" * 5000) + "".join(body))
    refused(tmp_path, pagenum_main, ["verify", bad], "count.jsonl:1", "5000 digits")
    reseal(catalog, lambda lines: [lines[0].replace('"id":1,', '"id":1' + "0" * 400 + ",")] + lines[1:])
    refused(tmp_path, pagenum_main, ["verify", catalog], "c.jsonl:2", "column", "401 digits")


# ------------------------------------------------------------------ catalog lines and truncation
def test_verify_dev_zero_stops_at_once(tmp_path):
    if not os.path.exists("/dev/zero"):
        pytest.skip("no /dev/zero here")
    refused(tmp_path, pagenum_main, ["verify", "/dev/zero"], "/dev/zero", "longer than 64 KiB")


def test_a_record_line_longer_than_the_limit(tmp_path, catalog):
    reseal(catalog, lambda lines: [lines[0].replace('"b":6', '"b":' + " " * 70000 + "6")] + lines[1:])
    refused(tmp_path, pagenum_main, ["verify", catalog], "c.jsonl:2", "longer than 64 KiB")


def test_a_truncated_catalog_says_what_happened(tmp_path, catalog):
    whole = catalog.read_bytes()
    catalog.write_bytes(whole[:-1])  # the last newline lost: the count of lines still matches the header
    line = refused(tmp_path, pagenum_main, ["verify", catalog], "c.jsonl:4", "truncated", "without its newline")
    assert "promises 3 PAGs, the file has 3" not in line
    catalog.write_bytes(whole[:whole.rindex(b"\n", 0, len(whole) - 1) + 1])  # a whole record lost
    refused(tmp_path, pagenum_main, ["verify", catalog], "truncated", "promises 3 PAGs", "has 2")
    catalog.write_bytes(whole + whole.splitlines(keepends=True)[1])  # a record appended
    refused(tmp_path, pagenum_main, ["verify", catalog], "c.jsonl:5", "more lines than the 3 PAGs")


# ------------------------------------------------------------------ the authors' XML catalogs
def authors(tmp_path, row_prefix="", rows="1"):
    text = (f'<?xml version="1.0"?>\n<xml>\n <Matrix rows="{rows}" cols="18" id="0">{row_prefix}'
            "5 4 0 3 4 4 1 3 4 1 2 3 4 3 3 3 4 2 \n</Matrix>\n</xml>\n")
    return write(tmp_path, "Top4.xml", text)


def test_authors_catalog_reads(tmp_path):
    code, out, err = run(pagenum_main, ["verify", authors(tmp_path)])
    assert code == 0 and "1 rows" in out, err


@pytest.mark.parametrize("prefix, rows, words", [
    ("7" * 200_000 + "x ", "1", ["Top4.xml:3", "row 1", "entry 1", "x' (200001 characters) is not an integer"]),
    ("7" * 200_000 + "- ", "1", ["Top4.xml:3", "row 1", "entry 1", "is not an integer", "characters"]),
    ("9" * 5000 + " ", "1", ["Top4.xml:3", "entry 1", "5000 digits", "at most 40"]),
    ("", "9" * 5000, ["Top4.xml:3", "<Matrix rows=...>", "5000 digits"]),
])
def test_one_bad_token_in_an_authors_catalog(tmp_path, prefix, rows, words):
    refused(tmp_path, pagenum_main, ["verify", authors(tmp_path, prefix, rows)], *words)


# ------------------------------------------------------------------ XML: no DTD, bounded depth
def xml_readers(tmp_path, text):
    """The XML readers of both packages on ``text``: (main, args) each."""
    cat, geo, svg = (write(tmp_path, name, text) for name in ("Top4.xml", "curves.xml", "d.svg"))
    return [(pagenum_main, ["verify", cat]), (paramopt_main, ["check", geo]), (paramopt_main, ["check", svg])]


@pytest.mark.parametrize("text, words", [
    (LAUGHS, ["line 2", "<!DOCTYPE xml>", "refused", "no DTD"]),
    ('<?xml version="1.0"?>\n<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN" '
     '"http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">\n<xml/>\n', ["<!DOCTYPE svg>", "delete it"]),
    ('<?xml version="1.0"?>\n<!DOCTYPE xml [<!ENTITY e SYSTEM "file:///etc/passwd">]>\n<xml>&e;</xml>\n',
     ["<!DOCTYPE xml>", "refused"]),
    ("<xml>" + "<a>" * 3000 + "</a>" * 3000 + "</xml>", ["line 1", "nested 101 elements deep", "at most 100"]),
    ("<xml><a>&lol;</a></xml>", ["undefined entity", "no entities beyond"]),
])
def test_hostile_xml_in_every_xml_reader(tmp_path, text, words):
    for main, args in xml_readers(tmp_path, text):
        line = refused(tmp_path, main, args, *words)
        assert "truncated" not in line and "damaged" not in line


def test_a_cut_xml_file_says_truncated(tmp_path):
    for main, args in xml_readers(tmp_path, "<xml><a>1 2 3"):
        refused(tmp_path, main, args, "no element found", "truncated?")


def test_graphml_is_screened(tmp_path):
    from pagenum.errors import InvalidPAGError
    from pagenum.io.exports import read_graph_file

    path = write(tmp_path, "g.graphml", LAUGHS)
    with pytest.raises(InvalidPAGError, match="not a readable graphml file: line 2: a <!DOCTYPE xml>"):
        read_graph_file(path)


# ------------------------------------------------------------------ coordinates
def coordinate_files(tmp_path, x):
    """The square (or, in G+Smo XML, a lens) with side ``x`` in each geometry format, with the place of ``x``."""
    square = {**SQUARE, "segments": [[[a * float(x) / 2 for a in p] for p in s] for s in SQUARE["segments"]]}
    return [(geometry(tmp_path, square), "$.segments[0][1][0]") if float(x) != float("inf") else None,
            (write(tmp_path, "c.csv", f"x,y\n0,0\n{x},0\n{x},{x}\n0,{x}\n"), "line 3"),
            (write(tmp_path, "c.xml", CURVES.format(degree=1, x=x)), "<coefs> (curve 1)"),
            (write(tmp_path, "c.svg", SVG.format(SVG_SQUARE.format("", x=x))), "<path>")]


@pytest.mark.parametrize("x, words", [
    ("1e300", ["outside ±1e+50", "scale the domain"]),
    ("-1e51", ["outside ±1e+50"]),
    ("1e999", ["not finite"]),
    ("1e-200", ["below 1e-50", "scale the"]),
])
def test_coordinates_out_of_range_in_every_format(tmp_path, x, words):
    for case in filter(None, coordinate_files(tmp_path, x)):
        path, place = case
        place = "" if float(x) < 1 else place  # a tiny domain: its extent is at fault, not one coordinate
        line = refused(tmp_path, paramopt_main, ["check", path], path.name, place, *words)
        assert "degenerate" not in line and "0 boundary segments" not in line and "intersect" not in line


@pytest.mark.parametrize("x", ["1", "1e50", "1e-40"])
def test_coordinates_in_range_are_read(tmp_path, x):
    for path, _ in filter(None, coordinate_files(tmp_path, x)):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            code, out, err = run(paramopt_main, ["check", path])
        assert code == 0 and "counter-clockwise" in out, (path.name, err)


def test_segment_sizes_are_bounded(tmp_path):
    data = dict(SQUARE, degree=1, knots=None)
    del data["knots"]
    data["segments"] = [[[0, 0], [1, 0]], [[1, 0], [1, 1]], [[1, 1], [0, 1]],
                        [[0, 1]] + [[0, 1 - k / 2000] for k in range(1, 1001)]]
    refused(tmp_path, paramopt_main, ["check", geometry(tmp_path, data)], "$.segments[3]", "1001 control points",
            "at most 1000")


@pytest.mark.slow
def test_many_control_points_are_checked_quickly(tmp_path):
    """1000 control points per segment (32000 sampled edges) passed the intersection test in 23 GB before."""
    import math

    m = 1000
    up = [[math.cos(math.pi * i / (m - 1)), math.sin(math.pi * i / (m - 1))] for i in range(m)]
    low = [[-x, -y] for x, y in up]
    code, out, err = run(paramopt_main, ["check", geometry(tmp_path, {"degree": 3, "segments": [up, low]}),
                                              "--ctrl", "20"])
    assert code == 0, err
    assert "b = 2 segments" in out


# ------------------------------------------------------------------ SVG transforms and the rest
@pytest.mark.parametrize("transform, words", [
    ("matrix(1 2)", ["attribute transform='matrix(1 2)'", "takes 6 numbers, got 2"]),
    ("matrix(1,0,0,1,0,x)", ["'x' is not a number"]),
    ("rotate()", ["rotate(...) takes 1 or 3 numbers, got 0"]),
    ("foo(1)", ["'foo'(...) is not an SVG transform"]),
    ("matrix(" + "1 " * 100000 + ")", ["takes 6 numbers, got 100000", "characters"]),
    ("matrix(0 0 0 0 0 0)", ["matrix(0 0 0 0 0 0) is singular"]),
    ("translate(3) scale(0, 2)", ["scale(0, 2) is singular"]),
])
def test_bad_svg_transform_is_named(tmp_path, transform, words):
    svg = write(tmp_path, "t.svg", SVG.format(SVG_SQUARE.format(f'transform="{transform}" ', x=10)))
    line = refused(tmp_path, paramopt_main, ["check", svg], "t.svg: line 1: <path>", *words)
    assert "IndexError" not in line


@pytest.mark.parametrize("d, words", [("M 0 0 L 1 0 L x 1 L 0 1 Z", ["attribute d: 'x 1 L 0 1 Z' at character 15"]),
                                      ("M 0 0 L 1 0 L 1 1 # L 0 1 Z", ["'# L 0 1 Z' at character 19"])])
def test_bad_path_data_names_the_token(tmp_path, d, words):
    """svgelements stops at the first character it cannot read and keeps the rest of the path open: the
    message names that character, not the open path it leaves."""
    svg = write(tmp_path, "t.svg", SVG.format(f'<path d="{d}"/>'))
    refused(tmp_path, paramopt_main, ["check", svg], "t.svg: line 1: <path>", *words)


@pytest.mark.parametrize("root, inner", [('viewBox="0 0 100 00" width="100mm" height="80mm"', ""),
                                         ('viewBox="0,0,0,0"', ""), ("", '<svg viewBox="0 0 40 0">{}</svg>'),
                                         ('viewBox="0 0 1:00 100"', "")])  # read as 0 0 1 0 (a random fuzz run)
def test_a_zero_viewbox_is_named(tmp_path, root, inner):
    """svgelements divides by a viewBox's width and height (a traceback, found by the fuzz tests)."""
    square = SVG_SQUARE.format("", x=10)
    svg = write(tmp_path, "v.svg", f'<svg xmlns="http://www.w3.org/2000/svg" {root}>{inner.format(square) or square}'
                                   "</svg>\n")
    refused(tmp_path, paramopt_main, ["check", svg], "v.svg: line 1: <svg> attribute viewBox=",
            "a zero width or height (read as", "draws nothing")


@pytest.mark.parametrize("attrs, name", [('width="0" viewBox="0 0 100 80"', "width='0'"),
                                         ('height="0.0mm" viewBox="a b c d"', "height='0.0mm'"),
                                         ('width="1e999mm" viewBox="0 0 100 80"', "width='1e999mm'"),
                                         ('width="auto" viewBox="0 0 100 80"', "width='auto'")])  # read as 0
def test_a_zero_viewport_beside_a_viewbox_is_named(tmp_path, attrs, name):
    """svgelements drops every shape: the message was "0 shapes with a path", of a file that has one."""
    svg = write(tmp_path, "v.svg", f'<svg xmlns="http://www.w3.org/2000/svg" {attrs}>{SVG_SQUARE.format("", x=10)}'
                                   "</svg>\n")
    refused(tmp_path, paramopt_main, ["check", svg], f"v.svg: line 1: <svg> attribute {name}",
            "draws nothing")


def test_other_viewboxes_still_read(tmp_path):
    """A negative or malformed root viewBox is ignored as before (the units say so), a marker's zero one too."""
    for attrs in ('viewBox="0 0 100 -5"', 'viewBox="a b c d"', 'viewBox="0 0 100"', 'width="0"', 'height="0%"',
                  'width="-5mm" viewBox="0 0 100 80"'):
        svg = write(tmp_path, "v.svg", f'<svg xmlns="http://www.w3.org/2000/svg" {attrs}>'
                                       f'<defs><marker id="m" viewBox="0 0 0 5"/></defs>{SVG_SQUARE.format("", x=10)}'
                                       "</svg>\n")
        code, out, err = run(paramopt_main, ["check", svg])
        assert code == 0 and "b = 4 segments" in out, (attrs, err)
        svg.unlink()


@pytest.mark.parametrize("sep, words", [(";", "separated by semicolons"), ("\t", "separated by tabs")])
def test_a_csv_with_another_separator_says_so(tmp_path, sep, words):
    path = write(tmp_path, "s.csv", "".join(f"{x}{sep}{y}\n" for x, y in ((0, 0), (1, 0), (1, 1), (0, 1))))
    refused(tmp_path, paramopt_main, ["check", path], "s.csv: line 1: 1 column; expected 2", words, "by commas")


def test_good_svg_transforms_still_read(tmp_path):
    svg = write(tmp_path, "t.svg", SVG.format(SVG_SQUARE.format('transform="translate(1, 2) scale(2) rotate(30 1 1)'
                                                                ' skewX(5)" ', x=10)))
    code, out, err = run(paramopt_main, ["check", svg])
    assert code == 0 and "b = 4 segments" in out, err


def test_huge_degree_attribute_in_gismo_curves(tmp_path):
    path = write(tmp_path, "c.xml", CURVES.format(degree="1" + "0" * 5000, x=1))
    refused(tmp_path, paramopt_main, ["check", path], "c.xml: line 3", "5001 digits")


def test_a_device_is_no_geometry(tmp_path):
    if not os.path.exists("/dev/zero"):
        pytest.skip("no /dev/zero here")
    link = tmp_path / "zero.json"
    link.symlink_to("/dev/zero")
    refused(tmp_path, paramopt_main, ["check", link], "zero.json", "not a geometry file")


# ------------------------------------------------------------------ the counting formula
def test_a_long_formula_run_needs_yes(tmp_path):
    line = refused(tmp_path, pagenum_main, ["count", "400", "240"], "'pagenum count 400 240'", "about", "min",
                   "--yes")
    assert "counting formula" in line


@pytest.mark.slow
def test_the_real_commands_print_one_line(tmp_path):
    """The same policy in real processes: no traceback, no warning, one line (a DTD, a huge coordinate)."""
    svg = write(tmp_path, "d.svg", LAUGHS)
    big = write(tmp_path, "b.svg", SVG.format(SVG_SQUARE.format("", x="1e300")))
    for args in (["paramopt", "check", svg], ["paramopt", "check", big], ["pagenum", "count", "400", "240"]):
        done = subprocess.run([sys.executable, "-W", "error", "-m", *args], capture_output=True, text=True,
                              timeout=120, cwd=tmp_path)
        assert done.returncode == 2, done.stderr
        assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr, done.stderr


INNER = '{"k": '


@pytest.mark.parametrize("name, main_of, text", [
    ("geo.json", "paramopt", '{"name": "x",\n "segments": ' + "[" * 5000 + "]" * 5000 + "}"),
    ("c.jsonl", "pagenum", '{"format": "pagenum-catalog", "cells": ' + INNER * 5000 + "1" + "}" * 5001 + "\n"),
])
def test_deep_json_names_the_place_and_the_depth(tmp_path, name, main_of, text):
    """JSON nested thousands deep (Python's parser would recurse out): the line and column where it passes
    100 levels, one line."""
    path = write(tmp_path, name, text)
    main = paramopt_main if main_of == "paramopt" else pagenum_main
    # the 101st open bracket: the 100th of line 2 after ' "segments": ', or the 100th '{"k": ' after the header's start
    head = ' "segments": ' if main_of == "paramopt" else '{"format": "pagenum-catalog", "cells": '
    where = (f"line 2, column {len(head) + 100}" if main_of == "paramopt"
             else f"c.jsonl:1: column {len(head) + 99 * len(INNER) + 1}")
    refused(tmp_path, main, ["check" if main_of == "paramopt" else "verify", path], name, where,
            "nested more than 100 levels deep")
