"""The paramopt command line: solve writes the four files (or none), show
summarises, bad input exits 2; reruns are byte-identical with --no-times."""
import json
import subprocess
import sys

import pytest

from paramopt.cli import main

KEYS = {"p", "pag_id", "authors_id", "objective", "terms", "terms_normalised", "regularity", "pag", "label"}


@pytest.fixture(scope="module")
def solved(tmp_path_factory, shared_dir):
    out = tmp_path_factory.mktemp("run") / "hex"
    assert main(["-q", "solve", str(shared_dir / "geometries" / "hexagon.json"), "--steps", "25",
                 "--no-times", "-o", str(out)]) == 0
    return out


def test_solve_writes_the_files(solved):
    assert sorted(p.name for p in solved.iterdir()) == [".pagtoolkit", "layout.png", "multipatch.vtu", "multipatch.xml", "result.json"]
    res = json.loads((solved / "result.json").read_text())
    assert res["b"] == 6 and res["p_max"] == 6 and res["valid_pags"] == 34 == len(res["candidates"])
    assert KEYS <= set(res["best"])
    assert set(res["best"]["terms"]) == {"length", "uniformity", "orthogonality", "skewness", "area"}
    assert res["best"]["regularity"]["status"] == "certified-regular"
    assert {"status", "min_det", "min_scaled_jacobian"} <= set(res["best"]["regularity"])
    # the best is the smallest objective among the certified-regular candidates
    regular = [c["objective"] for c in res["candidates"] if c["regularity"]["status"] == "certified-regular"]
    assert res["best"]["objective"] == pytest.approx(min(regular), rel=1e-9)  # ties broken by (p, id)
    assert res["best"]["authors_id"] in ("(6|6|4)", "(6|6|16)")


@pytest.mark.slow
def test_rerun_with_two_workers_is_byte_identical(solved, tmp_path, shared_dir):
    out = tmp_path / "hex2"
    assert main(["-q", "solve", str(shared_dir / "geometries" / "hexagon.json"), "--steps", "25", "--no-times",
                 "--workers", "2", "-o", str(out)]) == 0
    assert (out / "result.json").read_bytes() == (solved / "result.json").read_bytes()
    assert (out / "multipatch.xml").read_bytes() == (solved / "multipatch.xml").read_bytes()
    # every file, the folder's marker (.pagtoolkit) and the picture included
    assert {p.name: p.read_bytes() for p in out.iterdir()} == {p.name: p.read_bytes() for p in solved.iterdir()}


def test_show(solved, capsys):
    assert main(["show", str(solved), "--top", "3"]) == 0
    text = capsys.readouterr().out
    assert "34 valid PAGs" in text and "certified-regular" in text


@pytest.mark.parametrize("args,words", [
    (["solve", "no-such-geometry", "-o", "out"], "no geometry file"),
    (["solve", "hexagon", "--weights", "area=x", "-o", "out"], "weight"),
    (["solve", "hexagon", "--weights", "volume=1", "-o", "out"], "weight"),
    (["solve", "hexagon", "--p-max", "1", "-o", "out"], "p_max"),
    (["show", "nowhere"], "no such folder"),
])
def test_bad_input_exit_2_no_files(tmp_path, shared_dir, args, words):
    out = subprocess.run([sys.executable, "-m", "paramopt", "-q", *args], capture_output=True, text=True,
                         cwd=tmp_path, env={"PAG_SHARED": str(shared_dir), "PATH": ""})
    assert out.returncode == 2, out.stderr
    assert words in out.stderr
    assert list(tmp_path.iterdir()) == []


def test_odd_boundary_is_refused(tmp_path, shared_dir):
    geometry = json.loads((shared_dir / "geometries" / "hexagon.json").read_text())
    geometry["segments"] = geometry["segments"][:5] + [[geometry["segments"][4][-1], geometry["segments"][0][0]]]
    bad = tmp_path / "odd.json"
    bad.write_text(json.dumps(geometry))
    assert main(["-q", "solve", str(bad), "-o", str(tmp_path / "o")]) == 2
    assert not (tmp_path / "o").exists()
