"""Check of proofs/pag_quadrangulation.md: a PAG of (b, p) (§2.2, (G1)-(G3)) is the same
thing as a rooted quadrangulation of a b-gon with p faces and interior degrees >= 3.

Everything here is the test's own code; of pagenum it uses only the top-level names
``pagenum.PAG`` (its constructor and its canonical ``code``, the equality of PAGs, proved in
``proofs/canonical_form.md``), ``pagenum.iter_codes`` (generator G, the listing under test)
and ``pagenum.from_code``.  Faces are found by ``networkx.PlanarEmbedding`` on the graphs with
every edge subdivided (PAGs and quadrangulations have multi-edges).

* ``pag_to_quadrangulation`` is the construction (Q) of the proof, ``quadrangulation_to_pag``
  the construction (P); the round trip must give back the same canonical code.
* ``all_quadrangulations`` is an independent brute-force count: it glues squares onto the
  b-gon by peeling (every planar gluing exactly once, rooted), and is checked against Brown's
  closed form for the quadrangulations with a simple boundary before it is used.
"""
from collections import Counter
from fractions import Fraction
from math import factorial

import networkx as nx
import pytest
import sympy as sp
from networkx.utils import UnionFind

from pagenum import PAG, from_code, iter_codes

FAST_CELLS = [(b, p) for b in (2, 4, 6, 8) for p in range(1, 8)] + [(2, 8), (2, 9), (4, 8), (10, 5)]
SLOW_CELLS = [(6, 8), (10, 6), (12, 5), (12, 6), (8, 8)]
BRUTE_FAST = [(4, 1), (4, 3), (4, 4), (6, 2), (6, 3), (6, 4), (8, 3)]
BRUTE_SLOW = [(2, 6), (4, 5), (8, 4), (10, 4), (6, 5)]


# ----------------------------------------------------------------- the paper's definition
def check_definition(b, p, I, nbr, mate):
    """(G1)-(G3) of §2.2 and planarity of the rotation system, checked directly.
    Returns the list of the PAG's edges as pairs of darts ((v, slot), (w, slot))."""
    assert b >= 2 and len(I) == b and len(nbr) == p
    spokes = Counter(v for row in nbr for v in row if v <= b)
    # (G1): patches have four sides (valence 4); every boundary vertex has one spoke + two cycle edges
    assert all(len(row) == 4 for row in nbr) and all(spokes[k] == 1 for k in range(1, b + 1))
    # (G2): the boundary vertices form the cycle 1..b; I(k) is the patch of the one spoke
    assert all(nbr[I[k - 1] - b - 1].count(k) == 1 for k in range(1, b + 1))
    edges, seen = [], set()
    for k in range(1, b + 1):
        edges.append(((k, 0), (k % b + 1, 2)))                      # cycle edge k -> k+1
    for j in range(p):
        for s in range(4):
            v = nbr[j][s]
            here = (b + 1 + j, s)
            there = (v, 1) if v <= b else (v, mate[j][s])
            if v > b:
                assert nbr[v - b - 1][mate[j][s]] == b + 1 + j and mate[v - b - 1][mate[j][s]] == s
            if here not in seen:
                seen.update((here, there))
                edges.append((here, there))
    # (G3): no loops, inner graph connected (biangles are checked on the faces below)
    assert all(d[0] != e[0] for d, e in edges), "a loop"
    inner = nx.MultiGraph()
    inner.add_nodes_from(range(b + 1, b + p + 1))
    inner.add_edges_from((d[0], e[0]) for d, e in edges if d[0] > b and e[0] > b)
    assert nx.is_connected(inner)
    return edges


# --------------------------------------------------------------------- plane multigraphs
def embed(rotation, edges):
    """PlanarEmbedding of a plane multigraph, every edge subdivided by a node ``("m", e)``.
    ``rotation[v]``: the edge ids at v counter-clockwise; ``edges[e] = (u, w)``."""
    emb = nx.PlanarEmbedding()
    data = {v: [("m", e) for e in reversed(cyc)] for v, cyc in rotation.items()}   # clockwise
    for e, (u, w) in edges.items():
        data[("m", e)] = [u, w]
    emb.set_data(data)
    emb.check_structure()                       # a planar embedding: Euler holds (networkx)
    return emb


