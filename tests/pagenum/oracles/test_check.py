"""The independent checker (G1)-(G3) and the networkx conversion."""
import itertools
import math
import random
from types import SimpleNamespace

import networkx as nx
import pytest

from pagenum import PAG, InvalidPAGError, canonical_code, count, iter_pags
from pagenum.oracles.check import CheckReport, PAGCheckError, check_pag, is_pag
from pagenum.theory.lemma1 import lemma1
from pagenum.io.graphs import from_networkx, to_networkx
from tests.helpers import slow_params

CELLS = [(b, p) for b in (2, 4, 6, 8, 10) for p in range(1, 7)]
ROUND_TRIP_CELLS = [(2, 6), (2, 7), (2, 8), (4, 5), (4, 6), (6, 4), (6, 6), (8, 6), (10, 5)]


def _cell(b, p):
    return list(iter_pags(b, p))


def _map(b, I, nbr, mate):
    """A map that bypasses the PAG constructor (so it may be inconsistent)."""
    return SimpleNamespace(b=b, p=len(nbr), I=list(I), nbr=[list(r) for r in nbr], mate=[list(r) for r in mate])


FLAGS = ["g1_degrees", "g2_boundary", "g3_connected", "no_loops", "no_small_faces", "rotation_planar",
         "graph_planar", "layout_edges_ok", "interior_vertices_ok", "interior_degrees_ok",
         "one_boundary_edge_per_face"]


def _failing(report):
    return {f for f in FLAGS if not getattr(report, f)}


# ------------------------------------------------------------------ acceptance
@pytest.mark.parametrize("b,p", slow_params(CELLS, [(10, 5), (10, 6)]))
def test_checker_accepts_every_pag_of_the_cell(b, p):
    pags = _cell(b, p)
    assert len(pags) == count(b, p)
    for pag in pags:
        report = check_pag(pag)
        assert report.ok, str(report)
        assert not _failing(report)
        assert report.euler_characteristic == 2
        assert report.n_layout_edges * 2 == 4 * p + b
        assert report.n_interior_vertices == p - b // 2 + 1
        assert report.n_faces == 1 + b + report.n_interior_vertices
        assert report.n_edges == (4 * p + 3 * b) // 2
        assert is_pag(pag)


def _matchings(items):
    if not items:
        yield []
        return
    for i in range(1, len(items)):
        for rest in _matchings(items[1:i] + items[i + 1:]):
            yield [(items[0], items[i])] + rest


def _all_gluings(b, p):
    """Every map with segment 1 on side S of patch b+1 (each PAG of the cell
    has such a labelling): segments on distinct sides, the rest paired."""
    darts = [(j, s) for j in range(p) for s in range(4)]
    for others in itertools.permutations(darts[1:], b - 1):
        on_boundary = [darts[0], *others]
        free = [d for d in darts if d not in on_boundary]
        for pairs in _matchings(free):
            nbr = [[0] * 4 for _ in range(p)]
            mate = [[-1] * 4 for _ in range(p)]
            I = [0] * b
            for k, (j, s) in enumerate(on_boundary):
                nbr[j][s], I[k] = k + 1, b + 1 + j
            for (j, s), (q, t) in pairs:
                nbr[j][s], mate[j][s] = b + 1 + q, t
                nbr[q][t], mate[q][t] = b + 1 + j, s
            yield _map(b, I, nbr, mate)


@pytest.mark.slow
@pytest.mark.parametrize("b,p", [(2, 1), (2, 2), (4, 1), (4, 2), (6, 2)])
def test_brute_force_over_all_gluings_matches_the_generator(b, p):
    accepted = {canonical_code(m) for m in _all_gluings(b, p) if check_pag(m).ok}
    assert accepted == {pag.code for pag in _cell(b, p)}


def _swap_sides(pag, P, s, t):
    """``pag`` with the neighbours on sides s and t of patch P exchanged."""
    b = pag.b
    nbr = [list(r) for r in pag.nbr]
    mate = [list(r) for r in pag.mate]
    j = P - b - 1
    nbr[j][s], nbr[j][t] = nbr[j][t], nbr[j][s]
    mate[j][s], mate[j][t] = mate[j][t], mate[j][s]
    for side in (s, t):
        v, m = nbr[j][side], mate[j][side]
        if v > b:
            mate[v - b - 1][m] = side
    return _map(b, pag.I, nbr, mate)


