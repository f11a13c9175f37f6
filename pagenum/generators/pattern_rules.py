"""The rules of generator G under a corner pattern: condition (2) during the construction.

Generator G (:mod:`pagenum.generators.canonical_growth`) asks its rules
(:class:`~pagenum.generators.growth_rules.GrowthRules`) for the regions of a
partial map, the gluings of an open dart and the closings of a region.  These
rules give the same walks as the full cell's, but a region's shape also carries,
per open spoke, the patch classes it may no longer be glued to (a neighbour
spoke across a non-convex corner is already on that patch) and whether its next
open dart is that neighbour (the constraints of
:mod:`pagenum.generators.pattern_regions`, worked out per shape by
:class:`~pagenum.generators.region_shapes.ShapeBook`).  So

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
from .growth_rules import ShapeRules
from .pattern_regions import pattern_shape
from .regions import initial_region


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


class PatternRules(ShapeRules):
    """G's rules under the corner pattern ``pattern`` (a
    :class:`~pagenum.model.corner_pattern.CornerPattern`) for ``b`` segments;
    ``oracle``: a :class:`~pagenum.generators.feasibility.PatternOracle` of that pattern.
    The moves are those of every gluing G would try in the full cell (mask 0 where
    condition (2) or the oracle cuts it), with the plain shapes of their open sides."""

    constrained = True

    def __init__(self, b, pattern, oracle: PatternOracle):
        super().__init__(b, oracle)
        self.flags = pattern.flags

    def initial(self):
        """Patch 0 on segment 1: spokes 2 and b may not join it across corners 1 and b."""
        items, gaps, forbidden = initial_pattern_region(self.b, self.flags)
        labels, capped, cons = pattern_shape(items, gaps, forbidden, self.b, self.flags)
        return self.region(items, self.book.shape((labels, capped, cons if any(cons) else None)))
