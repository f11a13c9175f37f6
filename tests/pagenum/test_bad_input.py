"""Bad input to pagenum, tried as a user would: every case ends in one
line naming the file or option, exit code 2, and no file left behind; catalogs are
checked beyond their digest (order, ids, cells, derived fields)."""
import json
import pathlib

import pytest

from pagenum.cli import main
from pagenum.errors import CatalogError
from pagenum.io.catalog import read_catalog, write_catalog
from pagenum.generators.canonical_growth import iter_codes
from tests.helpers import reseal, run_main, snapshot


@pytest.fixture()
def catalog(tmp_path):
    path = tmp_path / "b6.jsonl"
    write_catalog(path, 6, ((p, iter_codes(6, p)) for p in (4, 5, 6)))
    return path


def expect_error(tmp_path, args, *words):
    before = snapshot(tmp_path)
    code, out, err = run_main(main, args)
    assert code == 2, (code, err)
    assert err.count("\n") == 1 and err.startswith("pagenum"), err
    for w in words:
        assert w in err, (w, err)
    assert snapshot(tmp_path) == before  # no file written, none changed
    return err


def line_of(path, p, ident):
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if n > 1 and json.loads(line)["p"] == p and json.loads(line)["id"] == ident:
            return n


def edit(line, **changes):
    rec = json.loads(line)
    for key, value in changes.items():
        rec[key] = value(rec) if callable(value) else value
    return json.dumps(rec, separators=(",", ":")) + "\n"


def renumber(lines):
    """Ids 1, 2, ... per cell again, so that only the order of the codes is wrong."""
    out, count = [], {}
    for line in lines:
        rec = json.loads(line)
        count[rec["p"]] = count.get(rec["p"], 0) + 1
        out.append(edit(line, id=count[rec["p"]]))
    return out


# lines 0..2 of the body are the cell p = 4, 3..22 the cell p = 5, 23.. the cell p = 6
@pytest.mark.parametrize("mutate,words", [
    (lambda L: renumber(L[:4] + [L[5], L[4]] + L[6:]), ["not increasing"]),            # two records swapped
    (lambda L: renumber(L[:5] + [L[4]] + L[5:]), ["not increasing"]),                  # a record repeated
    (lambda L: L[:4] + [L[5], L[4]] + L[6:], ["id 3, expected 2"]),                    # swapped with their ids
    (lambda L: L[:4] + L[5:], ["id 3, expected 2"]),                                   # a record missing
    (lambda L: L[:4] + [edit(L[4], orbit=3)] + L[5:], ["orbit is 3"]),
    (lambda L: L[:4] + [edit(L[4], multi_edge=lambda r: not r["multi_edge"])] + L[5:], ["multi_edge"]),
    (lambda L: L[:4] + [edit(L[4], interior_valences=[9, 9, 9])] + L[5:], ["interior_valences"]),
    (lambda L: L[:4] + [edit(L[4], code=lambda r: r["code"][::-1])] + L[5:], ["code does not match"]),
    (lambda L: L[:4] + [json.dumps({k: v for k, v in json.loads(L[4]).items() if k != "code"}) + "\n"] + L[5:],
     ["'code' is a required property"]),
    (lambda L: L[:4] + ["[1, 2, 3]\n"] + L[5:], ["is not of type 'object'"]),
    (lambda L: L[:4] + ['{"b": \n'] + L[5:], ["not valid JSON"]),
    (lambda L: L[:4] + [edit(L[4], E=lambda r: [999] + r["E"][1:])] + L[5:], ["names vertex 999"]),
    (lambda L: L[:4] + [edit(L[4], b=8)] + L[5:], ["b = 8"]),
    (lambda L: L[:4] + [edit(L[4], mates=lambda r: ["SSSS"] + r["mates"][1:])] + L[5:], ["patch"]),
])
def test_resealed_damaged_catalog_is_refused_with_its_line(catalog, tmp_path, mutate, words):
    reseal(catalog, mutate)
    with pytest.raises(CatalogError) as info:
        read_catalog(catalog)
    msg = str(info.value)
    assert f"{catalog}:" in msg  # the file and the line
    for w in words:
        assert w in msg, msg
    expect_error(tmp_path, ["show", str(catalog), "1", "--p", "6"])
    expect_error(tmp_path, ["verify", str(catalog)])


def test_an_unknown_header_key_is_a_warning_not_an_error(catalog, tmp_path):
    """Files of earlier versions (whose reader took any extra header key) still verify: one warning line."""
    lines = catalog.read_text().splitlines(keepends=True)
    header = json.loads(lines[0])
    header["extra"] = 1
    catalog.write_text(json.dumps(header) + "\n" + "".join(lines[1:]))
    code, _out, err = run_main(main, ["verify", str(catalog)])
    warned = [ln for ln in err.splitlines() if ln.startswith("pagenum: warning:")]
    assert code == 0 and len(warned) == 1 and "$.extra: unknown key" in warned[0] and str(catalog) in warned[0], err


@pytest.mark.parametrize("header_change,words", [
    (lambda h: h.pop("count"), ["'count' is a required property"]),
    (lambda h: h.pop("cells"), ["'cells' is a required property"]),
    (lambda h: h.update(count=5), ["count says 5"]),
    (lambda h: h.update(b=7), ["b"]),
])
def test_damaged_header(catalog, tmp_path, header_change, words):
    lines = catalog.read_text().splitlines(keepends=True)
    header = json.loads(lines[0])
    header_change(header)
    catalog.write_text(json.dumps(header) + "\n" + "".join(lines[1:]))
    err = expect_error(tmp_path, ["verify", str(catalog)], str(catalog))
    for w in words:
        assert w in err