def faces_left(emb):
    """Every face as the cyclic list of corners (vertex, id of the edge leaving it), walked with
    the face on the left (networkx walks with the face on the right, so the walk is reversed)."""
    marked, out = set(), []
    for half in emb.edges():
        if half in marked or half[0][0] == "m":
            continue
        nodes = emb.traverse_face(*half, mark_half_edges=marked)   # v0, m0, v1, m1, ...
        k = len(nodes) // 2
        out.append([(nodes[2 * i], nodes[2 * i - 1][1]) for i in [0] + list(range(k - 1, 0, -1))])
    return out


# --------------------------------------------------------------- construction (Q): PAG -> Q
def pag_to_quadrangulation(b, p, I, nbr, mate):
    """The dual of the PAG without its outer face (proof, §2): vertices = inner faces,
    an edge across every spoke and inner edge, a quad per patch.  Returns
    ``(rotation, edges, segment_edge, patch_faces)`` with the rotation of Q."""
    pag_edges = check_definition(b, p, I, nbr, mate)
    eid = {}
    for e, (d, f) in enumerate(pag_edges):
        eid[d] = eid[f] = e
    rotation = {("b", k): [eid[(k, 0)], eid[(k, 1)], eid[(k, 2)]] for k in range(1, b + 1)}
    rotation.update({("p", P): [eid[(P, s)] for s in range(4)] for P in range(b + 1, b + p + 1)})
    def name(v):
        return ("b", v) if v <= b else ("p", v)
    ends = {e: (name(d[0]), name(f[0])) for e, (d, f) in enumerate(pag_edges)}
    faces = faces_left(embed(rotation, ends))
    cycle = set(range(b))                        # edge ids 0..b-1 are the cycle edges
    outer = [f for f in faces if all(e in cycle for _, e in f)]
    # (G2) with the orientation: the boundary cycle bounds one face, which holds nothing else
    assert len(faces) == p + b // 2 + 2 and len(outer) == 1 and len(outer[0]) == b
    inner = [f for f in faces if f is not outer[0]]
    side_face = {}
    for fi, f in enumerate(inner):
        assert len(f) >= 3, "(G3): a face of degree 1 or 2 (a loop or biangle)"
        assert sum(e in cycle for _, e in f) <= 1
        for v, e in f:
            assert (v, e) not in side_face
            side_face[(v, e)] = fi
    # Q: vertex fi per inner face; its rotation = the non-cycle edges of the walk, in order
    q_rot = {fi: [e for _, e in f if e not in cycle] for fi, f in enumerate(inner)}
    q_edges = {}
    for e, (d, f) in enumerate(pag_edges):
        if e in cycle:
            continue
        sides = [fi for fi, walk in enumerate(inner) for _, g in walk if g == e]
        assert len(sides) == 2 and sides[0] != sides[1], "an edge with one face on both sides"
        q_edges[e] = tuple(sides)
    segment_edge = {k: eid[(k, 1)] for k in range(1, b + 1)}
    return q_rot, q_edges, segment_edge


def check_quadrangulation(b, p, q_rot, q_edges, segment_edge):
    """Q is a quadrangulation of the b-gon: planar, the segments 1..b bound the outer face
    counter-clockwise through b distinct vertices, every other face has degree 4.  Returns
    (faces, outer walk, interior degrees)."""
    faces = faces_left(embed({("q", v): r for v, r in q_rot.items()},
                             {e: (("q", u), ("q", w)) for e, (u, w) in q_edges.items()}))
    segs = set(segment_edge.values())
    label = {e: k for k, e in segment_edge.items()}
    # the outer face, walked with itself on the left, runs clockwise around the disk, so it
    # reads the segments b, b-1, ..., 1 (a quad made of four segments, b = 4, reads 1, 2, 3, 4)
    outer = [f for f in faces if all(e in segs for _, e in f) and len(f) == b
             and _cyclic([label[e] for _, e in f][::-1]) == list(range(1, b + 1))]
    assert len(outer) == 1, "no face (or two) bounded by the segments clockwise"
    outer = outer[0]
    assert len({v for v, _ in outer}) == b, "the boundary is not a simple cycle"
    bounded = [f for f in faces if f is not outer]
    assert len(bounded) == p and all(len(f) == 4 for f in bounded)
    corners = {v for v, _ in outer}
    deg = Counter(v for f in faces for v, _ in f)           # corners of faces = degree
    assert all(deg[("q", v)] == len(r) for v, r in q_rot.items())
    interior = sorted(len(r) for v, r in q_rot.items() if ("q", v) not in corners)
    return bounded, outer, interior


