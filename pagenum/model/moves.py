"""Layout moves: the PAGs next to a PAG (flips, splits, collapses of the quad layout).

A PAG is a plane map whose patches have degree 4 (§2.2); its dual is the
quad layout.  Three local moves change it and give a plane map again:

* **flip** (``p`` stays): contract the edge between two different patches
  ``P``, ``Q`` to one vertex of degree 6 and split that vertex again into two
  vertices of degree 4 along another pair of opposite wedges.  In the quad
  layout this turns the layout edge shared by the two quads one step inside
  their hexagon (the "edge rotation" of quad meshes), both ways.
* **collapse** (``p - 1``): delete a patch and join the partners of its sides
  S–E and N–W (or E–N and W–S).  In the layout this is the diagonal collapse
  of the quad: two opposite layout vertices of the patch become one.
* **split** (``p + 1``): the inverse of a collapse.  Put a new patch into a
  face of the PAG (a layout vertex) on two of the face's edges, subdividing
  both; the face becomes two faces (the layout vertex splits in two with the
  new quad between them).

Contracting a non-loop edge, splitting a vertex along a partition of its
rotation into two intervals, deleting a vertex and joining neighbouring darts
of its rotation, and subdividing two edges of one face through a new vertex
keep the map plane (``V - E + F`` is unchanged).  What a move can break is the
rest of the definition (a face of degree < 3, two corners in one face, a
boundary segment joined to another), so soundness does not rest on these
facts: every result is checked with the PAG constructor and
:meth:`~pagenum.model.darts.DartMap.layout_problem` (the definition itself:
connected, Euler characteristic 2, the outer face the boundary cycle, every
other face of degree >= 3 with at most one boundary edge) and kept only if it
passes.  Every neighbour is therefore a PAG of its cell,
returned in canonical form (:meth:`PAG.canonical_form`), and the tests check
each against generator G's catalog (:func:`pagenum.generators.ranking.rank_code`).

Ends: a patch side is ``(j, s)`` (patch ``b+1+j``, side ``s``), the end of
the spoke at boundary vertex ``k`` is ``("B", k)``; a map is the involution
``partner`` on the ends.
"""
from __future__ import annotations

from ..errors import InvalidPAGError
from .pag import BOUNDARY, PAG

MOVES = ("flip", "collapse", "split")


def _ends(pag):
    """``partner``: the end glued to each end (see the module docstring)."""
    b, partner = pag.b, {}
    for j, (row, mrow) in enumerate(zip(pag.nbr, pag.mate)):
        for s, (v, m) in enumerate(zip(row, mrow)):
            other = ("B", v) if v <= b else (v - b - 1, m)
            partner[(j, s)] = other
            partner[other] = (j, s)
    return partner


def _build(b, p, partner):
    """The PAG of an end involution on patches ``0..p-1``, or None where it
    is not one (a boundary end glued to a boundary end, or the definition fails)."""
    nbr = [[0] * 4 for _ in range(p)]
    mate = [[0] * 4 for _ in range(p)]
    I = [0] * b
    for j in range(p):
        for s in range(4):
            other = partner[(j, s)]
            if other[0] == "B":
                nbr[j][s], mate[j][s] = other[1], BOUNDARY
                I[other[1] - 1] = b + 1 + j
            else:
                nbr[j][s], mate[j][s] = b + 1 + other[0], other[1]
    for k in range(1, b + 1):
        if partner[("B", k)][0] == "B":
            return None
    try:
        pag = PAG(b, p, tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate)))
    except InvalidPAGError:
        return None
    if pag.layout_problem() is not None:
        return None
    return pag.canonical_form()


def _renumbered(partner, drop):
    """``partner`` without the ends of patch ``drop``, patches above it shifted down."""
    ren = lambda e: e if e[0] == "B" or e[0] < drop else (e[0] - 1, e[1])  # noqa: E731
    return {ren(e): ren(f) for e, f in partner.items() if e[0] != drop}


