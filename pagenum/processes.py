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
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
import weakref

WATCH_INTERVAL = 0.5  # seconds between two looks of a worker at its parent
PR_SET_PDEATHSIG = 1
_POOLS = weakref.WeakSet()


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
    _die_with_parent(parent, kernel)
    if initializer is not None:
        initializer(*initargs)


def new_pool(workers: int, initializer=None, initargs=()):
    """A process pool of ``workers`` whose workers watch this process (module docstring)."""
    from concurrent.futures import ProcessPoolExecutor

    pool = ProcessPoolExecutor(max_workers=workers, initializer=_worker_start,
                               initargs=(os.getpid(), threading.current_thread() is threading.main_thread(),
                                         initializer, tuple(initargs)))
    _POOLS.add(pool)
    return pool


def stop(pool, grace=1.0):
    """Cancel the pending work of ``pool`` and end its workers now."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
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
    _POOLS.discard(pool)


@contextlib.contextmanager
def worker_pool(workers: int, initializer=None, initargs=()):
    """A :func:`new_pool`, shut down on leaving the block: waiting for its work
    when the block ends normally, :func:`stop` on any exception."""
    pool = new_pool(workers, initializer, initargs)
    try:
        yield pool
    except BaseException:
        stop(pool)
        raise
    pool.shutdown(wait=True)
    _POOLS.discard(pool)


def stop_all():
    """:func:`stop` every pool of this process still alive."""
    for pool in list(_POOLS):
        stop(pool)
