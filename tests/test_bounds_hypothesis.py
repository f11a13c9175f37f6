"""Hypothesis for the bounds on options and input sizes: random values on both sides of every limit.

A value out of range must be refused with one line that states the limit
(exit 2 through the command line, the package's error through the API); a
value in range must be accepted.  The rule each test checks against is
written out here from the documented limit (README, ``paramopt/geometry/limits.py``,
``pagenum/io/limits.py``), not taken from the code under test.
"""
import json
import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pagenum.cli import main as pagenum_main
from pagenum.errors import PagError
from pagenum.io.jsonio import loads
from pagenum.io.xmldoc import parse_xml
from paramopt.cli import main as paramopt_main
from paramopt.errors import BoundaryError
from paramopt.geometry.boundary import (
    fitted_to_points,
    from_control_points,
    polygon,
)
from tests.helpers import reseal, run_main

CASES = settings(max_examples=40, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
SQUARE = {"name": "square", "degree": 2, "p_max": 1,
          "segments": [[[0, 0], [1, 0], [2, 0]], [[2, 0], [2, 1], [2, 2]], [[2, 2], [1, 2], [0, 2]],
                       [[0, 2], [0, 1], [0, 0]]]}
GIB = 2 ** 30


@pytest.fixture(scope="module")
def square(tmp_path_factory):
    path = tmp_path_factory.mktemp("geo") / "square.json"
    path.write_text(json.dumps(SQUARE))
    return path


def outcome(main, args):
    """``(accepted, the one line of a refusal)``; more than one line, or any other exit code, fails."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        code, out, err = run_main(main, [str(a) for a in args])
    if code == 0:
        return True, ""
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and len(lines[0]) <= 260, (code, err[-1000:])
    return False, lines[0]


def whole(draw_from):
    return st.one_of(st.integers(-5, 60), st.integers(-10 ** 30, 10 ** 30), draw_from)


@CASES
@given(d=whole(st.integers(1, 6)))
def test_degree(square, d):
    accepted, line = outcome(paramopt_main, ["check", square, "--degree", d])
    assert accepted == (1 <= d <= 6), line
    if not accepted:
        assert "--degree" in line and "1..6" in line


def kernel_fits(d, n):
    """The documented memory rule of the patch kernel: 56 (2 d (n - d))^2 n^2 bytes <= 1 GiB."""
    return 56 * (2 * d * (n - d)) ** 2 * n ** 2 <= GIB


@pytest.mark.slow
@CASES
@given(n=whole(st.integers(20, 50)), d=st.one_of(st.none(), st.integers(1, 6)))
def test_ctrl(square, n, d):
    args = ["check", square, "--ctrl", n] + ([] if d is None else ["--degree", d])
    accepted, line = outcome(paramopt_main, args)
    D = 2 if d is None else d  # the square's segments are quadratic
    assert accepted == (2 <= n <= 47 and n >= D + 1 and kernel_fits(D, n)), line
    if not accepted:
        assert "--ctrl" in line


KNOT_VALUES = st.sampled_from(["0", "0.25", "1/3", "0.5", "2/3", "0.75", "1", "nan", "inf", "-inf", "1e999",
                               "-0.5", "1.5", "1/0", "x", "1e-400"])


def valid_knots(d, values):
    """The documented rule of a knot vector: finite, clamped on [0, 1] with end knots exactly d + 1 times,
    non-decreasing, interior knots of multiplicity <= d."""
    try:
        t = [float(eval(v, {"__builtins__": {}}, {"nan": math.nan, "inf": math.inf})) for v in values]
    except (ZeroDivisionError, NameError, SyntaxError, OverflowError):
        return False
    if len(t) < 2 * d + 2 or not all(math.isfinite(x) for x in t) or t != sorted(t):
        return False
    inner = t[d + 1:len(t) - d - 1]
    if t[:d + 1] != [0.0] * (d + 1) or t[-d - 1:] != [1.0] * (d + 1) or not all(0 < x < 1 for x in inner):
        return False
    return all(inner.count(x) <= d for x in inner)


@CASES
@given(d=st.integers(1, 3), inner=st.lists(KNOT_VALUES, max_size=6), clamp=st.booleans(), shuffle=st.booleans())
def test_knots(square, d, inner, clamp, shuffle):
    values = (["0"] * (d + 1) if clamp else ["0"]) + sorted(inner, key=lambda v: (v != "0", v) if shuffle else 0) \
        + (["1"] * (d + 1) if clamp else ["1"])
    accepted, line = outcome(paramopt_main, ["check", square, "--degree", d, "--knots", ",".join(values)])
    assert accepted == valid_knots(d, values), (values, line)
    if not accepted:
        assert "--knots" in line


@settings(max_examples=60, deadline=None, derandomize=True)
@given(digits=st.integers(1, 6000), sign=st.booleans(), nested=st.booleans())
def test_json_integer_digits(digits, sign, nested):
    number = ("-" if sign else "") + "1" + "0" * (digits - 1)
    text = f'{{"a": [1, {number}]}}' if nested else f"[\n{number}]"
    try:
        value = loads(text, "f.json")
    except PagError as exc:
        assert digits > 40 and "f.json" in str(exc) and f"{digits} digits" in str(exc) and "at most 40" in str(exc)
        assert len(str(exc)) <= 200
    else:
        assert digits <= 40 and str(value).count("0") >= digits - 1


@CASES
@given(digits=st.integers(1, 80))
def test_geometry_json_integer_digits(tmp_path, digits):
    geo = tmp_path / "g.json"
    geo.write_text(json.dumps(SQUARE).replace('"p_max": 1', '"p_max": 1' + "0" * (digits - 1)))
    accepted, line = outcome(paramopt_main, ["check", geo])
    assert accepted == (digits <= 40), line


@settings(max_examples=80, deadline=None, derandomize=True)
@given(exponent=st.integers(-330, 330), mantissa=st.floats(0.1, 9.9), sign=st.sampled_from([1, -1]))
def test_coordinates(exponent, mantissa, sign):
    s = sign * mantissa * 10.0 ** exponent if exponent < 309 else sign * math.inf
    corners = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="ignore"):  # building the test's own input may overflow; the code under test may not
            P = corners * s
        segs = [P[[k, (k + 1) % 4]] for k in range(4)]
        biggest, extent = float(np.max(np.abs(P))), math.hypot(2 * s, 2 * s) if math.isfinite(s) else math.inf
        ok = math.isfinite(biggest) and biggest <= 1e50 and extent >= 1e-50
        expected = ["coincide"] if extent == 0 else (["1e-50"] if extent < 1e-50 else ["1e+50", "not finite"])
        for build in (lambda: from_control_points(segs, degree=1), lambda: polygon(P),
                      lambda: fitted_to_points(segs, degree=1, n_ctrl=2)):  # s < 0: turned by 180 degrees, still CCW
            try:
                build()
            except BoundaryError as exc:
                assert not ok, str(exc)
                assert "\n" not in str(exc) and len(str(exc)) <= 200
                assert any(w in str(exc) for w in expected), str(exc)
            else:
                assert ok, (s, biggest, extent)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(depth=st.integers(1, 400))
def test_xml_depth(tmp_path_factory, depth):
    path = tmp_path_factory.mktemp("xml") / "deep.xml"
    path.write_text("<a>" * depth + "</a>" * depth)
    try:
        root = parse_xml(path)
    except PagError as exc:
        assert depth > 100 and "at most 100" in str(exc) and "line 1" in str(exc)
    else:
        assert depth <= 100 and root.tag == "a"


@settings(max_examples=30, deadline=None, derandomize=True)
@given(digits=st.integers(1, 100))
def test_authors_catalog_entry_digits(tmp_path_factory, digits):
    path = tmp_path_factory.mktemp("top") / "Top4.xml"
    first = "0" * (digits - 1) + "5"  # leading zeros: the same row, v = 5, written with more digits
    path.write_text(f'<?xml version="1.0"?>\n<xml>\n <Matrix rows="1" cols="18" id="0">{first} '
                    "4 0 3 4 4 1 3 4 1 2 3 4 3 3 3 4 2 \n</Matrix>\n</xml>\n")
    accepted, line = outcome(pagenum_main, ["verify", path])
    assert accepted == (digits <= 40), line
    if not accepted:
        assert "entry 1" in line and "at most 40" in line


@pytest.fixture(scope="module")
def catalog_text(tmp_path_factory):
    path = tmp_path_factory.mktemp("cat") / "c.jsonl"
    assert run_main(pagenum_main, ["-q", "catalog", "6", "4", "-o", str(path)])[0] == 0
    return path.read_text()


@settings(max_examples=25, deadline=None, derandomize=True)
@given(extra=st.integers(-200, 200))
def test_catalog_line_length(tmp_path_factory, catalog_text, extra):
    path = tmp_path_factory.mktemp("cat") / "c.jsonl"
    path.write_text(catalog_text)
    record = catalog_text.splitlines(keepends=True)[1]
    pad = 64 * 1024 - len(record) + extra  # the padded line has 64 KiB + extra bytes, newline included
    reseal(path, lambda lines: [lines[0].replace('"b":6', '"b":' + " " * pad + "6")] + lines[1:])
    accepted, line = outcome(pagenum_main, ["verify", path])
    assert accepted == (extra <= 0), line
    if not accepted:
        assert "c.jsonl:2" in line and "64 KiB" in line
