"""An output is replaced only if the tools wrote it: markers, --force, symlinks,
locks, the temporaries of killed runs, modes under the umask, a full disk."""
import contextlib
import fcntl
import hashlib
import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pagenum.cli import main as pagenum
from pagenum.errors import OutputError
from pagenum.io import claims
from pagenum.io.outputs import check_folder, output_folder
from paramopt.cli import main as paramopt

from ..helpers import snapshot, slow_params
from .procs import SQUARE, debris, dead_pid, error_lines, refused, run, start, wait_until

SOLVE_FILES = [".pagtoolkit", "layout.png", "multipatch.vtu", "multipatch.xml", "result.json"]


@pytest.fixture
def work(tmp_path):
    (tmp_path / "sq.json").write_text(json.dumps(SQUARE))
    assert run(pagenum, ["catalog", "6", "4", "-o", "c.jsonl"], tmp_path)[0] == 0
    return tmp_path


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    """A solve folder (the square: one PAG, a second) to copy."""
    root = tmp_path_factory.mktemp("solved")
    (root / "sq.json").write_text(json.dumps(SQUARE))
    assert run(paramopt, ["solve", "sq.json", "--no-times", "-o", "out"], root)[0] == 0
    return root / "out"


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """A GML export folder (the 3 PAGs of (6, 4)) to copy."""
    root = tmp_path_factory.mktemp("exported")
    assert run(pagenum, ["catalog", "6", "4", "-o", "c.jsonl"], root)[0] == 0
    assert run(pagenum, ["export", "c.jsonl", "gml", "-o", "g"], root)[0] == 0
    return root / "g"


# ------------------------------------------------------------------ folders
def test_the_folder_marker_lists_what_was_written(solved):
    assert sorted(p.name for p in solved.iterdir()) == SOLVE_FILES
    marker = json.loads((solved / ".pagtoolkit").read_text())
    assert marker["tool"] == "pagtoolkit" and marker["command"] == "paramopt solve"
    assert marker["files"] == {name: hashlib.sha256((solved / name).read_bytes()).hexdigest()
                               for name in SOLVE_FILES[1:]}


def test_force_refuses_a_folder_of_user_files_and_leaves_them(work):
    thesis = work / "thesis"
    thesis.mkdir()
    for name in ("notes.txt", "draft.tex", "fig.pdf"):
        (thesis / name).write_text(f"my {name}\n")
    for main, args in ((paramopt, ["solve", "sq.json", "-o", "thesis"]),
                       (pagenum, ["export", "c.jsonl", "graphml", "-o", "thesis"])):
        for force in ([], ["--force"]):
            line = refused(main, [*args, *force], work, "-o thesis", "holds 3 entries not written by pagtoolkit",
                           "draft.tex, fig.pdf, notes.txt")
            assert "choose another folder" in line
    assert {p.name: p.read_text() for p in thesis.iterdir()} == {n: f"my {n}\n" for n in
                                                                 ("notes.txt", "draft.tex", "fig.pdf")}


@pytest.mark.slow
def test_force_replaces_our_own_folders(work):
    for main, args, files in ((paramopt, ["solve", "sq.json", "-o", "out"], SOLVE_FILES),
                              (pagenum, ["export", "c.jsonl", "gml", "-o", "g"],
                               [".pagtoolkit", "pag-6-4-000001.gml", "pag-6-4-000002.gml", "pag-6-4-000003.gml"])):
        out = work / args[-1]
        assert run(main, args, work)[0] == 0
        refused(main, args, work, "exists and is not empty; use --force")
        code, _, err = run(main, [*args, "--force"], work)
        assert code == 0, err
        assert sorted(p.name for p in out.iterdir()) == files
    assert debris(work) == []


def test_an_empty_folder_may_be_used(work):
    (work / "out").mkdir()
    code, _, err = run(paramopt, ["solve", "sq.json", "-o", "out"], work)
    assert code == 0 and sorted(p.name for p in (work / "out").iterdir()) == SOLVE_FILES, err


@pytest.mark.slow
def test_a_solve_folder_of_the_earlier_version_is_ours(work, solved):
    shutil.copytree(solved, work / "out")
    (work / "out" / ".pagtoolkit").unlink()  # the earlier version wrote no marker
    assert run(paramopt, ["solve", "sq.json", "-o", "out", "--force"], work)[0] == 0
    (work / "out" / ".pagtoolkit").unlink()
    (work / "out" / "mine.txt").write_text("keep")
    refused(paramopt, ["solve", "sq.json", "-o", "out", "--force"], work, "mine.txt")


