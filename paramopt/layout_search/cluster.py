"""Where a search runs: in-process, a process pool, any Executor, or a dask.distributed cluster.

:func:`executor_for` is the one place that makes (and closes) what runs the
tasks of a search, for an :class:`~paramopt.layout_search.options.Execution`,
and that puts OpenBLAS on one thread while the work runs in this process;
:func:`progress_bar` is the one maker of the search's progress bars.

``scheduler``: the address of a running ``dask scheduler``
(``tcp://host:8786``) or a ``distributed.Client``; its workers must have the
same ``pagtoolkit`` installed (the tasks are the functions of
:mod:`paramopt.layout_search.shards`, sent by name).  An address that does not
answer within :data:`CONNECT_TIMEOUT` seconds (the TCP connection, the dask
handshake, the Client and its first request each bounded, so a server that
accepts and never answers does not hang the run) is a one-line
:class:`~paramopt.errors.SearchError`.
"""
from __future__ import annotations

import contextlib
from typing import NamedTuple

from tqdm import tqdm

from pagenum.processes import worker_pool

from ..errors import SearchError
from ..solver.blas import single_threaded
from .dispatch import worker_init

CONNECT_TIMEOUT = 3  # seconds
WINDOW_PER_WORKER = 4  # tasks out at once per worker thread (the rest wait in the parent as units)


def reachable(address, timeout):
    """A dask handshake with ``address`` (no Client yet, so a failure costs
    ``timeout`` seconds and leaves nothing behind), or a SearchError."""
    import asyncio

    from distributed.comm import connect as handshake
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port

    try:
        protocol, loc = parse_address(address)  # tcp:// if no protocol is written
        if protocol in ("tcp", "tls"):
            parse_host_port(loc)
    except (ValueError, TypeError) as exc:
        raise SearchError(f"scheduler {address!r}: not an address ({exc}); write tcp://HOST:PORT, e.g. "
                          "tcp://127.0.0.1:8786") from None

    async def hello():  # distributed bounds the TCP connect, not the handshake's read: bound both together
        comm = await asyncio.wait_for(handshake(address, timeout=timeout), timeout)
        await comm.close()

    try:
        asyncio.get_running_loop()
        return  # inside an event loop (Jupyter): the Client's own timeout applies
    except RuntimeError:
        pass
    try:
        asyncio.run(hello())
    except Exception as exc:  # OSError, TimeoutError, or whatever answers is not dask
        why = str(exc).splitlines()[0][:120] if str(exc) else "it accepts the connection but does not answer"
        raise SearchError(f"scheduler {address}: no dask scheduler answers there within {timeout} s ({why}); start "
                          "one with 'dask scheduler' and workers with 'dask worker tcp://HOST:8786'") from None


def connect(address, timeout=CONNECT_TIMEOUT):
    """A ``distributed.Client`` of the scheduler at ``address``, or a SearchError."""
    if not isinstance(address, str) or not address.strip():
        raise SearchError(f"scheduler {address!r}: give the address of a dask scheduler, e.g. tcp://host:8786")
    from distributed import Client

    reachable(address, timeout)
    try:
        return Client(address, timeout=timeout, set_as_default=False)
    except Exception as exc:  # OSError, TimeoutError: something answers, but no dask scheduler
        why = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise SearchError(f"scheduler {address}: no dask scheduler answered within {timeout} s ({why})") from None


def nthreads(client, timeout=CONNECT_TIMEOUT):
    """``client.nthreads()`` (the first request to the scheduler), or a SearchError after ``timeout`` seconds."""
    try:
        return client.nthreads(callback_timeout=timeout)
    except Exception as exc:  # TimeoutError, OSError, CommClosedError
        why = str(exc).splitlines()[0][:120] if str(exc) else type(exc).__name__
        where = getattr(getattr(client, "scheduler", None), "address", "(the client's)")
        raise SearchError(f"scheduler {where}: no answer to the first request within {timeout} s ({why})") from None


@contextlib.contextmanager
def executor_for(execution):
    """``(executor or None for in-process, how many tasks to keep out at once)``
    for an :class:`~paramopt.layout_search.options.Execution`; a pool or client
    made here is closed on exit (Ctrl-C: pending work cancelled), and in-process
    OpenBLAS runs on one thread meanwhile."""
    scheduler, executor = execution.scheduler, execution.executor
    if scheduler is not None:
        own = isinstance(scheduler, str)
        client = connect(scheduler) if own else scheduler
        try:
            threads = sum(nthreads(client).values()) or 1
            yield client.get_executor(), WINDOW_PER_WORKER * threads
        finally:
            if own:
                client.close()
        return
    if executor is not None:
        yield executor, WINDOW_PER_WORKER * execution.processes
        return
    if execution.processes <= 1:
        with single_threaded():
            yield None, 1
        return
    with worker_pool(execution.processes, initializer=worker_init) as pool:  # workers watch this process
        yield pool, WINDOW_PER_WORKER * execution.processes


class Run(NamedTuple):
    """What a method's run is given besides the problem and the plan: the executor of
    :func:`executor_for` (None: in-process) and its window, whether bars show, and when the search started."""

    executor: object
    window: int
    progress: bool
    started: float


def progress_bar(progress, desc, total=None, unit=" PAG"):
    """A tqdm bar of the search (shown only with ``progress``, removed when done)."""
    return tqdm(desc=desc, total=total, disable=not progress, unit=unit, leave=False)
