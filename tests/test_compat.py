"""Files of earlier versions still load, and mean what they meant.

The corpus ``tests/data/compat`` (its README says which commit wrote or read each
file, and how): geometry files that earlier versions accepted, catalogs and
result folders that they wrote.  Geometry: ``paramopt check`` exits 0, any
warning is one line naming the file, and the boundary, p_max and weights are
those the earlier version read (``expected.json``, recorded by running that
version).  Catalogs: ``pagenum verify`` passes and the codes are those of the
current generator G (the ids mean the same PAGs).  Results: ``paramopt show``
and ``paramopt plot`` work for every schema version, and the PAG of a version-1
file is the one the writing version had at that id.
"""
import json
import pathlib
import warnings

import numpy as np
import pytest

from pagenum.cli import main as pagenum_main
from pagenum.generators.canonical_growth import iter_codes, iter_ranked_codes
from pagenum.io.catalog import iter_records, read_header
from paramopt.cli import main as paramopt_main
from pagenum.errors import PagWarning
from paramopt.errors import ParamoptWarning
from paramopt.geometry.resolve import load_boundary
from paramopt.io.result_json import read_result
from paramopt.solver.settings import NAMES, Settings
from tests.helpers import run_main

CORPUS = pathlib.Path(__file__).parent / "data" / "compat"
EXPECTED = json.loads((CORPUS / "expected.json").read_text())
GEOMETRIES = sorted(p.name for p in (CORPUS / "geometry").iterdir())
CATALOGS = sorted(p.name for p in (CORPUS / "catalogs").iterdir())
RESULTS = sorted(p.name for p in (CORPUS / "results").iterdir())


def test_every_corpus_file_is_described_and_small():
    readme = (CORPUS / "README.md").read_text()
    files = [p for p in CORPUS.rglob("*") if p.is_file()]
    missing = [p.name for p in files if p.parent != CORPUS and p.name not in readme
               and p.parent.name not in readme]
    assert not missing, missing
    assert sum(p.stat().st_size for p in files) < 150_000  # kilobytes, not a copy of anything large
    assert set(GEOMETRIES) == set(EXPECTED["geometry"])  # every geometry file was read by an earlier version


def warning_lines(err, prog="paramopt"):
    lines = err.splitlines()
    assert all(ln.startswith(f"{prog}: warning: ") for ln in lines), err  # one line each, no traceback
    assert all(len(ln) <= 200 for ln in lines), err
    return lines


@pytest.mark.parametrize("name", GEOMETRIES)
def test_geometry_of_an_earlier_version_checks(name):
    path = CORPUS / "geometry" / name
    code, out, err = run_main(paramopt_main, ["check", str(path)])
    assert code == 0, err
    for line in warning_lines(err):
        assert str(path) in line and "unknown key, ignored" in line


