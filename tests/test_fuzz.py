"""Fuzzing the readers and options of both commands: random byte-level and
structural mutations of valid geometry JSON, G+Smo XML (B-spline and NURBS), SVG, CSV
and catalog files, and random
option values.  The only outcomes allowed are success or a domain error with exit
code 2 and one line on stderr; never a traceback (it would fail the test), never a
file left behind.  A catalog that still verifies after a mutation must mean what it
meant before.  ``PAG_FUZZ_EXAMPLES`` (default 300 per test) sets the number of
cases; ``bench/fuzz.py`` runs many more."""
import copy
import json
import os
import shutil
import tempfile

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pagenum.cli import main as pagenum_main
from pagenum.generators.canonical_growth import iter_codes
from pagenum.io.catalog import write_catalog
from paramopt.cli import main as paramopt_main
from tests.helpers import reseal, run_main, snapshot
from tests.paramopt.geometry.test_inputs import quarter_circle_xml
from tests.paramopt.test_bad_input import GISMO, SQUARE

EXAMPLES = int(os.environ.get("PAG_FUZZ_EXAMPLES", "300"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=not os.environ.get("PAG_FUZZ_RANDOM"),
                # each example removes the files it creates, so one folder serves them all
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.function_scoped_fixture])

json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**30, 10**30) | st.floats(allow_nan=False, allow_infinity=False)
    | st.sampled_from(["", "1/3", "1/0", "x", "NaN", "-1", "2", "ccw", "cw"]),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.sampled_from(["a", "segments", "p", "b"]), inner,
                                                                max_size=3),
    max_leaves=8)


def paths(obj, prefix=()):
    """Every path into a JSON value."""
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from paths(v, prefix + (i,))


@st.composite
def structural(draw, base):
    """``base`` with one to three random edits: delete, replace, duplicate or drop a part."""
    data = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, 3))):
        where = draw(st.sampled_from(list(paths(data))))
        if not where:
            data = draw(json_values) if draw(st.booleans()) else data
            continue
        parent = data
        for key in where[:-1]:
            parent = parent[key]
        last = where[-1]
        action = draw(st.sampled_from(["delete", "replace", "duplicate"]))
        if action == "delete":
            del parent[last]
        elif action == "replace":
            parent[last] = draw(json_values)
        elif isinstance(parent, list):
            parent.insert(last, copy.deepcopy(parent[last]))
    return data


@st.composite
def byte_level(draw, text):
    """``text`` with random bytes flipped, deleted, inserted or cut off."""
    raw = bytearray(text.encode())
    for _ in range(draw(st.integers(1, 4))):
        if not raw:
            break
        i = draw(st.integers(0, len(raw) - 1))
        action = draw(st.sampled_from(["flip", "delete", "insert", "cut"]))
        if action == "flip":
            raw[i] ^= 1 << draw(st.integers(0, 7))
        elif action == "delete":
            del raw[i]
        elif action == "insert":
            raw.insert(i, draw(st.integers(0, 255)))
        else:
            del raw[i:]
    return bytes(raw)


def outcome(main, args, folder, prog):
    """Run a command on files in ``folder``; 0 or 2, one error line, nothing written."""
    before = snapshot(folder)
    code, out, err = run_main(main, args)
    assert code in (0, 2), (code, err)
    if code == 2:
        lines = [ln for ln in err.splitlines() if ln.startswith(prog) and not ln.startswith(f"{prog}: warning: ")]
        assert len(lines) == 1, err  # warnings (unknown keys: one line each) may come before it
    assert snapshot(folder) == before
    return code


@pytest.fixture()
def folder():
    path = tempfile.mkdtemp(prefix="pag-fuzz-")
    yield path
    shutil.rmtree(path, ignore_errors=True)


def _check_geometry(folder, content, name):
    path = os.path.join(folder, name)
    with open(path, "wb") as fh:
        fh.write(content if isinstance(content, bytes) else content.encode())
    try:
        outcome(paramopt_main, ["check", path], folder, "paramopt")
    finally:
        os.unlink(path)


def replaced(text, edits):
    """``text`` with each ``(old, new)`` of ``edits`` replaced once."""
    for old, new in edits:
        text = text.replace(old, new, 1)
    return text


@pytest.mark.slow
@FUZZ
@given(data=structural(SQUARE))
def test_geometry_json_structural(folder, data):
    _check_geometry(folder, json.dumps(data), "geo.json")


@pytest.mark.slow
@FUZZ
@given(edits=st.lists(st.tuples(st.sampled_from(['degree="1"', "geoDim", "BSpline", "Basis", "0 0 1 1", "1 0",
                                                  "coefs", "KnotVector", "id=", "<xml>"]),
                                st.sampled_from(["", "degree", "2", "x", "-1", "1e999", "Nurbs", "<a/>", "1 0 1"])),
                      min_size=1, max_size=3))
def test_gismo_xml_structural(folder, edits):
    _check_geometry(folder, replaced(GISMO, edits), "geo.xml")


SVG_TEXT = ('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">\n'
            '  <path d="M 0 0 L 0 40 L 0 80 L 40 80 C 60 80 80 60 80 30 Q 80 10 60 0 Z"/>\n</svg>\n')
CSV_TEXT = "x,y\n0,0\n2,0\n2,1\n1,1\n1,2\n0,2\n"
NURBS_TEXT = quarter_circle_xml()


