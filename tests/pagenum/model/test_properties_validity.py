"""Property tests: condition (2) against the quad layout, and Lemma 1.

* ``PAG.is_valid_for`` (I(k) != I(k+1) at every non-convex corner k) agrees
  with a check made on the dual layout alone: at a non-convex corner the two
  segments may not lie on one patch, i.e. no layout corner shared by segments
  k and k+1 may carry a single patch corner (valence 2).  For b >= 4 the only
  shared corner is layout vertex k-1; for b = 2 the two segments share both
  corners (proofs/fewest_patches.md, Theorem 1).
* Lemma 1 (proofs/lemma1.md) for random even b in 2..200; odd b is refused.
"""
from functools import lru_cache

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from pagenum import count, from_code, iter_codes, quad_layout
from pagenum.oracles.check import check_pag
from pagenum.theory.lemma1 import lemma1

# cells small enough to list once (about 2700 PAGs), covering b = 2..10
CELLS = ([(2, p) for p in range(6, 10)] + [(4, 1)] + [(4, p) for p in range(5, 10)]
         + [(6, p) for p in range(2, 9)] + [(8, p) for p in range(3, 9)] + [(10, p) for p in range(4, 8)])


@lru_cache(maxsize=None)
def _codes(b, p):
    return tuple(iter_codes(b, p))


def _shared_corners(b, k):
    """Layout vertices that are ends of both segment k and segment k+1.
    Segment k runs from corner k-1 to corner k, i.e. from layout vertex
    k-2 to layout vertex k-1 (mod b)."""
    ends = lambda seg: {(seg - 2) % b, (seg - 1) % b}  # noqa: E731
    return ends(k) & ends(k % b + 1)


def layout_valid(pag, nonconvex):
    """Condition (2) decided on the quad layout only."""
    b = pag.b
    lay = quad_layout(pag)
    corners_at = [0] * lay.vertices  # patch corners at each layout vertex
    for quad in lay.quads:
        for v in quad:
            corners_at[v] += 1
    for v in range(b):
        assert corners_at[v] == lay.valence[v] - 1  # a corner's valence counts its two segments' edge
    return all(not nonconvex[k - 1] or all(corners_at[v] >= 2 for v in _shared_corners(b, k))
               for k in range(1, b + 1))


@st.composite
def member_and_pattern(draw):
    b, p = draw(st.sampled_from(CELLS))
    codes = _codes(b, p)
    code = codes[draw(st.integers(0, len(codes) - 1))]
    flags = draw(st.lists(st.booleans(), min_size=b, max_size=b))
    return from_code(b, code), flags


def test_pool_is_the_full_cells():
    for b, p in CELLS:
        assert len(_codes(b, p)) == count(b, p) > 0


@settings(max_examples=300, deadline=None)
@given(member_and_pattern())
def test_condition_2_agrees_with_the_layout(case):
    pag, flags = case
    assert pag.is_valid_for(flags) == layout_valid(pag, flags)


@settings(max_examples=100, deadline=None)
@given(member_and_pattern())
def test_single_non_convex_corner(case):
    """One non-convex corner at a time: for b >= 4 the verdict is the valence
    of that corner alone."""
    pag, _ = case
    b = pag.b
    lay = quad_layout(pag)
    for k in range(1, b + 1):
        flags = [j == k - 1 for j in range(b)]
        assert pag.is_valid_for(flags) == layout_valid(pag, flags)
        if b >= 4:
            assert pag.is_valid_for(flags) == (lay.valence[k - 1] >= 3)


def test_b2_needs_both_corners():
    """b = 2: a patch can hold both segments with one of its corners alone at
    one domain corner and two of its corners at the other (a pinched patch), so
    the valence of a single corner does not decide (2) there."""
    found = 0
    for code in _codes(2, 7):
        pag = from_code(2, code)
        lay = quad_layout(pag)
        if pag.I[0] == pag.I[1]:
            assert sorted(lay.valence[:2])[0] == 2 < max(lay.valence[:2])
            assert not pag.is_valid_for([True, False]) and not layout_valid(pag, [True, False])
            found += 1
    assert found == 2


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(st.integers(1, 100).map(lambda h: 2 * h))
@example(2)
@example(4)
@example(6)
@example(200)
def test_lemma1_random_even_b(b):
    pag = lemma1(b)
    report = check_pag(pag)
    assert report.ok, str(report)
    assert (pag.b, pag.p) == (b, {2: 6, 4: 5}.get(b, b + b // 2))
    assert pag.is_valid_for([True] * b)
    assert all(pag.I[k] != pag.I[(k + 1) % b] for k in range(b))
    assert layout_valid(pag, [True] * b)
    if b > 4:
        assert len(set(pag.I)) == b  # one outer patch per segment


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 100).map(lambda h: 2 * h + 1))
def test_lemma1_refuses_odd_b(b):
    try:
        lemma1(b)
    except ValueError as exc:
        assert "even" in str(exc) and str(b) in str(exc)
    else:
        raise AssertionError(f"lemma1({b}) did not raise")