def flips(pag):
    """The PAGs one edge rotation away (same ``p``), see the module docstring."""
    b, p = pag.b, pag.p
    partner = _ends(pag)
    out = []
    for P in range(p):
        for s in range(4):
            Q, m = partner[(P, s)]
            if Q == "B" or Q == P or (Q, m) < (P, s):
                continue
            ring = [(P, (s + i) % 4) for i in (1, 2, 3)] + [(Q, (m + i) % 4) for i in (1, 2, 3)]
            for turn in (1, 2):
                new_p = ring[turn:turn + 3]
                new_q = ring[turn + 3:] + ring[:turn]
                where = {old: (P, 1 + i) for i, old in enumerate(new_p)}
                where.update({old: (Q, 1 + i) for i, old in enumerate(new_q)})
                moved = dict(partner)
                for old in ring:
                    del moved[old]
                for e in (P, s), (Q, m):
                    del moved[e]
                for old, new in where.items():
                    other = partner[old]
                    moved[new] = where.get(other, other)
                    if other not in where:
                        moved[other] = new
                moved[(P, 0)], moved[(Q, 0)] = (Q, 0), (P, 0)
                out.append(_build(b, p, moved))
    return _unique(out)


def collapses(pag):
    """The PAGs with one patch fewer by a diagonal collapse of one patch."""
    b, p = pag.b, pag.p
    if p == 1:
        return []
    partner = _ends(pag)
    out = []
    for P in range(p):
        if any(partner[(P, s)][0] == P for s in range(4)):
            continue  # a patch glued to itself: no collapse
        for pairs in (((0, 1), (2, 3)), ((1, 2), (3, 0))):
            moved = dict(partner)
            for s, t in pairs:
                x, y = partner[(P, s)], partner[(P, t)]
                moved[x], moved[y] = y, x
            out.append(_build(b, p - 1, _renumbered(moved, P)))
    return _unique(out)


def splits(pag):
    """The PAGs with one patch more: a new patch on two edges of one face."""
    b, p = pag.b, pag.p
    darts = pag.darts
    partner = _ends(pag)

    def end(d):  # the end a dart leaves from
        return ("B", d // 3 + 1) if d < 3 * b else ((d - 3 * b) // 4, (d - 3 * b) % 4)

    out = []
    for face in darts.faces:
        edges = [d for d in face if not (d < 3 * b and d % 3 != 1)]  # no boundary-cycle dart
        for i, a in enumerate(edges):
            for c in edges[i + 1:]:
                if c == darts.twin[a]:
                    continue
                ex, ey, ez, ew = end(a), end(darts.twin[a]), end(c), end(darts.twin[c])
                moved = dict(partner)
                # new patch p: S -> y, E -> z, N -> w, W -> x (ccw: a2, c1', c2, a1')
                for side, e in ((0, ey), (1, ez), (2, ew), (3, ex)):
                    moved[(p, side)], moved[e] = e, (p, side)
                out.append(_build(b, p + 1, moved))
    return _unique(out)


def neighbours(pag, moves=MOVES, pattern=None, p_max=None):
    """The distinct PAGs one move away, in canonical form, sorted by (p, code);
    ``moves``: a subset of ``("flip", "collapse", "split")``; ``pattern``: keep
    only those valid for a corner pattern (condition (2)); ``p_max``: keep p <= p_max."""
    unknown = set(moves) - set(MOVES)
    if unknown:
        raise InvalidPAGError(f"unknown moves {sorted(unknown)}: choose from {', '.join(MOVES)}")
    found = set()
    if "flip" in moves:
        found.update(flips(pag))
    if "collapse" in moves:
        found.update(collapses(pag))
    if "split" in moves and (p_max is None or pag.p < p_max):
        found.update(splits(pag))
    found.discard(pag)
    out = [g for g in found if (p_max is None or g.p <= p_max) and (pattern is None or g.is_valid_for(pattern))]
    return sorted(out, key=lambda g: (g.p, g.code))


def _unique(pags):
    seen = {}
    for g in pags:
        if g is not None:
            seen.setdefault(g, g)
    return list(seen)
