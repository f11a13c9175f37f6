"""Check of proofs/appendix_a_completeness.md: T's raw candidates are exactly
the pairs (PAG, spanning tree of its inner multigraph); the canonical-tree
filter keeps one per PAG; the paper's duplicate bound, where it is tight."""
from collections import Counter
from functools import lru_cache
from itertools import combinations
from math import comb

import pytest
import sympy as sp

from pagenum import count, iter_codes, iter_pags
from pagenum.oracles.spanning import inner_edges, integer_determinant, laplacian, spanning_tree_count
from pagenum.generators.ternary_trees import count_ternary_trees
from pagenum.generators.tree_gluing import iter_candidates, iter_codes_tree, tree_stats

EVEN_B = range(2, 13, 2)
SMALL = [(b, p) for b in EVEN_B for p in range(1, 7)]
CELLS = [(b, p) for b in EVEN_B for p in range(1, 8)]


@lru_cache(maxsize=None)
def cell(b, p):
    """The PAGs of (b, p) from generator G."""
    return tuple(iter_pags(b, p))


# ------------------------------------------------------------ written afresh
def _edges(pag):
    """Inner edges as dart pairs ((patch, side), (patch, side)), 0-based patches."""
    b = pag.b
    out = []
    for j, row in enumerate(pag.nbr):
        for s, v in enumerate(row):
            if v > b and (j, s) < (v - b - 1, pag.mate[j][s]):
                out.append(((j, s), (v - b - 1, pag.mate[j][s])))
    return out


def _spanning_trees(pag):
    """Every spanning tree of the inner multigraph, as a set of darts, by brute
    force over the (p-1)-subsets of the edges (union-find for cycles)."""
    edges = _edges(pag)
    for subset in combinations(edges, pag.p - 1):
        root = list(range(pag.p))

        def find(x):
            while root[x] != x:
                x = root[x]
            return x

        for (j, _), (q, _) in subset:
            a, c = find(j), find(q)
            if a == c:
                break
            root[a] = c
        else:
            yield frozenset(d for e in subset for d in e)


def _bfs_tree(pag):
    """Darts of the breadth-first spanning tree from I(b): root entered from b,
    each patch's darts read counter-clockwise from its entry dart."""
    b = pag.b
    root = pag.I[b - 1] - b - 1
    entry = {root: pag.nbr[root].index(b)}
    queue, darts = [root], set()
    for u in queue:
        for r in (1, 2, 3):
            s = (entry[u] + r) % 4
            v = pag.nbr[u][s]
            if v > b and v - b - 1 not in entry:
                q = v - b - 1
                entry[q] = pag.mate[u][s]
                darts |= {(u, s), (q, entry[q])}
                queue.append(q)
    return frozenset(darts)


def _as_candidate(pag, tree):
    """(I, nbr, mate) of ``pag`` as T writes a candidate with tree ``tree``:
    nodes numbered in preorder from I(b) (children in counter-clockwise slot
    order after the parent dart), each node's parent dart (for the root: the
    dart to b) written as side S."""
    b = pag.b
    root = pag.I[b - 1] - b - 1
    order, entry = [], {}

    def visit(u, e):
        entry[u] = e
        order.append(u)
        for r in (1, 2, 3):
            s = (e + r) % 4
            if (u, s) in tree:
                visit(pag.nbr[u][s] - b - 1, pag.mate[u][s])

    visit(root, pag.nbr[root].index(b))
    assert len(order) == pag.p
    new = {u: n for n, u in enumerate(order)}
    nbr, mate = [], []
    for u in order:
        rn, rm = [], []
        for r in range(4):
            s = (entry[u] + r) % 4
            v = pag.nbr[u][s]
            if v <= b:
                rn.append(v)
                rm.append(-1)
            else:
                q = v - b - 1
                rn.append(b + 1 + new[q])
                rm.append((pag.mate[u][s] - entry[q]) % 4)
        nbr.append(tuple(rn))
        mate.append(tuple(rm))
    I = tuple(b + 1 + new[v - b - 1] for v in pag.I)
    return I, tuple(nbr), tuple(mate)


