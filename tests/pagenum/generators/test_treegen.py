"""Generator T (App. A.2 by ternary trees) against closed forms, brute force
and generator G."""
from collections import Counter
from fractions import Fraction
from itertools import combinations
from math import comb

import networkx as nx
import pytest

from pagenum.model.canonical import canonical_code
from pagenum import from_code
from pagenum.generators.matchings import (
    count_gapped, count_matchings, count_separators, iter_gapped, iter_matchings, iter_separators,
)
from pagenum.model.pag import PAG
from pagenum.generators.ternary_trees import (
    count_by_recursion, count_ternary_trees, iter_ternary_trees, paper_recursion, parse,
)
from pagenum.generators.tree_gluing import (
    _assemble, iter_candidates, _tree_info, count_tree, iter_codes_tree, iter_pags_tree, paper_bounds,
    tree_stats,
)

EVEN_B = (2, 4, 6, 8, 10, 12)


# ---------------------------------------------------------------- ternary trees
@pytest.mark.parametrize("p", range(1, 8))
def test_ternary_iteration_matches_closed_form(p):
    words = list(iter_ternary_trees(p))
    assert len(words) == comb(3 * p, p) // (2 * p + 1) == count_ternary_trees(p)
    assert len(set(words)) == len(words)
    for w in words:
        parent, _, child = parse(w)
        assert len(w) == 3 * p and len(parent) == p
        assert sum(c is None for row in child for c in row) == 2 * p + 1


def test_tree_recursions():
    assert [count_ternary_trees(p) for p in range(1, 6)] == [1, 3, 12, 55, 273]
    assert [paper_recursion(p) for p in range(1, 6)] == [1, 3, 12, 55, 273]
    for p in range(1, 11):
        assert paper_recursion(p) == count_by_recursion(p) == count_ternary_trees(p)


def test_parse_rejects_bad_words():
    with pytest.raises(ValueError):
        parse((1, 0, 0))
    with pytest.raises(ValueError):
        parse((0, 0, 0, 0))


# -------------------------------------------------------------------- matchings
def _crossing(m):
    return any(a < c < b < d or c < a < d < b for (a, b), (c, d) in combinations(m, 2))


def _all_perfect(points):
    if not points:
        yield ()
        return
    x = points[0]
    for i in range(1, len(points)):
        rest = points[1:i] + points[i + 1:]
        for m in _all_perfect(rest):
            yield ((x, points[i]),) + m


@pytest.mark.parametrize("m", range(0, 8))
def test_matchings_catalan(m):
    catalan = comb(2 * m, m) // (m + 1)
    ms = list(iter_matchings(range(2 * m)))
    assert len(ms) == len(set(ms)) == count_matchings(2 * m) == catalan
    assert count_matchings(2 * m + 1) == 0
    if m <= 5:  # against brute force: all perfect matchings, filtered
        brute = {tuple(sorted(x)) for x in _all_perfect(tuple(range(2 * m))) if not _crossing(x)}
        assert {tuple(sorted(x)) for x in ms} == brute


@pytest.mark.parametrize("n,k", [(1, 0), (3, 3), (5, 1), (7, 3), (9, 5), (11, 1), (13, 7), (8, 2)])
def test_separators_and_gapped(n, k):
    seqs = list(iter_separators(n, k))
    assert len(seqs) == count_separators(n, k)
    for f in seqs:
        assert f[0] % 2 == 1 and all((y - x) % 2 == 1 for x, y in zip(f, f[1:]))
    if (n - k) % 2:
        assert count_gapped(n, k) == 0
        return
    h = (n - k) // 2  # [x^h] Cat(x)^(k+1) = (k+1)/(2h+k+1) C(2h+k+1, h)
    closed = Fraction(k + 1, 2 * h + k + 1) * comb(2 * h + k + 1, h)
    assert count_gapped(n, k) == closed == sum(1 for _ in iter_gapped(n, k))


# ------------------------------------------------------------------ T against G
@pytest.mark.parametrize("b", EVEN_B)
@pytest.mark.parametrize("p", [*range(1, 7), pytest.param(7, marks=pytest.mark.slow)])
def test_T_equals_G(b, p):
    from pagenum.generators.canonical_growth import iter_codes

    T = list(iter_codes_tree(b, p))
    assert len(T) == len(set(T))
    assert set(T) == set(iter_codes(b, p))


