"""Solving a stream of candidates in fixed groups over any executor, with results by index.

Groups of ``size`` consecutive candidates go out as they fill, one task
each (:func:`run_group` calls :func:`paramopt.solver.solve.solve_group`), to
a :class:`concurrent.futures.Executor` (a process pool, or
``dask.distributed.Client.get_executor()``), or are solved in-process; the
results are collected by candidate index, so neither the executor nor the
timing of the workers changes the result.  Worker processes run OpenBLAS on
one thread (the solves' small dense systems run 5–50 times slower threaded on
a busy machine) and ignore Ctrl-C (the parent cancels).
"""
from __future__ import annotations

import os
import signal
from concurrent.futures import FIRST_COMPLETED

from pagenum.processes import wait  # notices a lost worker itself

from ..solver.blas import blas_threads
from ..solver.solve import solve_group

_PINNED = {}  # pid -> True once this process runs BLAS on one thread


def worker_init():
    """Initializer of the default process pool."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent cancels on Ctrl-C
    blas_threads(1)


def pin_blas_once():
    """BLAS on one thread in this worker process (also a dask worker's): once per process."""
    if not _PINNED.get(os.getpid()):
        _PINNED[os.getpid()] = True
        blas_threads(1)


def run_group(problem, items, screen_only=False, worker=True):
    """One task: ``[(index, pag), ...]`` -> ``[(index, Solution), ...]``."""
    if worker:
        pin_blas_once()
    solutions = solve_group(problem, [pag for _, pag in items], screen_only)
    return [(i, s) for (i, _), s in zip(items, solutions)]


def dispatch(executor, size, items, problem, screen_only, bar):
    """Solve ``(index, pag)`` items, groups of ``size`` submitted as they
    fill; ``{index: Solution}``.  ``bar`` is updated per finished group."""
    out, futures, group = {}, [], []

    def flush():
        if executor is None:
            res = run_group(problem, group, screen_only, worker=False)
            out.update(res)
            bar.update(len(res))
        else:
            futures.append(executor.submit(run_group, problem, list(group), screen_only))
        group.clear()

    def collect(block):
        nonlocal futures
        done, pending = wait(futures, timeout=None if block else 0, return_when=FIRST_COMPLETED)
        for f in done:
            res = f.result()
            out.update(res)
            bar.update(len(res))
        futures = list(pending)

    try:
        for item in items:
            group.append(item)
            if len(group) == size:
                flush()
                if futures:
                    collect(False)
        if group:
            flush()
        while futures:
            collect(True)
    except BaseException:
        for f in futures:
            f.cancel()
        raise
    return out
