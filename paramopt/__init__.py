"""paramopt: the best multi-patch B-spline parameterization over all layouts (§3).

The subpackages read as the pipeline:

* :mod:`paramopt.geometry`: the boundary (§2.1, §3.1), its corners, the
  common spline space, the resolver from a name or file, the MultiPatch type;
* :mod:`paramopt.solver`: settings, control structure (§3.1), linear start
  (5), Gauss–Newton on (6) (both schemes), the Solution;
* :mod:`paramopt.regularity`: the certificate of det J > 0;
* :mod:`paramopt.layout_search`: the valid layouts solved, the best chosen (:func:`paramopt.search`, one
  entry point with ``method=``, one :class:`SearchResult`);
* :mod:`paramopt.export`: G+Smo XML, VTK, pictures, result.json;
* :mod:`paramopt.paper`: Tables 1 and 2 of the paper;
* :mod:`paramopt.reference`: the independent reference the tests compare with.

It imports :mod:`pagenum`; :mod:`pagenum` never imports it.  The names below
are loaded on first use, so ``import paramopt`` (and ``paramopt --help``)
stays fast.
"""
from __future__ import annotations

import importlib

_EXPORTS = {
    "Boundary": "paramopt.geometry.boundary",
    "SplineSpace": "paramopt.geometry.spline",
    "MultiPatch": "paramopt.geometry.multipatch",
    "load_boundary": "paramopt.geometry.resolve",
    "Weights": "paramopt.solver.settings",
    "Settings": "paramopt.solver.settings",
    "Status": "paramopt.solver.settings",
    "PAPER_WEIGHTS": "paramopt.solver.settings",
    "Problem": "paramopt.solver.problem",
    "Solution": "paramopt.solver.solution",
    "solve": "paramopt.solver.solve",
    "solve_group": "paramopt.solver.solve",
    "certify": "paramopt.regularity",
    "Regularity": "paramopt.regularity",
    "search": "paramopt.layout_search.search",
    "SearchResult": "paramopt.layout_search.result",
    "SearchStatus": "paramopt.layout_search.result",
    "Execution": "paramopt.layout_search.options",
    "Budget": "paramopt.layout_search.options",
    "SearchOptions": "paramopt.layout_search.options",
    "ParamoptError": "paramopt.errors",
    "BoundaryError": "paramopt.errors",
    "SettingsError": "paramopt.errors",
    "SearchError": "paramopt.errors",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'paramopt' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