@pytest.mark.parametrize("name", GEOMETRIES)
def test_geometry_reads_as_the_earlier_version_read_it(name):
    want = EXPECTED["geometry"][name]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParamoptWarning)
        B = load_boundary(CORPUS / "geometry" / name)
    assert B.b == len(want["segments"])
    for seg, w in zip(B.segments, want["segments"]):
        assert seg.degree == w["degree"]
        np.testing.assert_allclose(seg.knots, w["knots"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(seg.ctrl, w["ctrl"], rtol=0, atol=1e-9)
    assert B.p_max == want["p_max"]
    if "weights" in want:
        s = Settings.for_boundary(B)
        assert {n: s.weights.get(n) for n in NAMES} == pytest.approx(want["weights"])
        assert {n: s.start_weights.get(n) for n in NAMES} == pytest.approx(want["start_weights"])


def test_misspelt_keys_name_the_nearest_known_key():
    path = CORPUS / "geometry" / "misspelt-keys.json"
    code, _, err = run_main(paramopt_main, ["check", str(path)])
    assert code == 0
    lines = warning_lines(err)
    for wrong, right in (("wieghts", "weights"), ("pmax", "p_max"), ("corner_group", "corner_groups")):
        assert any(f"$.{wrong}: unknown key, ignored; did you mean '{right}'?" in ln for ln in lines), err
    assert any("$.comment: unknown key, ignored" in ln and "did you mean" not in ln for ln in lines), err


SQUARE = {"segments": [[[0, 0], [1, 0], [2, 0]], [[2, 0], [2, 1], [2, 2]], [[2, 2], [1, 2], [0, 2]],
                       [[0, 2], [0, 1], [0, 0]]], "degree": 2, "p_max": 1}


def test_nested_unknown_keys_warn_with_their_path():
    data = {**SQUARE, "weights": {"aera": 1, "orthogonality": 0.5}, "initial_weights": {"lenght": 1, "u": 1}}
    with pytest.warns(ParamoptWarning) as record:
        B = load_boundary(data)
    messages = [str(w.message) for w in record]
    assert any("$.weights.aera: unknown key, ignored; did you mean 'area'?" in m for m in messages), messages
    assert any("$.initial_weights.lenght" in m and "'length'" in m for m in messages), messages
    s = Settings.for_boundary(B)
    assert (s.weights.area, s.weights.orthogonality, s.start_weights.length) == (0, 0.5, 0)


def test_null_means_absent_for_every_optional_field():
    from pagenum.io.jsonio import schema

    optional = [k for k in schema("paramopt", "geometry")["properties"] if k != "segments"]
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a null is no unknown key: no warning at all
        B = load_boundary({**SQUARE, **{k: None for k in optional}})
        assert (B.b, B.p_max, B.corner_groups) == (4, None, None)
        per = load_boundary({**SQUARE, "degree": [2, None, 2, None], "knots": [None, [0, 0, 0, 1, 1, 1], None, None]})
    assert [s.degree for s in per.segments] == [2, 2, 2, 2]


@pytest.mark.parametrize("text,reverse", [("CCW", False), ("Counter-Clockwise", False), ("anticlockwise", False),
                                          (" Clockwise ", True), ("CW", True)])
def test_orientation_in_any_spelling(text, reverse):
    data = {**SQUARE, "orientation": text, "segments": SQUARE["segments"] if not reverse else
            [s[::-1] for s in SQUARE["segments"][::-1]]}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        B = load_boundary(data)
    assert B.area > 0


def test_an_unknown_orientation_is_read_as_ccw_with_a_warning(tmp_path):
    path = tmp_path / "g.json"
    path.write_text(json.dumps({**SQUARE, "orientation": "clokwise"}))
    code, _, err = run_main(paramopt_main, ["check", str(path)])
    assert code == 0
    (line,) = warning_lines(err)
    assert str(path) in line and "$.orientation" in line and "read as ccw" in line and "'clockwise'" in line


def test_python_users_see_a_warning_not_a_print(capsys):
    with pytest.warns(ParamoptWarning, match=r"\$\.comment: unknown key"):
        load_boundary({**SQUARE, "comment": "mine"})
    assert capsys.readouterr().err == ""


def test_a_wrong_value_is_still_an_error(tmp_path):
    path = tmp_path / "g.json"
    path.write_text(json.dumps({**SQUARE, "comment": "mine", "weights": {"area": -1}}))
    code, _, err = run_main(paramopt_main, ["check", str(path)])
    assert code == 2
    assert "$.weights.area" in err.splitlines()[-1] and err.splitlines()[-1].startswith("paramopt: error:")


# ---------------------------------------------------------------- catalogs
@pytest.mark.parametrize("name", CATALOGS)
def test_catalog_of_an_earlier_version_verifies(name):
    path = CORPUS / "catalogs" / name
    code, out, err = run_main(pagenum_main, ["verify", str(path)])
    assert code == 0, err
    if "user-keys" not in name:
        assert err == ""
    for line in warning_lines(err, "pagenum"):
        assert str(path) in line and "unknown key, ignored" in line


def test_catalog_user_keys_warn_with_the_nearest_key():
    """The user's keys (header and records) are warnings naming the key, its line and the nearest
    known key; null derived fields are computed: the records are those of the file they were added to."""
    path = CORPUS / "catalogs" / "b6-p2-4-user-keys.jsonl"
    code, _, err = run_main(pagenum_main, ["verify", str(path)])
    assert code == 0
    assert warning_lines(err, "pagenum") == [f"pagenum: warning: {path}:{where}: {text}" for where, text in [
        ("1 (header)", "$.comment: unknown key, ignored; did you mean 'count'?"),
        ("1 (header)", "$.author: unknown key, ignored"),
        ("1 (header)", "$.sorce: unknown key, ignored; did you mean 'source'?"),
        ("2", "$.comment: unknown key, ignored"), ("5", "$.note: unknown key, ignored")]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PagWarning)
        got = list(iter_records(path))
        assert "pattern" not in read_header(path) and "order" not in read_header(path)  # null: absent
    want = list(iter_records(CORPUS / "catalogs" / "b6-p2-4-1b25138.jsonl"))
    assert got == want


@pytest.mark.parametrize("name", [n for n in CATALOGS if n.endswith(".jsonl") and "converted" not in n])
def test_catalog_ids_mean_the_same_pags(name):
    """The records are those of the current generator G, id by id (independent of the file's own checks)."""
    path = CORPUS / "catalogs" / name
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PagWarning)  # the user-keys file's warnings: tested above
        head = read_header(path)
        got = [(r["p"], r["id"], tuple(r["code"])) for r in iter_records(path)]
    want = []
    for p in sorted(int(p) for p in head["cells"]):
        if head.get("pattern"):
            want += [(p, rank + 1, tuple(code)) for rank, code in iter_ranked_codes(head["b"], p, head["pattern"])]
        else:
            want += [(p, k + 1, tuple(code)) for k, code in enumerate(iter_codes(head["b"], p))]
    assert got == want


# ----------------------------------------------------------------- results
def version_of(folder):
    return int(folder.split("-")[0][1:])


@pytest.mark.parametrize("folder", RESULTS)
def test_result_of_an_earlier_version_shows(folder):
    path = CORPUS / "results" / folder
    code, out, err = run_main(paramopt_main, ["show", str(path)])
    assert code == 0 and (err == "" or "user-keys" in folder), err
    assert all("unknown key, ignored" in line and str(path) in line for line in warning_lines(err))
    assert "best: (6|4|1)" in out and "geometry hexagon: b = 6, p <= 4" in out
    code, out, err = run_main(paramopt_main, ["show", str(path), "--json"])
    assert code == 0, err
    shown = json.loads(out)
    assert shown.get("upgraded_from", 3) == version_of(folder)
    assert shown["best"]["label"] == "(6|4|1)" and shown["best"]["regularity"]["certified_regular"]


def test_result_user_keys_warn_and_read_as_without_them():
    folder = CORPUS / "results" / "v3-0a0d9a0-user-keys"
    code, _, err = run_main(paramopt_main, ["show", str(folder)])
    assert code == 0
    where = folder / "result.json"
    assert warning_lines(err) == [f"paramopt: warning: {where}: {text}" for text in [
        "$.comment: unknown key, ignored", "$.boundary.note: unknown key, ignored; did you mean 'notes'?",
        "$.best.notes: unknown key, ignored; did you mean 'terms'?",
        "$.candidates[1].lable: unknown key, ignored; did you mean 'label'?"]]
    with pytest.warns(ParamoptWarning) as caught:  # in Python: warnings, not prints
        res = read_result(folder)
    assert len(caught) == 4 and "$.candidates[1].lable" in str(caught[-1].message)
    assert res == read_result(CORPUS / "results" / "v3-0a0d9a0-prune")  # the file it was made from


@pytest.mark.parametrize("folder", [f for f in RESULTS if version_of(f) == 1])
def test_a_version_1_pag_is_the_one_its_writer_meant(folder):
    res = read_result(CORPUS / "results" / folder)
    codes = EXPECTED["results"][folder]["codes_by_label"]
    assert res["best"]["pag"]["code"] == codes[res["best"]["label"]]
    for c in res["candidates"]:  # every id, against the writing version's own catalog order
        assert list(list(iter_codes(6, c["p"]))[c["pag_id"] - 1]) == codes[c["label"]]


@pytest.mark.parametrize("folder", [pytest.param(f, marks=[] if f == "v1-9592215" else [pytest.mark.slow])
                                    for f in RESULTS])
def test_result_of_an_earlier_version_plots(folder, tmp_path):
    out = tmp_path / "layout.png"
    code, stdout, err = run_main(paramopt_main, ["plot", str(CORPUS / "results" / folder), "-o", str(out)])
    assert code == 0, err
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("change,words", [
    (lambda r: {**r, "schema_version": 5}, ["$.schema_version: 5", "newer paramopt", "1 to 4"]),
    (lambda r: {**r, "format": "something-else"}, ["$.format", "'something-else'"]),
    (lambda r: {"hello": 1}, ["is this a result.json"]),
    (lambda r: [r], ["is not of type 'object'"]),
])
def test_a_result_of_no_known_version_is_one_line(tmp_path, change, words):
    src = CORPUS / "results" / "v3-0a0d9a0-prune"
    (tmp_path / "r").mkdir()
    res = json.loads((src / "result.json").read_text())
    (tmp_path / "r" / "result.json").write_text(json.dumps(change(res)))
    code, _, err = run_main(paramopt_main, ["show", str(tmp_path / "r")])
    assert code == 2
    (line,) = err.splitlines()
    assert line.startswith("paramopt: error: ") and all(w in line for w in words), line


def test_a_damaged_version_1_file_is_one_line(tmp_path):
    res = json.loads((CORPUS / "results" / "v1-d2b83d5" / "result.json").read_text())
    del res["candidates"][0]["objective"]
    (tmp_path / "r").mkdir()
    (tmp_path / "r" / "result.json").write_text(json.dumps(res))
    code, _, err = run_main(paramopt_main, ["show", str(tmp_path / "r")])
    assert code == 2 and "$.candidates[0]" in err and "'objective' is a required property" in err, err
