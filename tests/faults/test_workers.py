"""Worker processes under stress: a worker killed by a real signal (as the out-of-memory killer does) ends the
run with one line and exit 2, stops the other workers and leaves nothing; the hard limit of 256 workers holds
even with --workers-unsafe (refused before any work); a pool starts no more processes than it has tasks where
they are known; and a SIGTERM while a pool forks its workers ends the run at once (it used to be lost in
``os.fork``'s hooks, and the run went on ignoring every signal)."""
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

from pagenum import processes
from pagenum.errors import UsageError
from pagenum.generators import parallel_listing

from ..helpers import run_main, slow_params
from .procs import (
    AS_FROM_A_TERMINAL,
    LONG,
    children,
    descendants,
    error_lines,
    finish,
    running,
    start,
    start_python,
    wait_for_workers,
    wait_until,
)

HOW = {signal.SIGKILL: "killed by SIGKILL, perhaps by the out-of-memory killer", signal.SIGTERM: "killed by SIGTERM"}


@pytest.mark.parametrize("tool,sig", slow_params(
    [("paramopt", signal.SIGKILL), ("paramopt", signal.SIGTERM), ("pagenum", signal.SIGKILL),
     ("pagenum", signal.SIGTERM)], [("paramopt", signal.SIGKILL), ("paramopt", signal.SIGTERM),
                                    ("pagenum", signal.SIGTERM)]), ids=lambda v: getattr(v, "name", v))
