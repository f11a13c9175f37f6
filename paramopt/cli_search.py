"""The search options of ``paramopt solve``: exact (every PAG, or ``--prune``),
heuristic (``--screen``), anytime (``--anytime``, ``--local-search``) and where
the work runs (``--workers``, ``--shards``, ``--scheduler``); which of them
combine, checked before any work."""
from __future__ import annotations

import contextlib

from pagenum.cli.options import bounded_int

from .errors import UsageError

positive = bounded_int(1, what="a whole number >= 1")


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
    how = c.add_mutually_exclusive_group()
    how.add_argument("--prune", action="store_true",
                     help="exact: solve the PAGs in increasing order of a proven lower bound on (6) and stop when "
                          "none left can win (proofs/lower_bounds.md); the same best PAG and (6) as solving all")
    how.add_argument("--screen", type=positive, default=None, metavar="K",
                     help="a heuristic, NOT exact (may miss the optimum): Gauss-Newton only on the K PAGs with "
                          "the best linear starts (5)")
    c.add_argument("--anytime", type=positive_seconds, default=None, metavar="SECONDS",
                   help="large domains: an anytime local search over layouts (moves that keep the PAG valid) for "
                        "at most SECONDS, reporting the best so far and the proven lower bound (gap)")
    c.add_argument("--local-search", type=positive, default=None, metavar="SOLVES",
                   help="the same local search with a budget of SOLVES solves (deterministic); with --anytime "
                        "it stops at whichever comes first")
    c.add_argument("--shards", action="store_true",
                   help="split the work by generator prefixes: no process holds the whole catalog, candidates keep "
                        "compact rows (the same result.json for any number of workers and with --scheduler)")
    c.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the search on a dask.distributed cluster, e.g. tcp://host:8786 (the shards; with "
                        "--prune, its bound and solve tasks; the workers need the same pagtoolkit installed)")


def check_search_options(args):
    """One line naming the two options that do not combine (exit 2), before any work."""
    if (args.screen is not None or args.prune) and (args.anytime is not None or args.local_search is not None):
        raise UsageError(f"{'--screen' if args.screen is not None else '--prune'} belongs to the full search; the "
                         "local search (--anytime, --local-search) solves the layouts it visits and skips those "
                         "its proven bound rules out")
    if (args.shards or args.scheduler) and (args.anytime is not None or args.local_search is not None):
        raise UsageError("--shards and --scheduler split the full search; the local search (--anytime, "
                         "--local-search) runs on the local process pool")
    if args.prune and args.shards:
        raise UsageError("--prune streams the valid PAGs from one process and does not take --shards; give "
                         "--scheduler ADDRESS alone to run its tasks on a dask cluster")


def anytime(args, problem):
    """``--anytime SECONDS`` / ``--local-search SOLVES``: the local search (:mod:`paramopt.layout_search.local`)."""
    from .layout_search.local import local_search

    return local_search(problem, p_max=args.p_max, corners=args.corners, workers=args.workers,
                        max_seconds=args.anytime, max_solves=args.local_search, progress=not args.quiet)


@contextlib.contextmanager
def scale_out(args):
    """--shards / --scheduler (issue 11): the search split by generator prefixes,
    locally or on a dask cluster; the scheduler is reached before any work."""
    if args.screen is not None and (args.shards or args.scheduler):
        raise UsageError("--screen ranks all candidates at once: it does not combine with --shards or --scheduler")
    if not args.scheduler:
        yield {"shards": True} if args.shards else {}
        return
    from .layout_search.cluster import connect

    client = connect(args.scheduler)
    try:
        yield {"scheduler": client}
    finally:
        client.close()
