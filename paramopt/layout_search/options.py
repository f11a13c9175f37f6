"""What a search is given besides the boundary, ``p_max`` and the method, as three frozen values.

* :class:`Execution`: *where* it runs (this process, a process pool, any
  Executor, a dask cluster; the full search split by generator prefixes);
* :class:`Budget`: how much a method that is not exhaustive may spend (the
  local search's solves or seconds; screening's K, the PAGs that run
  Gauss–Newton (6), §3.3);
* :class:`SearchOptions`: how the candidates are chosen (the corner pattern
  of condition (2), a catalog instead of generator G, the authors' ids, the
  tie tolerance of the choice, the size of a solve task, the local search's
  walk).

Each value checks its own fields once, when it is made (one-line
:class:`~paramopt.errors.SearchError`); which of them combine with which
method is :func:`paramopt.layout_search.plan.plan`'s.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields
from numbers import Real

from ..errors import SearchError

METHODS = ("exhaustive", "prune", "screen", "local")
EXACT = {"exhaustive": True, "prune": True, "screen": False, "local": False}
"""Exact: the result is the exhaustive search's choice (bit for bit)."""


def _whole(value, low) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= low


@dataclass(frozen=True)
class Execution:
    """Where a search runs; the default is a process pool of one worker per core.

    ``workers``: processes of the default pool (1: in this process; None: one
    per core); with ``executor``, how many tasks it runs at once.
    ``executor``: any :class:`concurrent.futures.Executor` instead of the pool
    (e.g. ``distributed.Client.get_executor()``), never shut down by the search.
    ``scheduler``: the address of a running ``dask scheduler``
    (``tcp://host:8786``) or a ``distributed.Client``: the tasks run on its
    workers (:mod:`paramopt.layout_search.cluster`).
    ``shards``: split the exhaustive search by generator prefixes, so no
    process holds the catalog (:mod:`paramopt.layout_search.shards`); a
    scheduler implies it for ``method="exhaustive"``.
    The result does not depend on any of them.
    """

    workers: int | None = None
    executor: object = None
    scheduler: object = None
    shards: bool = False

    def __post_init__(self):
        if self.workers is not None and not _whole(self.workers, 1):
            raise SearchError(f"Execution(workers={self.workers!r}): the number of worker processes is a whole "
                              "number >= 1 (None: one per core)")
        if not isinstance(self.shards, bool):
            raise SearchError(f"Execution(shards={self.shards!r}): True or False")
        if self.executor is not None and not callable(getattr(self.executor, "submit", None)):
            raise SearchError(f"Execution(executor={self.executor!r}): a concurrent.futures.Executor (with submit)")
        if self.scheduler is not None and not isinstance(self.scheduler, str) \
                and not callable(getattr(self.scheduler, "get_executor", None)):
            raise SearchError(f"Execution(scheduler={self.scheduler!r}): the address of a dask scheduler "
                              "(tcp://host:8786) or a distributed.Client")

    @property
    def processes(self) -> int:
        """The workers of the default pool (or the executor's tasks at once): ``workers``, else the cores."""
        return self.workers or os.cpu_count() or 1

    @property
    def split(self) -> bool:
        """The work split into tasks by generator prefixes (``shards``) or sent to a dask cluster."""
        return self.shards or self.scheduler is not None


@dataclass(frozen=True)
class Budget:
    """How much a search may spend: ``solves`` (full solves: structure §3.1,
    linear start (5), Gauss–Newton on (6) and the certificate) and/or
    ``seconds`` (wall clock).  The local search stops at whichever comes
    first; screening is ``Budget(solves=K)``: Gauss–Newton on the K PAGs with
    the lowest linear start only."""

    solves: int | None = None
    seconds: float | None = None

    def __post_init__(self):
        if self.solves is None and self.seconds is None:
            raise SearchError("Budget: give solves= (a number of solves) or seconds= (a time), or both")
        if self.solves is not None and not _whole(self.solves, 1):
            raise SearchError(f"Budget(solves={self.solves!r}): the number of solves is a whole number >= 1")
        if self.seconds is not None and (not isinstance(self.seconds, Real) or isinstance(self.seconds, bool)
                                         or not math.isfinite(self.seconds) or not self.seconds > 0):
            raise SearchError(f"Budget(seconds={self.seconds!r}): a number of seconds > 0")


@dataclass(frozen=True)
class SearchOptions:
    """How a search chooses and solves its candidates.

    ``corners``: the corner pattern of condition (2): ``"geometry"`` (the
    boundary's angles), ``"groups"`` (the authors' ``corner_groups``) or a
    pattern (an N/C string or b flags, True = non-convex); it selects which
    PAGs are valid, so it belongs to the search (a solve never reads it).
    ``catalog``: None (generator G) or JSONL catalog path(s) written by
    ``pagenum catalog`` (not with the local search or a split search).
    ``authors``: False skips the authors' ids (b <= 10).
    ``tie_rtol``: (6) values within this relative tolerance tie; ties go to
    the smaller ``(p, id)`` (§3's choice).
    ``group``: PAGs per solve task (None: 16, the local search 4).

    The local search's walk (:mod:`paramopt.layout_search.local_walk`): ``order``
    ("parent" or "bound"), ``batch`` (PAGs solved per round), ``start_cells``
    and ``start_limit`` (its start), ``bound`` (``f(problem, p)``, a proven
    lower bound of (6) for every PAG with p patches) and ``pag_bound``
    (``f(problem, pag)``); default both from :mod:`paramopt.solver.bounds`.
    """

    corners: object = "geometry"
    catalog: object = None
    authors: bool = True
    tie_rtol: float = 1e-9
    group: int | None = None
    order: str = "parent"
    batch: int = 8
    start_cells: int = 2
    start_limit: int = 5000
    bound: object = None
    pag_bound: object = None

    LOCAL = ("order", "batch", "start_cells", "start_limit", "bound", "pag_bound")
    """The fields only the local search reads."""

    def __post_init__(self):
        if not isinstance(self.authors, bool):
            raise SearchError(f"SearchOptions(authors={self.authors!r}): True or False")
        if not isinstance(self.tie_rtol, Real) or not math.isfinite(self.tie_rtol) or self.tie_rtol < 0:
            raise SearchError(f"SearchOptions(tie_rtol={self.tie_rtol!r}): a finite number >= 0")
        if self.order not in ("parent", "bound"):
            raise SearchError(f"SearchOptions(order={self.order!r}): 'parent' (next to the best layouts first) "
                              "or 'bound' (the smallest lower bound first)")
        for name, low in (("group", 1), ("batch", 1), ("start_cells", 1), ("start_limit", 0)):
            value = getattr(self, name)
            if not (value is None and name == "group") and not _whole(value, low):
                raise SearchError(f"SearchOptions({name}={value!r}): a whole number >= {low}")
        for name in ("bound", "pag_bound"):
            if getattr(self, name) is not None and not callable(getattr(self, name)):
                raise SearchError(f"SearchOptions({name}=...): a function f(problem, {'p' if name == 'bound' else 'pag'})")

    def local_fields_set(self) -> list:
        """The local search's fields given other values than the defaults."""
        default = {f.name: f.default for f in fields(self)}
        return [name for name in self.LOCAL if getattr(self, name) != default[name]]
