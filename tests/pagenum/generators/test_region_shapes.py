"""Generator G's decisions learnt per region shape (pagenum.generators.region_shapes) are
those of the region's own darts: checked here against the region walk built directly
(split, grow, shape of pagenum.generators.regions) on every region G met."""
from __future__ import annotations

from itertools import accumulate

import pytest

from pagenum.generators.canonical_growth import CanonicalGrowth, rules_for
from pagenum.generators.regions import cap, closes, grow, lower_bound, shape, side_bounds, split


def _met(b, p, pattern=None):
    rules = rules_for(b, p, pattern)
    CanonicalGrowth(b, p, rules).run()
    return rules, [reg for reg in rules.known.values() if reg.entries]


@pytest.mark.parametrize("b,p,pattern", [(8, 7, None), (10, 7, None), (10, 7, "NCCNCNCCNC")])
def test_every_entry_is_the_split_of_its_own_darts(b, p, pattern):
    rules, regions = _met(b, p, pattern)
    checked = 0
    for reg in regions:
        gaps = reg.shape.key[1]
        for dart, entry in reg.entries.items():
            i = reg.darts.index(dart)
            walk, gp = reg.darts[i:] + reg.darts[:i], gaps[i:] + gaps[:i]
            assert entry.walk == walk
            partners = [m.partner for m in entry.moves]
            assert partners == sorted(partners) and set(partners) <= set(walk[1::2])
            for move, plain in zip(entry.moves, entry.sides):
                j = walk.index(move.partner)
                sides = [(it, g) for it, g in split(walk, gp, j) if it is not None]
                assert not any(it is None and not closes(g) for it, g in split(walk, gp, j))
                assert list(plain) == [shape(it, g, b) for it, g in sides]
                if move.mask:
                    assert [r.darts for r in move.regions] == [it for it, _ in sides]
                    assert [r.full_shape() for r in move.regions] == list(plain)
                checked += 1
            for placed, grown in entry.grown.items():
                v0 = b + 4 * placed
                it, g = grow(walk, gp, (v0 + 3, v0 + 2, v0 + 1))
                assert grown.darts == it and grown.full_shape() == shape(it, g, b)
    assert checked > 500


def test_side_bounds_are_the_bounds_of_the_sides_built():
    rules, regions = _met(10, 7)
    seen = 0
    for sh in rules.book.shapes.values():
        labels, gaps, _ = sh.key
        n = len(labels)
        before = list(accumulate(gaps, initial=0))
        for j in range(1, n, 2):
            want = tuple(0 if it is None else lower_bound(len(it), sum(cap(x) for x in g))
                         for it, g in split(labels, gaps, j))
            assert side_bounds(n, gaps, before, gaps[0], j) == want
            seen += 1
    assert seen > 1000