@pytest.mark.slow
def test_a_picture_redrawn_by_plot_keeps_the_folder_ours(work):
    assert run(paramopt, ["solve", "sq.json", "-o", "out"], work)[0] == 0
    refused(paramopt, ["plot", "out"], work, "layout.png: exists; use --force")
    assert run(paramopt, ["plot", "out", "--force", "--dpi", "30"], work)[0] == 0
    assert run(paramopt, ["solve", "sq.json", "-o", "out", "--force"], work)[0] == 0


def test_an_edited_file_without_a_marker_is_not_ours(work, exported):
    shutil.copytree(exported, work / "g")
    with open(work / "g" / "pag-6-4-000002.gml", "a") as fh:
        fh.write("# my remark\n")
    refused(pagenum, ["export", "c.jsonl", "gml", "-o", "g", "--force"], work, "pag-6-4-000002.gml")


def test_a_file_that_appears_during_the_run_stops_the_commit(work, solved):
    shutil.copytree(solved, work / "out")
    with pytest.raises(OutputError, match="holds 1 entry not written by pagtoolkit \\(late.txt\\)"):
        with output_folder(work / "out", force=True) as tmp:
            (tmp / "new.txt").write_text("new")
            (work / "out" / "late.txt").write_text("the user's")
    assert (work / "out" / "late.txt").read_text() == "the user's" and (work / "out" / "result.json").exists()
    assert debris(work) == []


KINDS = ["user file", "user folder", "symlink", "user file over ours", "ours edited", "ours deleted"]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(template=st.sampled_from(["solved", "exported"]),
       changes=st.lists(st.tuples(st.sampled_from(KINDS), st.text("abcxyz.-_", min_size=1, max_size=8)),
                        max_size=4))
def test_force_refuses_whenever_one_entry_is_not_ours(solved, exported, template, changes):
    source = {"solved": solved, "exported": exported}[template]
    with tempfile.TemporaryDirectory() as root:
        folder = Path(root) / "out"
        shutil.copytree(source, folder)
        ours = sorted(p.name for p in folder.iterdir() if p.name != ".pagtoolkit")
        foreign = set()
        for k, (kind, name) in enumerate(changes):
            name = f"u{k}{name}"
            if kind == "user file":
                (folder / name).write_text("mine")
                foreign.add(name)
            elif kind == "user folder":
                (folder / name).mkdir()
                (folder / name / "inside.txt").write_text("mine")
                foreign.add(name + "/")
            elif kind == "symlink":
                (folder / name).symlink_to(root)
                foreign.add(name)
            else:
                victim = ours[k % len(ours)]
                if not (folder / victim).exists():
                    continue
                if kind == "user file over ours":
                    (folder / victim).write_bytes(b"my own text, no marker")
                    foreign.add(victim)
                elif kind == "ours edited":  # a format with its own marker stays ours; a GML file does not
                    with open(folder / victim, "ab") as fh:
                        fh.write(b"\n")
                    if template == "exported":
                        foreign.add(victim)
                else:
                    (folder / victim).unlink()
                    foreign.discard(victim)
        before = snapshot(folder)
        with claims.scope():
            if foreign:
                with pytest.raises(OutputError) as info:
                    check_folder(folder, force=True)
                n = len(foreign)
                assert f"holds {n} entr{'y' if n == 1 else 'ies'} not written by pagtoolkit" in str(info.value)
                assert sorted(foreign)[0][:37] in str(info.value)
            else:
                check_folder(folder, force=True)
        assert snapshot(folder) == before
        assert debris(root) == []


# ------------------------------------------------------------------ files of every command
FILE_COMMANDS = {  # (main, arguments with the file OUT) of each command that writes one file
    "catalog": (pagenum, ["catalog", "6", "4", "-o", "OUT"]),
    "convert to xml": (pagenum, ["convert", "c.jsonl", "OUT.xml"]),
    "convert to jsonl": (pagenum, ["convert", "own.xml", "OUT.jsonl"]),
    "export layout-json": (pagenum, ["export", "c.jsonl", "layout-json", "-o", "OUT"]),
    "export planar_code": (pagenum, ["export", "c.jsonl", "planar_code", "-o", "OUT"]),
    "show --png": (pagenum, ["show", "c.jsonl", "1", "--png", "OUT"]),
    "plot": (paramopt, ["plot", "out", "-o", "OUT", "--dpi", "30"]),
}