@pytest.mark.slow
@pytest.mark.parametrize("b,p,expected", [(2, 8, 15), (8, 8, 810), (12, 8, 8190)])
def test_T_equals_G_p8(b, p, expected):
    from pagenum.generators.canonical_growth import iter_codes

    T = set(iter_codes_tree(b, p, mode="canonical-tree" if b == 8 else "dedup"))
    assert len(T) == expected
    assert T == set(iter_codes(b, p))


@pytest.mark.slow
@pytest.mark.parametrize("b", EVEN_B)
@pytest.mark.parametrize("p", range(1, 8))
def test_canonical_tree_mode_is_exactly_once(b, p):
    canon = list(iter_codes_tree(b, p, mode="canonical-tree"))
    assert len(canon) == len(set(canon))
    assert set(canon) == set(iter_codes_tree(b, p, mode="dedup"))
    assert count_tree(b, p, mode="canonical-tree") == len(canon)


def _bfs_word(pag):
    """Slot word of the breadth-first spanning tree from I(b) (root entered
    from b, darts scanned counter-clockwise from the entry dart), written
    independently of treegen."""
    b = pag.b
    root = pag.I[b - 1] - b - 1
    entry = {root: pag.nbr[root].index(b)}
    children = {}
    order = [root]
    for u in order:
        kids = []
        for r in range(1, 4):
            s = (entry[u] + r) % 4
            v = pag.nbr[u][s]
            if v > b and v - b - 1 not in entry:
                entry[v - b - 1] = pag.mate[u][s]
                order.append(v - b - 1)
                kids.append((r, v - b - 1))
        children[u] = dict(kids)

    def word(u):
        out = []
        for r in range(1, 4):
            if r in children[u]:
                out += [1] + word(children[u][r])
            else:
                out.append(0)
        return out

    return tuple(word(root))


@pytest.mark.slow
@pytest.mark.parametrize("b,p", [(2, 6), (4, 6), (6, 6), (8, 7), (12, 7)])
def test_canonical_tree_is_the_bfs_tree(b, p):
    words = list(iter_ternary_trees(p))
    n = 0
    for t, I, nbr, mate in iter_candidates(b, p, "canonical-tree"):
        assert _bfs_word(PAG(b, p, I, nbr, mate)) == words[t]
        n += 1
    # and a raw candidate whose tree is not the BFS tree exists where a PAG
    # has several spanning trees (so the filter does something)
    raw_words = [(words[t], _bfs_word(PAG(b, p, I, nbr, mate))) for t, I, nbr, mate in iter_candidates(b, p, "raw")]
    assert sum(w == v for w, v in raw_words) == n < len(raw_words)


# ------------------------------------------------------------- faces, planarity
def _short_faces(pag):
    """Faces of degree <= 2 other than the outer face (which has degree 2
    when b = 2)."""
    dm = pag.darts
    return [f for i, f in enumerate(dm.faces) if i != dm.outer_face and len(f) <= 2]


@pytest.mark.parametrize("b,p", [(b, p) for b in EVEN_B for p in range(1, 7)]
                         + [pytest.param(6, 7, marks=pytest.mark.slow), pytest.param(12, 7, marks=pytest.mark.slow)])
def test_T_is_planar_without_short_faces(b, p):
    for pag in iter_pags_tree(b, p, mode="dedup"):
        assert pag.darts.euler_characteristic == 2
        assert not _short_faces(pag)
        assert canonical_code(from_code(b, pag.code)) == pag.code


@pytest.mark.slow
@pytest.mark.parametrize("b,p", [(4, 1), (6, 2), (2, 4), (2, 5), (4, 4), (4, 5), (6, 4), (6, 5), (8, 5), (10, 5)])
def test_pruned_scan_equals_literal_steps(b, p):
    """Steps 1 and 2 literally (every sequence, every matching per gap), the
    rejection by the faces of the built map: same raw multiset as the
    pruned scan; and every literal candidate is planar."""
    literal = Counter()
    n_cand = 0
    for word in iter_ternary_trees(p):
        info = _tree_info(word)
        L = 2 * p + 1
        for f, matching in iter_gapped(L, b - 1):
            n_cand += 1
            glue = [0] * L
            for i, x in enumerate(f):
                glue[x - 1] = -(i + 1)
            for x, y in matching:
                glue[x - 1], glue[y - 1] = y - 1, x - 1
            pag = PAG(b, p, *_assemble(b, info, glue))
            assert pag.darts.euler_characteristic == 2
            if not _short_faces(pag):
                literal[pag.code] += 1
    raw = Counter(iter_codes_tree(b, p, mode="raw"))
    assert raw == literal
    st = tree_stats(b, p)
    assert st["candidates"] == n_cand
    assert st["multiplicity"] == dict(literal)


