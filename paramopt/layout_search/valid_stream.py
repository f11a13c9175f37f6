"""Pass 1 of every search but the local one: the valid PAGs, listed before any solve.

Every PAG with p <= p_max valid for the corner pattern (condition (2), §3), in (p, id) order, as compact
records (:func:`~paramopt.layout_search.shards.pack`): from the JSONL catalogs if given
(:func:`~paramopt.layout_search.candidates.from_catalogs`), else listed by generator G unit by unit
(:mod:`paramopt.layout_search.shards`: G's valid-only search cut at a fixed depth, each valid code with its
full-cell id) as tasks of the search's executor, in this process, on a pool or on a dask cluster: the same
list wherever the tasks ran.  In this process (no executor) the same list comes from one unsplit run of G
(:func:`~paramopt.layout_search.candidates.generated`): planning the units ranks every prefix by a full-cell
count (65 s for the b = 20 ship's (20, 12), the cost of the full-cell ranks).  The bar of that listing has its
exact total at once: the valid PAGs counted without listing
(:func:`pagenum.theory.valid_counting.count_valid_up_to`, the ear recursion of ``proofs/valid_counting.md``,
milliseconds for the ship); listing first gives the later passes their totals.
"""
from __future__ import annotations

from pagenum.theory.valid_counting import count_valid_up_to

from .candidates import from_catalogs, generated
from .cluster import progress_bar
from .shards import COUNT_UNITS, all_units, pack, packed_units, run_tasks


def valid_stream(problem, pattern, p_max, catalog, run) -> list:
    """``[(p, id, packed PAG)]`` of the valid PAGs with p <= ``p_max`` (module docstring); ``run``: the
    search's :class:`~paramopt.layout_search.cluster.Run` (executor, window, bars)."""
    b = problem.b
    if catalog is not None:
        return [(p, i, pack(pag)) for p, i, pag in from_catalogs(catalog, b, p_max, pattern)]
    flags, name = tuple(pattern.flags), problem.boundary.name or "search"
    if run.executor is None:
        total = count_valid_up_to(pattern, p_max) if run.progress else None
        with progress_bar(run.progress, f"{name}: listing", total) as bar:
            listed = []
            for p, i, pag in generated(b, p_max, pattern):
                listed.append((p, i, pack(pag)))
                bar.update()
        return listed
    units = all_units(b, p_max, flags)
    batches = [units[k:k + COUNT_UNITS] for k in range(0, len(units), COUNT_UNITS)]
    with progress_bar(run.progress, f"{name}: listing", len(units), " unit") as bar:
        listed = [r for rs in run_tasks(packed_units, [(b, u, flags) for u in batches], run.executor, run.window,
                                        bar, len) for r in rs]
    return [(u.p, i, code) for u, (ids, codes) in zip(units, listed) for i, code in zip(ids, codes)]
