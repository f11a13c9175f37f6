"""The rules of generator G under a corner pattern: condition (2) during the construction.

Generator G (:mod:`pagenum.generators.canonical_growth`) asks its rules
(:class:`~pagenum.generators.growth_rules.GrowthRules`) for the regions of a
partial map, the gluings of an open dart and the closings of a region.  These
rules give the same walks as the full cell's, but a region also carries, per
open spoke, the patches it may no longer be glued to (``forbidden``: bit ``t``
where a neighbour spoke across a non-convex corner is already on patch ``t``).  So

* a gluing of patch ``t``'s dart to a spoke with ``t`` forbidden is cut at once
  (``I(k) = I(k+1)`` at a non-convex corner ``k``); gluing spoke ``s`` to
  ``t`` forbids ``t`` to the open neighbours of ``s`` across non-convex corners;
* a region's feasibility mask comes from its pattern shape
  (:class:`~pagenum.generators.feasibility.PatternOracle`): exact under the
  pattern for up to ``PATTERN_EXACT`` new patches, the plain oracle beyond;
* the final closings are those that keep condition (2).

For the full-cell ranks the moves also keep the sides of every gluing that
G without a pattern would try; their plain filling polynomials
(:func:`~pagenum.generators.regions.product_coefficient`) count the
completions of the full cell.  Proof: ``proofs/valid_generation.md``.
"""
from __future__ import annotations

from .feasibility import PatternOracle
from .filling import pattern_filling
from .growth_rules import Entry, Move, Region, region_table
from .pattern_regions import admissible, pattern_closings, pattern_shape
from .regions import closes, closings, grow, initial_region, shape, split, sumset


def initial_pattern_region(b, flags):
    """G's initial region under the corner pattern ``flags`` as ``(darts, gaps, forbidden)``:
    patch 0 on segment 1, so spokes 2 and b may not join it across corners 1 and b."""
    items, gaps = initial_region(b)
    forbidden = [0] * len(items)
    forbidden[3] |= 1 if flags[0] else 0
    forbidden[-1] |= 1 if flags[b - 1] else 0
    return items, gaps, forbidden


def count_valid(b, p, pattern) -> int:
    """The number of PAGs of ``(b, p)`` valid for ``pattern`` (a
    :class:`~pagenum.model.corner_pattern.CornerPattern`), without listing them:
    ``[z^(p-1)]`` of the pattern filling polynomial of G's initial region
    (``proofs/valid_generation.md``, Lemma 3 and *Counting the valid PAGs*).  The production count is
    the ear recursion (:func:`pagenum.theory.valid_counting.count_valid_cell`, polynomial); this one,
    exponential in p, is its independent check (the tests and ``bench/valid_count.py``)."""
    labels, gaps, cons = pattern_shape(*initial_pattern_region(b, pattern.flags), b, pattern.flags)
    return pattern_filling(labels, gaps, cons if any(cons) else None, p - 1)[p - 1]


class PatternRules:
    """G's rules under the corner pattern ``pattern`` (a
    :class:`~pagenum.model.corner_pattern.CornerPattern`) for ``b`` segments;
    ``oracle``: a :class:`~pagenum.generators.feasibility.PatternOracle` of that pattern."""

    def __init__(self, b, pattern, oracle: PatternOracle):
        self.b, self.oracle, self.bits = b, oracle, oracle.bits
        self.flags = pattern.flags
        self.known = region_table(oracle.key)

    def region_of(self, items, gaps, forbidden) -> Region:
        """The one region object of these darts, gaps and forbidden patches
        (the patches absent from the region dropped)."""
        b = self.b
        present = 0
        for v in items:
            if v >= b:
                present |= 1 << ((v - b) >> 2)
        forbidden = tuple(f & present for f in forbidden)
        key = (items, gaps, forbidden)
        reg = self.known.get(key)
        if reg is None:
            reg = self.known[key] = Region(items, gaps, self.oracle.mask(items, gaps, forbidden), forbidden)
        return reg

    def initial(self):
        """Patch 0 on segment 1: spokes 2 and b may not join it across corners 1 and b."""
        return self.region_of(*initial_pattern_region(self.b, self.flags))

    def entry(self, region, dart):
        """The moves of every gluing G would try in the full cell (mask 0 where
        condition (2) or the oracle cuts it), in increasing partner value, with the
        plain shapes of their open sides."""
        entry = region.entries.get(dart)
        if entry is not None:
            return entry
        b, flags = self.b, self.flags
        items, gaps, forb = region.darts, region.gaps, region.forbidden
        i = items.index(dart)
        it, gp, fb = items[i:] + items[:i], gaps[i:] + gaps[:i], forb[i:] + forb[:i]
        n = len(it)
        t = (dart - b) >> 2
        moves, sides = [], []
        for y, j in sorted((it[j], j) for j in range(1, n, 2)):
            if y >= b and (y - b) >> 2 == t:
                continue  # a loop
            cut = y < b and fb[j] >> t & 1
            nf = list(fb)
            if y < b and not cut:
                if j + 1 < n and flags[y] and it[j + 1] == (y + 1) % b:
                    nf[j + 1] |= 1 << t
                if flags[(y - 1) % b] and it[j - 1] == (y - 1) % b:
                    nf[j - 1] |= 1 << t
            new, open_sides, combined = [], [], 0 if cut else 1
            for (side_items, side_gaps), side_forb in zip(split(it, gp, j), (nf[1:j], nf[j + 1:])):
                if side_items is None:
                    if not closes(side_gaps):
                        break
                else:
                    open_sides.append(shape(side_items, side_gaps, b))
                    if combined:
                        side = self.region_of(side_items, side_gaps, side_forb)
                        combined = sumset(combined, side.mask, self.bits) if side.mask else 0
                        new.append(side)
            else:
                moves.append(Move(y, new, combined))
                sides.append(open_sides)
        entry = region.entries[dart] = Entry(it, gp, moves, sides, fb)
        return entry

    def grown(self, entry, dart0):
        """The region after hanging a new patch (dart 0 = ``dart0``) on the walk's first dart."""
        return self.region_of(*grow(entry.walk, entry.gaps, (dart0 + 3, dart0 + 2, dart0 + 1)),
                              (0, 0, 0) + entry.forbidden[1:])

    def closings(self, region, every):
        """The closings of a region as ``(dart pairs, keeps condition (2))``;
        only the valid ones unless ``every``."""
        opts = region.all_closings if every else region.closings
        if opts is None:
            items = region.darts
            labels, capped, cons = pattern_shape(items, region.gaps, region.forbidden, self.b, self.flags)
            ms = closings(labels, capped) if every else pattern_closings(labels, capped, cons)
            opts = [(tuple((items[i], items[j]) for i, j in m), admissible(labels, cons, m)) for m in ms]
            if every:
                region.all_closings = opts
            else:
                region.closings = opts
        return opts

    def side_shapes(self, entry, k):
        return entry.sides[k]
