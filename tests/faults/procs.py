"""Real processes for the fault tests: start a command, find its workers through
/proc (the ppid chain), send signals, and look for what a run left behind."""
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ..helpers import run_main, snapshot

SQUARE = {"name": "square", "degree": 2, "knots": [0, 0, 0, 1, 1, 1], "p_max": 1,
          "segments": [[[0, 0], [1, 0], [2, 0]], [[2, 0], [2, 1], [2, 2]], [[2, 2], [1, 2], [0, 2]],
                       [[0, 2], [0, 1], [0, 0]]]}
LONG = {  # runs of many seconds with two workers: a signal comes while the pool works
    "paramopt": ["-q", "solve", "car", "-o", "out", "--workers", "2"],  # 3,920 valid PAGs: many solve groups
    "pagenum": ["-q", "catalog", "12", "10", "-o", "c.jsonl", "--workers", "2"],  # about 7 s (10 9: now 1 s)
}
DEBRIS = re.compile(r"(\.lock$|pagtoolkit-lock$|pagtoolkit-(tmp|old)-|^\.tmp-|\.old-)")


# the signal actions and mask of a terminal, whatever the test process inherited or blocked (set in the
# child itself: a preexec_fn is not safe in a process with threads)
AS_FROM_A_TERMINAL = """
import signal
for s in (signal.SIGTERM, signal.SIGHUP):
    signal.signal(s, signal.SIG_DFL)
signal.signal(signal.SIGINT, signal.default_int_handler)
signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM, signal.SIGHUP})
import faulthandler  # SIGUSR1: the stacks of all threads on stderr (finish(), when a run hangs)
faulthandler.register(signal.SIGUSR1, all_threads=True)
"""
RUN_MODULE = AS_FROM_A_TERMINAL + """
import runpy, sys
sys.argv = sys.argv[1:]
runpy.run_module(sys.argv[0], run_name="__main__", alter_sys=True)
"""


def start(tool, args, cwd):
    """``python -m tool args`` in ``cwd``, signals as from a terminal."""
    return subprocess.Popen([sys.executable, "-c", RUN_MODULE, tool, *args], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def finish(proc, timeout):
    """``proc.communicate(timeout=timeout)``; where the run hangs instead, the test fails with the stacks
    of all its threads (faulthandler on SIGUSR1, :data:`AS_FROM_A_TERMINAL`), then the run is killed."""
    try:
        return proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGUSR1)
        time.sleep(1)
        proc.kill()
        _, err = proc.communicate()
        pytest.fail(f"the run hung for {timeout} s; its threads then:\n{err[-8000:]}")


def start_python(code, cwd, args=()):
    """``python -c code args`` in ``cwd``, signals as from a terminal."""
    return subprocess.Popen([sys.executable, "-c", AS_FROM_A_TERMINAL + code, *args], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def stat(pid):
    """``(state, ppid, start time)`` of a process from /proc, or None if it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text.rsplit(")", 1)[1].split()
    return fields[0], int(fields[1]), int(fields[19])


def children(pid):
    out = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            st = stat(int(entry))
            if st is not None and st[1] == pid and st[0] != "Z":
                out.append(int(entry))
    return out


def descendants(pid):
    """Every live process below ``pid``, with its start time (to tell a reused pid)."""
    found, todo = {}, [pid]
    while todo:
        for c in children(todo.pop()):
            st = stat(c)
            if st is not None:
                found[c] = st[2]
                todo.append(c)
    return found


def running(procs):
    """The processes of ``{pid: start time}`` that still run (a zombie has ended)."""
    out = []
    for pid, started in procs.items():
        st = stat(pid)
        if st is not None and st[2] == started and st[0] != "Z":
            out.append(pid)
    return out


def wait_until(condition, timeout, step=0.05):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(step)
    return condition()


def wait_for_workers(proc, n=2, timeout=60):
    """The descendants of ``proc`` once it has ``n`` children (its pool is up)."""
    assert wait_until(lambda: proc.poll() is not None or len(children(proc.pid)) >= n, timeout), \
        "the workers never started"
    assert proc.poll() is None, proc.communicate()
    return descendants(proc.pid)


def debris(folder):
    """Names below ``folder`` that a run must not leave behind (locks, temporaries)."""
    return sorted(str(p.relative_to(folder)) for p in Path(folder).rglob(".*") if DEBRIS.search(p.name))


def error_lines(stderr, prog):
    return [ln for ln in stderr.replace("\r", "\n").splitlines() if ln.startswith(f"{prog}:")]


def dead_pid():
    """The pid of a process that has ended."""
    p = subprocess.Popen(["true"])
    p.wait()
    return p.pid


def run(main, args, cwd):
    """``(code, stdout, stderr)`` of a command run in ``cwd`` (in this process)."""
    old = os.getcwd()
    os.chdir(cwd)
    try:
        return run_main(main, ["-q", *args])
    finally:
        os.chdir(old)


def refused(main, args, cwd, *words):
    """The command exits 2 with one line holding ``words`` and changes nothing in ``cwd``."""
    before = snapshot(cwd)
    code, out, err = run(main, args, cwd)
    prog = main.__module__.split(".")[0]  # pagenum.cli.main -> pagenum
    lines = error_lines(err, prog)
    assert code == 2 and len(lines) == 1, (code, out, err)
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert len(lines[0]) <= 300 and ".tmp" not in lines[0]
    assert snapshot(cwd) == before
    return lines[0]
