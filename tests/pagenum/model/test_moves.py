"""Layout moves (pagenum.model.moves): every neighbour is a PAG of its cell, checked against generator G's
catalog (an independent construction), the moves are inverse to each other, and the move graph connects
the small cells (networkx)."""
import random

import networkx as nx
import pytest

from pagenum.errors import InvalidPAGError
from pagenum.generators.canonical_growth import iter_codes
from pagenum.generators.ranking import rank_code
from pagenum.model.corner_pattern import CornerPattern
from pagenum.model.moves import collapses, flips, neighbours, splits
from pagenum.model.pag import PAG


def cells(b, p_max):
    return {p: [PAG.from_code(b, c) for c in iter_codes(b, p)] for p in range(1, p_max + 1)}


def move_graph(b, p_max, pattern=None):
    G = nx.Graph()
    for p, pags in cells(b, p_max).items():
        for g in pags:
            if pattern is None or g.is_valid_for(pattern):
                G.add_node(g)
                G.add_edges_from((g, h) for h in neighbours(g, pattern=pattern, p_max=p_max))
    return G


def test_every_neighbour_is_in_its_cells_catalog():
    b, p_max = 6, 5
    catalog = {p: set(iter_codes(b, p)) for p in range(1, p_max + 2)}
    n = 0
    for p, pags in cells(b, p_max).items():
        for g in pags:
            for h in neighbours(g):
                assert h.p in (p - 1, p, p + 1)
                assert h.code in catalog[h.p]
                assert PAG.from_code(b, h.code) == h and h.code == PAG.from_code(b, h.code).code
                assert h.layout_problem() is None
                n += 1
    assert n > 50
    # rank_code (G's decisions walked backwards) accepts a sample of them
    g = PAG.from_code(8, next(iter(iter_codes(8, 5))))
    for h in neighbours(g, p_max=5):
        assert 0 <= rank_code(8, h.p, h.code) < 10 ** 6


def test_moves_come_back():
    # flips are inverse to flips, splits to collapses: the move graph is undirected
    for b, p_max in ((6, 5), (8, 4)):
        for p, pags in cells(b, p_max).items():
            for g in pags:
                assert all(g in flips(h) for h in flips(g))
                assert all(g in splits(h) for h in collapses(g))
                assert all(g in collapses(h) for h in splits(g))


@pytest.mark.slow
@pytest.mark.parametrize("b,p_max", [(6, 5), (8, 6)])
def test_the_move_graph_connects_the_small_cells(b, p_max):
    G = move_graph(b, p_max)
    assert G.number_of_nodes() == sum(len(v) for v in cells(b, p_max).values())
    assert nx.is_connected(G)
    # flips alone (p fixed) do not: the splits and collapses are needed
    assert any(nx.number_connected_components(G.subgraph([g for g in G if g.p == p])) > 1 for p in range(3, p_max))


def test_neighbours_keep_condition_2():
    rng = random.Random(3)
    patterns = [CornerPattern.parse("".join(rng.choice("NC") for _ in range(8))) for _ in range(4)]
    for g in [PAG.from_code(8, c) for c in iter_codes(8, 5)][:12]:
        all_ = neighbours(g, p_max=6)
        for pattern in patterns:
            valid = neighbours(g, pattern=pattern, p_max=6)
            assert valid == [h for h in all_ if pattern.admits(h.single_patch_corners)]
            assert all(h.is_valid_for(pattern) and h.p <= 6 for h in valid)


@pytest.mark.slow
def test_valid_layouts_connected_with_room_for_one_more_patch():
    """The valid PAGs of a corner pattern with p <= 6 are connected through valid PAGs with p <= 7; within
    p <= 6 alone one of NNCNCCCC's is isolated (its valid neighbours all have 7 patches)."""
    nbrs = {g: neighbours(g, p_max=7) for pags in cells(8, 7).values() for g in pags}
    rng = random.Random(1)
    patterns = ["NNCNCCCC"] + ["".join(rng.choice("NC") for _ in range(8)) for _ in range(3)]
    for pattern in patterns:
        for p_max in (6, 7):
            G = nx.Graph()
            G.add_nodes_from(g for g in nbrs if g.p <= p_max and g.is_valid_for(pattern))
            G.add_edges_from((g, h) for g in G for h in nbrs[g] if h in G)
            if p_max == 7 and G.number_of_nodes():
                assert nx.is_connected(G), pattern
            if pattern == "NNCNCCCC" and p_max == 6:
                assert sorted(map(len, nx.connected_components(G))) == [1, 18]


def test_unknown_move_is_refused():
    with pytest.raises(InvalidPAGError, match="unknown moves"):
        neighbours(PAG.from_code(6, next(iter(iter_codes(6, 2)))), moves=("twist",))