def test_a_worker_killed_by_a_signal_is_one_line_and_leaves_nothing(tmp_path, tool, sig):
    proc = start(tool, LONG[tool], tmp_path)
    try:
        workers = wait_for_workers(proc)
        time.sleep(0.5)  # the workers are busy
        victim = children(proc.pid)[0]
        os.kill(victim, sig)  # one worker, as the OOM killer picks one
        _, err = finish(proc, 60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    lines = error_lines(err, tool)
    assert proc.returncode == 2 and len(lines) == 1 and "Traceback" not in err, err
    assert "a worker process ended abruptly" in lines[0] and HOW[sig] in lines[0], lines
    assert "no partial output was left" in lines[0] and len(lines[0]) <= 200, lines
    assert wait_until(lambda: not running(workers), 5), f"workers {running(workers)} outlived the run"
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no output, no temporary, no lock


def test_a_lost_worker_in_python_is_a_worker_lost(tmp_path):
    """The library's view: WorkerLost (a PagError) naming how the worker ended, the other workers ended."""
    with pytest.raises(processes.WorkerLost, match=r"ended abruptly \(exit code 7\)"):
        with processes.worker_pool(2) as pool:
            list(pool.map(os._exit, [7, 7]))
    assert not processes._POOLS


def test_a_lost_worker_leaves_no_thread_of_the_pool_running():
    """The pool's manager thread has finished its clean-up when WorkerLost is raised: CPython 3.11's exit
    handler, meeting it half way, printed an OSError traceback after the one line (seen in a CI run)."""
    before = set(threading.enumerate())
    for _ in range(3):
        with pytest.raises(processes.WorkerLost):
            with processes.worker_pool(2) as pool:
                list(pool.map(os._exit, [7, 7]))
        assert [t.name for t in threading.enumerate() if t not in before and t.is_alive()] == []


# ------------------------------------------------------------------ how many workers
@pytest.mark.parametrize("tool,args", [("pagenum", ["count", "6", "4", "--method", "G"]),
                                       ("paramopt", ["solve", "hexagon", "-o", "never"])])
def test_the_hard_limit_holds_even_with_workers_unsafe(tool, args, monkeypatch):
    import paramopt.layout_search.search as search_module
    from pagenum.cli import main as pagenum_main
    from paramopt.cli import main as paramopt_main
    monkeypatch.setattr(search_module, "search", lambda *a, **k: pytest.fail("the search ran"))
    monkeypatch.setattr(processes, "new_pool", lambda *a, **k: pytest.fail("a pool was made"))
    main = {"pagenum": pagenum_main, "paramopt": paramopt_main}[tool]
    for workers in ("257", "10000"):
        code, out, err = run_main(main, [*args, "--workers", workers, "--workers-unsafe"])
        lines = error_lines(err, tool)
        assert code == 2 and len(lines) == 1 and len(lines[0]) <= 200, err
        assert f"--workers {workers}: at most 256 worker processes, even with --workers-unsafe" in lines[0]
    code, out, err = run_main(pagenum_main, ["count", "6", "4", "--method", "G", "--workers", "256", "--workers-unsafe"])
    assert code == 0 and out.splitlines()[-1] == "3", err  # the limit itself is allowed (the shards bound it)


def test_the_pool_refuses_more_than_the_limit_before_any_process():
    with pytest.raises(UsageError, match="257 worker processes: at most 256"):
        processes.new_pool(processes.MAX_WORKERS + 1)
    from pagenum.cli import main

    code, out, _ = run_main(main, ["count", "--help"])
    assert code == 0 and "up to 256 (the hard limit, never exceeded)" in " ".join(out.split())


def test_no_more_workers_than_tasks(monkeypatch):
    made = []
    real = processes.worker_pool

    def recording(workers, *a, **k):
        made.append(workers)
        return real(workers, *a, **k)

    monkeypatch.setattr(parallel_listing, "worker_pool", recording)
    plan = [x for x in parallel_listing.shard_plan(8, 5, 6) if x[0] == "prefix"]
    codes = list(parallel_listing.iter_codes_sharded(8, 5, workers=50))
    assert codes == list(parallel_listing.iter_codes(8, 5))
    assert made == [len(plan)] and 1 < len(plan) < 50
    assert list(parallel_listing.iter_codes_sharded(6, 4, workers=50)) == list(parallel_listing.iter_codes(6, 4))
    assert made == [len(plan)]  # no shard: no pool at all
    with processes.worker_pool(8, tasks=2) as pool:
        assert sum(pool.map(abs, range(-5, 5))) == 25
        assert len(pool._processes) == 2


# ------------------------------------------------------------------ a signal while the pool starts
STARTING = """
import os, sys, time
from pagenum.cli.run import command_parser, run_cli
from pagenum.processes import worker_pool

os.register_at_fork(after_in_parent=lambda: time.sleep(0.1))  # a slow start-up: the signal comes in a hook

def go(args):
    with worker_pool(40) as pool:
        list(pool.map(abs, range(40)))
        print("done", flush=True)

ap, sub = command_parser("starter", "a pool of 40 starting slowly")
sub.add_parser("go").set_defaults(func=go)
sys.exit(run_cli("starter", ap, sys.argv[1:]))
"""


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP], ids=lambda s: s.name)
def test_a_signal_while_the_pool_starts_ends_the_run_at_once(tmp_path, sig):
    proc = start_python(STARTING, tmp_path, ["go"])
    try:
        assert wait_until(lambda: proc.poll() is not None or len(children(proc.pid)) >= 3, 30), "no start-up"
        seen = descendants(proc.pid)
        sent = time.monotonic()
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert time.monotonic() - sent < 5, "the run went on starting its workers"
    assert proc.returncode == 128 + sig and "done" not in out, (proc.returncode, out, err)
    lines = error_lines(err, "starter")
    assert len(lines) == 1 and f"stopped by {sig.name}" in lines[0] and "Exception ignored" not in err, err
    assert wait_until(lambda: not running(seen), 5), f"workers {running(seen)} outlived the run"


@pytest.mark.slow
def test_sigterm_while_paramopt_starts_40_workers(tmp_path):
    code = AS_FROM_A_TERMINAL + """
import os, runpy, sys, time
os.register_at_fork(after_in_parent=lambda: time.sleep(0.05))
sys.argv = ["paramopt", "-q", "solve", "car", "-o", "wu", "--workers", "40", "--workers-unsafe"]  # 245 solve groups
runpy.run_module("paramopt", run_name="__main__", alter_sys=True)
"""
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        assert wait_until(lambda: proc.poll() is not None or len(children(proc.pid)) >= 3, 60), "no start-up"
        seen = descendants(proc.pid)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    lines = error_lines(err, "paramopt")
    assert proc.returncode == 143 and len(lines) == 1 and "stopped by SIGTERM" in lines[0], err
    assert wait_until(lambda: not running(seen), 5)
    assert list(tmp_path.iterdir()) == []