@pytest.mark.parametrize("b,p", slow_params([(6, 4), (4, 6), (8, 5)], [(8, 5)]))
def test_perturbed_maps_are_accepted_only_if_they_are_in_the_cell(b, p):
    codes = {pag.code for pag in _cell(b, p)}
    rejected = 0
    for pag in _cell(b, p):
        for P in pag.patches:
            for s, t in itertools.combinations(range(4), 2):
                m = _swap_sides(pag, P, s, t)
                if check_pag(m).ok:
                    assert canonical_code(m) in codes
                else:
                    rejected += 1
    assert rejected > 0


# ------------------------------------------------------------------ rejection
def test_loop_is_rejected():
    # patch 6 glues its sides N and W: a face bounded by one edge
    m = _map(4, [5, 5, 5, 6], [[1, 2, 3, 6], [4, 5, 6, 6]], [[-1, -1, -1, 1], [-1, 3, 3, 2]])
    report = check_pag(m)
    assert _failing(report) == {"no_loops", "no_small_faces", "interior_degrees_ok"}
    assert any("loop at patch 6" in line for line in report.problems)
    assert report.min_interior_degree == 1


def test_biangle_is_rejected():
    # two patches on two segments each, glued along N-W and W-N: a biangle
    m = PAG(4, 2, (5, 5, 6, 6), ((1, 2, 6, 6), (3, 4, 5, 5)), ((-1, -1, 3, 2), (-1, -1, 3, 2)))
    report = check_pag(m)
    assert _failing(report) == {"no_small_faces", "interior_degrees_ok"}
    assert report.rotation_planar and report.graph_planar
    assert not is_pag(m)


def test_double_edge_turned_into_a_biangle_is_rejected():
    # Fig. 3: patches sharing two sides; swapping the two mates keeps the graph
    pag = next(g for g in iter_pags(2, 8) if g.has_multi_edge)
    j = next(j for j, row in enumerate(pag.nbr) if len({v for v in row if v > 2}) < len([v for v in row if v > 2]))
    s, t = [s for s, v in enumerate(pag.nbr[j]) if v > 2 and pag.nbr[j].count(v) == 2]
    q = pag.nbr[j][s] - 3
    mate = [list(r) for r in pag.mate]
    ms, mt = mate[j][s], mate[j][t]
    mate[j][s], mate[j][t], mate[q][mt], mate[q][ms] = mt, ms, s, t
    report = check_pag(PAG(2, 8, pag.I, pag.nbr, mate))
    assert not report.ok and not report.no_small_faces
    assert check_pag(pag).ok


def test_non_planar_rotation_of_a_planar_graph_is_rejected():
    # mirror the rotation at one patch of the Lemma 1 map: same graph
    m = _swap_sides(lemma1(6), 7, 1, 3)
    report = check_pag(m)
    assert report.graph_planar and not report.rotation_planar
    assert report.euler_characteristic == 0
    assert not report.ok


def test_non_planar_graph_is_rejected():
    # boundary 1..4 with patch 5 on segments 1, 3 and patch 6 on 2, 4: K_{3,3}
    m = PAG(4, 2, (5, 6, 5, 6), ((1, 3, 6, 6), (2, 4, 5, 5)), ((-1, -1, 2, 3), (-1, -1, 2, 3)))
    report = check_pag(m)
    assert not report.graph_planar and not report.rotation_planar
    assert report.euler_characteristic == -2


def test_disconnected_patches_and_two_boundary_edges_in_a_face_are_rejected():
    m = PAG(8, 2, (9,) * 4 + (10,) * 4, ((1, 2, 3, 4), (5, 6, 7, 8)), ((-1,) * 4, (-1,) * 4))
    report = check_pag(m)
    assert not report.g3_connected and not report.one_boundary_edge_per_face
    assert report.rotation_planar


def test_degree_and_boundary_faults_are_reported():
    good = lemma1(6)
    three_sides = _map(6, good.I, [list(r) for r in good.nbr[:-1]] + [[8, 13, 14]], good.mate)
    report = check_pag(three_sides)
    assert not report.g1_degrees and "G1" in report.problems[0]
    twice = _map(4, [5, 5, 5, 5], [[1, 2, 3, 3]], [[-1, -1, -1, -1]])
    report = check_pag(twice)
    assert not report.g1_degrees and not report.g2_boundary
    wrong_I = _map(6, (8,) + good.I[1:], good.nbr, good.mate)
    report = check_pag(wrong_I)
    assert report.g1_degrees and not report.g2_boundary
    one_sided = _map(6, good.I, good.nbr, [[-1, 3, 0, 0]] + [list(r) for r in good.mate[1:]])
    assert any("does not meet it back" in line for line in check_pag(one_sided).problems)


