"""Signals to real processes: SIGTERM, SIGHUP and Ctrl-C stop a command with one line
and the signal's exit code, leave no temporary, lock or output behind, and no worker
process outlives its parent (not even a SIGKILLed one).  Also the --workers bound and
a dask "scheduler" that accepts the connection and never answers."""
import json
import signal
import socket
import threading
import time

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pagenum.cli import run as cli_run
from pagenum.errors import UsageError
from pagenum.processes import worker_pool

from .procs import LONG, SQUARE, debris, error_lines, finish, running, start, start_python, stat, wait_for_workers, wait_until

CODES = {signal.SIGTERM: 143, signal.SIGHUP: 129, signal.SIGINT: 130}
WORDS = {signal.SIGTERM: "stopped by SIGTERM", signal.SIGHUP: "stopped by SIGHUP", signal.SIGINT: "interrupted"}


@pytest.mark.slow
@pytest.mark.parametrize("tool", sorted(LONG))
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT], ids=lambda s: s.name)
def test_a_signal_stops_the_run_and_its_workers(tmp_path, tool, sig):
    proc = start(tool, LONG[tool], tmp_path)
    workers = wait_for_workers(proc)
    proc.send_signal(sig)
    _, err = finish(proc, 30)
    assert proc.returncode == CODES[sig], err
    lines = error_lines(err, tool)
    assert len(lines) == 1 and WORDS[sig] in lines[0] and "no partial output" in lines[0], err
    assert "Traceback" not in err
    assert wait_until(lambda: not running(workers), 5), f"workers {running(workers)} outlived their parent"
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no output, no temporary, no lock


@pytest.mark.slow
def test_a_sigkilled_parent_leaves_no_worker_and_the_next_run_goes_ahead(tmp_path):
    (tmp_path / "sq.json").write_text(json.dumps(SQUARE))
    proc = start("paramopt", LONG["paramopt"], tmp_path)
    workers = wait_for_workers(proc)
    assert len(workers) >= 2
    proc.kill()
    proc.communicate(timeout=10)
    assert wait_until(lambda: not running(workers), 5), f"workers {running(workers)} outlived their parent"
    assert (tmp_path / ".out.pagtoolkit-lock").exists()  # what a SIGKILL leaves: the lock file, no longer locked
    again = start("paramopt", ["-q", "solve", "sq.json", "-o", "out"], tmp_path)
    _, err = again.communicate(timeout=60)
    assert again.returncode == 0, err
    assert debris(tmp_path) == []


WATCHED = """
import os, sys, threading, time
from pagenum.processes import new_pool

pools = []
def run():  # a pool made outside the main thread: no PR_SET_PDEATHSIG, the watchdog alone
    pool = new_pool(2)
    futures = [pool.submit(time.sleep, 60) for _ in range(2)]
    pools.append(pool)
threading.Thread(target=run).start()
while not pools or len(pools[0]._processes) < 2:
    time.sleep(0.05)
print(" ".join(map(str, pools[0]._processes)), flush=True)
time.sleep(60)
"""


def test_the_watchdog_alone_ends_the_workers_of_a_killed_parent(tmp_path):
    proc = start_python(WATCHED, tmp_path)
    workers = wait_for_workers(proc)
    line = proc.stdout.readline()
    assert {int(p) for p in line.split()} <= set(workers)
    proc.kill()
    proc.communicate(timeout=10)
    assert wait_until(lambda: not running(workers), 5), f"workers {running(workers)} outlived their parent"


