"""Map the authors' catalog rows (b|p|row) to our catalog ids.

Our id of a PAG is its 1-based position in ``list(iter_codes(b, p))``; the
authors' id is the 1-based row in their Matrix of ``(b, p)``.  Every row falls
in exactly one class: *distinct* (the first row of its PAG), *duplicate* (the
same PAG as an earlier row), *unmatched* (a valid layout that is not in our
catalog: would be a gap in our enumeration) or *invalid* (fails
:meth:`~pagenum.model.pag.PAG.layout_problem`).  So
``distinct + duplicates + unmatched + invalid == rows`` and
``distinct + missing == ours``.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import PagError
from ..generators.canonical_growth import iter_codes
from ..model.canonical import canonical_code
from .gismo_xml import read_gismo_catalog


@dataclass(frozen=True)
class Reconciliation:
    """Result of :func:`reconcile` for one cell ``(b, p)``.

    ``row_to_id[r - 1]``: our id of row ``r`` (None if invalid/unmatched);
    ``duplicates``: ``(row, earlier_row)`` pairs, ``earlier_row`` the first row
    of that PAG; ``missing``: our ids no row hits; ``invalid``: ``(row,
    reason)``; ``unmatched``: rows of valid layouts not in our catalog."""

    b: int
    p: int
    ours: int
    row_to_id: tuple
    duplicates: tuple
    missing: tuple
    invalid: tuple
    unmatched: tuple

    @property
    def rows(self):
        return len(self.row_to_id)

    @property
    def distinct(self):
        return len({i for i in self.row_to_id if i is not None})

    def rows_of(self, our_id):
        """The authors' rows (1-based) of our PAG ``our_id``."""
        return [r for r, i in enumerate(self.row_to_id, 1) if i == our_id]

    def summary(self):
        return (f"({self.b}|{self.p}) rows {self.rows}  distinct {self.distinct}  "
                f"duplicates {len(self.duplicates)}  missing {len(self.missing)}  "
                f"invalid {len(self.invalid)}  unmatched {len(self.unmatched)}  ours {self.ours}")


def our_ids(b, p):
    """``{canonical code: our id}`` for the cell ``(b, p)``."""
    return {code: i for i, code in enumerate(iter_codes(b, p), 1)}


def reconcile(authors_rows, b, p, ids=None) -> Reconciliation:
    """Match ``authors_rows`` (PAGs of ``(b, p)`` in row order) against our
    catalog; ``ids`` (from :func:`our_ids`) saves re-enumerating."""
    ids = our_ids(b, p) if ids is None else ids
    row_to_id, duplicates, invalid, unmatched = [], [], [], []
    first = {}
    for r, pag in enumerate(authors_rows, 1):
        if (pag.b, pag.p) != (b, p):
            raise PagError(f"row {r} is a PAG of (b={pag.b}, p={pag.p}), not ({b}, {p})")
        problem = pag.layout_problem()
        if problem:
            invalid.append((r, problem))
            row_to_id.append(None)
            continue
        code = canonical_code(pag)
        i = ids.get(code)
        row_to_id.append(i)
        if i is None:
            unmatched.append(r)
        elif i in first:
            duplicates.append((r, first[i]))
        else:
            first[i] = r
    missing = tuple(i for i in range(1, len(ids) + 1) if i not in first)
    return Reconciliation(b, p, len(ids), tuple(row_to_id), tuple(duplicates), missing,
                          tuple(invalid), tuple(unmatched))


class AuthorsIndex:
    """Look-ups between the authors' ids (b|p|row) and ours, per cell on
    demand.  ``catalogs``: ``{(b, p): [PAG, ...]}`` (e.g. merged results of
    :func:`~pagenum.io.gismo_xml.read_gismo_catalog`) or a list of paths."""

    def __init__(self, catalogs):
        if not isinstance(catalogs, dict):
            merged = {}
            for path in catalogs:
                merged.update(read_gismo_catalog(path))
            catalogs = merged
        self.catalogs = catalogs
        self._cells = {}
        self._ids = {}

    def cell(self, b, p) -> Reconciliation:
        if (b, p) not in self._cells:
            self._ids[(b, p)] = ids = our_ids(b, p)
            self._cells[(b, p)] = reconcile(self.catalogs.get((b, p), []), b, p, ids)
        return self._cells[(b, p)]

    def our_id(self, b, p, row):
        """Our id of the authors' PAG (b|p|row), None if it has none."""
        rec = self.cell(b, p)
        if not 1 <= row <= rec.rows:
            raise IndexError(f"(b={b}, p={p}) has rows 1..{rec.rows}, not {row}")
        return rec.row_to_id[row - 1]

    def authors_rows(self, pag):
        """The authors' rows (1-based, in their cell (pag.b, pag.p)) of ``pag``."""
        rec = self.cell(pag.b, pag.p)
        i = self._ids[(pag.b, pag.p)].get(canonical_code(pag))
        return [] if i is None else rec.rows_of(i)
