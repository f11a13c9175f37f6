"""The journal of ``bench/exact_layer.py``: a stopped run resumes from its whole lines, and nothing that is not
its journal is ever cut or reused."""
import importlib.util
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "bench" / "exact_layer.py"
spec = importlib.util.spec_from_file_location("exact_layer", SCRIPT)
exact_layer = importlib.util.module_from_spec(spec)
spec.loader.exec_module(exact_layer)

HEADER = {"name": "ship", "p": 13, "pattern": "NC", "chunk": 4, "limit": None}


def line(rec) -> bytes:
    return exact_layer.header_line(rec)


def test_absent_journal_is_new(tmp_path):
    assert exact_layer.read_journal(str(tmp_path / "j.jsonl"), HEADER) == {}


def test_torn_last_line_is_dropped_and_cut(tmp_path):
    path = tmp_path / "j.jsonl"
    rec = {"chunk": 0, "cpu": 1.5, "rows": [[7, 1.0, True, "certified-regular", 3]]}
    path.write_bytes(line(HEADER) + line(rec) + line({"chunk": 1, "cpu": 2.0, "rows": []})[:9])
    assert exact_layer.read_journal(str(path), HEADER) == {0: rec}
    assert path.read_bytes() == line(HEADER) + line(rec)  # the next append starts on a line of its own


@pytest.mark.parametrize("cut", [0, 5])
def test_run_killed_while_writing_its_header_starts_anew(tmp_path, cut):
    path = tmp_path / "j.jsonl"
    path.write_bytes(line(HEADER)[:cut])
    assert exact_layer.read_journal(str(path), HEADER) == {}
    assert path.read_bytes() == b""


@pytest.mark.parametrize("content", [b"hello", b"x,y\n0,0\n", line({**HEADER, "p": 12}), b'{"name": "sh'])
def test_a_foreign_file_is_refused_and_left_alone(tmp_path, content):
    path = tmp_path / "j.jsonl"
    path.write_bytes(content)
    with pytest.raises(SystemExit, match="line 1"):
        exact_layer.read_journal(str(path), HEADER)
    assert path.read_bytes() == content


def test_a_damaged_inner_line_is_refused(tmp_path):
    path = tmp_path / "j.jsonl"
    content = line(HEADER) + b"{not json\n" + line({"chunk": 1, "cpu": 2.0, "rows": []})
    path.write_bytes(content)
    with pytest.raises(SystemExit, match="line 2"):
        exact_layer.read_journal(str(path), HEADER)
    assert path.read_bytes() == content


def test_report_reads_a_gzipped_partial_journal_and_changes_nothing(tmp_path, capsys):
    import argparse
    import gzip

    from paramopt.layout_search.search import corner_pattern
    from paramopt.solver.problem import Problem

    letters = str(corner_pattern(Problem.of("ship").boundary, "geometry"))
    header = {"name": "ship", "p": 13, "pattern": letters, "chunk": 256, "limit": None}
    rows0 = [[5, 30.0, False, "certified-singular", 9], [9, 41.5, True, "certified-regular", 7]]
    rows1 = [[12, 40.25, True, "certified-regular", 8], [14, 50.0, True, "certified-regular", 8]]
    content = line(header) + line({"chunk": 0, "cpu": 3.0, "rows": rows0}) + line(
        {"chunk": 1, "cpu": 5.0, "rows": rows1}) + b'{"chunk": 2, "cp'
    path = tmp_path / "j.jsonl.gz"
    path.write_bytes(gzip.compress(content))
    before = path.read_bytes()
    args = argparse.Namespace(name="ship", p=13, journal=str(path), chunk=256, limit=None)
    exact_layer.report_journal(args)
    table = capsys.readouterr().out.splitlines()
    cells = [c.strip() for c in table[3].split("|")]
    # 4 solved, 3 regular, the best regular is id 12 (40.25 < 41.5), the best overall the singular id 5
    assert cells[3:7] == ["4", "3", "(13, 12): 40.250000", "(13, 5): 30.000000"]
    assert cells[7] == "8"
    assert table[4].startswith("partial: 4 of ")
    assert path.read_bytes() == before


def main_refuses(monkeypatch, capsys, *argv):
    """``exact_layer.main()`` on ``argv`` in this process: its exit code and its stderr."""
    monkeypatch.setattr("sys.argv", ["exact_layer.py", *argv])
    old = signal.getsignal(signal.SIGTERM)
    try:
        with pytest.raises(SystemExit) as exc:
            exact_layer.main()
    finally:
        signal.signal(signal.SIGTERM, old)
    return exc.value.code, capsys.readouterr().err


def test_a_gzipped_journal_is_not_resumed(tmp_path, monkeypatch, capsys):
    code, err = main_refuses(monkeypatch, capsys, "ship", "13", "--journal", str(tmp_path / "j.jsonl.gz"))
    assert code == 2 and "only read" in err