@pytest.mark.parametrize("command", sorted(FILE_COMMANDS))
def test_every_file_output_obeys_the_marker_rule(work, solved, command):
    main, args = FILE_COMMANDS[command]
    target = work / next(a for a in args if "OUT" in a).replace("OUT", "target")
    args = [a.replace("OUT", "target") for a in args]
    shutil.copytree(solved, work / "out")
    assert run(pagenum, ["convert", "c.jsonl", "own.xml"], work)[0] == 0
    target.write_text("the user's own file\n")
    for force in ([], ["--force"]):
        refused(main, [*args, *force], work, f"{target.name}: exists and was not written by pagtoolkit")
    target.unlink()
    code, _, err = run(main, args, work)
    assert code == 0 and target.is_file(), err
    refused(main, args, work, f"{target.name}: exists; use --force to replace it")
    code, _, err = run(main, [*args, "--force"], work)
    assert code == 0, err
    target.unlink()
    os.symlink("c.jsonl", target)
    for force in ([], ["--force"]):
        refused(main, [*args, *force], work, "is a symbolic link")
    assert os.readlink(target) == "c.jsonl"
    assert debris(work) == []


def test_table_commands_never_replace_a_foreign_file(work):
    (work / "fewest_patches.md").write_text("my notes\n")
    for force in ([], ["--force"]):
        refused(pagenum, ["fewest", "--b-max", "4", "--out-dir", ".", *force], work, "fewest_patches.md",
                "not generated by this command")
    (work / "fewest_patches.md").unlink()
    for _ in range(2):  # its own table is rewritten, --force or not
        assert run(pagenum, ["fewest", "--b-max", "4", "--out-dir", "."], work)[0] == 0
    assert debris(work) == []


def test_the_planar_code_sidecar_knows_its_bytes(work):
    assert run(pagenum, ["export", "c.jsonl", "planar_code", "-o", "x.plc"], work)[0] == 0
    sidecar = json.loads((work / ".x.plc.pagtoolkit").read_text())
    assert sidecar["sha256"] == hashlib.sha256((work / "x.plc").read_bytes()).hexdigest()
    data = (work / "x.plc").read_bytes()
    (work / "x.plc").write_bytes(data[:-1] + bytes([data[-1] ^ 1]))  # the user changed one byte
    refused(pagenum, ["export", "c.jsonl", "planar_code", "-o", "x.plc", "--force"], work, "not written by pagtoolkit")
    (work / "x.plc").unlink()
    assert run(pagenum, ["export", "c.jsonl", "layout-json", "-o", "x.plc"], work)[0] == 0
    assert not (work / ".x.plc.pagtoolkit").exists()  # a layout JSON carries its own marker


# ------------------------------------------------------------------ symlinks
@pytest.mark.parametrize("main,args", [(paramopt, ["solve", "sq.json", "-o", "link"]),
                                       (pagenum, ["export", "c.jsonl", "graphml", "-o", "link"])])
def test_a_symlink_as_output_folder_is_refused(work, solved, main, args):
    shutil.copytree(solved, work / "real")
    (work / "empty").mkdir()
    for target in ("real", "empty", "missing"):
        with contextlib.suppress(FileNotFoundError):
            (work / "link").unlink()
        (work / "link").symlink_to(target)
        for force in ([], ["--force"]):
            refused(main, [*args, *force], work, "-o link: is a symbolic link", f"(to {target})")
        assert os.readlink(work / "link") == target
    assert debris(work) == [] and sorted(p.name for p in (work / "real").iterdir()) == SOLVE_FILES


# ------------------------------------------------------------------ locks
def test_a_held_lock_stops_a_second_run_at_once(work):
    fd = os.open(work / ".c2.jsonl.pagtoolkit-lock", os.O_RDWR | os.O_CREAT)
    try:
        os.write(fd, b"pagtoolkit-lock 4242\n")
        fcntl.flock(fd, fcntl.LOCK_EX)
        line = refused(pagenum, ["catalog", "6", "4", "-o", "c2.jsonl"], work,
                       "-o c2.jsonl: another pagtoolkit run (pid 4242) is writing it")
        assert "wait" in line
    finally:
        os.close(fd)
    (work / ".c2.jsonl.pagtoolkit-lock").unlink()
    assert run(pagenum, ["catalog", "6", "4", "-o", "c2.jsonl"], work)[0] == 0  # a free lock file is no obstacle
    assert debris(work) == []


