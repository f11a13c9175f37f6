"""The pagenum command line: counts, catalogs, errors and exit codes."""
import subprocess
import sys

import pytest

from pagenum.cli import main


def run(*args):
    return subprocess.run([sys.executable, "-m", "pagenum", "-q", *args], capture_output=True, text=True)


def test_count_last_line():
    out = run("count", "8", "5")
    assert out.returncode == 0
    # b = 8, p = 5: one interior vertex; check against a listing by generator T
    from pagenum.generators.tree_gluing import count_tree

    assert int(out.stdout.strip().splitlines()[-1]) == count_tree(8, 5)


@pytest.mark.parametrize("args,words", [
    (("count", "7", "3"), "even"),
    (("count", "0", "3"), "even"),
    (("count", "6", "0"), "at least one patch"),
    (("count", "6", "40", "--method", "G"), "too large"),
    (("catalog", "5", "3", "-o", "x.jsonl"), "even"),
])
def test_bad_cells_exit_2(tmp_path, args, words):
    out = subprocess.run([sys.executable, "-m", "pagenum", "-q", *args], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 2
    assert words in out.stderr
    assert not (tmp_path / "x.jsonl").exists()


def test_catalog_identical_for_any_workers(tmp_path):
    outs = []
    for workers in ("1", "2"):
        path = tmp_path / f"c{workers}.jsonl"
        assert main(["-q", "catalog", "6", "7", "--p-min", "2", "-o", str(path), "--workers", workers]) == 0
        outs.append(path.read_bytes())
    assert outs[0] == outs[1]


def test_show_and_damaged_file(tmp_path, capsys):
    path = tmp_path / "c.jsonl"
    assert main(["-q", "catalog", "6", "6", "-o", str(path)]) == 0
    capsys.readouterr()
    assert main(["-q", "show", str(path), "16"]) == 0
    text = capsys.readouterr().out
    assert "(6|6|16)" in text and "mates" in text
    assert main(["-q", "show", str(path), "999"]) == 2
    path.write_bytes(path.read_bytes()[:-200])
    assert main(["-q", "show", str(path), "1"]) == 2
    assert "truncated" in capsys.readouterr().err


def test_show_png(tmp_path):
    path = tmp_path / "c.jsonl"
    png = tmp_path / "pag.png"
    assert main(["-q", "catalog", "8", "5", "-o", str(path)]) == 0
    assert main(["-q", "show", str(path), "3", "--png", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_convert_round_trip(tmp_path, reference_catalogs):
    from pagenum.io.catalog import read_catalog, read_header

    jsonl = tmp_path / "top4.jsonl"
    assert main(["-q", "convert", str(reference_catalogs / "Top4.xml"), str(jsonl)]) == 0
    header = read_header(jsonl)
    assert header["order"] == "authors-rows"
    recs = read_catalog(jsonl, verify_codes=True)
    # every authors' row got one of our ids; duplicates point to an earlier row of the same PAG
    assert all(r["our_id"] for r in recs)
    by_row = {(r["p"], r["id"]): r for r in recs}
    for r in recs:
        if r["duplicate_of"]:
            assert by_row[(r["p"], r["duplicate_of"])]["code"] == r["code"]
    xml = tmp_path / "back.xml"
    assert main(["-q", "convert", str(jsonl), str(xml)]) == 0
    again = tmp_path / "again.jsonl"
    assert main(["-q", "convert", str(xml), str(again)]) == 0
    assert [r["code"] for r in read_catalog(again)] == [r["code"] for r in recs]
    assert main(["-q", "convert", str(jsonl), str(tmp_path / "x.txt")]) == 2