def test_raise_on_error():
    m = PAG(4, 2, (5, 5, 6, 6), ((1, 2, 6, 6), (3, 4, 5, 5)), ((-1, -1, 3, 2), (-1, -1, 3, 2)))
    with pytest.raises(PAGCheckError, match="bounded by 2 edge"):
        check_pag(m, raise_on_error=True)
    assert isinstance(check_pag(lemma1(8), raise_on_error=True), CheckReport)


# ----------------------------------------------------------------- networkx
@pytest.mark.parametrize("b,p", ROUND_TRIP_CELLS)
def test_networkx_round_trip(b, p):
    for pag in _cell(b, p):
        graph, emb = to_networkx(pag)
        emb.check_structure()
        assert graph.number_of_edges() == (4 * p + 3 * b) // 2
        assert all(d == (3 if v <= b else 4) for v, d in graph.degree())
        cycle = [(u, v) for u, v, k in graph.edges(data="kind") if k == "boundary"]
        assert len(cycle) == b
        for u, v, data in graph.edges(data=True):
            for w, s in data["sides"].items():
                if w > b:
                    assert pag.nbr[w - b - 1][s] == (v if w == u else u)
        back = from_networkx(graph, emb, b)
        assert back.code == pag.code
        assert check_pag(back).ok


def _turn_sides(pag, rng):
    """The same PAG with each patch's side labels turned by a random amount."""
    b, turn = pag.b, [rng.randrange(4) for _ in range(pag.p)]
    nbr, mate = [], []
    for j in range(pag.p):
        r = turn[j]
        nbr.append(tuple(pag.nbr[j][(s + r) % 4] for s in range(4)))
        row = []
        for s in range(4):
            v, m = pag.nbr[j][(s + r) % 4], pag.mate[j][(s + r) % 4]
            row.append(-1 if v <= b else (m - turn[v - b - 1]) % 4)
        mate.append(tuple(row))
    return PAG(b, pag.p, pag.I, tuple(nbr), tuple(mate))


def test_round_trip_ignores_turned_side_labels():
    rng = random.Random(1)
    changed = 0
    for pag in _cell(8, 6) + _cell(2, 8):
        turned = _turn_sides(pag, rng)
        changed += turned.nbr != pag.nbr
        assert turned.code == pag.code
        assert from_networkx(*to_networkx(turned), pag.b).code == pag.code
    assert changed > 0


def test_embedding_is_clockwise_in_networkx_own_drawing():
    """networkx stores clockwise orders: its own straight-line drawing must
    show our counter-clockwise rotations counter-clockwise."""
    for pag in _cell(6, 4) + [lemma1(8), lemma1(2)]:
        graph, emb = to_networkx(pag)
        pos = nx.combinatorial_embedding_to_pos(emb)
        for v in graph.nodes:
            ccw = list(emb.neighbors_cw_order(v))[::-1]
            angles = [math.atan2(pos[w][1] - pos[v][1], pos[w][0] - pos[v][0]) for w in ccw]
            ascents = sum(angles[(i + 1) % len(angles)] > angles[i] for i in range(len(angles)))
            assert ascents == len(angles) - 1, (v, angles)
        # and around boundary vertex k the order is k+1, I(k), k-1
        for k in range(1, pag.b + 1):
            ccw = list(emb.neighbors_cw_order(k))[::-1]
            heads = [next(w for w in emb[m] if w != k) for m in ccw]
            i = heads.index(pag.I[k - 1])
            assert heads[(i - 1) % 3] == k % pag.b + 1 and heads[(i + 1) % 3] == (k - 2) % pag.b + 1


@pytest.mark.parametrize("pag", [lemma1(2), lemma1(6)], ids=["b2", "b6"])
def test_mirrored_embedding_is_refused(pag):
    graph, emb = to_networkx(pag)
    mirror = nx.PlanarEmbedding()
    for v in emb.nodes:
        order = list(emb.neighbors_cw_order(v))[::-1]
        mirror.add_half_edge(v, order[0])
        for prev, w in zip(order, order[1:]):
            mirror.add_half_edge(v, w, ccw=prev)
    mirror.check_structure()
    with pytest.raises(InvalidPAGError, match="mirrored"):
        from_networkx(graph, mirror, pag.b)


def test_loop_cannot_be_embedded():
    looped = PAG(4, 2, (5, 5, 5, 6), ((1, 2, 3, 6), (4, 5, 6, 6)), ((-1, -1, -1, 1), (-1, 3, 3, 2)))
    with pytest.raises(ValueError, match="loop"):
        to_networkx(looped)
