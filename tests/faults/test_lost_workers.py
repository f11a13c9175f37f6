"""The parent watches its workers itself: a worker that has ended is raised at once by
:func:`pagenum.processes.wait` and :func:`~pagenum.processes.ordered_map`, even where the executor's
manager thread never reports it (the fake pools below stand for that executor), and a command never
hangs on its way out when a thread that is not a daemon is left running
(:func:`~pagenum.processes.exit_if_stuck`)."""
import os
import subprocess
import sys
import threading
from concurrent.futures import Future
from concurrent.futures.process import BrokenProcessPool

import pytest

from pagenum import processes

from .procs import AS_FROM_A_TERMINAL


class _Worker:
    def __init__(self, exitcode):
        self.pid, self.exitcode = 12345, exitcode


class _SilentPool:
    """A pool as :func:`lost_worker` sees it, whose manager thread reports nothing."""

    def __init__(self, exitcode, shut_down=False, broken=False):
        self._processes = {12345: _Worker(exitcode)}
        self._shutdown_thread, self._broken = shut_down or broken, broken and "a child process terminated"


def within(seconds, call):
    """What ``call()`` returned or raised (as ``("raised", exc)``), run in a daemon thread that must end
    within ``seconds``: a regression that waits forever fails the test instead of hanging the run."""
    out = []

    def run():
        try:
            out.append(("returned", call()))
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            out.append(("raised", exc))

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    thread.join(seconds)
    assert out, f"still waiting after {seconds} s"
    return out[0]


@pytest.fixture
def silent_pool():
    made = []

    def make(exitcode, shut_down=False, broken=False):
        pool = _SilentPool(exitcode, shut_down, broken)
        processes._POOLS.add(pool)
        made.append(pool)
        return pool

    yield make
    for pool in made:
        processes._POOLS.discard(pool)


def test_wait_raises_a_worker_that_ended_unreported(silent_pool):
    silent_pool(-9)
    how, exc = within(3 * processes.POLL + 1, lambda: processes.wait([Future()], timeout=10))
    assert how == "raised" and isinstance(exc, BrokenProcessPool) and "exit code -9" in str(exc), exc


def test_a_pool_marked_broken_whose_futures_were_never_failed_is_raised(silent_pool):
    """The executor marks a broken pool shut down first, then fails its futures: stuck between the two."""
    silent_pool(-9, broken=True)
    how, exc = within(3 * processes.POLL + 1, lambda: processes.wait([Future()], timeout=10))
    assert how == "raised" and isinstance(exc, BrokenProcessPool), exc


def test_wait_without_timeout_raises_too(silent_pool):
    silent_pool(1)
    how, exc = within(5, lambda: processes.wait([Future()]))
    assert how == "raised" and isinstance(exc, BrokenProcessPool), exc


def test_ordered_map_raises_a_worker_that_ended_unreported(silent_pool):
    class Executor:
        def submit(self, fn, *args):
            return Future()  # never done: the work of a dead worker

    silent_pool(-15)
    how, exc = within(5, lambda: list(processes.ordered_map(Executor(), abs, range(5))))
    assert how == "raised" and isinstance(exc, BrokenProcessPool), exc


def test_live_workers_and_a_pool_shut_down_are_left_alone(silent_pool):
    silent_pool(None)  # running
    silent_pool(0, shut_down=True)  # its workers end because it was shut down
    done, pending = processes.wait([Future()], timeout=0.6)
    assert (done, len(pending)) == (set(), 1)


def test_wait_returns_as_concurrent_futures_does():
    finished = Future()
    finished.set_result(1)
    open_ = Future()
    assert processes.wait([finished, open_]) == ({finished}, {open_})
    assert processes.wait([finished, open_], timeout=0.3, return_when="ALL_COMPLETED") == ({finished}, {open_})
    with pytest.raises(ValueError, match="FIRST_COMPLETED or ALL_COMPLETED"):
        processes.wait([finished], return_when="FIRST_EXCEPTION")


@pytest.mark.parametrize("chunksize", [1, 3, 7, 20])
def test_ordered_map_is_the_map_in_order(chunksize):
    items = list(range(-10, 10))
    with processes.worker_pool(2) as pool:
        assert list(processes.ordered_map(pool, abs, items, chunksize)) == [abs(i) for i in items]


def test_ordered_map_of_a_worker_that_exits_is_a_worker_lost():
    with pytest.raises(processes.WorkerLost, match=r"exit code 7"):
        with processes.worker_pool(2) as pool:
            list(processes.ordered_map(pool, os._exit, [7, 7, 7]))
    assert not processes._POOLS


STUCK = AS_FROM_A_TERMINAL + """
import sys, threading
threading.Thread(target=threading.Event().wait, name="stuck").start()  # not a daemon: exit would wait for it
"""


def _run(code, timeout=30):
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=timeout)
    return proc.returncode, proc.stdout, proc.stderr


def test_exit_if_stuck_ends_the_process_with_its_code_and_its_output():
    code, out, _ = _run(STUCK + "from pagenum.processes import exit_if_stuck\nprint('written')\n"
                                "exit_if_stuck(5, grace=0.2)\nprint('never')")
    assert (code, out) == (5, "written\n")


def test_exit_if_stuck_returns_when_no_thread_is_left():
    code, out, _ = _run(AS_FROM_A_TERMINAL + "from pagenum.processes import exit_if_stuck\n"
                                             "exit_if_stuck(5, grace=0.2)\nprint('returned')")
    assert (code, out) == (0, "returned\n")


def test_a_command_with_a_thread_left_running_ends_anyway():
    """``python -m pagenum count 8 6`` (argv from the command line) in a process that has a stuck thread."""
    code, out, err = _run(STUCK + "import runpy\nsys.argv = ['pagenum', '-q', 'count', '8', '6']\n"
                                  "runpy.run_module('pagenum', run_name='__main__', alter_sys=True)")
    assert (code, out.split()[-1:]) == (0, ["84"]), err


def test_stop_does_not_wait_for_an_executor_that_holds_its_lock():
    """``pool.shutdown`` can block on the executor's lock while its manager thread waits for a worker:
    ``stop`` goes on ending the workers and returns."""
    class Locked:
        _processes, _executor_manager_thread = {}, None

        def shutdown(self, wait=True, cancel_futures=False):
            threading.Event().wait()  # the lock never comes

    how, codes = within(3, lambda: processes.stop(Locked(), grace=0.2))
    assert (how, codes) == ("returned", [])


A_BUG = """
import runpy, sys
import pagenum.cli.run as run
def bug(args):
    raise RuntimeError('a bug')
run.dispatch = bug
sys.argv = ['pagenum', 'count', '8', '6']
runpy.run_module('pagenum', run_name='__main__', alter_sys=True)
"""


@pytest.mark.parametrize("before", [STUCK, AS_FROM_A_TERMINAL], ids=["a thread left running", "none left"])
def test_a_bug_is_its_traceback_once_and_exit_1(before):
    """With a thread left running the process ends after the traceback (it hung); without, Python's own exit."""
    code, out, err = _run(before + A_BUG)
    assert code == 1 and err.count("Traceback") == 1 and "RuntimeError: a bug" in err, err