def test_an_unlinked_lock_is_not_trusted(work, monkeypatch):
    """Between our open and our flock the holder unlinked the file and another run
    made a new one: the inode check notices and locks the file of the name."""
    lock = work / ".c3.jsonl.pagtoolkit-lock"
    lock.write_text("pagtoolkit-lock 999999\n")  # left by a run that was killed: ours to take over
    real_flock, calls = fcntl.flock, []

    def racing_flock(fd, op):
        if not calls and lock.exists() and os.path.samestat(os.fstat(fd), os.stat(lock)):
            calls.append(fd)
            os.unlink(lock)  # the old holder ends ...
            new = os.open(lock, os.O_RDWR | os.O_CREAT)  # ... and a new run takes the name
            os.write(new, b"pagtoolkit-lock 777\n")
            real_flock(new, fcntl.LOCK_EX)
            calls.append(new)
        return real_flock(fd, op)

    monkeypatch.setattr(fcntl, "flock", racing_flock)
    code, _, err = run(pagenum, ["catalog", "6", "4", "-o", "c3.jsonl"], work)
    os.close(calls[1])
    assert code == 2 and "c3.jsonl: another pagtoolkit run (pid 777) is writing it" in err, err
    assert not (work / "c3.jsonl").exists()


def test_a_lock_file_is_made_whole_and_a_users_file_of_its_name_is_left_alone(work):
    """The tools' lock file has its content from the start, so an empty file, a file of other content or a
    symlink of that name is the user's: refused, untouched."""
    (work / "mine.txt").write_text("data\n")
    cases = {"e.jsonl": lambda p: p.write_bytes(b""), "t.jsonl": lambda p: p.write_text("1\n"),
             "s.jsonl": lambda p: p.symlink_to(work / "mine.txt")}
    for name, make in cases.items():
        lock = work / f".{name}.pagtoolkit-lock"
        make(lock)
        before = (os.lstat(lock).st_ino, os.lstat(lock).st_size, lock.is_symlink())
        code, _, err = run(pagenum, ["catalog", "6", "4", "-o", name], work)
        assert code == 2 and f"a file .{name}.pagtoolkit-lock is beside it that pagtoolkit did not write" in err
        assert (os.lstat(lock).st_ino, os.lstat(lock).st_size, lock.is_symlink()) == before
        assert not (work / name).exists()
    assert (work / "mine.txt").read_text() == "data\n"
    code, _, err = run(pagenum, ["catalog", "6", "4", "-o", "ok.jsonl"], work)
    assert code == 0 and not (work / ".ok.jsonl.pagtoolkit-lock").exists(), err
    assert not [p.name for p in work.iterdir() if "pagtoolkit-tmp" in p.name]


@pytest.mark.slow
def test_two_concurrent_runs_into_one_output(tmp_path):
    (tmp_path / "sq.json").write_text(json.dumps(SQUARE))
    first = start("paramopt", ["-q", "solve", "muffin", "-o", "out"], tmp_path)
    assert wait_until(lambda: (tmp_path / ".out.pagtoolkit-lock").exists() or first.poll() is not None, 30)
    second = start("paramopt", ["-q", "solve", "sq.json", "-o", "out"], tmp_path)
    _, err = second.communicate(timeout=30)
    assert first.poll() is None, "the first run ended before the second was refused"
    lines = error_lines(err, "paramopt")
    assert second.returncode == 2 and len(lines) == 1, err
    assert f"-o out: another pagtoolkit run (pid {first.pid}) is writing it" in lines[0]
    first.terminate()
    first.communicate(timeout=30)
    assert first.returncode == 143 and list(p.name for p in tmp_path.iterdir()) == ["sq.json"]