def _cyclic(ks):
    start = ks.index(1) if 1 in ks else 0
    return ks[start:] + ks[:start]


# --------------------------------------------------------------- construction (P): Q -> PAG
def quadrangulation_to_pag(b, faces, outer, segment_edge):
    """The PAG of a quadrangulation (proof, §3): a patch per bounded face, sides = the
    face's edges counter-clockwise, glued across every edge; boundary vertex k on segment k."""
    label = {e: k for k, e in segment_edge.items()}
    p = len(faces)
    where = {}
    for j, f in enumerate(faces):
        for s, (_, e) in enumerate(f):
            where.setdefault(e, []).append((j, s))
    I, nbr, mate = [0] * b, [[0] * 4 for _ in range(p)], [[0] * 4 for _ in range(p)]
    for e, sides in where.items():
        if e in label:
            ((j, s),) = sides
            nbr[j][s], mate[j][s], I[label[e] - 1] = label[e], -1, b + 1 + j
        else:
            (j, s), (k, t) = sides
            nbr[j][s], mate[j][s] = b + 1 + k, t
            nbr[k][t], mate[k][t] = b + 1 + j, s
    return PAG(b, p, tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate)))


# -------------------------------------------------------------------------------- tests
def test_counts_of_the_construction_in_sympy():
    """Euler and degree counts of both constructions (proof, §2.3 and §4)."""
    n, p = sp.symbols("n p", integer=True, positive=True)
    b = 2 * n
    V_pag, E_pag = b + p, (4 * p + 3 * b) / 2                    # (G1): degree sum 4p + 3b
    F_pag = 2 - V_pag + E_pag
    assert sp.expand(F_pag - (p + n + 2)) == 0
    # Q: vertices = inner faces of the PAG, edges = PAG edges minus the b cycle edges
    V_q, E_q, F_q = F_pag - 1, E_pag - b, p + 1
    assert sp.expand(V_q - E_q + F_q - 2) == 0                  # Q is planar and connected
    assert sp.expand(2 * E_q - (4 * p + b)) == 0                # quad sides: 4p + b = 2 E_Q
    interior = V_q - b
    assert sp.expand(interior - (p - n + 1)) == 0
    # degree sum of Q = face degrees of the inner faces of the PAG minus the b cycle edges
    assert sp.expand((2 * E_pag - b) - b - 2 * E_q) == 0
    # back: the PAG of a Q with V_q = b + i: E = 2p + n + b, V = b + p, F = p + n + 2
    V2, E2 = b + p, (4 * p + b) / 2 + b
    F2 = 2 - V2 + E2
    assert sp.expand(F2 - (1 + b + (p - n + 1))) == 0          # outer + corners + interior
    assert sp.expand(2 * E2 - (4 * p + 3 * b)) == 0             # (G1) again


@pytest.mark.parametrize("b,p", FAST_CELLS + [pytest.param(*c, marks=pytest.mark.slow) for c in SLOW_CELLS])
def test_round_trip_on_every_listed_pag(b, p):
    codes = list(iter_codes(b, p))
    for code in codes:
        pag = from_code(b, code)
        q_rot, q_edges, seg = pag_to_quadrangulation(b, p, pag.I, pag.nbr, pag.mate)
        faces, outer, interior = check_quadrangulation(b, p, q_rot, q_edges, seg)
        assert len(interior) == p - b // 2 + 1 and all(d >= 3 for d in interior)
        back = quadrangulation_to_pag(b, faces, outer, seg)
        check_definition(b, p, back.I, back.nbr, back.mate)
        assert back.code == code
    assert len(set(codes)) == len(codes)


