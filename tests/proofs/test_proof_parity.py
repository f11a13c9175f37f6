"""Check of proofs/parity.md: a PAG (or a valid MPP) needs an even b."""

import pytest
import sympy as sp

from pagenum import count, iter_codes, iter_pags
from pagenum.oracles.check import check_pag
from pagenum.theory.lemma1 import lemma1
from pagenum.generators.matchings import iter_gapped
from pagenum.generators.tree_gluing import count_tree, iter_codes_tree, iter_pags_tree, tree_stats
from tests.helpers import even_gap_sequences as _even_gap_sequences

ODD_B = range(1, 16, 2)


def test_handshake_congruences_symbolically():
    p, k = sp.symbols("p k", integer=True)
    b = 2 * k + 1
    assert sp.Mod(4 * p + b, 2) == 1  # |S| = 4p + b curves paired by (R1)
    assert sp.Mod(4 * p + 3 * b, 2) == 1  # degree sum of the PAG, (G1)
    # and with an even b both sums are even
    assert sp.Mod(4 * p + 2 * k, 2) == 0 and sp.Mod(4 * p + 3 * (2 * k), 2) == 0


def test_handshake_congruences_numerically():
    for b in range(1, 42):
        for p in range(1, 21):
            assert ((4 * p + b) % 2 == 0) == (b % 2 == 0)
            assert ((4 * p + 3 * b) % 2 == 0) == (b % 2 == 0)


def _calls(b, p):
    return {
        "iter_codes": lambda: next(iter(iter_codes(b, p)), None),
        "iter_pags": lambda: next(iter(iter_pags(b, p)), None),
        "count": lambda: count(b, p),
        "iter_pags_tree dedup": lambda: next(iter(iter_pags_tree(b, p, "dedup")), None),
        "iter_pags_tree raw": lambda: next(iter(iter_pags_tree(b, p, "raw")), None),
        "iter_pags_tree canonical-tree": lambda: next(iter(iter_pags_tree(b, p, "canonical-tree")), None),
        "iter_codes_tree": lambda: next(iter(iter_codes_tree(b, p)), None),
        "count_tree": lambda: count_tree(b, p),
        "tree_stats": lambda: tree_stats(b, p),
        "lemma1": lambda: lemma1(b),
    }


@pytest.mark.parametrize("b", ODD_B)
def test_generators_refuse_odd_b_with_a_reason(b):
    for p in (1, 3, 6):
        for name, call in _calls(b, p).items():
            with pytest.raises(ValueError, match="even") as info:
                call()
            assert f"b = {b}" in str(info.value) or f"b={b}" in str(info.value), name


@pytest.mark.parametrize("b", [1, 3, 5, 7, 9])
def test_odd_b_leaves_cannot_be_paired(b):
    for p in range(1, 7):
        n, k = 2 * p + 1, b - 1
        assert (n - k) % 2 == 1  # 2p + 2 - b leaves to pair: odd
        assert _even_gap_sequences(n, k) == []
        assert list(iter_gapped(n, k)) == []


def test_every_even_b_has_pags():
    least = {}
    for b in range(2, 13, 2):
        for p in range(1, 9):
            pags = list(iter_pags(b, p))
            if pags:
                least[b] = p
                assert all(check_pag(g).ok for g in pags)
                assert count_tree(b, p, mode="canonical-tree") == len(pags) == count(b, p)
                break
    assert least == {2: 6, 4: 1, 6: 2, 8: 3, 10: 4, 12: 5}
    for b in range(2, 13, 2):
        assert check_pag(lemma1(b)).ok