# ------------------------------------------------------------- matrix-tree
@pytest.mark.parametrize("b,p", SMALL)
def test_kirchhoff_count_equals_brute_force(b, p):
    for n, pag in enumerate(cell(b, p)):
        trees = list(_spanning_trees(pag))
        assert len(trees) == len(set(trees)) == spanning_tree_count(pag)
        if n < 20:  # sympy's determinant of the reduced Laplacian, on a sample
            lap = sp.Matrix(laplacian(pag))
            assert lap[1:, 1:].det() == len(trees)
            assert sum(lap.row(0)) == 0


def test_integer_determinant():
    for m in ([[2, -1, 0], [-1, 2, -1], [0, -1, 2]], [[0, 1], [1, 0]], [[0, 0], [1, 1]], [[5]],
              [[0, 2, 1], [3, 0, 4], [1, 1, 0]]):
        assert integer_determinant(m) == sp.Matrix(m).det()
    assert integer_determinant([]) == 1


# ------------------------------------------------------ candidates <-> (PAG, tree)
@pytest.mark.parametrize("b,p", SMALL)
def test_raw_candidates_are_the_pairs_pag_spanning_tree(b, p):
    pairs = Counter(_as_candidate(pag, t) for pag in cell(b, p) for t in _spanning_trees(pag))
    raw = Counter((I, nbr, mate) for _, I, nbr, mate in iter_candidates(b, p, "raw"))
    assert raw == pairs
    assert set(raw.values()) <= {1}


@pytest.mark.parametrize("b,p", SMALL + [(2, 7)])
def test_raw_multiplicity_is_the_number_of_spanning_trees(b, p):
    st = tree_stats(b, p)
    G = {pag.code: pag for pag in cell(b, p)}
    assert set(st["multiplicity"]) == set(G)  # completeness: every PAG arises
    for code, m in st["multiplicity"].items():
        assert m == spanning_tree_count(G[code])
    assert st["raw"] == sum(spanning_tree_count(g) for g in G.values())
    if G:
        assert st["max_repeats_within_tree"] == 1  # PAGs from one tree are different


@pytest.mark.parametrize("b,p", SMALL + [(2, 7), pytest.param(12, 7, marks=pytest.mark.slow)])
def test_canonical_tree_keeps_the_bfs_tree_once_per_pag(b, p):
    kept = [(I, nbr, mate) for _, I, nbr, mate in iter_candidates(b, p, "canonical-tree")]
    assert Counter(kept) == Counter(_as_candidate(pag, _bfs_tree(pag)) for pag in cell(b, p))
    codes = list(iter_codes_tree(b, p, mode="canonical-tree"))
    assert len(codes) == len(set(codes)) == count(b, p)
    assert set(codes) == {pag.code for pag in cell(b, p)}


# ------------------------------------------------------- the duplicate bound
@pytest.mark.parametrize("b,p", CELLS)
def test_duplicate_bound_and_where_it_is_tight(b, p):
    M = 2 * p - b + 2
    for pag in cell(b, p):
        edges = inner_edges(pag)
        assert len(edges) == 2 * p - b // 2 == p - 1 + M // 2
        tau = spanning_tree_count(pag)
        bound = comb(p - 1 + M // 2, M // 2)
        assert 1 <= tau <= bound
        degrees = Counter(v for e in edges for v in e)
        is_cycle = len(edges) == p and all(degrees[j] == 2 for j in range(p))
        # tight exactly when the inner graph is a tree (M = 0) or a p-cycle (M = 2)
        assert (tau == bound) == (M == 0 or (M == 2 and is_cycle))
    if M == 2 and p >= 3:
        assert sum(spanning_tree_count(g) == p for g in cell(b, p)) == 2


def test_tree_cells_hold_t_p_pags():
    """i = 0 (M = 0): the inner graph is a tree, so the cell (b, b/2 - 1) has
    one PAG per ternary tree."""
    for b in range(4, 15, 2):
        p = b // 2 - 1
        assert count(b, p) == count_ternary_trees(p)
        if b <= 12:
            assert len(list(iter_codes(b, p))) == count_ternary_trees(p)
            assert all(spanning_tree_count(g) == 1 for g in cell(b, p))