WRITER = """
import sys, time
from pagenum.cli.run import command_parser, run_cli
from pagenum.io.files import atomic_output
from pagenum.io.outputs import check_file, output_folder

def write(args):  # a command stopped while it writes: half a file in a temporary folder
    if args.kind == "folder":
        with output_folder(args.out, args.force, command="test writer") as tmp:
            (tmp / "a.txt").write_text("a")
            with atomic_output(tmp / "b.bin", "wb") as fh:
                fh.write(b"half"); fh.flush()
                print("ready", flush=True); time.sleep(60)
    else:
        check_file(args.out, args.force)
        with atomic_output(args.out, "wb") as fh:
            fh.write(b"half"); fh.flush()
            print("ready", flush=True); time.sleep(60)

ap, sub = command_parser("writer", "a test command")
c = sub.add_parser("write")
c.add_argument("kind"); c.add_argument("out"); c.add_argument("--force", action="store_true")
c.set_defaults(func=write)
sys.exit(run_cli("writer", ap, sys.argv[1:]))
"""


def start_writer(tmp_path, kind, out):
    proc = start_python(WRITER, tmp_path, ["write", kind, out])
    assert proc.stdout.readline().strip() == "ready", proc.communicate()
    return proc


@pytest.mark.parametrize("kind,out", [("folder", "out"), ("file", "c.jsonl")])
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT], ids=lambda s: s.name)
def test_a_signal_while_writing_leaves_nothing(tmp_path, kind, out, sig):
    proc = start_writer(tmp_path, kind, out)
    assert debris(tmp_path)  # the temporaries and the lock exist while it writes
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == CODES[sig] and len(error_lines(err, "writer")) == 1, err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
@pytest.mark.parametrize("kind,out,tool,args", [
    ("folder", "out", "paramopt", ["-q", "solve", "sq.json", "-o", "out"]),
    ("file", "c.jsonl", "pagenum", ["-q", "catalog", "6", "4", "-o", "c.jsonl"]),
])
def test_the_debris_of_a_sigkill_is_cleaned_by_the_next_run(tmp_path, kind, out, tool, args):
    (tmp_path / "sq.json").write_text(json.dumps(SQUARE))
    proc = start_writer(tmp_path, kind, out)
    proc.kill()
    proc.communicate(timeout=10)
    left = debris(tmp_path)
    assert f".{out}.pagtoolkit-lock" in left and any("pagtoolkit-tmp" in d for d in left), left
    again = start(tool, args, tmp_path)
    _, err = again.communicate(timeout=60)
    assert again.returncode == 0, err
    notes = [ln for ln in err.splitlines() if ln.strip()]  # -q: no bars, only the note
    assert len(notes) == 1 and notes[0].startswith(f"-o {out}: removed 1 temporary of an interrupted earlier run"), err
    assert debris(tmp_path) == [] and (tmp_path / out).exists()


def test_an_interrupted_pool_ends_its_workers_at_once():
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        with worker_pool(2) as pool:
            futures = [pool.submit(time.sleep, 30) for _ in range(4)]
            assert wait_until(lambda: len(pool._processes) == 2 and any(f.running() for f in futures), 10)
            workers = {pid: stat(pid)[2] for pid in pool._processes}
            raise KeyboardInterrupt
    assert time.monotonic() - started < 8  # not the 30 s of the tasks
    assert workers and not running(workers)


# ------------------------------------------------------------------ --workers
def test_too_many_workers_are_refused_before_any_work(monkeypatch):
    from pagenum.cli import main as pagenum_main
    from paramopt.cli import main as paramopt_main

    from ..helpers import run_main

    monkeypatch.setattr(cli_run, "cores", lambda: 2)
    import paramopt.layout_search.search as search_module
    monkeypatch.setattr(search_module, "search", lambda *a, **k: pytest.fail("the search ran"))
    for main, prog, args in ((pagenum_main, "pagenum", ["count", "6", "4", "--method", "G"]),
                             (paramopt_main, "paramopt", ["solve", "hexagon", "-o", "never"])):
        code, out, err = run_main(main, [*args, "--workers", "200"])
        lines = error_lines(err, prog)
        assert code == 2 and len(lines) == 1, err
        assert "--workers 200: at most 8 (4 x the 2 cores here)" in lines[0] and "--workers-unsafe" in lines[0]
        code, out, err = run_main(main, [*args, "--workers", "10000", "--workers-unsafe"])  # the hard limit
        lines = error_lines(err, prog)
        assert code == 2 and len(lines) == 1 and len(lines[0]) <= 200, err
        assert "--workers 10000: at most 256 worker processes, even with --workers-unsafe" in lines[0]
    code, out, err = run_main(pagenum_main, ["count", "6", "4", "--method", "G", "--workers", "9", "--workers-unsafe"])
    assert code == 0 and out.splitlines()[-1] == "3", err  # the 3 PAGs of (6, 4), listed by 9 workers


