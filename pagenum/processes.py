"""Worker processes that never outlive their parent.

:func:`worker_pool` is the one way the tools start a
:class:`concurrent.futures.ProcessPoolExecutor`.  The pool is shut down on
every exit path: normally it waits for its work; on an exception (Ctrl-C,
SIGTERM, SIGHUP, an error, a generator closed early) the pending work is
cancelled and the running workers are terminated (killed if they do not
stop within a second).  Each worker ignores SIGINT (the parent handles it),
takes SIGTERM/SIGHUP with the default action, and watches its parent: on
Linux the kernel kills it when the parent dies (``prctl(PR_SET_PDEATHSIG)``),
and everywhere a watchdog thread ends it once its parent is gone, so even a
SIGKILLed parent leaves no orphan.  :func:`stop_all` ends the pools still
alive (the end of a command, :func:`pagenum.cli.run.run_cli`).

A pool has at most :data:`MAX_WORKERS` processes (and no more than its
``tasks``, where the caller knows them).  A worker that ends abruptly (SIGKILL
of the out-of-memory killer, SIGTERM, a crash) stops the whole pool and is one
:class:`WorkerLost` naming how it ended.  A signal that comes while a worker
is forked is held (:func:`hold`) and raised once the fork is done: raised
inside ``os.fork``'s hooks it would be lost.
"""
from __future__ import annotations

import contextlib
import functools
import os
import signal
import sys
import threading
import time
import weakref

from .errors import PagError, UsageError

MAX_WORKERS = 256  # worker processes of one pool, even with --workers-unsafe (each is a Python process)
WATCH_INTERVAL = 0.5  # seconds between two looks of a worker at its parent
PR_SET_PDEATHSIG = 1
_POOLS = weakref.WeakSet()
_FORKING = []  # the thread forking a worker now (at most one entry)
_HELD = []  # the exception of a signal that came during that fork


class WorkerLost(PagError):
    """A worker process ended abruptly (killed by a signal, e.g. the out-of-memory killer, or crashed)."""


def hold(exc) -> bool:
    """Keep ``exc`` (a signal's) to be raised once the worker being forked by this thread is started;
    False if no fork is under way (then raise it now)."""
    if _FORKING and _FORKING[0] == threading.get_ident():
        _HELD[:] = [exc]
        return True
    return False


def _die_with_parent(parent: int, kernel: bool):
    if kernel and sys.platform.startswith("linux"):  # only for a fork from the main thread (the signal
        # comes when the forking *thread* ends)
        with contextlib.suppress(Exception):
            import ctypes

            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if os.getppid() != parent:  # the parent died before the line above
        os._exit(1)

    def watch():
        while os.getppid() == parent:
            time.sleep(WATCH_INTERVAL)
        os._exit(1)

    threading.Thread(target=watch, name="pagtoolkit-parent-watch", daemon=True).start()


def _worker_start(parent, kernel, initializer, initargs):
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), signal.SIG_DFL)
    held, _FORKING[:], _HELD[:] = _HELD[:], [], []  # a SIGTERM/SIGHUP held since the fork ends this worker
    if held and getattr(held[0], "signum", None):
        os._exit(128 + held[0].signum)
    _die_with_parent(parent, kernel)
    if initializer is not None:
        initializer(*initargs)


@functools.cache
def _pool_type():
    from concurrent.futures import ProcessPoolExecutor

    class WorkerPool(ProcessPoolExecutor):
        """A ProcessPoolExecutor whose forks hold the signals that come meanwhile (:func:`hold`)."""

        def _spawn_process(self):
            _FORKING[:] = [threading.get_ident()]
            try:
                super()._spawn_process()
            finally:
                _FORKING.clear()
                held, _HELD[:] = _HELD[:], []
                if held:
                    raise held[0]

    return WorkerPool


def new_pool(workers: int, initializer=None, initargs=(), tasks=None):
    """A process pool of ``workers`` (at most ``tasks`` and :data:`MAX_WORKERS`) whose workers
    watch this process (module docstring)."""
    if workers > MAX_WORKERS:
        raise UsageError(f"{workers} worker processes: at most {MAX_WORKERS}, the hard limit of one pool")
    if tasks is not None:
        workers = max(1, min(workers, tasks))
    pool = _pool_type()(max_workers=workers, initializer=_worker_start,
                        initargs=(os.getpid(), threading.current_thread() is threading.main_thread(),
                                  initializer, tuple(initargs)))
    _POOLS.add(pool)
    return pool


def stop(pool, grace=1.0):
    """Cancel the pending work of ``pool`` and end its workers now; their exit codes.  The pool's
    manager thread is waited for too (up to ``grace``): CPython 3.11's exit handler wakes it without a
    lock and can meet its pipe half closed (``OSError: Bad file descriptor`` printed at exit), so the
    thread must be done with its clean-up before the command ends."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)  # shutdown() forgets it
    with contextlib.suppress(Exception):
        pool.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        with contextlib.suppress(Exception):
            p.terminate()
    deadline = time.monotonic() + grace
    for p in procs:
        with contextlib.suppress(Exception):
            p.join(max(0.0, deadline - time.monotonic()))
            if p.is_alive():
                p.kill()
                p.join(grace)
    if manager is not None and manager is not threading.current_thread():
        manager.join(grace)
    _POOLS.discard(pool)
    return [p.exitcode for p in procs]


def _how(codes) -> str:
    """How the first worker that ended abruptly ended, told from the exit codes of all (the pool
    terminates the others with SIGTERM)."""
    signals = [-c for c in codes if c is not None and c < 0]
    exits = [c for c in codes if c is not None and c > 0]
    if signal.SIGKILL in signals:
        return "killed by SIGKILL, perhaps by the out-of-memory killer"
    for s in signals:
        if s != signal.SIGTERM:
            with contextlib.suppress(ValueError):
                return f"killed by {signal.Signals(s).name}"
    if exits:
        return f"exit code {exits[0]}"
    return "killed by SIGTERM" if signals else "killed by a signal, perhaps by the out-of-memory killer"


@contextlib.contextmanager
def worker_pool(workers: int, initializer=None, initargs=(), tasks=None):
    """A :func:`new_pool`, shut down on leaving the block: waiting for its work
    when the block ends normally, :func:`stop` on any exception (a worker lost: :class:`WorkerLost`)."""
    from concurrent.futures.process import BrokenProcessPool

    pool = new_pool(workers, initializer, initargs, tasks)
    try:
        yield pool
    except BrokenProcessPool:
        how = _how(stop(pool))
        raise WorkerLost(f"a worker process ended abruptly ({how}); the other workers were stopped") from None
    except BaseException:
        stop(pool)
        raise
    pool.shutdown(wait=True)
    _POOLS.discard(pool)


def stop_all():
    """:func:`stop` every pool of this process still alive."""
    for pool in list(_POOLS):
        stop(pool)