# ------------------------------------------------------- brute force: all quadrangulations
def all_quadrangulations(b, p):
    """Every rooted planar map made of the b-gon's outer face and p squares, exactly once, as
    PAG data ``(I, nbr, mate)`` together with its vertex classes.  Peeling: the unexplored
    regions are disks whose boundaries are lists of free sides; the first free side of the
    first region is glued to side 0 of a new square or to another free side of its region
    (which splits the region in two).  Squares are numbered in order of creation."""
    out = []
    OUT = "o"

    def rec(regions, pairs, squares):
        while regions and not regions[-1]:
            regions = regions[:-1]
        if not regions:
            if squares == p:
                out.append(dict(pairs))
            return
        region = regions[-1]
        if len(region) % 2:
            return
        x, rest = region[0], region[1:]
        if squares < p:
            j = squares
            rec(regions[:-1] + [[(j, 1), (j, 2), (j, 3)] + rest],
                pairs + [(x, (j, 0)), ((j, 0), x)], squares + 1)
        for i in range(0, len(rest), 2):           # y = rest[i]; both parts even
            y = rest[i]
            if x[0] == OUT and y[0] == OUT:        # an edge with the outer face on both sides:
                continue                           # the boundary would not be a simple cycle
            rec(regions[:-1] + [rest[i + 1:], rest[:i]], pairs + [(x, y), (y, x)], squares)

    # the outer face walked with itself on the left: segments b, b-1, ..., 1
    rec([[(OUT, t) for t in range(b)]], [], 0)
    maps = []
    for alpha in out:
        I = [0] * b
        nbr = [[0] * 4 for _ in range(p)]
        mate = [[0] * 4 for _ in range(p)]
        for j in range(p):
            for s in range(4):
                f, t = alpha[(j, s)]
                if f == OUT:
                    nbr[j][s], mate[j][s], I[b - t - 1] = b - t, -1, b + 1 + j   # side t = segment b - t
                else:
                    nbr[j][s], mate[j][s] = b + 1 + f, t
        # vertices: the corner at the end of side x is the corner at the end of prev(alpha(x))
        corners = [(OUT, t) for t in range(b)] + [(j, s) for j in range(p) for s in range(4)]
        uf = UnionFind(corners)
        for x in corners:
            f, t = alpha[x]
            uf.union(x, (f, (t - 1) % (b if f == OUT else 4)))
        classes = Counter(uf[c] for c in corners)
        V, E, F = len(classes), (4 * p + b) // 2, p + 1
        assert V - E + F == 2                       # the peeling glues planar maps only
        boundary = {uf[(OUT, t)] for t in range(b)}
        interior = [d for c, d in classes.items() if c not in boundary]
        maps.append((tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate)),
                     len(boundary) == b, interior))
    return maps


def brown(n, p):
    """Brown (1965): rooted quadrangulations of a simple 2n-gon with p faces (literature)."""
    if p < n - 1:
        return 0
    value = (Fraction(3) ** (p - n) * factorial(3 * n) * factorial(2 * p + n - 1)
             / (factorial(n) * factorial(2 * n - 1) * factorial(p - n + 1) * factorial(p + 2 * n)))
    assert value.denominator == 1
    return int(value)


def _brute_force_equals_listing(b, p):
    maps = all_quadrangulations(b, p)
    simple = [m for m in maps if m[3]]
    assert len(simple) == brown(b // 2, p)           # the brute force is complete (Brown)
    three = [m for m in simple if all(d >= 3 for d in m[4])]
    codes = []
    for I, nbr, mate, _, interior in three:
        check_definition(b, p, I, nbr, mate)         # (P) gives (G1)-(G3)
        pag = PAG(b, p, I, nbr, mate)
        q_rot, q_edges, seg = pag_to_quadrangulation(b, p, I, nbr, mate)
        _, _, again = check_quadrangulation(b, p, q_rot, q_edges, seg)
        assert again == sorted(interior)             # (Q) of (P) has the same interior degrees
        codes.append(pag.code)
    # distinct quadrangulations give distinct PAGs, and exactly G's listing
    assert len(set(codes)) == len(codes)
    assert sorted(codes) == list(iter_codes(b, p))
    return len(three)


@pytest.mark.parametrize("b,p", BRUTE_FAST)
def test_brute_force_count_of_quadrangulations(b, p):
    _brute_force_equals_listing(b, p)


@pytest.mark.slow
@pytest.mark.parametrize("b,p", BRUTE_SLOW)
def test_brute_force_count_of_quadrangulations_slow(b, p):
    _brute_force_equals_listing(b, p)


def test_brute_force_sees_what_degree_three_excludes():
    # the filter matters: (2, 6) has quadrangulations with interior degree <= 2, and
    # (4, 2) has no PAG although it has quadrangulations
    assert _brute_force_equals_listing(4, 2) == 0
    maps = all_quadrangulations(4, 2)
    assert sum(m[3] for m in maps) == brown(2, 2) == 10


def test_definition_check_can_fail():
    pag = from_code(6, next(iter_codes(6, 2)))
    I, nbr, mate = pag.I, [list(r) for r in pag.nbr], pag.mate
    nbr[0][nbr[0].index(1)] = 2                      # segment 1 left without its spoke
    with pytest.raises(AssertionError):
        check_definition(6, 2, I, nbr, mate)
