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
inside ``os.fork``'s hooks it would be lost.  The tools wait for their
results with :func:`wait` and :func:`ordered_map`, which look at the workers
themselves every :data:`POLL` seconds: a lost worker is noticed even if the
executor's own manager thread never reports it.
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
POLL = 0.25  # seconds between two looks of a waiting parent at its workers (wait, ordered_map)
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


def _shut_down(pool):
    with contextlib.suppress(Exception):
        pool.shutdown(wait=False, cancel_futures=True)


def stop(pool, grace=1.0):
    """Cancel the pending work of ``pool`` and end its workers now; their exit codes.  The pool's
    manager thread is waited for too (up to ``grace``): CPython 3.11's exit handler wakes it without a
    lock and can meet its pipe half closed (``OSError: Bad file descriptor`` printed at exit), so the
    thread must be done with its clean-up before the command ends.  ``stop`` itself never blocks for
    more than about three times ``grace``, whatever state the executor is in."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)  # shutdown() forgets it
    shutdown = threading.Thread(target=_shut_down, args=(pool,), name="pagtoolkit-pool-stop", daemon=True)
    shutdown.start()  # in a thread: the executor's lock may be held by its manager, which waits for a worker
    shutdown.join(grace)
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
    shutdown.join(grace)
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


def lost_worker():
    """``(pid, exit code)`` of a worker that has ended while its pool (one of this process's, not shut
    down, or broken: the executor marks a broken pool shut down before it fails the futures) still runs,
    or None.  Workers of a running pool never end on their own."""
    for pool in list(_POOLS):
        if getattr(pool, "_shutdown_thread", False) and not getattr(pool, "_broken", False):
            continue
        for proc in list((getattr(pool, "_processes", None) or {}).values()):
            with contextlib.suppress(Exception):
                if proc.exitcode is not None:
                    return proc.pid, proc.exitcode
    return None


def wait(fs, timeout=None, return_when="FIRST_COMPLETED"):
    """:func:`concurrent.futures.wait` (FIRST_COMPLETED or ALL_COMPLETED), which also looks at the workers
    every :data:`POLL` seconds and raises ``BrokenProcessPool`` (:func:`worker_pool` makes it
    :class:`WorkerLost`) once one of them has ended, whether or not the executor has noticed."""
    from concurrent import futures
    from concurrent.futures.process import BrokenProcessPool

    if return_when not in (futures.FIRST_COMPLETED, futures.ALL_COMPLETED):
        raise ValueError(f"return_when={return_when!r}: FIRST_COMPLETED or ALL_COMPLETED")
    deadline = None if timeout is None else time.monotonic() + timeout
    while True:
        step = POLL if deadline is None else max(0.0, min(POLL, deadline - time.monotonic()))
        done, pending = futures.wait(fs, step, return_when)
        if not pending or (done and return_when == futures.FIRST_COMPLETED):
            return done, pending
        lost = lost_worker()
        if lost is not None:
            raise BrokenProcessPool(f"worker {lost[0]} ended with exit code {lost[1]}")
        if deadline is not None and time.monotonic() >= deadline:
            return done, pending


def _run_chunk(fn, chunk):
    return [fn(item) for item in chunk]


def ordered_map(pool, fn, items, chunksize=1):
    """``pool.map(fn, items, chunksize=chunksize)``: the results in order, each waited for with
    :func:`wait` (a lost worker is raised, never waited for); the pending chunks are cancelled if the
    consumer stops early."""
    items = list(items)
    futures = [pool.submit(_run_chunk, fn, items[i:i + chunksize]) for i in range(0, len(items), chunksize)]
    try:
        for future in futures:
            wait([future])
            yield from future.result()
    finally:
        for future in futures:
            future.cancel()


def stop_all():
    """:func:`stop` every pool of this process still alive."""
    for pool in list(_POOLS):
        stop(pool)


def stuck_threads(grace=1.0):
    """The threads that are not daemons (but the calling one) still alive after ``grace`` seconds: a
    pool's manager thread stuck in its clean-up, which the interpreter's exit would wait for forever."""
    deadline = time.monotonic() + grace
    others = [t for t in threading.enumerate() if t is not threading.current_thread() and not t.daemon]
    for thread in others:
        thread.join(max(0.0, deadline - time.monotonic()))
    return [t for t in others if t.is_alive()]


def exit_if_stuck(code, grace=1.0):
    """At the end of a command: if :func:`stuck_threads` finds one after ``grace`` seconds, flush the
    standard streams and end the process with ``code`` now (``os._exit``).  Otherwise return."""
    if stuck_threads(grace):
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(Exception):
                stream.flush()
        os._exit(code)
