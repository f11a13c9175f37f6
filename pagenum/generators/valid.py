"""The rules of generator G under a corner pattern: condition (2) during the construction.

Generator G (:mod:`pagenum.generators.g`) asks its *rules* for the regions of a
partial map, the gluings of an open dart and the closings of a region.  These
rules give the same walks as G's own, but a region also carries, per open
spoke, the patches it may no longer be glued to (``forb``: bit ``t`` where a
neighbour spoke across a non-convex corner is already on patch ``t``).  So

* a gluing of patch ``t``'s dart to a spoke with ``t`` forbidden is cut at once
  (``I(k) = I(k+1)`` at a non-convex corner ``k``); gluing spoke ``s`` to
  ``t`` forbids ``t`` to the open neighbours of ``s`` across non-convex corners;
* a region's feasibility mask comes from its pattern shape
  (:func:`~pagenum.generators.pattern_regions.pattern_mask`): exact under the
  pattern for up to ``PATTERN_EXACT`` new patches, G's plain oracle beyond;
* the final closings are those that keep condition (2).

For the full-cell ranks the moves also keep the sides of every gluing that
G without a pattern would try, and a region its plain filling polynomial
(:func:`~pagenum.generators.regions.filling_polynomial`), which counts the
completions of the full cell.  Proof: ``proofs/valid_generation.md``.
"""
from __future__ import annotations

from .pattern_regions import admissible, pattern_closings, pattern_mask, pattern_shape
from functools import lru_cache

from .regions import closes, closings, filling_polynomial, grow, initial_region, lower_bound, shape, split, sumset

_REGIONS = {}  # per (b, exact, Q, pattern mask): the regions met so far


class PatternRules:
    """G's rules for the cell ``(b, p)`` under ``pattern`` (a
    :class:`~pagenum.model.corners.CornerPattern`); ``exact``/``Q`` as in G;
    masks know condition (2) for up to ``pattern_exact`` new patches (plain
    filling polynomial up to ``exact`` beyond, then the Euler bound)."""

    ranks = True

    def __init__(self, b, p, pattern, exact, Q, pattern_exact):
        self.b, self.p, self.Q, self.exact, self.pexact = b, p, Q, exact, min(pattern_exact, exact)
        self.flags = pattern.flags
        self.known = _REGIONS.setdefault((b, exact, Q, pattern.mask, self.pexact), {})
        if len(self.known) > 2_000_000:
            self.known.clear()

    def region_of(self, items, gaps, forb):
        """The one region object ``(darts, gaps, mask, memo, forb)`` per distinct region."""
        b = self.b
        present = 0
        for v in items:
            if v >= b:
                present |= 1 << ((v - b) >> 2)
        forb = tuple(f & present for f in forb)
        key = (items, gaps, forb)
        reg = self.known.get(key)
        if reg is None:
            mask = pattern_mask(pattern_shape(items, gaps, forb, b, self.flags), self.pexact, self.Q, self.exact)
            reg = self.known[key] = (items, gaps, mask, {}, forb)
        return reg

    def initial(self):
        """Patch 0 on segment 1: spokes 2 and b may not join it across corners 1 and b."""
        b, flags = self.b, self.flags
        items, gaps = initial_region(b)
        forb = [0] * len(items)
        forb[3] |= 1 if flags[0] else 0
        forb[-1] |= 1 if flags[b - 1] else 0
        return self.region_of(items, gaps, forb)

    def entry(self, reg, x):
        """``(walk from x, gaps, moves, successors, sides, forbidden)``: the moves
        ``(partner, new regions, summed mask)`` of every gluing G would try
        (mask 0 where condition (2) or the oracle cuts it), in increasing
        partner value; ``sides[k]``: the plain shapes of the open sides of move ``k``."""
        b, flags = self.b, self.flags
        items, gaps, forb = reg[0], reg[1], reg[4]
        i = items.index(x)
        it, gp, fb = items[i:] + items[:i], gaps[i:] + gaps[:i], forb[i:] + forb[:i]
        n = len(it)
        t = (x - b) >> 2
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
                        region = self.region_of(side_items, side_gaps, side_forb)
                        combined = sumset(combined, region[2], self.Q) if region[2] else 0
                        new.append(region)
            else:
                moves.append((y, new, combined))
                sides.append(open_sides)
        return it, gp, moves, {}, sides, fb

    def grown(self, entry, v0):
        """The region after hanging a new patch (dart 0 = ``v0``) on the walk's first dart."""
        it, gp = entry[0], entry[1]
        return self.region_of(*grow(it, gp, (v0 + 3, v0 + 2, v0 + 1)), (0, 0, 0) + entry[5][1:])

    def closing_options(self, reg, every):
        """The closings of a region as ``(dart pairs, keeps condition (2))``;
        only the valid ones unless ``every``."""
        items, gaps, _, memo, forb = reg
        key = -2 if every else -1
        opts = memo.get(key)
        if opts is None:
            labels, capped, cons = pattern_shape(items, gaps, forb, self.b, self.flags)
            ms = closings(labels, capped) if every else pattern_closings(labels, capped, cons)
            opts = memo[key] = [(tuple((items[i], items[j]) for i, j in m), admissible(labels, cons, m))
                                for m in ms]
        return opts

    def shape_of(self, reg):
        """The plain shape of a region (cached in its memo)."""
        sh = reg[3].get("shape")
        if sh is None:
            sh = reg[3]["shape"] = shape(reg[0], reg[1], self.b)
        return sh

    @staticmethod
    def full_count(shapes, q):
        """The completions of the full cell with ``q`` new patches over regions
        of the plain ``shapes``: ``[z^q]`` of the product of their plain filling
        polynomials, each taken only to the degree the others' Euler bounds leave."""
        return product_coefficient(tuple(sorted(shapes)), q)


@lru_cache(maxsize=1 << 20)
def product_coefficient(shapes, q):
    """``[z^q]`` of the product of the plain filling polynomials of region shapes."""
    bounds = [lower_bound(len(labels), sum(gaps)) for labels, gaps in shapes]
    total = sum(bounds)
    if total > q:
        return 0
    acc = [1] + [0] * q
    for (labels, gaps), lb in zip(shapes, bounds):
        f = filling_polynomial(labels, gaps, q - total + lb)
        nxt = [0] * (q + 1)
        for i, a in enumerate(acc):
            if a:
                for j in range(min(q - i, len(f) - 1) + 1):
                    nxt[i + j] += a * f[j]
        acc = nxt
    return acc[q]
