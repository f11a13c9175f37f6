"""The search options of ``paramopt solve``: exact (every PAG, or ``--prune``),
heuristic (``--screen``), anytime (``--anytime``, ``--local-search``) and where
the work runs (``--workers``, ``--shards``, ``--scheduler``), mapped onto the
``method``, :class:`~paramopt.layout_search.options.Execution` and
:class:`~paramopt.layout_search.options.Budget` of
:func:`paramopt.layout_search.search.search`; which of them combine is
:func:`paramopt.layout_search.plan.plan`'s, asked before any work, in the
command line's words."""
from __future__ import annotations

from pagenum.cli.options import POSITIVE

from ..errors import UsageError


def positive_seconds(text):
    """An argparse type: a number of seconds > 0 (``--anytime``)."""
    import argparse
    import math

    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds > 0 (e.g. 120)")
    return value


def add_search_options(c):
    """The options above on the ``solve`` parser ``c``."""
    c.add_argument("--prune", action="store_true",
                     help="exact: solve the PAGs in increasing order of a proven lower bound on (6) and stop when "
                          "none left can win (proofs/lower_bounds.md); the same best PAG and (6) as solving all")
    c.add_argument("--screen", type=POSITIVE, default=None, metavar="K",
                     help="a heuristic, NOT exact (may miss the optimum): Gauss-Newton only on the K PAGs with "
                          "the best linear starts (5)")
    c.add_argument("--anytime", type=positive_seconds, default=None, metavar="SECONDS",
                   help="large domains: an anytime local search over layouts (moves that keep the PAG valid) for "
                        "at most SECONDS, reporting the best so far and the proven lower bound (gap)")
    c.add_argument("--local-search", type=POSITIVE, default=None, metavar="SOLVES",
                   help="the same local search with a budget of SOLVES solves (deterministic); with --anytime "
                        "it stops at whichever comes first")
    c.add_argument("--shards", action="store_true",
                   help="split the work by generator prefixes: no process holds the whole catalog, candidates keep "
                        "compact rows (the same result.json for any number of workers and with --scheduler)")
    c.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the search on a dask.distributed cluster, e.g. tcp://host:8786 (the shards; with "
                        "--prune, its bound and solve tasks; the workers need the same pagtoolkit installed)")


CLI_WORDS = {"exhaustive": "the full search", "prune": "--prune", "screen": "--screen", "shards": "--shards",
             "scheduler": "--scheduler", "local": "the local search (--anytime, --local-search)"}
"""How :func:`paramopt.layout_search.plan.plan`'s messages name the options here."""


def method_of(prune=False, screen=None, anytime=None, local_search=None):
    """``(method, budget)`` of the options; which flags exclude each other is
    :func:`paramopt.layout_search.plan.one_method`'s (one line, exit 2)."""
    from ..errors import SearchError
    from ..layout_search.options import Budget
    from ..layout_search.plan import one_method

    asked = [m for m, given in (("prune", prune), ("screen", screen is not None),
                                ("local", anytime is not None or local_search is not None)) if given]
    try:
        method = one_method(asked, words=CLI_WORDS)
    except SearchError as e:
        raise UsageError(str(e)) from None
    if method == "local":
        return method, Budget(solves=local_search, seconds=anytime)
    if method == "screen":
        return method, Budget(solves=screen)
    return method, None


def search_request(*, prune=False, screen=None, anytime=None, local_search=None, workers=1, shards=False,
                   scheduler=None):
    """``(method, execution, budget)`` of the parsed options, checked as the search will check them
    (one line, exit 2) before any work; an empty ``--scheduler`` is none."""
    from ..layout_search.options import Execution
    from ..layout_search.plan import plan

    method, budget = method_of(prune, screen, anytime, local_search)
    execution = Execution(workers=workers, shards=shards, scheduler=scheduler or None)
    plan(method, execution, budget, words=CLI_WORDS)
    return method, execution, budget
