"""Fewest patches for a corner pattern (§3).

Given a boundary of ``b`` segments whose corners are convex (``c``) or
non-convex (``n``), find the least ``p`` such that some PAG of the cell
``(b, p)`` is valid for it (condition (2) of §3), with a witness.  Proof:
``proofs/fewest_patches.md``.

Corner ``k`` (1-based, between segments ``k`` and ``k+1``) is
``nonconvex[k-1]``, as in :meth:`pagenum.model.pag.PAG.is_valid_for`; it is layout
vertex ``k-1`` of :func:`pagenum.model.darts.quad_layout`.  Write ``i = p - b/2 + 1``
for the number of interior layout vertices (``proofs/euler.md``) and ``c`` for
the number of convex corners.

The least ``p`` is not a function of the numbers of ``c`` and ``n`` and the
multisets of their run lengths (for ``b = 8`` two patterns that agree in all of
these need 4 and 5 patches; ``proofs/fewest_patches.md`` says exactly what is
shown), so this is an exact algorithm:

1. **Quad/star dissections** (:func:`star_dissection`).  Dissect the convex
   ``b``-gon of the corners by non-crossing diagonals into quadrilaterals and
   *stars*, even polygons with ``2d >= 6`` vertices and a centre joined to
   every other vertex.  A dissection with ``s`` stars is the layout of a PAG
   with ``i = s`` (:func:`pag_from_dissection`), and it is valid exactly when
   every non-convex corner is the end of a diagonal or of a star edge.  A
   dynamic program over the polygon's intervals finds the least ``s = s*``.
   Every layout with ``i <= 1`` *is* such a dissection, so ``s* <= 1`` gives
   the answer at once; otherwise ``i >= 2``.
2. **Bounds.**  Lower: ``i >= 4 - c`` (Gauss-Bonnet for quad layouts), and
   ``i >= min(s*, 2)`` by step 1.  Upper: ``b/2 - 1 + s*`` and Lemma 1.
3. **Search** the cells between the bounds with generator G, in increasing
   ``p``; the first valid PAG is the answer.  If none, the upper bound is
   the answer, with its construction as witness.

For ``b <= 10`` the dissection bound ``b/2 - 1 + s*`` turned out exact
whenever finite; where it is infinite (long runs of non-convex corners) the
search decides.  :func:`pagenum.tables.fewest_table.write_fewest_table` writes ``tables/fewest_patches.md``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import PagError
from ..generators.canonical_growth import iter_codes
from ..model.cells import check_cell
from ..model.corner_pattern import CornerPattern, code_mask
from ..model.pag import BOUNDARY, PAG
from .lemma1 import lemma1

INF = math.inf
QUAD, STAR_EVEN, STAR_ODD = "quad", "star0", "star1"  # star0: centre joined to z_0, z_2, ...


# ----------------------------------------------------------------- patterns
def _flags(nonconvex):
    flags = list(CornerPattern.parse(nonconvex).flags)
    check_cell(len(flags), 1)
    return flags


def pattern_string(nonconvex) -> str:
    """``'c'``/``'n'`` per corner, corner 1 first (the notation of
    ``tables/fewest_patches.md``; :class:`~pagenum.model.corner_pattern.CornerPattern`
    writes the same in capitals)."""
    return str(CornerPattern.parse(nonconvex)).lower()


def parse_pattern(text: str):
    """The corner flags of a string of ``c`` and ``n`` (either case; corner 1 first)."""
    return list(CornerPattern.parse(text).flags)


def canonical_rotation(text: str) -> str:
    """The least rotation of a pattern string (``c < n``): its name up to rotation."""
    return min(text[j:] + text[:j] for j in range(len(text)))


def patterns_up_to_rotation(b: int):
    """One string per corner pattern of ``b`` corners up to rotation (the least
    rotation), ordered by the number of non-convex corners, then as strings."""
    seen = set()
    for m in range(1 << b):
        seen.add(canonical_rotation("".join("n" if m >> j & 1 else "c" for j in range(b))))
    return sorted(seen, key=lambda s: (s.count("n"), s))


# ------------------------------------------------- quad/star dissections (DP)
@dataclass(frozen=True)
class Piece:
    """One piece of a dissection: its corners (layout vertices, increasing,
    i.e. counter-clockwise) and its kind: a quadrilateral, or a star whose
    centre is joined to ``corners[0::2]`` (``star0``) or ``corners[1::2]``
    (``star1``)."""

    corners: tuple
    kind: str

    @property
    def hubs(self):
        """The corners joined to the centre (none for a quad)."""
        if self.kind == QUAD:
            return ()
        return self.corners[0::2] if self.kind == STAR_EVEN else self.corners[1::2]


def _next_len(L):
    # piece chain lengths 1, 2, 3, 4, then 5 = "odd >= 5", 6 = "even >= 6"
    return L + 1 if L < 5 else (6 if L == 5 else 5)


def _chains(u, nc, g, root):
    """Piece chains ``u = z_0 < z_1 < ...`` (odd gaps) of the DP.

    States at ``z``: ``(L, pending, kind) -> (stars, back)``; ``pending``:
    ``z`` is non-convex and not yet covered.  When not ``root``, ``g[(u, z)]``
    is finalized as soon as all chains into ``z`` are known (they only go
    forward), before chains leave ``z``; the closing edge ``(u, z)`` is then a
    diagonal, which covers ``u`` and ``z``.  For the root (``u = 0``) the
    closing edge ``(b-1, 0)`` is a segment, so ``0`` and ``b-1`` need cover of
    their own."""
    b = len(nc)
    states = {z: {} for z in range(u, b)}
    for z in range(u + 1, b):
        if not root and (z - u) % 2 == 1 and z - u >= 3:
            best = (INF, None)
            for key, (cost, _) in states[z].items():
                L, _, kind = key
                total = cost if (kind == QUAD and L == 3) else (cost + 1 if (kind != QUAD and L == 5) else INF)
                if total < best[0]:
                    best = (total, (z, key))
            g[(u, z)] = (best[0], _trace(states, best[1], u))
        if (z - u) % 2 == 1:
            side = 0 if z == u + 1 else g[(u, z)][0]
            if side < INF:
                for kind in (QUAD, STAR_EVEN, STAR_ODD):
                    if root and nc[u] and z == u + 1 and kind != STAR_EVEN:
                        continue  # corner 0 would stay uncovered
                    covered = z - u >= 3 or kind == STAR_ODD
                    key = (1, nc[z] and not covered, kind)
                    if side < states[z].get(key, (INF,))[0]:
                        states[z][key] = (side, None)
        for key, (cost, _) in list(states[z].items()):
            L, pending, kind = key
            if kind == QUAD and L >= 3:
                continue
            for z2 in range(z + 1, b, 2):
                gap = z2 - z
                if gap == 1 and pending:
                    continue  # z would stay uncovered
                side = 0 if gap == 1 else g[(z, z2)][0]
                if side == INF:
                    continue
                L2 = _next_len(L)
                odd = L2 % 2 == 1
                covered = gap >= 3 or (kind == STAR_EVEN and not odd) or (kind == STAR_ODD and odd)
                key2 = (L2, nc[z2] and not covered, kind)
                if cost + side < states[z2].get(key2, (INF,))[0]:
                    states[z2][key2] = (cost + side, (z, key))
    return states


def _trace(states, end, u):
    """The corners of the best chain ending at ``end = (z, key)``, and its kind."""
    if end is None:
        return None
    z, key = end
    kind = key[2]
    corners = [z]
    while True:
        _, back = states[z][key]
        if back is None:
            break
        z, key = back
        corners.append(z)
    corners.append(u)
    return Piece(tuple(reversed(corners)), kind)


def star_dissection(nonconvex):
    """``(s, pieces)``: a dissection of the corners' convex ``b``-gon into
    quadrilaterals and ``s`` stars in which every non-convex corner is the end
    of a diagonal or a star edge, with ``s`` least; ``(inf, None)`` if there is
    none (always for ``b = 2``, and e.g. when all corners are non-convex)."""
    nc = _flags(nonconvex)
    b = len(nc)
    if b < 4:
        return INF, None
    g = {}
    for u in range(b - 1, -1, -1):
        _chains(u, nc, g, root=False)
    states = _chains(0, nc, g, root=True)
    best = (INF, None)
    for key, (cost, _) in states[b - 1].items():
        L, pending, kind = key
        if pending:
            continue
        total = cost if (kind == QUAD and L == 3) else (cost + 1 if (kind != QUAD and L == 5) else INF)
        if total < best[0]:
            best = (total, (b - 1, key))
    if best[0] == INF:
        return INF, None
    pieces = []

    def expand(piece):
        pieces.append(piece)
        for x, y in zip(piece.corners, piece.corners[1:]):
            if y - x >= 3:
                expand(g[(x, y)][1])

    expand(_trace(states, best[1], 0))
    return best[0], tuple(pieces)


def pag_from_dissection(b: int, pieces) -> PAG:
    """The PAG whose quad layout is the dissection: corners ``0..b-1`` on a
    circle counter-clockwise, quads of the pieces (a star's centres are new
    interior vertices), patches numbered in the order of the pieces."""
    if b < 4:
        raise PagError(f"b = {b}: a dissection needs b >= 4 corners")
    quads = []
    centre = b
    for piece in pieces:
        z = piece.corners
        if piece.kind == QUAD:
            if len(z) != 4:
                raise PagError(f"a quad piece needs 4 corners, got {z}")
            quads.append(tuple(z))
            continue
        if len(z) < 6 or len(z) % 2:
            raise PagError(f"a star piece needs an even number >= 6 of corners, got {z}")
        start = 0 if piece.kind == STAR_EVEN else 1
        m = len(z)
        for j in range(start, m + start, 2):
            quads.append((z[j % m], z[(j + 1) % m], z[(j + 2) % m], centre))
        centre += 1
    # side s of a quad runs from its vertex s to vertex s+1 (counter-clockwise)
    edge_at = {}
    for q, w in enumerate(quads):
        for s in range(4):
            key = frozenset((w[s], w[(s + 1) % 4]))
            edge_at.setdefault(key, []).append((q, s))
    p = len(quads)
    nbr = [[0] * 4 for _ in range(p)]
    mate = [[0] * 4 for _ in range(p)]
    I = [0] * b
    for key, ends in edge_at.items():
        u, v = sorted(key)
        if len(ends) == 1:
            (q, s), = ends
            if not (u < b and v < b and (v - u == 1 or (u, v) == (0, b - 1))):
                raise PagError(f"layout edge {u}-{v} lies on one quad but is not a segment")
            k = u + 2 if v - u == 1 else 1  # edge (j, j+1) is segment j+2, edge (b-1, 0) is segment 1
            nbr[q][s], mate[q][s] = k, BOUNDARY
            I[k - 1] = b + 1 + q
        elif len(ends) == 2:
            (q1, s1), (q2, s2) = ends
            nbr[q1][s1], mate[q1][s1] = b + 1 + q2, s2
            nbr[q2][s2], mate[q2][s2] = b + 1 + q1, s1
        else:
            raise PagError(f"layout edge {u}-{v} lies on {len(ends)} quads")
    return PAG(b, p, tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate)))


# ----------------------------------------------------------------- bounds
@dataclass(frozen=True)
class FewestBounds:
    """The cheap part of the algorithm for one pattern (see module docstring).

    ``stars``: least ``s`` of a valid quad/star dissection (``inf`` if none);
    ``lower``/``upper``: bounds on the least ``p``; ``exact``: they agree."""

    b: int
    convex: int
    stars: float
    lower: int
    upper: int
    lemma1_p: int

    @property
    def exact(self):
        return self.lower == self.upper


def lemma1_patches(b: int) -> int:
    """Patches of :func:`pagenum.theory.lemma1.lemma1`: 6, 5 and ``b + b/2``."""
    return {2: 6, 4: 5}.get(b, b + b // 2)


def fewest_bounds(nonconvex) -> FewestBounds:
    """The bounds of Corollary 6 of ``proofs/fewest_patches.md`` (no search)."""
    return _bounds(_flags(nonconvex), star_dissection(nonconvex)[0])


def _bounds(nc, s):
    b = len(nc)
    c = b - sum(nc)
    base = b // 2 - 1
    lower = base + (s if s <= 1 else max(2, 4 - c))
    upper = min(base + s, lemma1_patches(b)) if s < INF else lemma1_patches(b)
    return FewestBounds(b, c, s, int(lower), int(upper), lemma1_patches(b))


# ----------------------------------------------------------------- search
def cell_masks(b: int, p: int):
    """``{mask: first code}`` over the cell ``(b, p)`` in catalog order, mask
    as in :func:`pagenum.model.corner_pattern.code_mask`: the whole cell, by generator G."""
    out = {}
    for code in iter_codes(b, p):
        out.setdefault(code_mask(b, code), code)
    return out


def _first_valid(b, p, forbidden, cache):
    """The first code of ``(b, p)`` (catalog order) valid for the non-convex
    mask ``forbidden``, or ``None``."""
    if cache is not None and (b, p) in cache:
        hits = [code for m, code in cache[(b, p)].items() if not m & forbidden]
        return min(hits) if hits else None
    if cache is not None:
        cache[(b, p)] = cell_masks(b, p)
        return _first_valid(b, p, forbidden, cache)
    for code in iter_codes(b, p):
        if not code_mask(b, code) & forbidden:
            return code
    return None


def fewest_patches(nonconvex, cache=None):
    """``(p, pag)``: the least ``p`` such that a PAG of ``(b, p)`` is valid
    for the corner flags ``nonconvex`` (condition (2)), and such a PAG.

    ``cache``: an optional dict shared between calls; it then keeps, per
    searched cell, the masks of :func:`cell_masks` (whole cells are listed).
    Without it a cell is listed only up to its first valid PAG.  The search is
    needed only where the bounds differ; for large ``b`` it can be long."""
    nc = _flags(nonconvex)
    b = len(nc)
    s, pieces = star_dissection(nc)
    bounds = _bounds(nc, s)
    forbidden = CornerPattern(nc).mask
    for p in range(bounds.lower, bounds.upper):
        code = _first_valid(b, p, forbidden, cache)
        if code is not None:
            return p, PAG.from_code(b, code)
    if s < INF and b // 2 - 1 + s == bounds.upper:
        return bounds.upper, pag_from_dissection(b, pieces)
    return bounds.upper, lemma1(b)
