"""The rules generator G grows a map under, and the regions it keeps (``proofs/generator_g.md``).

Generator G (:mod:`pagenum.generators.canonical_growth`) knows the partial map
only as its regions (faces, seen from inside, :mod:`pagenum.generators.regions`)
and asks its *rules* what it may do there: :class:`GrowthRules` is that
protocol, implemented by :class:`FullRules` (the full cell) and by
:class:`~pagenum.generators.pattern_rules.PatternRules` (condition (2) of §3
under a corner pattern).  Which numbers of new patches can still fill a region
is the business of the rules' filling oracle (:mod:`pagenum.generators.feasibility`).

There is one :class:`Region` object per distinct region per process (its
table, :func:`region_table`), so what is learnt about a region (its masks, its
entries, its closings) serves every search that meets it again.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

from .feasibility import BoundedOracle
from .regions import closes, closings, grow, initial_region, shape, split, sumset

MAX_REGIONS = 2_000_000  # a region table is emptied when it grows past this


@dataclass(slots=True, eq=False)
class Region:
    """A face of the partial map, one object per distinct one."""

    darts: tuple  # the open darts of its boundary walk, in walk order (code values)
    gaps: tuple  # after each dart, the edges to the next: traversals + 256 * boundary edges
    mask: int  # the oracle's feasibility mask: bit q where q new patches might fill it
    forbidden: tuple | None = None  # per open dart, bit t where a spoke may not join patch t (a pattern)
    entries: dict = field(default_factory=dict)  # first dart -> its Entry
    closings: list | None = None  # the closings that keep the rules, once asked
    all_closings: list | None = None  # every closing, flagged, once asked (for ranks)
    plain_shape: tuple | None = None  # its shape in the full cell, once asked

    def full_shape(self, b) -> tuple:
        """Its shape in the full cell (:func:`~pagenum.generators.regions.shape`; no pattern), kept."""
        if self.plain_shape is None:
            self.plain_shape = shape(self.darts, self.gaps, b)
        return self.plain_shape


class Move(NamedTuple):
    """A gluing of the entry dart: the partner's code value, the regions it leaves
    and their summed feasibility mask (0: the rules or the oracle cut it)."""

    partner: int
    regions: list
    mask: int


@dataclass(slots=True, eq=False)
class Entry:
    """A region entered at one of its open darts: what G needs there, worked out once."""

    walk: tuple  # the region's darts from the entry dart on
    gaps: tuple  # the gaps after them
    moves: list  # the Moves, in increasing partner value
    sides: list | None = None  # per move, the plain shapes of its open sides (None: those of its regions)
    forbidden: tuple | None = None  # the forbidden patches per dart of the walk (a pattern)
    grown: dict = field(default_factory=dict)  # patches placed -> the region after a new patch


class GrowthRules(Protocol):
    """What generator G asks of the rules it grows a map under."""

    bits: int  # feasibility masks cover 0..bits new patches

    def initial(self) -> Region:
        """The one region after patch 0 is hung at segment 1."""

    def entry(self, region: Region, dart: int) -> Entry:
        """``region`` entered at its open ``dart`` (memoised in ``region.entries``)."""

    def grown(self, entry: Entry, dart0: int) -> Region:
        """The region after hanging a new patch, whose dart 0 is ``dart0``, on the entry dart."""

    def closings(self, region: Region, every: bool) -> list:
        """The ways to close ``region`` by gluing alone, as ``(dart pairs, keeps the rules)``
        in G's order; ``every``: also those the rules reject (for ranks in the full cell)."""

    def side_shapes(self, entry: Entry, k: int) -> list:
        """The full-cell shapes of the open sides of move ``k`` of ``entry``, whether the
        rules allow it or not: its completions in the full cell count towards ranks."""


_TABLES = {}


def region_table(key) -> dict:
    """The regions met so far in this process under the oracle key ``key``."""
    table = _TABLES.setdefault(key, {})
    if len(table) > MAX_REGIONS:
        table.clear()
    return table


class FullRules:
    """G's rules in the full cell: every gluing into the same region, every closing."""

    def __init__(self, b, oracle: BoundedOracle):
        self.b, self.oracle, self.bits = b, oracle, oracle.bits
        self.known = region_table(oracle.key)

    def region_of(self, items, gaps) -> Region:
        """The one region object of these darts and gaps."""
        key = (items, gaps)
        reg = self.known.get(key)
        if reg is None:
            reg = self.known[key] = Region(items, gaps, self.oracle.mask(items, gaps, None))
        return reg

    def initial(self):
        return self.region_of(*initial_region(self.b))

    def entry(self, region, dart):
        entry = region.entries.get(dart)
        if entry is None:
            items, gaps = region.darts, region.gaps
            i = items.index(dart)
            it, gp = items[i:] + items[:i], gaps[i:] + gaps[:i]
            entry = region.entries[dart] = Entry(it, gp, self._moves(it, gp))
        return entry

    def _moves(self, it, gp):
        """The gluings of the walk's first dart that leave fillable regions, in
        increasing partner value (no loop, no odd side, closed sides are faces)."""
        b, bits = self.b, self.bits
        t = (it[0] - b) >> 2
        moves = []
        for y, j in sorted((it[j], j) for j in range(1, len(it), 2)):
            if y >= b and (y - b) >> 2 == t:
                continue  # a loop
            new = []
            combined = 1
            for side_items, side_gaps in split(it, gp, j):
                if side_items is None:
                    if not closes(side_gaps):
                        break
                else:
                    region = self.region_of(side_items, side_gaps)
                    if not region.mask:
                        break
                    combined = sumset(combined, region.mask, bits)
                    new.append(region)
            else:
                moves.append(Move(y, new, combined))
        return moves

    def grown(self, entry, dart0):
        return self.region_of(*grow(entry.walk, entry.gaps, (dart0 + 3, dart0 + 2, dart0 + 1)))

    def closings(self, region, every):
        opts = region.closings
        if opts is None:
            items = region.darts
            opts = region.closings = [(tuple((items[i], items[j]) for i, j in m), True)
                                      for m in closings(*region.full_shape(self.b))]
        return opts

    def side_shapes(self, entry, k):
        return [r.full_shape(self.b) for r in entry.moves[k].regions]