@pytest.mark.parametrize("argv, says", [
    (["ship", "9", "--chunk", "0"], "--chunk: 0 is out of range: need >= 1"),
    (["ship", "0"], "argument p: 0 is out of range: need >= 1"),
    (["ship", "9", "--reference", "12"], "--reference: '12' is not P:ID"),
    (["ship", "9", "--limit", "-1"], "--limit: -1 is out of range: need >= 1"),
    (["nosuch", "9"], "no geometry file 'nosuch'"),
    (["ship", "9", "--workers", "100000"], "--workers 100000: at most"),
    (["ship", "25"], "p = 25: about 10^12 valid PAGs"),  # the cell is counted (ms), never listed
    (["ship", "9", "--reference", "9:999999999"], "rank 999999998 is outside"),
])
def test_bad_input_is_one_line_exit_2_and_no_journal(tmp_path, monkeypatch, capsys, argv, says):
    journal = tmp_path / "j.jsonl"
    code, err = main_refuses(monkeypatch, capsys, *argv, "--journal", str(journal))
    assert code == 2 and says in err and "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith("exact_layer.py: error: ")
    assert not journal.exists()


@pytest.mark.parametrize("where", ["missing/j.jsonl", "."])
def test_a_journal_place_that_is_no_file_is_refused(tmp_path, monkeypatch, capsys, where):
    code, err = main_refuses(monkeypatch, capsys, "ship", "9", "--journal", str(tmp_path / where))
    assert code == 2 and "--journal must be a file in an existing folder" in err
    assert list(tmp_path.iterdir()) == []


ENV = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}


def layer_command(journal, *more, limit=12):
    """``python bench/exact_layer.py ship 9`` on its first ``limit`` valid PAGs in chunks of 4 (a fresh process, as
    a user runs it)."""
    return [sys.executable, str(SCRIPT), "ship", "9", "--journal", str(journal), "--limit", str(limit), "--chunk",
            "4", *more]


def chunks_of(journal):
    """The journal's ``(chunk, rows)`` in chunk order."""
    return sorted((rec["chunk"], rec["rows"]) for rec in map(json.loads, journal.read_text().splitlines()[1:]))


def run_layer(journal, *more, code=0, limit=12):
    """:func:`layer_command` run: the journal's ``(chunk, rows)``, or its stderr where the exit code ``code`` is not
    0."""
    out = subprocess.run(layer_command(journal, *more, limit=limit), capture_output=True, text=True, env=ENV,
                         timeout=300)
    assert out.returncode == code, out.stderr
    return out.stderr if code else chunks_of(journal)


def test_one_worker_and_two_give_the_same_journal(tmp_path):
    one = run_layer(tmp_path / "one.jsonl", "--workers", "1")
    assert [k for k, _ in one] == [0, 1, 2] and sum(len(rows) for _, rows in one) == 12
    assert run_layer(tmp_path / "two.jsonl", "--workers", "2") == one


@pytest.mark.slow
def test_a_dask_cluster_gives_the_same_journal(tmp_path, monkeypatch):
    from distributed import LocalCluster

    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "1")  # the cluster's worker processes inherit it
    one = run_layer(tmp_path / "one.jsonl", "--workers", "1")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        assert run_layer(tmp_path / "dask.jsonl", "--scheduler", cluster.scheduler_address) == one


def test_a_scheduler_where_none_listens_is_one_line_and_no_journal(tmp_path):
    import socket

    with socket.socket() as s:  # a free port, closed again: nothing listens there
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    err = run_layer(tmp_path / "j.jsonl", "--scheduler", f"tcp://127.0.0.1:{port}", code=2)
    assert "no scheduler listens there" in err and "Traceback" not in err
    assert not (tmp_path / "j.jsonl").exists()


@pytest.mark.slow
def test_sigterm_then_the_same_command_gives_the_uninterrupted_journal(tmp_path):
    """A run stopped by SIGTERM mid-layer leaves only whole chunks and says how to resume; the same command then
    writes the rows of an uninterrupted one-worker run, bit for bit."""
    journal = tmp_path / "stopped.jsonl"
    cmd = layer_command(journal, "--workers", "2", limit=48)
    run = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)
    deadline = time.monotonic() + 240
    while (not journal.exists() or journal.read_text().count("\n") < 3) and time.monotonic() < deadline:
        time.sleep(0.05)  # header and two chunks journaled
    run.send_signal(signal.SIGTERM)
    _, err = run.communicate(timeout=120)
    assert run.returncode == 128 + signal.SIGTERM and "the same command resumes" in err and "Traceback" not in err, err
    kept = journal.read_text().splitlines()
    assert 3 <= len(kept) < 1 + 12 and all(json.loads(line) for line in kept)  # stopped, and no torn line
    subprocess.run(cmd, check=True, capture_output=True, env=ENV, timeout=300)
    assert chunks_of(journal) == run_layer(tmp_path / "whole.jsonl", "--workers", "1", limit=48)
