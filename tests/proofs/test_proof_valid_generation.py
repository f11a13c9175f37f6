"""Check of proofs/valid_generation.md: the cut sees final values and fires exactly on invalid PAGs
(Lemma 1), the pattern filling polynomial counts valid completions exactly (Lemma 3), the valid-only
listing is the filter (Theorem 1), and the rank bookkeeping adds up (Theorem 2: truncated products
against sympy, prefix ranks against the full catalog's decision sequences).

Oracles: the full catalog of G without a pattern, PAG.is_valid_for on the built PAG, sympy."""
import itertools
import random

import pytest
import sympy as sp

from pagenum.generators.canonical_growth import iter_codes, iter_ranked_codes, rules_for
from pagenum.generators.filling import filling_polynomial, pattern_filling, product_coefficient
from pagenum.generators.pattern_regions import pattern_shape
from pagenum.generators.pattern_rules import initial_pattern_region
from pagenum.model.corner_pattern import CornerPattern
from pagenum.model.pag import PAG


def all_patterns(b):
    return [CornerPattern(f) for f in itertools.product((False, True), repeat=b)]


def some_patterns(b, k, seed=11):
    rng = random.Random(seed)
    return [CornerPattern(tuple(rng.random() < 0.5 for _ in range(b))) for _ in range(k)]


def decisions(b, code):
    """G's decisions of a code: partners at the open positions in increasing order (position 0 is preset)."""
    filled, out = {0}, []
    for pos in range(1, len(code)):
        if pos not in filled:
            filled.add(pos)
            out.append(code[pos])
            if code[pos] >= b:
                filled.add(code[pos] - b)
    return out


def cut_fires(b, code, flags):
    """Replay the decisions: does some gluing of a spoke meet a linked neighbour already on that patch?"""
    owner = {0: 0}
    filled = {0}
    for pos in range(1, len(code)):
        if pos in filled:
            continue
        filled.add(pos)
        y = code[pos]
        if y >= b:
            filled.add(y - b)
            continue
        t = pos >> 2
        for s, corner in ((y - 1) % b, (y - 1) % b), ((y + 1) % b, y):
            if flags[corner] and owner.get(s) == t:
                return True
        owner[y] = t
    return False


@pytest.mark.parametrize("b,p", [(b, p) for b in (2, 4, 6, 8) for p in range(1, 8)])
def test_lemma1_the_cut_fires_exactly_on_invalid_pags(b, p):
    pats = all_patterns(b) if b <= 6 else some_patterns(b, 8)
    for code in iter_codes(b, p):
        pag = PAG.from_code(b, code)
        for pat in pats:
            assert cut_fires(b, code, pat.flags) == (not pag.is_valid_for(list(pat.flags)))


def initial_count(b, p, pattern):
    items, gaps, forbidden = initial_pattern_region(b, pattern.flags)
    labels, capped, cons = pattern_shape(items, gaps, forbidden, b, pattern.flags)
    assert rules_for(b, p, pattern).initial().shape.key == (labels, capped, cons if any(cons) else None)
    return pattern_filling(labels, capped, cons, p - 1)[p - 1]


@pytest.mark.parametrize("b,p", [(b, p) for b in (2, 4, 6, 8) for p in range(1, 7)])
def test_lemma3_pattern_filling_counts_the_valid_pags(b, p):
    codes = list(iter_codes(b, p))
    for pat in all_patterns(b) if b <= 6 else some_patterns(b, 8):
        assert initial_count(b, p, pat) == sum(1 for c in codes if pat.admits_code(c)), str(pat)


@pytest.mark.parametrize("p", [*range(1, 7), pytest.param(7, marks=pytest.mark.slow)])
def test_theorem1_every_pattern_of_b6(p):
    codes = list(iter_codes(6, p))
    for pat in all_patterns(6):
        assert list(iter_codes(6, p, pattern=pat)) == [c for c in codes if pat.admits_code(c)]


def test_theorem2_truncated_products_are_the_products():
    b, p, pat = 10, 7, CornerPattern.parse("NCCNCNCCNC")
    list(iter_ranked_codes(b, p, pat))
    shapes = sorted({reg.full_shape() for reg in rules_for(b, p, pat).known.values() if len(reg.darts) <= 12})
    rng = random.Random(3)
    z = sp.Symbol("z")
    for _ in range(150):
        picked = rng.sample(shapes, rng.randint(1, 3))
        q = rng.randint(0, 6)
        product = sp.Integer(1)
        for labels, gaps in picked:
            product *= sum(c * z ** k for k, c in enumerate(filling_polynomial(labels, gaps, q)))
        want = sp.Poly(sp.expand(product), z).coeff_monomial(z ** q) if product != 0 else 0
        assert product_coefficient(tuple(sorted(picked)), q) == want


@pytest.mark.parametrize("b,p,depth", [(8, 7, 4), (10, 6, 3), (6, 6, 5)])
def test_theorem2_prefix_ranks_count_the_full_codes_before(b, p, depth):
    codes = list(iter_codes(b, p))
    seqs = [tuple(decisions(b, c)) for c in codes]
    for pat in some_patterns(b, 3, seed=depth):
        for item in iter_ranked_codes(b, p, pat, split_depth=depth):
            if item[0] == "prefix":
                _, path, rank = item
                assert rank == sum(1 for s in seqs if s[:depth] < path)
            else:
                rank, code = item[1]
                assert codes[rank] == code
