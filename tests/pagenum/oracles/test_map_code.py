"""pagenum.oracles.map_code: a second canonical form (darts, rooted at vertex b), and
generator T de-duplicated by it, against G's canonical code and the counts."""
import random

import pytest

import pagenum
from pagenum import PAG, iter_pags
from pagenum.generators.tree_gluing import count_tree
from pagenum.oracles.map_code import count_tree_by_map_code, pag_map_code


def shuffled(pag, rng):
    """The same map with the patches renumbered and each patch's side labels turned."""
    b, p = pag.b, pag.p
    perm = list(range(p))
    rng.shuffle(perm)
    turn = [rng.randrange(4) for _ in range(p)]
    new = lambda v: v if v <= b else b + 1 + perm[v - b - 1]  # noqa: E731
    nbr = [[0] * 4 for _ in range(p)]
    mate = [[0] * 4 for _ in range(p)]
    for j in range(p):
        for s in range(4):
            v, m = pag.nbr[j][s], pag.mate[j][s]
            t = (s + turn[j]) % 4
            nbr[perm[j]][t] = new(v)
            mate[perm[j]][t] = m if v <= b else (m + turn[v - b - 1]) % 4
    I = [new(v) for v in pag.I]
    return PAG(b, p, tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate)))


@pytest.mark.parametrize("b,p", [(6, 6), (8, 6), (2, 8), (4, 8)])
def test_equal_codes_iff_same_pag(b, p):
    pags = list(iter_pags(b, p))
    codes = [pag_map_code(g) for g in pags]
    assert len(set(codes)) == len(pags)
    rng = random.Random(1)
    for g, c in zip(pags, codes):
        h = shuffled(g, rng)
        assert h.code == g.code and pag_map_code(h) == c


@pytest.mark.parametrize("b,p", [(6, 6), (8, 6), (10, 6)])
def test_T_deduplicated_by_the_map_code(b, p):
    r = count_tree_by_map_code(b, p)
    assert r["distinct"] == count_tree(b, p) == pagenum.count(b, p)
    assert r["raw"] > r["distinct"]


@pytest.mark.slow
@pytest.mark.parametrize("b,p", [(4, 7), (6, 7), (8, 7), (2, 8)])
def test_T_deduplicated_by_the_map_code_larger(b, p):
    # bench/dedup_check.py does (10, 9), (12, 8), (12, 9), the disputed cells
    assert count_tree_by_map_code(b, p)["distinct"] == pagenum.count(b, p)