# ------------------------------------------------------------------ stale temporaries
def test_the_temporaries_of_a_dead_run_are_removed(work, capsys):
    pid = dead_pid()
    stale = work / f".out.pagtoolkit-tmp-{pid}-abc123"
    stale.mkdir()
    (stale / ".pagtoolkit").write_text(json.dumps({"tool": "pagtoolkit", "temporary": True, "pid": pid}))
    (stale / "result.json").write_text("{half")
    (work / f".c5.jsonl.pagtoolkit-tmp-{pid}-xyz789").write_bytes(b"half a catalog")
    (work / ".out.pagtoolkit-lock").write_text(f"pagtoolkit-lock {pid}\n")
    alive = work / ".out.pagtoolkit-tmp-1-live00"  # pid 1 runs: not ours to touch
    alive.mkdir()
    code, _, err = run(paramopt, ["solve", "sq.json", "-o", "out"], work)
    assert code == 0 and err.splitlines() == [
        f"-o out: removed 1 temporary of an interrupted earlier run (.out.pagtoolkit-tmp-{pid}-abc123)"], err
    code, _, err = run(pagenum, ["catalog", "6", "4", "-o", "c5.jsonl"], work)
    assert code == 0 and err.startswith("-o c5.jsonl: removed 1 temporary")
    assert debris(work) == [alive.name]


@pytest.mark.slow
def test_a_temporary_without_the_marker_is_left_alone(work):
    stale = work / f".out.pagtoolkit-tmp-{dead_pid()}-abc123"
    stale.mkdir()
    (stale / "precious.txt").write_text("not ours")
    code, _, err = run(paramopt, ["solve", "sq.json", "-o", "out"], work)
    assert code == 0 and f"left {stale.name} alone" in err
    assert (stale / "precious.txt").read_text() == "not ours"


def test_an_output_set_aside_by_a_killed_force_run_is_restored(work, solved):
    old = work / f".out.pagtoolkit-old-{dead_pid()}-abc123"  # killed between its two renames
    shutil.copytree(solved, old)
    code, _, err = run(paramopt, ["solve", "sq.json", "-o", "out"], work)
    assert code == 2 and err.splitlines() == [
        f"-o out: restored it from {old.name}, which an interrupted --force run had set aside",
        "paramopt: error: -o out: exists and is not empty; use --force to replace it as a whole"], err
    assert snapshot(work / "out") == snapshot(solved) and not old.exists()


# ------------------------------------------------------------------ modes
@pytest.mark.parametrize("mask,folder_mode,file_mode", slow_params([(0o022, 0o755, 0o644), (0o077, 0o700, 0o600)],
                                                                  [(0o077, 0o700, 0o600)]))
def test_modes_follow_the_umask(work, mask, folder_mode, file_mode):
    old = os.umask(mask)
    try:
        assert run(paramopt, ["solve", "sq.json", "-o", "deep/out"], work)[0] == 0
        assert run(pagenum, ["export", "c.jsonl", "gml", "-o", "g"], work)[0] == 0
        assert run(pagenum, ["catalog", "6", "4", "-o", "c6.jsonl"], work)[0] == 0
    finally:
        os.umask(old)
    for folder in (work / "deep", work / "deep" / "out", work / "g"):
        assert folder.stat().st_mode & 0o777 == folder_mode, folder
    files = [*(work / "deep" / "out").iterdir(), *(work / "g").iterdir(), work / "c6.jsonl"]
    assert {f.name: f.stat().st_mode & 0o777 for f in files} == {f.name: file_mode for f in files}


# ------------------------------------------------------------------ a full disk
@pytest.fixture
def tiny_disk(tmp_path):
    """A 64 KiB tmpfs (needs the right to mount: root in a container or a VM)."""
    disk = tmp_path / "small"
    disk.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(disk)], capture_output=True,
                          text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tiny tmpfs here ({done.stderr.strip() or 'mount failed'}): the disk-full "
                    "case needs the right to mount")
    try:
        yield disk
    finally:
        subprocess.run(["umount", str(disk)], check=False)


@pytest.mark.slow
def test_a_full_disk_names_the_file_and_leaves_nothing(work, tiny_disk):
    assert run(pagenum, ["catalog", "10", "8", "-o", "big.jsonl"], work)[0] == 0
    cases = [(paramopt, ["solve", "sq.json", "-o", "small/out"], "small/out/layout.png"),
             (pagenum, ["catalog", "10", "8", "-o", "small/c.jsonl"], "small/c.jsonl"),
             (pagenum, ["export", "big.jsonl", "layout-json", "-o", "small/l.json"], "small/l.json"),
             (pagenum, ["export", "big.jsonl", "planar_code", "-o", "small/x.plc"], "small/x.plc"),
             (pagenum, ["export", "big.jsonl", "gml", "-o", "small/g"], "small/g/pag-10-8-")]
    for main, args, name in cases:
        line = refused(main, args, work, name, "no space left on the device")
        assert "tmp" not in line.split(":")[2] and os.listdir(tiny_disk) == [], (line, os.listdir(tiny_disk))
