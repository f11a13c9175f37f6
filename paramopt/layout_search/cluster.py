"""Where a search runs: in-process, a process pool, any Executor, or a dask.distributed cluster.

:func:`executor_for` is the one place that makes (and closes) what runs the
tasks of a search, for an :class:`~paramopt.layout_search.options.Execution`,
and that puts OpenBLAS on one thread while the work runs in this process;
:func:`progress_bar` is the one maker of the search's progress bars.

``scheduler``: the address of a running ``dask scheduler``
(``tcp://host:8786``) or a ``distributed.Client``; its workers must have the
same ``pagtoolkit`` installed (the tasks are the functions of
:mod:`paramopt.layout_search.shards`, sent by name).  An address where no
dask scheduler answers within :data:`CONNECT_TIMEOUT` seconds (the TCP
connection, the dask handshake, the Client and its first request each bounded,
so a server that accepts and never answers does not hang the run) is a
one-line :class:`~paramopt.errors.SearchError` of at most 200 characters that
names the cause: nothing listens (connection refused), no answer, or a reply
that is not dask's protocol (at most 60 characters of any detail quoted).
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


def _cut(text, n=60) -> str:
    """``text`` on one line, at most about ``n`` characters."""
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[:n - 3] + "..."


def _detail(exc) -> str:
    """An exception's kind and (cut) detail, for a message."""
    return _cut(f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__)


def _listens(address, host, port, timeout):
    """A plain TCP connection to ``host:port``, or a SearchError naming why none is made."""
    import socket

    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except ConnectionRefusedError:
        raise SearchError(f"scheduler {address}: no scheduler listens there (connection refused); start one "
                          "with 'dask scheduler'") from None
    except TimeoutError:
        raise SearchError(f"scheduler {address}: the TCP connection was not accepted within {timeout} s (host "
                          "down, or a firewall drops it?)") from None
    except OSError as exc:  # no such host, network unreachable, ...
        raise SearchError(f"scheduler {address}: cannot connect ({_cut(exc.strerror or exc)})") from None
    except UnicodeError:  # a label of more than 63 characters
        raise SearchError(f"scheduler {address}: cannot connect ({_cut(host, 30)} is no host name)") from None


def reachable(address, timeout):
    """A TCP connection and a dask handshake with ``address`` (no Client yet, so a failure
    costs at most ``timeout`` seconds each and leaves nothing behind), or a SearchError
    naming the cause: nothing listens, no answer, or an answer that is not dask's."""
    import asyncio

    from distributed.comm import connect as handshake
    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port

    where = _cut(address, 60)
    try:
        protocol, loc = parse_address(address)  # tcp:// if no protocol is written
        host_port = parse_host_port(loc) if protocol in ("tcp", "tls") else None
        if host_port is not None and not 0 < host_port[1] < 65536:
            raise ValueError(f"port {host_port[1]} is not in 1..65535")
    except (ValueError, TypeError) as exc:
        raise SearchError(f"scheduler {where!r}: not an address ({_cut(exc)}); write tcp://HOST:PORT, "
                          "e.g. tcp://127.0.0.1:8786") from None

    async def hello():  # distributed bounds the TCP connect, not the handshake's read: bound both together
        comm = await asyncio.wait_for(handshake(address, timeout=timeout), timeout)
        await comm.close()

    try:
        asyncio.get_running_loop()
        return  # inside an event loop (Jupyter): the Client's own timeout applies
    except RuntimeError:
        pass
    if host_port is not None:
        _listens(where, *host_port, timeout)
    try:
        asyncio.run(hello())
    except TimeoutError:  # asyncio.TimeoutError is TimeoutError since Python 3.11
        raise SearchError(f"scheduler {where}: it accepts the connection but does not answer dask's handshake "
                          f"within {timeout} s (is it a dask scheduler?)") from None
    except Exception as exc:  # noqa: BLE001 - whatever answers is not dask (junk bytes, HTTP, a closed stream)
        if host_port is None:  # another protocol (inproc, ucx, ...): no TCP connection was made first
            raise SearchError(f"scheduler {where}: cannot connect ({_detail(exc)})") from None
        raise SearchError(f"scheduler {where}: not a dask scheduler ({_not_dask(exc)})") from None


def _not_dask(exc) -> str:
    """Why a reply to the dask handshake is not dask's (junk read as frame lengths asks for exabytes)."""
    if isinstance(exc, MemoryError):
        return "its reply is not dask's protocol: it announces a message of an impossible size"
    if isinstance(exc, OSError):  # distributed's CommClosedError included
        return "it closed the connection without dask's handshake"
    return f"its reply is not dask's protocol: {_detail(exc)}"


def connect(address, timeout=CONNECT_TIMEOUT):
    """A ``distributed.Client`` of the scheduler at ``address``, or a SearchError."""
    if not isinstance(address, str) or not address.strip():
        raise SearchError(f"scheduler {_cut(repr(address))}: give the address of a dask scheduler, e.g. "
                          "tcp://host:8786")
    from distributed import Client

    reachable(address, timeout)
    try:
        return Client(address, timeout=timeout, set_as_default=False)
    except Exception as exc:  # noqa: BLE001 - OSError, TimeoutError: something answers, but no dask scheduler
        raise SearchError(f"scheduler {_cut(address)}: no dask scheduler answered within {timeout} s "
                          f"({_detail(exc)})") from None


def nthreads(client, timeout=CONNECT_TIMEOUT):
    """``client.nthreads()`` (the first request to the scheduler), or a SearchError after ``timeout`` seconds."""
    try:
        return client.nthreads(callback_timeout=timeout)
    except Exception as exc:  # noqa: BLE001 - TimeoutError, OSError, CommClosedError
        where = _cut(getattr(getattr(client, "scheduler", None), "address", "(the client's)"))
        raise SearchError(f"scheduler {where}: no answer to the first request within {timeout} s "
                          f"({_detail(exc)})") from None


@contextlib.contextmanager
def executor_for(execution, tasks=None):
    """``(executor or None for in-process, how many tasks to keep out at once)``
    for an :class:`~paramopt.layout_search.options.Execution`; a pool or client
    made here is closed on exit (Ctrl-C: pending work cancelled; a worker lost:
    :class:`pagenum.processes.WorkerLost`), and in-process OpenBLAS runs on one
    thread meanwhile.  ``tasks``: how many tasks there will be at most, where
    known (the pool starts no more processes)."""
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
    workers = execution.processes if tasks is None else max(1, min(execution.processes, tasks))
    with worker_pool(workers, initializer=worker_init) as pool:  # workers watch this process
        yield pool, WINDOW_PER_WORKER * workers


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