@pytest.mark.slow
@FUZZ
@given(edits=st.lists(st.tuples(st.sampled_from(["M 0 0", "L", "C", "Q", "Z", "80", "path", "d=", "viewBox",
                                                  "0 40"]),
                                st.sampled_from(["", "A 10 10 0 0 1 5 5", "M 1 1", "nan", "1e999", "H 3", "<rect/>",
                                                 "transform=\"scale(0)\"", "-", "L 0 0"])),
                      min_size=1, max_size=3))
def test_svg_structural(folder, edits):
    _check_geometry(folder, replaced(SVG_TEXT, edits), "geo.svg")


BYTE_LEVEL = {"geo.json": json.dumps(SQUARE, indent=1), "geo.xml": GISMO, "geo.svg": SVG_TEXT, "geo.csv": CSV_TEXT,
              "nurbs.xml": NURBS_TEXT}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(BYTE_LEVEL))
@FUZZ
@given(data=st.data())
def test_geometry_bytes(folder, name, data):
    _check_geometry(folder, data.draw(byte_level(BYTE_LEVEL[name])), name)


CATALOG_TEXT = None


def catalog_text():
    global CATALOG_TEXT
    if CATALOG_TEXT is None:
        path = os.path.join(tempfile.mkdtemp(prefix="pag-fuzz-cat-"), "c.jsonl")
        write_catalog(path, 6, ((p, iter_codes(6, p)) for p in (4, 5)))
        with open(path) as fh:
            CATALOG_TEXT = fh.read()
        shutil.rmtree(os.path.dirname(path))
    return CATALOG_TEXT


def canonical_json(line):
    """A JSON line's value, written canonically (``1`` and ``1.0`` differ)."""
    return json.dumps(json.loads(line), sort_keys=True)


def records(text):
    return [json.loads(line) for line in text.splitlines()[1:]]


@pytest.mark.slow
@FUZZ
@given(data=st.data())
def test_catalog_resealed_structural(folder, data):
    original = records(catalog_text())
    k = data.draw(st.integers(0, len(original) - 1))
    rec = data.draw(structural(original[k]))
    path = os.path.join(folder, "c.jsonl")
    with open(path, "w") as fh:
        fh.write(catalog_text())
    reseal(path, lambda lines: lines[:k] + [json.dumps(rec) + "\n"] + lines[k + 1:])
    try:
        code = outcome(pagenum_main, ["verify", path], folder, "pagenum")
        if code == 0:  # accepted: then it still means the same, read as the readers read it (a derived field
            # left out or null is computed from the PAG; a key of the user's is ignored with a warning)
            import warnings

            from pagenum.io.catalog import read_catalog

            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                assert read_catalog(path) == original
    finally:
        os.unlink(path)


@pytest.mark.slow
@FUZZ
@given(content=byte_level(catalog_text()))
def test_catalog_bytes(folder, content):
    path = os.path.join(folder, "c.jsonl")
    with open(path, "wb") as fh:
        fh.write(content)
    try:
        code = outcome(pagenum_main, ["verify", path], folder, "pagenum")
        if code == 0:  # accepted: the records are the original bytes (their digest covers them) and the header
            # the original JSON value (whitespace around it is JSON's: a leading space was found by a random run)
            header, _, rest = content.partition(b"\n")
            original_header, _, original_rest = catalog_text().encode().partition(b"\n")
            assert rest == original_rest
            assert canonical_json(header) == canonical_json(original_header)
    finally:
        os.unlink(path)


tokens = st.sampled_from(["0", "1", "2", "3", "-1", "7", "25", "1.5", "x", "", "nan", "inf", "1e9", "area=1",
                          "area=nan", "length=0", "u=2", "geometry", "groups", "G", "T"])


space_tokens = st.sampled_from(["0", "1", "2", "3", "5", "x", "", "-1", "0,0,0,1,1,1", "0,0,1,1", "0,0,0,0.3,1,1,1",
                                "1/0", "0,1", "1,1,0,0"])


@pytest.mark.slow
@FUZZ
@given(opts=st.lists(st.tuples(st.sampled_from(["--p-max", "--screen", "--steps", "--workers", "--weights",
                                                 "--corners", "--no-times", "--force"]), tokens)
                     | st.tuples(st.sampled_from(["--degree", "--ctrl", "--knots"]), space_tokens), max_size=4))
def test_paramopt_options(folder, opts):
    geo = os.path.join(folder, "geo.json")
    with open(geo, "w") as fh:
        json.dump(SQUARE, fh)
    args = ["solve", geo, "-q", "-o", os.path.join(folder, "out")]
    for name, value in opts:
        args += [name] if name in ("--no-times", "--force") else [name, value]
    try:
        before = snapshot(folder)
        code, out, err = run_main(paramopt_main, args)
        assert code in (0, 2, 3), (code, err)  # 3: solved, nothing certified regular (files written)
        after = snapshot(folder)
        if code == 2:
            assert after == before and len([ln for ln in err.splitlines() if ln.startswith("paramopt")]) == 1
        else:  # a run that worked wrote the output folder, and nothing else
            assert set(after) - set(before) <= {"out", "out/result.json", "out/multipatch.xml", "out/multipatch.vtu",
                                                "out/layout.png", "out/.pagtoolkit"}
    finally:
        shutil.rmtree(os.path.join(folder, "out"), ignore_errors=True)
        os.unlink(geo)


@pytest.mark.slow
@FUZZ
@given(args=st.lists(st.sampled_from(["count", "2", "4", "6", "5", "-2", "x", "--method", "G", "T", "Z",
                                       "--workers", "1", "0", "--json", "--p-min", "show", "verify", "--p", "-o"]),
                     min_size=1, max_size=6))
def test_pagenum_options(folder, args):
    outcome(pagenum_main, args, folder, "pagenum")
