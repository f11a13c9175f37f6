"""Check of proofs/valid_counting.md (the ear recursion) lemma by lemma, on listed layouts.

Everything is read off generator G's listing of the full cells (``pagenum.iter_codes``) through the dual
quad layout of each PAG (``PAG.darts.quad_layout()``: corner degrees and the quads at each corner); the
counts ``V(w, p)`` of the proof are computed here by filtering that listing, never by the recursion under
test, except in the last test, which compares the recursion with them.
"""
import itertools
import random
from functools import lru_cache

import pytest

from pagenum import from_code, iter_codes
from pagenum.model.corner_pattern import CornerPattern
from pagenum.theory.valid_counting import valid_row


@lru_cache(maxsize=None)
def layouts(m, p):
    """``(corner degrees, quads)`` of every 3-layout of the m-gon with p quads (the PAGs of (m, p))."""
    out = []
    for code in iter_codes(m, p):
        q = from_code(m, code).darts.quad_layout()
        out.append((q.valence[:m], q.quads))
    return tuple(out)


def listed_V(word, p):
    """V(w, p) of §0 from the listing: layouts whose marked corners have degree >= 3."""
    if p == 0:
        return 0
    return sum(all(d >= 3 for d, marked in zip(deg, word) if marked) for deg, _ in layouts(len(word), p))


def piece(word, p, single_edge_ok):
    """The piece series' coefficient of §2 (b): a single edge (p = 0) counts 1 where allowed."""
    return int(single_edge_ok) if p == 0 else listed_V(word, p)


def apex(quads, k):
    """The vertex opposite corner k in the one quad at k (the corner has degree 2)."""
    (q,) = [q for q in quads if k in q]
    return q[(q.index(k) + 2) % 4]


@pytest.mark.parametrize("b", [2, 4, 6, 8, 10])
def test_condition_2_is_a_degree_condition(b):
    """§1: I(k) = I(k+1) iff corner k has degree 2 (b >= 4); for b = 2 iff some corner has degree 2."""
    for p in range(1, 7):
        for code in iter_codes(b, p):
            deg = from_code(b, code).darts.quad_layout().valence[:b]
            for k in range(b):
                flags = tuple(i == k for i in range(b))
                valid = CornerPattern(flags).admits_code(code)
                assert valid == (deg[k] >= 3 if b >= 4 else min(deg) >= 3), (b, p, code, k)


def words(m, rng, n):
    return [tuple(rng.random() < 0.5 for _ in range(m)) for _ in range(n)] + [(True,) * m]


@pytest.mark.parametrize("m,p_max", [(2, 9), (4, 8), (6, 8), (8, 7), (10, 7)])
def test_the_cases_of_a_degree_2_corner(m, p_max):
    """§2: the layouts of X (corner k of degree 2, the other marks kept) split by their apex into
    z V_{w'} (apex interior) and z A_j B_j (apex the corner j), class by class."""
    rng = random.Random(m)
    for w in words(m, rng, 4):
        k = 0
        w = (True,) + w[1:]
        for p in range(1, p_max + 1):
            by_apex = {}
            for deg, quads in layouts(m, p):
                if deg[k] == 2 and all(d >= 3 for i, (d, marked) in enumerate(zip(deg, w)) if marked and i != k):
                    x = apex(quads, k)
                    by_apex[x if x < m else "interior"] = by_apex.get(x if x < m else "interior", 0) + 1
            w_ear = tuple(marked and i not in (1, m - 1) for i, marked in enumerate(w))
            assert by_apex.get("interior", 0) == listed_V(w_ear, p - 1), (m, w, p)
            for j in range(2, m - 1, 2):
                a_word = (False,) + w[2:j] + (False,)
                b_word = (False,) + w[j + 1:m - 1] + (False,)
                want = sum(piece(a_word, s, j == 2 and not w[1]) * piece(b_word, p - 1 - s, j == m - 2 and not w[m - 1])
                           for s in range(p) if not (s == 0 and p - 1 - s == 0 and w[j]))
                assert by_apex.get(j, 0) == want, (m, w, p, j)
            assert set(by_apex) <= {"interior"} | set(range(2, m - 1, 2))


@pytest.mark.parametrize("m,p_max", [(2, 9), (4, 8), (6, 8), (8, 7)])
def test_the_recursion_is_the_listing_for_every_word(m, p_max):
    """(E) as a whole: the degree-word counts of the recursion equal the listing's, for every word."""
    for w in itertools.product((False, True), repeat=m):
        if m == 2 and w.count(True) == 1:
            continue  # b = 2: valid_row reads one mark as two (§1); that word is checked as (True, True)
        assert valid_row(w, p_max)[1:] == tuple(listed_V(w, p) for p in range(1, p_max + 1)), w
