"""pagenum count/catalog --pattern: the valid-only generator on the command line.

Oracles: the full catalog written without a pattern, filtered by PAG.is_valid_for, and its ids."""
import json
import subprocess
import sys

import pytest

from pagenum.cli import main
from pagenum.io.catalog import iter_records, pag_from_record, read_header

PATTERN = "NCCNCNCC"


def test_count_with_a_pattern_is_the_filter(tmp_path, capsys):
    full = tmp_path / "full.jsonl"
    assert main(["-q", "catalog", "8", "6", "-o", str(full)]) == 0
    valid = sum(1 for r in iter_records(full) if pag_from_record(r).is_valid_for([c == "N" for c in PATTERN]))
    capsys.readouterr()
    assert main(["-q", "count", "8", "6", "--pattern", PATTERN]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert int(out[-1]) == valid and PATTERN in out[0]
    for method in ("formula", "G"):
        assert main(["-q", "count", "8", "6", "--pattern", PATTERN.lower(), "--json", "--workers", "2",
                     "--method", method]) == 0
        want = {"b": 8, "p": 6, "count": valid, "method": method, "pattern": PATTERN}
        assert json.loads(capsys.readouterr().out) == want


def test_listing_under_a_pattern_shows_its_total_at_once(monkeypatch, capsys):
    """``count --pattern --method G``: the bar's total is the ear recursion's count, known before the first
    PAG; G, listing, must reach it (two independent counts); past the quick limit the bar goes without one."""
    import io

    from tqdm import tqdm

    from pagenum.cli import pattern as cli_pattern
    from pagenum.theory import valid_counting

    bars = []

    def recording(desc, disable, total=None):
        bar = tqdm(desc=desc, total=total, file=io.StringIO())  # counts as the real bar does, out of sight
        bars.append(bar)
        return bar

    monkeypatch.setattr(cli_pattern, "progress", recording)
    assert main(["count", "10", "8", "--pattern", "NCCNCNCCNC", "--method", "G"]) == 0
    listed = int(capsys.readouterr().out.split()[-1])
    (bar,) = bars
    assert bar.total == bar.n == listed > 0
    monkeypatch.setattr(valid_counting, "QUICK_SECONDS", -1.0)
    assert main(["-q", "count", "10", "8", "--pattern", "NCCNCNCCNC", "--method", "G"]) == 0
    assert bars[-1].total is None and bars[-1].n == listed


def test_catalog_with_a_pattern_keeps_the_full_cell_ids(tmp_path, capsys):
    full, part = tmp_path / "full.jsonl", tmp_path / "valid.jsonl"
    assert main(["-q", "catalog", "8", "7", "--p-min", "3", "-o", str(full)]) == 0
    assert main(["-q", "catalog", "8", "7", "--p-min", "3", "--pattern", PATTERN, "-o", str(part)]) == 0
    flags = [c == "N" for c in PATTERN]
    want = [(r["p"], r["id"], r["code"]) for r in iter_records(full) if pag_from_record(r).is_valid_for(flags)]
    assert [(r["p"], r["id"], r["code"]) for r in iter_records(part)] == want
    header = read_header(part)
    assert header["pattern"] == PATTERN and header["count"] == len(want)
    two = tmp_path / "two.jsonl"
    assert main(["-q", "catalog", "8", "7", "--p-min", "3", "--pattern", PATTERN, "-o", str(two), "--workers", "2"]) == 0
    assert two.read_bytes() == part.read_bytes()
    capsys.readouterr()
    assert main(["-q", "verify", str(part)]) == 0
    p, ident, _ = want[-1]
    assert main(["-q", "show", str(part), str(ident), "--p", str(p)]) == 0
    assert f"(8|{p}|{ident})" in capsys.readouterr().out
    missing = next(i for i in range(1, 100) if (7, i) not in {(q, j) for q, j, _ in want})
    assert main(["-q", "show", str(part), str(missing), "--p", "7"]) == 2
    assert "valid for the corner pattern" in capsys.readouterr().err


def test_a_tampered_pattern_catalog_is_refused(tmp_path, capsys):
    """A record that breaks the header's pattern, with a correct digest, is found by verify."""
    import hashlib

    part = tmp_path / "valid.jsonl"
    assert main(["-q", "catalog", "6", "5", "--pattern", "CCCCCC", "-o", str(part)]) == 0
    lines = part.read_bytes().splitlines(keepends=True)
    header = json.loads(lines[0])
    header["pattern"] = "NNNNNN"
    body = b"".join(lines[1:])
    header["sha256"] = hashlib.sha256(body).hexdigest()
    part.write_bytes(json.dumps(header, separators=(",", ":")).encode() + b"\n" + body)
    capsys.readouterr()
    assert main(["-q", "verify", str(part)]) == 2
    assert "condition (2)" in capsys.readouterr().err


@pytest.mark.parametrize("args,words", [
    (("count", "8", "6", "--pattern", "NCCNCNC"), "has 7 corners"),
    (("count", "8", "6", "--pattern", "NCCNCNCX"), "one letter per corner"),
    (("count", "8", "6", "--pattern", ""), "one letter per corner"),
    (("count", "8", "6", "--pattern", "NCCNCNCC", "--method", "T"), "generator G"),
    (("catalog", "8", "6", "--pattern", "NCCNCNCCN", "-o", "x.jsonl"), "has 9 corners"),
    (("catalog", "8", "6", "--pattern", "N-CNCNCC", "-o", "x.jsonl"), "one letter per corner"),
])
def test_bad_patterns_exit_2(tmp_path, args, words):
    out = subprocess.run([sys.executable, "-m", "pagenum", "-q", *args], capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 2, out.stderr
    assert words in out.stderr and len(out.stderr.strip().splitlines()) == 1 and not out.stdout
    assert not (tmp_path / "x.jsonl").exists()


def test_export_by_full_cell_id(tmp_path, capsys):
    part = tmp_path / "valid.jsonl"
    assert main(["-q", "catalog", "8", "6", "--pattern", PATTERN, "-o", str(part)]) == 0
    ids = [r["id"] for r in iter_records(part)]
    missing = next(i for i in range(1, 100) if i not in ids)
    assert main(["-q", "export", str(part), "graphml", "--id", str(ids[-1]), "-o", str(tmp_path / "g")]) == 0
    assert sorted(f.name for f in (tmp_path / "g").iterdir()) == [".pagtoolkit", f"pag-8-6-{ids[-1]:06d}.graphml"]
    capsys.readouterr()
    assert main(["-q", "export", str(part), "graphml", "--id", str(missing), "-o", str(tmp_path / "h")]) == 2
    assert "valid for the corner pattern" in capsys.readouterr().err and not (tmp_path / "h").exists()