def test_intact_catalog_verifies(catalog):
    code, out, err = run_main(main, ["verify", str(catalog)])
    assert code == 0 and "every derived field checked" in out and str(catalog) in out


@pytest.mark.parametrize("args,words", [
    (["count", "7", "3"], ["b = 7", "even"]),
    (["count", "6", "0"], ["p = 0"]),
    (["count", "6", "x"], ["argument p", "'x'"]),
    (["count", "6", "3", "--workers", "0"], ["--workers", "0"]),
    (["count", "6", "3", "--method", "Z"], ["--method"]),
    (["catalog", "6", "4", "--p-min", "5", "-o", "c.jsonl"], ["--p-min 5"]),
    (["show", "nowhere.jsonl", "1"], ["nowhere.jsonl", "cannot read"]),
    (["table", "--b-min", "3"], ["b = 3"]),
    (["table", "--t-limit", "-1"], ["--t-limit"]),
    (["table", "--p-max", "40"], ["--p-max"]),
    (["fewest", "--b-max", "99"], ["--b-max"]),
    (["convert", "a.txt", "b.jsonl"], ["a.txt"]),
])
def test_bad_options_and_cells(tmp_path, monkeypatch, args, words):
    monkeypatch.chdir(tmp_path)
    expect_error(tmp_path, args, *words)


def test_outputs_are_never_overwritten_without_force(catalog, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    target = tmp_path / "out.jsonl"
    target.write_text("mine\n")
    expect_error(tmp_path, ["catalog", "6", "4", "-o", str(target)], "out.jsonl", "--force")
    expect_error(tmp_path, ["convert", str(catalog), str(catalog)], "is the input file")
    expect_error(tmp_path, ["catalog", "6", "4", "-o", str(tmp_path)], "is a folder")
    expect_error(tmp_path, ["catalog", "6", "4", "-o", str(tmp_path / "no" / "c.jsonl")], "does not exist")
    # --force replaces only what the tools wrote
    expect_error(tmp_path, ["catalog", "6", "4", "-o", str(target), "--force"], "not written by pagtoolkit")
    assert target.read_text() == "mine\n"
    target.unlink()
    for extra in ([], ["--force"]):  # a new file, then our own file replaced
        code, _, _ = run_main(main, ["catalog", "6", "4", "-o", str(target), "-q", *extra])
        assert code == 0 and target.read_text().startswith('{"format":"pagenum-catalog"')


def test_table_commands_refuse_files_they_did_not_write(tmp_path):
    (tmp_path / "fewest_patches.md").write_text("my notes\n")
    expect_error(tmp_path, ["fewest", "--b-max", "4", "--out-dir", str(tmp_path)], "fewest_patches.md",
                 "not generated by this command", "--force")
    expect_error(tmp_path, ["fewest", "--b-max", "4", "--out-dir", str(tmp_path), "--force"],
                 "not generated by this command")  # --force replaces only what the tools wrote
    assert (tmp_path / "fewest_patches.md").read_text() == "my notes\n"
    (tmp_path / "fewest_patches.md").unlink()
    code, out, _ = run_main(main, ["fewest", "--b-max", "4", "--out-dir", str(tmp_path)])
    assert code == 0 and "Generated by `pagenum fewest`" in (tmp_path / "fewest_patches.md").read_text()
    code, out, _ = run_main(main, ["fewest", "--b-max", "4", "--out-dir", str(tmp_path)])  # its own file: fine
    assert code == 0


def test_unwritable_folder_names_the_users_path(tmp_path):
    import os
    import tempfile

    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    def writable(folder):
        try:
            fd, name = tempfile.mkstemp(dir=folder)
        except OSError:
            return False
        os.close(fd)
        os.unlink(name)
        return True

    try:
        folder = ro if not writable(ro) else pathlib.Path("/sys")  # root writes anywhere but into /sys
        if writable(folder):
            pytest.skip("no unwritable folder here")
        err = expect_error(tmp_path, ["catalog", "6", "4", "-o", str(folder / "c.jsonl")], str(folder / "c.jsonl"))
        assert ".tmp" not in err and "probe" not in err
    finally:
        ro.chmod(0o755)


def test_long_listings_announce_themselves(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    err = expect_error(tmp_path, ["count", "12", "14", "--method", "G"], "15,070,146 PAGs", "--yes", "min")
    assert "exact count" in err
    expect_error(tmp_path, ["catalog", "16", "12", "-o", "big.jsonl"], "7,949,676", "GB", "--yes")
    expect_error(tmp_path, ["table", "--b-max", "16", "--p-max", "12"], "--yes")
    code, out, _ = run_main(main, ["count", "12", "14"])  # the formula needs no listing
    assert code == 0 and out.splitlines()[-1] == "15070146"
    code, out, _ = run_main(main, ["count", "12", "14", "--json"])
    assert json.loads(out) == {"b": 12, "p": 14, "count": 15070146, "method": "formula"}


def test_bars_show_their_totals(tmp_path):
    code, _, err = run_main(main, ["catalog", "8", "6", "-o", str(tmp_path / "c.jsonl")])
    assert code == 0 and "/84 " in err
    code, _, err = run_main(main, ["count", "8", "6", "--method", "G"])
    assert code == 0 and "/84 " in err
    code, _, err = run_main(main, ["fewest", "--b-max", "4", "--out-dir", str(tmp_path)])
    assert code == 0 and "/9 " in err
