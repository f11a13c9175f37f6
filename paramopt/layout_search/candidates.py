"""The candidates of a search: every PAG with p <= p_max valid for the boundary (condition (2), §3).

A candidate is a valid PAG with its catalog id ``(b|p|id)`` (our id: its
1-based position in the catalog order of its cell) and, once solved, its
:class:`~paramopt.solver.solution.Solution`.  A search lists them first
(:mod:`paramopt.layout_search.valid_stream`: generator G's valid-only units, or
the JSON Lines catalogs written by ``pagenum catalog``, :func:`from_catalogs`), in
``(p, id)`` order either way; :func:`generated` is the same list from one
unsplit run of G (for scripts).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field

from pagenum.generators.canonical_growth import iter_ranked_codes
from pagenum.io.catalog import iter_records, pag_from_record, read_header
from pagenum.model.pag import PAG
from pagenum.shared import authors_catalog_path

from ..errors import SearchError

MAX_P_GENERATE = 12  # the cell (12, 12) alone has 1.1 million PAGs; beyond, pass a catalog
MAX_P_PRUNED = 14  # the pruned search keeps ~100 bytes a valid PAG: up to G's listing limit


@dataclass
class Candidate:
    """One valid PAG of a search: ``(b|p|id)``, the authors' rows of the same
    layout (b <= 10), its ``solution`` (None until solved) and, in a pruned
    search, its proven ``lower_bound`` on (6) (:mod:`paramopt.solver.bounds`)."""

    index: int
    b: int
    p: int
    id: int
    pag: PAG
    authors_ids: list = field(default_factory=list)
    solution: object = None
    lower_bound: float | None = None

    label = property(lambda self: f"({self.b}|{self.p}|{'?' if self.id is None else self.id})")
    authors_id = property(lambda self: self.authors_ids[0] if self.authors_ids else None)
    objective = property(lambda self: None if self.solution is None else self.solution.objective)
    regular = property(lambda self: self.solution is not None and self.solution.regular)


def check_generate(p_max, pruned=False):
    """A SearchError if generator G cannot list the PAGs with p <= ``p_max`` for the search (``pruned``: the
    pruned search, which keeps only compact codes of the valid PAGs)."""
    limit = MAX_P_PRUNED if pruned else MAX_P_GENERATE
    if p_max > limit:
        more = "" if pruned else f" ({MAX_P_PRUNED} for --prune, which keeps only compact codes)"
        raise SearchError(f"p_max = {p_max} is too large to generate the PAGs on the fly (at most {limit}{more}; "
                          f"the cell (12, 12) alone has 1.1 million); pass catalog= with a JSONL catalog written by "
                          "'pagenum catalog'")


def generated(b, p_max, pattern):
    """Valid ``(p, id, pag)`` from generator G under the corner pattern, in (p,
    our id) order: G never builds a PAG that violates condition (2) and keeps
    each valid code's full-cell id (``proofs/valid_generation.md``)."""
    for p in range(max(1, b // 2 - 1), p_max + 1):
        for rank, code in iter_ranked_codes(b, p, pattern):
            yield p, rank + 1, PAG.from_code(b, code)


def from_catalogs(paths, b, p_max, pattern):
    """Valid ``(p, id, pag)`` from JSONL catalogs (:mod:`pagenum.io.catalog`), which must cover p = 1..p_max."""
    paths = [paths] if isinstance(paths, (str, os.PathLike)) else list(paths)
    cells = {int(p) for path in paths if read_header(path)["b"] == b for p in read_header(path)["cells"]}
    missing = sorted(set(range(1, p_max + 1)) - cells)
    if missing:
        raise SearchError(f"the catalog(s) {[str(p) for p in paths]} have no cells (b = {b}, p) for p = {missing}; "
                          f"write them with 'pagenum catalog {b} {p_max} -o FILE'")
    seen = {}
    for path in paths:
        for rec in iter_records(path):
            if rec["b"] == b and rec["p"] <= p_max and (rec["p"], rec["id"]) not in seen:
                pag = pag_from_record(rec)
                seen[(rec["p"], rec["id"])] = pag if pag.is_valid_for(pattern) else None
    return [(p, i, g) for (p, i), g in sorted(seen.items()) if g is not None]


def best_of(cands, tie_rtol=1e-9):
    """The search's choice (§3): the certified-regular candidate with the
    smallest (6), ties within ``tie_rtol`` broken by ``(p, id)``; None if none is regular."""
    regular = [c for c in cands if c.regular]
    if not regular:
        return None
    low = min(c.objective for c in regular)
    return min((c for c in regular if c.objective <= low + tie_rtol * abs(low)), key=lambda c: (c.p, c.id))


def lowest_uncertified(solutions):
    """The index of the solution with the smallest (6) among those the
    certificate ran on and did not certify regular (first in order on ties;
    None if there is none): the one definition of the best uncertified."""
    failed = [k for k, s in enumerate(solutions)
              if s is not None and s.certificate is not None and not s.regular and s.objective is not None]
    return min(failed, key=lambda k: solutions[k].objective, default=None)


def best_uncertified(cands):
    """The candidate of :func:`lowest_uncertified` (ties: the first in the
    candidates' (p, id) order), what a user may look at when no layout is certified."""
    k = lowest_uncertified([c.solution for c in cands])
    return None if k is None else cands[k]


def no_valid_pag(b, p_max, pattern):
    """The error for a search without candidates, with the least p that has one (counted without listing
    where that takes seconds; else the Euler bound b/2 - 1)."""
    from pagenum.theory.fewest import lemma1_patches
    from pagenum.theory.valid_counting import least_valid_p, quick

    if quick(b, lemma1_patches(b)):
        need = least_valid_p(pattern)
        what = f"a valid PAG needs at least {need} patches: use p_max >= {need}"
    else:
        need = max(b // 2 - 1, p_max + 1)
        what = f"a PAG of b = {b} segments needs at least {b // 2 - 1} patches (proofs/euler.md): use p_max >= {need}"
    return SearchError(f"no PAG with p <= {p_max} is valid for the corner pattern {pattern} "
                       f"(corners 1..{b}, N non-convex, C convex; condition (2)); {what}")


def attach_authors_ids(cands, b, authors=True):
    """The authors' rows (b|p|row) of each candidate's layout (b <= 10, their catalogs)."""
    if not authors or b > 10 or authors_catalog_path(b) is None:
        return
    from pagenum.io.reconcile import AuthorsIndex

    index = AuthorsIndex([authors_catalog_path(b)])
    for c in cands:
        c.authors_ids = [f"({b}|{c.p}|{r})" for r in index.cell(b, c.p).rows_of(c.id)]
