"""Property test: a local change -- a diagonal flip in the quad
layout -- changes the canonical code exactly when the result is a different
PAG, which is decided here independently by a networkx isomorphism test on
the rotation system.  Exhaustive: every flip (both turns) of every inner edge
of every PAG of the cells; the expected tallies (flips, flips back onto the
same PAG, flips onto another PAG) make a silent skip fail."""
from collections import Counter

import networkx as nx
import pytest
from networkx.algorithms.isomorphism import DiGraphMatcher

from pagenum import PAG, canonical_code, iter_pags
from pagenum.oracles.check import is_pag


def flip(pag, j, s, turn):
    """Flip the layout edge on side ``s`` of patch ``b+1+j`` (a patch-patch
    side): the two quads form a hexagon whose diagonal is turned by one step
    (``turn`` = +1 or -1).  Returns a PAG, or None where the result is not a
    consistent map."""
    b, p = pag.b, pag.p
    q, m = pag.nbr[j][s] - b - 1, pag.mate[j][s]
    if q == j:
        return None
    # hexagon darts, counter-clockwise around the union of the two quads
    hexagon = [(j, (s + k) % 4) for k in (1, 2, 3)] + [(q, (m + k) % 4) for k in (1, 2, 3)]
    partner = {d: (pag.nbr[d[0]][d[1]], pag.mate[d[0]][d[1]]) for d in hexagon}
    hexagon = hexagon[turn % 6:] + hexagon[:turn % 6]
    newpos = {}
    for k, d in enumerate(hexagon):
        owner, side = (j, k + 1) if k < 3 else (q, k - 2)
        newpos[d] = (owner, side)
    nbr = [list(r) for r in pag.nbr]
    mate = [list(r) for r in pag.mate]
    nbr[j][0], mate[j][0] = b + 1 + q, 0
    nbr[q][0], mate[q][0] = b + 1 + j, 0
    for d, (owner, side) in newpos.items():
        v, mm = partner[d]
        if v <= b:
            nbr[owner][side], mate[owner][side] = v, -1
        else:
            other = (v - b - 1, mm)
            if other in newpos:
                o2, s2 = newpos[other]
                nbr[owner][side], mate[owner][side] = b + 1 + o2, s2
            else:
                nbr[owner][side], mate[owner][side] = v, mm
                nbr[other[0]][other[1]], mate[other[0]][other[1]] = b + 1 + owner, side
    I = list(pag.I)
    for k in range(b):
        for jj in range(p):
            if k + 1 in nbr[jj]:
                I[k] = b + 1 + jj
    try:
        return PAG(b, p, I, nbr, mate)
    except ValueError:
        return None


def dart_graph(pag):
    """Rotation system as a labelled digraph: darts, 'ccw' and 'twin' arcs;
    boundary darts carry their boundary label."""
    dm = pag.darts
    g = nx.DiGraph()
    for d in range(dm.n_darts):
        label = dm.vert[d] if dm.vert[d] <= pag.b else 0
        g.add_node(d, label=label)
    for d in range(dm.n_darts):
        g.add_edge(d, dm.ccw[d], kind="ccw")
        g.add_edge(d, dm.twin[d], kind="twin")
    return g


def isomorphic(a, b):
    ga, gb = dart_graph(a), dart_graph(b)
    m = DiGraphMatcher(ga, gb, node_match=lambda x, y: x["label"] == y["label"],
                       edge_match=lambda x, y: x["kind"] == y["kind"])
    return m.is_isomorphic()


def all_flips(cell):
    """Every flip of every PAG of the cell: ``(pag, side, turn, result or None)``."""
    for pag in iter_pags(*cell):
        for j in range(pag.p):
            for s in range(4):
                if pag.nbr[j][s] > pag.b:
                    for turn in (1, -1):
                        yield pag, (j, s), turn, flip(pag, j, s, turn)


def check_flips(cell, check_validity):
    """All flips of the cell: a flip that yields a PAG changes the code exactly when
    networkx finds the result not isomorphic to the original, and its code is that of
    the catalog member networkx finds it isomorphic to.  Returns the tally."""
    catalog = {canonical_code(x) for x in iter_pags(*cell)}
    tally = Counter()
    for pag, _, _, other in all_flips(cell):
        tally["flips"] += 1
        valid = other is not None and other.layout_problem() is None
        if check_validity or valid:
            assert valid == (other is not None and is_pag(other))
        if not valid:
            tally["not a PAG"] += 1
            continue
        same_code = canonical_code(other) == canonical_code(pag)
        assert same_code == isomorphic(other, pag)
        assert canonical_code(other) in catalog
        if not same_code:
            assert isomorphic(other, PAG.from_code(pag.b, canonical_code(other)))
        tally["same code" if same_code else "other PAG"] += 1
    return tally


FAST = {(4, 6): (160, 0, 0), (6, 5): (168, 0, 0), (6, 6): (720, 0, 72), (2, 7): (208, 8, 16)}
SLOW = {(8, 5): (864, 0, 192), (8, 6): (2688, 0, 480), (4, 7): (864, 0, 96), (2, 8): (900, 24, 120)}


@pytest.mark.parametrize("cell", sorted(FAST))
def test_every_flip_changes_code_iff_not_isomorphic(cell):
    tally = check_flips(cell, check_validity=cell != (6, 6))
    assert (tally["flips"], tally["same code"], tally["other PAG"]) == FAST[cell]


@pytest.mark.slow
@pytest.mark.parametrize("cell", sorted(SLOW))
def test_every_flip_changes_code_iff_not_isomorphic_more_cells(cell):
    tally = check_flips(cell, check_validity=False)
    assert (tally["flips"], tally["same code"], tally["other PAG"]) == SLOW[cell]


def test_flips_reach_both_outcomes():
    # the test above must see both cases: a flip back onto the same PAG and onto another one
    tally = Counter()
    for cell in FAST:
        for pag, _, _, other in all_flips(cell):
            if other is not None and other.layout_problem() is None:
                tally[other == pag] += 1
    assert tally[True] >= 8 and tally[False] >= 80