# ---------------------------------------------------- multiplicity, statistics
def _kirchhoff(pag):
    """Spanning trees of the inner multigraph: a cofactor of the Laplacian,
    by exact elimination."""
    b, p = pag.b, pag.p
    lap = [[Fraction(0)] * p for _ in range(p)]
    for j, row in enumerate(pag.nbr):
        for v in row:
            if v > b and v - b - 1 != j:
                lap[j][j] += 1
                lap[j][v - b - 1] -= 1
    a = [r[1:] for r in lap[1:]]
    det = Fraction(1)
    for c in range(p - 1):
        piv = next((r for r in range(c, p - 1) if a[r][c] != 0), None)
        if piv is None:
            return 0
        if piv != c:
            a[c], a[piv] = a[piv], a[c]
            det = -det
        det *= a[c][c]
        for r in range(c + 1, p - 1):
            q = a[r][c] / a[c][c]
            a[r] = [x - q * y for x, y in zip(a[r], a[c])]
    return int(det)


def _networkx_trees(pag):
    b = pag.b
    G = nx.MultiGraph()
    G.add_nodes_from(pag.patches)
    for j, row in enumerate(pag.nbr):
        for s, v in enumerate(row):
            if v > b and (b + 1 + j, s) < (v, pag.mate[j][s]):
                G.add_edge(b + 1 + j, v)
    return round(nx.number_of_spanning_trees(G)) if pag.p > 1 else 1


@pytest.mark.parametrize("b,p", [(2, 6), (4, 6), (8, 6)] + [pytest.param(b, p, marks=pytest.mark.slow)
                                                            for b, p in [(12, 6), (6, 7), (2, 7)]])
def test_raw_multiplicity_is_number_of_spanning_trees(b, p):
    st = tree_stats(b, p)
    assert st["multiplicity"]
    for code, m in st["multiplicity"].items():
        pag = from_code(b, code)
        assert m == _kirchhoff(pag) == _networkx_trees(pag)


@pytest.mark.parametrize("b", EVEN_B)
@pytest.mark.parametrize("p", range(1, 7))
def test_stats_add_up_and_bounds(b, p):
    st = tree_stats(b, p)
    M = 2 * p - b + 2
    assert st["trees"] == count_ternary_trees(p)
    rejected = st["rejected_loop"] + st["rejected_biangle"] + st["rejected_disconnected"]
    assert st["candidates"] == st["raw"] + rejected
    assert st["rejected_disconnected"] == 0
    assert st["raw"] == sum(st["multiplicity"].values())
    assert st["distinct"] == len(st["multiplicity"]) == count_tree(b, p)
    if M < 0:
        assert st["candidates"] == st["raw"] == 0
        return
    h = M // 2
    assert st["sequences_per_tree"] == comb(h + b - 1, b - 1)
    assert st["candidates"] == st["trees"] * Fraction(b, M + b) * comb(M + b, h)
    bounds = paper_bounds(b, p)
    assert st["sequences_per_tree"] <= bounds["sequences"]
    assert st["max_pairings_per_sequence"] <= bounds["pairings"]
    assert st["max_multiplicity"] <= bounds["duplicates"]
    assert st["max_repeats_within_tree"] <= 1  # "all PAGs from one tree are different"


def test_modes_and_errors():
    with pytest.raises(ValueError):
        list(iter_pags_tree(3, 4))
    with pytest.raises(ValueError):
        list(iter_pags_tree(4, 4, mode="nonsense"))
    with pytest.raises(ValueError):
        count_tree(4, 4, mode="raw")
    codes = list(iter_codes_tree(6, 5))
    assert [pag.code for pag in iter_pags_tree(6, 5)] == codes
    raw = list(iter_codes_tree(6, 5, mode="raw"))
    assert len(raw) > len(codes) and set(raw) == set(codes)
    assert list(dict.fromkeys(raw)) == codes  # dedup = raw in order of first appearance
