"""The rules generator G grows a map under, and the regions it keeps (``proofs/generator_g.md``).

Generator G (:mod:`pagenum.generators.canonical_growth`) knows the partial map
only as its regions (faces, seen from inside, :mod:`pagenum.generators.regions`)
and asks its *rules* what it may do there: :class:`GrowthRules` is that
protocol, implemented by :class:`FullRules` (the full cell) and by
:class:`~pagenum.generators.pattern_rules.PatternRules` (condition (2) of §3
under a corner pattern).  Which numbers of new patches can still fill a region
is the business of the rules' filling oracle (:mod:`pagenum.generators.feasibility`).

There is one :class:`Region` object per distinct region per process (its
table, :func:`region_table`), so what is learnt about a region (its entries,
its closings as darts) serves every search that meets it again; what depends
only on its shape (masks, gluings, closings) is learnt once per shape
(:mod:`pagenum.generators.region_shapes`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple, Protocol

from .region_shapes import EntryShape, Shape, ShapeBook
from .regions import initial_region, shape

MAX_REGIONS = 2_000_000  # a region table is emptied when it grows past this


@dataclass(slots=True, eq=False)
class Region:
    """A face of the partial map, one object per distinct one: its open darts and their :class:`Shape`."""

    darts: tuple  # the open darts of its boundary walk, in walk order (code values)
    shape: Shape  # what it allows, learnt once per shape (:mod:`pagenum.generators.region_shapes`)
    mask: int  # the shape's feasibility mask: bit q where q new patches might fill it
    entries: dict = field(default_factory=dict)  # first dart -> its Entry
    closings: list | None = None  # the closings that keep the rules, as dart pairs, once asked
    all_closings: list | None = None  # every closing, flagged, once asked (for ranks)

    def full_shape(self) -> tuple:
        """Its shape in the full cell (:func:`~pagenum.generators.regions.shape`; no pattern)."""
        return self.shape.plain


class Move(NamedTuple):
    """A gluing of the entry dart: the partner's code value, the sides it leaves (as
    ``(start, stop, Shape)`` spans of the entry's walk) and their summed feasibility mask
    (0: the rules or the oracle cut it)."""

    partner: int
    spans: tuple
    mask: int


@dataclass(slots=True, eq=False)
class Entry:
    """A region entered at one of its open darts: what G needs there, worked out once."""

    walk: tuple  # the region's darts from the entry dart on
    moves: list  # the Moves, in increasing partner value
    sides: list  # per move, the plain shapes of its open sides (cut or not: for ranks)
    shape: EntryShape  # what it maps to darts
    regions: list  # per move, the regions it leaves, made when G first takes it (None before)
    grown: dict = field(default_factory=dict)  # patches placed -> the region after a new patch
    fits: dict = field(default_factory=dict)  # patches left -> the moves whose own mask allows that many


class GrowthRules(Protocol):
    """What generator G asks of the rules it grows a map under."""

    bits: int  # feasibility masks cover 0..bits new patches

    def initial(self) -> Region:
        """The one region after patch 0 is hung at segment 1."""

    def learnt(self) -> int:
        """How much the rules have learnt so far in this process (regions and shapes met)."""

    def entry(self, region: Region, dart: int) -> Entry:
        """``region`` entered at its open ``dart`` (memoised in ``region.entries``)."""

    def side_regions(self, entry: Entry, k: int) -> list:
        """The regions move ``k`` of ``entry`` leaves (memoised in ``entry.regions``)."""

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
    """The regions met so far in this process under the oracle key ``key``, by ``(darts, Shape)``."""
    tables = _TABLES.get(key)
    return {} if tables is None else tables[0]


def _tables(oracle, constrained) -> tuple:
    """``(regions, ShapeBook)`` of ``oracle``'s key (the regions emptied past ``MAX_REGIONS``)."""
    tables = _TABLES.get(oracle.key)
    if tables is None or len(tables[0]) > MAX_REGIONS:
        tables = _TABLES[oracle.key] = ({}, ShapeBook(oracle, constrained))
    return tables


class ShapeRules:
    """What the rules of the full cell and of a corner pattern share: regions are darts
    over shapes, and every decision is the shape's (:class:`ShapeBook`), mapped to darts."""

    constrained = False

    def __init__(self, b, oracle):
        self.b, self.oracle, self.bits = b, oracle, oracle.bits
        self.known, self.book = _tables(oracle, self.constrained)

    def learnt(self):
        return len(self.known) + len(self.book.shapes)

    def region(self, darts, sh: Shape) -> Region:
        """The one region object of these darts over this shape."""
        key = (darts, sh)
        reg = self.known.get(key)
        if reg is None:
            reg = self.known[key] = Region(darts, sh, sh.mask)
        return reg

    def entry(self, region, dart):
        entry = region.entries.get(dart)
        if entry is None:
            darts = region.darts
            i = darts.index(dart)
            walk = darts[i:] + darts[:i]
            es = self.book.entry(region.shape, i)
            moves = sorted(es.moves, key=lambda move: walk[move.j])  # by partner value
            entry = region.entries[dart] = Entry(walk, [Move(walk[move.j], move.sides, move.mask) for move in moves],
                                                 [move.plain for move in moves], es, [None] * len(moves))
        return entry

    def side_regions(self, entry, k):
        new = entry.regions[k]
        if new is None:
            walk = entry.walk
            new = entry.regions[k] = [self.region(walk[start:stop], sh) for start, stop, sh in entry.moves[k].spans]
        return new

    def grown(self, entry, dart0):
        return self.region((dart0 + 3, dart0 + 2, dart0 + 1) + entry.walk[1:], entry.shape.grown)

    def closings(self, region, every):
        opts = region.all_closings if every else region.closings
        if opts is None:
            darts = region.darts
            opts = [(tuple((darts[i], darts[j]) for i, j in m), ok)
                    for m, ok in self.book.closings(region.shape, every)]
            if every:
                region.all_closings = opts
            else:
                region.closings = opts
        return opts

    def side_shapes(self, entry, k):
        return list(entry.sides[k])


class FullRules(ShapeRules):
    """G's rules in the full cell under ``oracle`` (a
    :class:`~pagenum.generators.feasibility.BoundedOracle`): every gluing into the same
    region, every closing."""

    def initial(self):
        items, gaps = initial_region(self.b)
        return self.region(items, self.book.shape(shape(items, gaps, self.b) + (None,)))
