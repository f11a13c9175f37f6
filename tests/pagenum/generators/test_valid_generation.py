"""Generator G under a corner pattern: the valid-only search emits exactly
the codes of the full catalog that satisfy condition (2), in the same order, and each one's
full-cell rank is its position in the full catalog.

The oracle is the full catalog of G without a pattern, filtered by
:meth:`pagenum.model.corner_pattern.CornerPattern.admits_code` (condition (2) read off the finished
code), and its positions.  Cells covered: every cell b <= 10, p <= 8 and (2|4|6, 9) with five patterns each
(all-convex, all-non-convex, three seeded random ones; all-non-convex and one random one on the cells
of 500 PAGs or more), (12, 5..7) with the Flow Passage pattern and a random one, (8, p = 4..7) with 40 random
patterns (hypothesis); the slow test adds (12, 9) with the Flow Passage pattern, (12, 8) with it and a
random one, (10, 9) with a random one and (8, 9) with two: every cell b <= 12, p <= 9 that holds a PAG.
"""
import random

import pytest
from hypothesis import given, settings, strategies as st

from pagenum.generators.canonical_growth import iter_codes, iter_ranked_codes, search_stats
from pagenum.generators.parallel_listing import iter_codes_sharded
from pagenum.model.corner_pattern import CornerPattern
from tests.helpers import slow_params

FLOW_PASSAGE = "CNNCCCCNNCCC"  # paramopt's corner_flags of the Flow Passage, corners="geometry"
_FULL = {}


def full(b, p):
    if (b, p) not in _FULL:
        _FULL[(b, p)] = list(iter_codes(b, p))
    return _FULL[(b, p)]


def patterns(b, k, seed):
    rng = random.Random(seed * 1000 + b)
    out = [CornerPattern.convex(b), CornerPattern((True,) * b)]
    return out + [CornerPattern(tuple(rng.random() < 0.5 for _ in range(b))) for _ in range(k)]


def check(b, p, pattern):
    codes = full(b, p)
    want = [(i, c) for i, c in enumerate(codes) if pattern.admits_code(c)]
    assert list(iter_codes(b, p, pattern=pattern)) == [c for _, c in want], (b, p, str(pattern))
    assert list(iter_ranked_codes(b, p, pattern)) == want, (b, p, str(pattern))


SMALL = [(b, p) for b in range(2, 11, 2) for p in range(1, 9)] + [(2, 9), (4, 9), (6, 9)]


@pytest.mark.parametrize("b,p", slow_params(SMALL, [(8, 8), (10, 8), (4, 9), (6, 9)]))
def test_valid_only_g_is_the_filter_of_the_full_catalog(b, p):
    chosen = patterns(b, 3, p)
    for pattern in chosen if len(full(b, p)) < 500 else chosen[1:3]:
        check(b, p, pattern)


@pytest.mark.parametrize("p", [5, 6, 7])
def test_b12_flow_passage_and_a_random_pattern(p):
    for pattern in [CornerPattern.parse(FLOW_PASSAGE), patterns(12, 1, p)[2]]:
        check(12, p, pattern)


@pytest.mark.slow
@pytest.mark.parametrize("b,p", [(12, 9), (12, 8), (10, 9), (8, 9)])
def test_larger_cells(b, p):
    """(12, 9) with the Flow Passage pattern, (12, 8) with it and a random one, (10, 9) with a random
    one, (8, 9) with two."""
    chosen = {(12, 9): [CornerPattern.parse(FLOW_PASSAGE)],
              (12, 8): [CornerPattern.parse(FLOW_PASSAGE)] + patterns(12, 1, 8)[2:],
              (10, 9): patterns(10, 1, 9)[2:], (8, 9): patterns(8, 2, 9)[2:]}[(b, p)]
    for pattern in chosen:
        check(b, p, pattern)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.booleans(), min_size=8, max_size=8), st.integers(4, 7))
def test_random_patterns_b8(flags, p):
    check(8, p, CornerPattern(tuple(flags)))


@pytest.mark.parametrize("b,p,depth", [(8, 6, 3), (10, 7, 5), (6, 6, 2)])
def test_prefixes_and_split_depth_keep_their_meaning(b, p, depth):
    """The plan at a depth, each prefix run on its own, is the serial output; a prefix item's
    rank is the rank of its first code; the prefixes hold those of the full plan that hold a valid code, and
    any other holds no PAG at all."""
    for pattern in patterns(b, 2, depth)[1:]:
        plan = list(iter_ranked_codes(b, p, pattern, split_depth=depth))
        serial = list(iter_ranked_codes(b, p, pattern))
        joined = []
        for item in plan:
            if item[0] == "code":
                joined.append(item[1])
                continue
            below = list(iter_ranked_codes(b, p, pattern, prefix=item[1]))
            assert below == list(iter_ranked_codes(b, p, pattern, prefix=item[1], start=item[2]))
            assert [c for _, c in below] == list(iter_codes(b, p, prefix=item[1], pattern=pattern))
            assert not below or below[0][0] >= item[2]
            joined += below
        assert joined == serial
        full_prefixes = [it[1] for it in iter_codes(b, p, split_depth=depth) if it[0] == "prefix"]
        valid_prefixes = [it[1] for it in iter_codes(b, p, split_depth=depth, pattern=pattern) if it[0] == "prefix"]
        for extra in set(valid_prefixes) - set(full_prefixes):  # the oracles differ: a dead branch of the pattern's
            assert not list(iter_codes(b, p, prefix=extra))
        holding = [q for q in full_prefixes if any(True for _ in iter_codes(b, p, prefix=q, pattern=pattern))]
        assert set(holding) <= set(valid_prefixes)


def test_two_workers_give_the_serial_output():
    pattern = CornerPattern.parse("NCCNCNCC")
    serial = list(iter_ranked_codes(8, 7, pattern))
    assert list(iter_codes_sharded(8, 7, 2, depth=4, pattern=pattern, ranked=True)) == serial
    assert list(iter_codes_sharded(8, 7, 2, depth=4, pattern=pattern)) == [c for _, c in serial]


def test_no_pattern_and_all_convex_are_the_full_catalog():
    assert list(iter_codes(8, 7, pattern="CCCCCCCC")) == full(8, 7)
    assert list(iter_ranked_codes(8, 7, None)) == list(enumerate(full(8, 7)))


def test_fewer_branches_than_the_full_search():
    """The valid-only search enters fewer branches than G on the full cell and leaves a
    part of them dead (the oracle is exact only for few patches); the counts are what bench/ reports."""
    s = search_stats(10, 7, "NCCNCCNCCN")
    f = search_stats(10, 7)
    assert s["codes"] == sum(1 for c in full(10, 7) if CornerPattern.parse("NCCNCCNCCN").admits_code(c))
    assert s["entered"] < f["entered"] / 3 and 0 <= s["dead"] < s["entered"]


def test_a_bad_pattern_is_a_domain_error():
    from pagenum.errors import PatternError

    with pytest.raises(PatternError):
        list(iter_codes(8, 5, pattern="NCNC"))
    with pytest.raises(PatternError):
        list(iter_ranked_codes(8, 5, "NCNCNCNX"))
