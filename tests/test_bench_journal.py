"""The journal of ``bench/exact_layer.py``: a stopped run resumes from its whole lines, and nothing that is not
its journal is ever cut or reused."""
import importlib.util
import pathlib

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
