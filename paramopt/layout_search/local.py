"""Deprecated (one release): the anytime local search's own entry point and result type.

``local_search(boundary, settings, p_max=, max_solves=, max_seconds=, ...)``
is now ``search(boundary, p_max, method="local", budget=Budget(solves=,
seconds=), execution=Execution(workers=, executor=),
options=SearchOptions(order=, batch=, ...))``, and ``LocalSearchResult`` is
the one :class:`~paramopt.layout_search.result.SearchResult`; the walk itself
is :mod:`paramopt.layout_search.local_walk`.
"""
from __future__ import annotations

import warnings

from ..deprecation import PagDeprecationWarning
from ..solver.problem import Problem
from .legacy import deprecated, old_budget
from .options import Execution, SearchOptions
from .result import SearchResult
from .search import search


def local_search(boundary, settings=None, *, p_max=None, corners="geometry", max_solves=None, max_seconds=None,
                 order="parent", batch=8, start_cells=2, start_limit=5000, workers=None, executor=None,
                 bound=None, pag_bound=None, progress=False, tie_rtol=1e-9, **overrides) -> SearchResult:
    """Deprecated: ``search(boundary, p_max, method="local", budget=Budget(solves=max_solves,
    seconds=max_seconds), execution=Execution(workers, executor), options=SearchOptions(...))``."""
    deprecated("local_search()")
    options = SearchOptions(corners=corners, order=order, batch=batch, start_cells=start_cells,
                            start_limit=start_limit, bound=bound, pag_bound=pag_bound, tie_rtol=tie_rtol)
    return search(Problem.of(boundary, settings, **overrides), p_max, method="local",
                  execution=Execution(workers=workers, executor=executor),
                  budget=old_budget(max_solves=max_solves, max_seconds=max_seconds), progress=progress,
                  options=options)


def __getattr__(name):
    if name == "LocalSearchResult":
        warnings.warn("paramopt.layout_search.local.LocalSearchResult is deprecated: the local search gives "
                      "the one paramopt.SearchResult", PagDeprecationWarning, stacklevel=2)
        return SearchResult
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
