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
                    new = rules.side_regions(entry, entry.moves.index(move))
                    assert [r.darts for r in new] == [it for it, _ in sides]
                    assert [r.full_shape() for r in new] == list(plain)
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


def _closes_by_brute_force(labels, gaps):
    """Independent oracle: some non-crossing matching of the walk glues no dart to its own patch
    or to another spoke and leaves only faces of degree >= 3 with at most one boundary edge (each
    face walked arc by arc: the gap after a position, then the chord from the next one); the
    matchings are generator T's (``iter_matchings``), which shares nothing with G's recursion."""
    from pagenum.generators.matchings import iter_matchings

    n = len(labels)
    for m in iter_matchings(range(n)):
        partner = {a: c for a, c in m} | {c: a for a, c in m}
        if any(labels[a] == labels[c] for a, c in m):
            continue
        seen, good = set(), True
        for start in range(n):
            if start in seen:
                continue
            i, degree, beta = start, 0, 0
            while i not in seen:
                seen.add(i)
                degree += (gaps[i] & 0xFF) + 1
                beta += gaps[i] >> 8
                i = partner[(i + 1) % n]
            good &= degree >= 3 and beta <= 1
        if good:
            return True
    return False


@pytest.mark.parametrize("b,p", [(8, 7), (12, 8)])
def test_the_constant_term_is_the_brute_force_closing_test(b, p):
    """The filling polynomial's constant term (the oracle's only exact bit past ``LARGE``) is
    non-zero exactly where some non-crossing matching closes the shape, on every shape G met
    with at most 14 open darts, and it counts ``closings``; both answers occur."""
    from pagenum.generators.filling import filling_polynomial
    from pagenum.generators.regions import closings

    rules, _ = _met(b, p)
    answers = set()
    for key in rules.book.shapes:
        labels, gaps, _ = key
        if len(labels) <= 14:
            want = _closes_by_brute_force(labels, gaps)
            count = filling_polynomial(labels, gaps, 0)[0]
            assert bool(count) == want and count == len(closings(labels, gaps)), key
            answers.add(want)
    assert answers == {True, False}


@pytest.mark.parametrize("b,p,pattern", [(8, 7, "NCCNCNCC"), (12, 8, "CNNCCCCNNCCC")])
def test_the_pattern_constant_term_counts_the_admissible_closings(b, p, pattern):
    """Under a pattern shape's constraints the constant term counts the plain closings that are
    admissible (``pattern_closings``: each closing checked against the forbidden classes); some
    shapes close plainly but not validly."""
    from pagenum.generators.filling import pattern_filling
    from pagenum.generators.pattern_regions import pattern_closings
    from pagenum.generators.regions import closings

    rules, _ = _met(b, p, pattern)
    only_plain = 0
    for labels, gaps, cons in rules.book.shapes:
        if cons is None or len(labels) > 14:
            continue
        valid = len(pattern_closings(labels, gaps, cons))
        assert pattern_filling(labels, gaps, cons, 0)[0] == valid
        only_plain += bool(closings(labels, gaps)) and not valid
    assert only_plain > 0
