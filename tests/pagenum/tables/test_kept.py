"""Generated tables never degrade (issue 16, item 6; pagenum.tables.kept).

Every table command run without ``../shared`` (``$PAG_SHARED`` pointing at an
empty folder, as on a fresh clone) into a folder holding the table it wrote with
``../shared`` writes the same bytes, and says on stdout what it kept; where it
cannot keep the columns, it leaves the table as it is (one line, exit 2); table1
and table2, which are nothing but such columns, refuse.  The slow test runs the
README's first command (`pagenum table`, the defaults) against the tracked files.
"""
import pathlib
import shutil

import pytest

from pagenum.cli import main as pagenum_main
from paramopt.cli import main as paramopt_main
from tests.helpers import run_main, snapshot

ROOT = pathlib.Path(__file__).resolve().parents[3]

SMALL = {  # every table command of both tools, with arguments that keep it cheap
    "table": ["table", "--b-max", "6", "--p-max", "6"],
    "definitions": ["definitions", "--b-max", "8", "--p-max", "7"],
    "fewest": ["fewest", "--b-max", "6"],
    "diagonals": ["diagonals", "--n-max", "4"],
    "counts": ["counts", "--b-max", "10", "--p-max", "8"],
    "asymptotics": ["asymptotics", "--i-max", "3", "--p-max", "20"],
    "symmetry": ["symmetry", "--b-max", "6", "--p-max", "6"],
}
KEEPS = {"table", "definitions"}  # the two that read ../shared (the others must not need it)


@pytest.fixture()
def no_shared(tmp_path, monkeypatch):
    empty = tmp_path / "empty-shared"
    empty.mkdir()
    monkeypatch.setenv("PAG_SHARED", str(empty))
    return empty


def run(args, out_dir):
    return run_main(pagenum_main, ["-q", *args, "--out-dir", str(out_dir)])


def files(folder):
    return {p.name: p.read_bytes() for p in sorted(pathlib.Path(folder).iterdir())}


@pytest.mark.parametrize("name", sorted(SMALL))
def test_a_table_written_with_shared_is_rewritten_the_same_without(name, shared_dir, tmp_path, monkeypatch):
    with_shared, without = tmp_path / "with", tmp_path / "without"
    code, _, err = run(SMALL[name], with_shared)
    assert code == 0, err
    shutil.copytree(with_shared, without)
    empty = tmp_path / "empty-shared"
    empty.mkdir()
    monkeypatch.setenv("PAG_SHARED", str(empty))
    code, out, err = run(SMALL[name], without)
    assert code == 0, err
    assert files(without) == files(with_shared)
    if name in KEEPS:
        (note,) = [ln for ln in out.splitlines() if not ln.startswith("wrote ")]
        assert "columns and the section" in note and "kept from the existing table" in note, note
        assert "the paper and the authors' catalogs: not in $PAG_SHARED or ../shared" in note, note
    else:
        assert all(ln.startswith("wrote ") for ln in out.splitlines()), out


@pytest.mark.parametrize("name", sorted(KEEPS))
def test_what_cannot_be_kept_is_not_overwritten(name, shared_dir, tmp_path, monkeypatch):
    folder = tmp_path / "t"
    assert run(SMALL[name], folder)[0] == 0
    empty = tmp_path / "empty-shared"
    empty.mkdir()
    monkeypatch.setenv("PAG_SHARED", str(empty))
    before = snapshot(folder)
    smaller = [*SMALL[name][:-1], str(int(SMALL[name][-1]) - 1)]  # --p-max one less: another command line
    larger = [*SMALL[name][:2], str(int(SMALL[name][2]) + 2), *SMALL[name][3:]]  # --b-max + 2: rows it has not
    for args, why in ((smaller, "made by other options"), (larger, "it has no row")):
        code, out, err = run(args, folder)
        assert code == 2 and out == "", (out, err)
        (line,) = err.splitlines()
        assert line.startswith("pagenum: error: ") and "not overwritten" in line and why in line, line
        assert "the paper and the authors' catalogs" in line and len(line) - len(str(folder)) <= 200, line
        assert snapshot(folder) == before


def test_without_shared_and_nothing_to_keep_the_columns_are_empty_and_it_says_so(no_shared, tmp_path):
    code, out, err = run(SMALL["table"], tmp_path / "fresh")
    assert code == 0, err
    assert "the paper's and the authors' columns left empty" in out
    csv = (tmp_path / "fresh" / "table_a3.csv").read_text().splitlines()
    assert csv[1].split(",")[5:] == ["", "", "", "", ""]  # paper and the authors' columns


def test_a_foreign_csv_is_never_a_source(no_shared, tmp_path):
    """--force replaces a file of another origin; nothing of it is taken over."""
    folder = tmp_path / "t"
    folder.mkdir()
    (folder / "table_a3.csv").write_text("b,p,paper\n2,1,77\n")
    code, out, err = run([*SMALL["table"], "--force"], folder)
    assert code == 0, err
    assert "77" not in (folder / "table_a3.csv").read_text() and "left empty" in out


@pytest.mark.parametrize("command", ["table1", "table2"])
def test_the_paper_tables_refuse_without_shared(command, no_shared, tmp_path):
    folder = tmp_path / "t"
    folder.mkdir()
    shutil.copy(ROOT / "tables" / f"{command}.md", folder)
    before = snapshot(folder)
    code, out, err = run_main(paramopt_main, ["-q", command, "--out-dir", str(folder)])
    assert code == 2 and out == ""
    (line,) = err.splitlines()
    assert f"{folder / command}.md: this table needs the authors' catalogs and the paper's geometries" in line
    assert snapshot(folder) == before


@pytest.mark.slow
@pytest.mark.parametrize("shared", ["absent", "present"])
def test_the_readmes_first_command_leaves_the_tracked_tables_as_they_are(shared, tmp_path, monkeypatch):
    """`pagenum table` with its defaults, on a copy of the tracked tables/table_a3.{csv,md}."""
    from pagenum.shared import shared_dir

    if shared == "absent":
        (tmp_path / "empty-shared").mkdir()
        monkeypatch.setenv("PAG_SHARED", str(tmp_path / "empty-shared"))
    elif shared_dir() is None:
        pytest.skip("the shared material is not here ($PAG_SHARED or ../shared)")
    folder = tmp_path / "tables"
    folder.mkdir()
    for name in ("table_a3.csv", "table_a3.md"):
        shutil.copy(ROOT / "tables" / name, folder)
    code, out, err = run(["table"], folder)
    assert code == 0, err
    for name in ("table_a3.csv", "table_a3.md"):
        assert (folder / name).read_bytes() == (ROOT / "tables" / name).read_bytes(), name