@given(cores=st.integers(1, 128), workers=st.one_of(st.integers(1, 600), st.integers(1, 10 ** 6)),
       unsafe=st.booleans())
def test_the_workers_bound(cores, workers, unsafe):
    import argparse

    args = argparse.Namespace(workers=workers, workers_unsafe=unsafe)
    original = cli_run.cores
    cli_run.cores = lambda: cores
    try:
        if workers > 256:
            with pytest.raises(UsageError, match="at most 256 worker processes, even with --workers-unsafe"):
                cli_run.check_workers(args)
        elif workers > 4 * cores and not unsafe:
            with pytest.raises(UsageError, match=f"at most {4 * cores} "):
                cli_run.check_workers(args)
        else:
            cli_run.check_workers(args)
    finally:
        cli_run.cores = original


# ------------------------------------------------------------------ scheduler
@pytest.fixture
def silent_server():
    """A TCP server that accepts every connection and never sends a byte."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(16)
    conns, stop = [], threading.Event()

    def accept():
        srv.settimeout(0.2)
        while not stop.is_set():
            try:
                conns.append(srv.accept()[0])
            except OSError:
                pass

    t = threading.Thread(target=accept, daemon=True)
    t.start()
    yield f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    stop.set()
    t.join()
    for c in conns:
        c.close()
    srv.close()


@pytest.mark.slow
def test_a_scheduler_that_never_answers_fails_within_the_timeout(silent_server):
    from paramopt.errors import SearchError
    from paramopt.layout_search.cluster import CONNECT_TIMEOUT, connect

    started = time.monotonic()
    with pytest.raises(SearchError) as info:
        connect(silent_server)
    assert time.monotonic() - started < CONNECT_TIMEOUT + 3
    assert silent_server in str(info.value) and "\n" not in str(info.value)
    assert "does not answer" in str(info.value) and len(str(info.value)) <= 200


@pytest.mark.slow
def test_solve_with_a_silent_scheduler_is_one_line(tmp_path, silent_server):
    from paramopt.layout_search.cluster import CONNECT_TIMEOUT

    (tmp_path / "sq.json").write_text(json.dumps(SQUARE))
    started = time.monotonic()
    proc = start("paramopt", ["-q", "solve", "sq.json", "--scheduler", silent_server, "-o", "out"], tmp_path)
    _, err = proc.communicate(timeout=60)
    assert time.monotonic() - started < CONNECT_TIMEOUT + 15  # the process start included
    lines = error_lines(err, "paramopt")
    assert proc.returncode == 2 and len(lines) == 1 and silent_server in lines[0], err
    assert list(p.name for p in tmp_path.iterdir()) == ["sq.json"]


def test_the_first_request_to_the_scheduler_is_bounded():
    from paramopt.errors import SearchError
    from paramopt.layout_search.cluster import nthreads

    class Silent:  # a Client whose scheduler took the handshake and then fell silent
        class scheduler:
            address = "tcp://10.0.0.1:8786"

        def nthreads(self, callback_timeout=None):
            assert callback_timeout is not None  # the request is bounded
            raise TimeoutError(f"timed out after {callback_timeout} s")

    with pytest.raises(SearchError, match=r"tcp://10.0.0.1:8786: no answer to the first request within 3 s"):
        nthreads(Silent())
