"""The core of a general layout, and the PAG of a 3-layout.

``proofs/counting.md`` §3.  The moves, at an interior vertex ``w``:

* (M2) ``deg w = 2``: delete ``w`` and its two edges (its two quads merge);
* (M1) ``deg w = 1``, pendant at ``v`` inside the digon ``alpha, beta``:
  delete ``w``, its edge and one of ``alpha, beta`` that is not a boundary
  edge; if both are boundary edges (``b = 2``, one face left) the layout
  reduces to the degenerate 2-gon.

Every maximal sequence of moves ends in the same 3-layout, the *core*
(Theorem 3.3), or, for ``b = 2`` only, in the degenerate 2-gon (no core).
:func:`reduce_layout` applies the moves; :func:`layout_to_pag` turns a
3-layout into the PAG of §2.2 (patch ``b + 1 + t`` is quad ``t``, its sides
S, E, N, W the quad's sides counter-clockwise, segment ``k`` the boundary
edge ``k``; ``proofs/counting.md`` §0.2).
"""
from __future__ import annotations

from collections import defaultdict

from ..model.pag import BOUNDARY, PAG
from .layouts import Flat, Layout


class _Reducer:
    """Faces by id with incidence maps, for :func:`reduce_layout`."""

    def __init__(self, layout):
        self.faces = {}
        self.at_v = defaultdict(set)     # vertex -> faces with a corner there
        self.corners = defaultdict(int)  # vertex -> corners (= its degree if interior)
        self.at_e = defaultdict(set)     # edge -> faces having it as a side
        self.next_id = 0
        for f in layout.faces:
            self.add(list(f))

    def add(self, f):
        t = self.next_id
        self.next_id += 1
        self.faces[t] = f
        for v, e in f:
            self.corners[v] += 1
            self.at_v[v].add(t)
            self.at_e[e].add(t)

    def drop(self, t):
        for v, e in self.faces[t]:
            self.corners[v] -= 1
            self.at_v[v].discard(t)
            self.at_e[e].discard(t)
        del self.faces[t]

    def rotated(self, t, v):
        f = self.faces[t]
        k = next(i for i, (u, _) in enumerate(f) if u == v)
        return f[k:] + f[:k]


def _flat(layout) -> Flat:
    return layout.flat if isinstance(layout, Layout) else layout


def reduce_layout(layout, rng=None):
    """The core of ``layout`` (a :class:`~pagenum.theory.layouts.Layout` or
    :class:`~pagenum.theory.layouts.Flat`) as a :class:`Flat` whose interior
    vertices all have degree >= 3, or ``None`` when it reduces to the
    degenerate 2-gon.  The moves are applied last-found first, or, with
    ``rng`` (a :class:`random.Random`), in a random order: by Theorem 3.3 the
    core is the same (the tests check it)."""
    layout = _flat(layout)
    boundary_v = {v for v, _ in layout.boundary}
    boundary_e = {e for _, e in layout.boundary}
    r = _Reducer(layout)
    stack = [v for v in r.corners if v not in boundary_v and r.corners[v] <= 2]
    while stack:
        w = stack.pop() if rng is None else stack.pop(rng.randrange(len(stack)))
        if w in boundary_v or r.corners[w] == 0 or r.corners[w] > 2:
            continue
        if r.corners[w] == 2:                                   # (M2)
            t1, t2 = sorted(r.at_v[w])
            f1, f2 = r.rotated(t1, w), r.rotated(t2, w)
            if f2[3][1] != f1[0][1]:  # f1 = (w, c, x, a), f2 = (w, a, y, c)
                f1, f2 = f2, f1
            r.drop(t1)
            r.drop(t2)
            r.add([f1[1], f1[2], f2[1], f2[2]])
            touched = (f1[1][0], f2[1][0])
        else:                                                   # (M1)
            (t,) = r.at_v[w]
            (_, _), (v, alpha), (u, beta), _ = r.rotated(t, w)   # (w, v, u, v): pendant w - v
            r.drop(t)
            if alpha in boundary_e and beta in boundary_e:
                return None
            keep, gone = (beta, alpha) if alpha not in boundary_e else (alpha, beta)
            for s in list(r.at_e[gone]):
                g = r.faces[s]
                r.drop(s)
                r.add([(x, keep if e == gone else e) for x, e in g])
            touched = (v, u)
        stack.extend(x for x in touched if x not in boundary_v and r.corners[x] <= 2)
    return _compact(list(r.faces.values()), layout.boundary)


def _compact(faces, boundary):
    vmap, emap = {}, {}
    for v, e in list(boundary) + [c for f in faces for c in f]:
        vmap.setdefault(v, len(vmap))
        emap.setdefault(e, len(emap))
    return Flat(tuple(tuple((vmap[v], emap[e]) for v, e in f) for f in faces),
                  tuple((vmap[v], emap[e]) for v, e in boundary), len(vmap), len(emap))


def interior_degrees(layout) -> dict:
    """``{vertex: degree}`` of the interior vertices (degree = corners there)."""
    layout = _flat(layout)
    bv = {v for v, _ in layout.boundary}
    deg = defaultdict(int)
    for f in layout.faces:
        for v, _ in f:
            if v not in bv:
                deg[v] += 1
    return dict(deg)


def layout_to_pag(layout) -> PAG:
    """The PAG of a 3-layout (module docstring); raises
    :class:`~pagenum.errors.InvalidPAGError` if the layout is not one."""
    layout = _flat(layout)
    b, p = len(layout.boundary), len(layout.faces)
    segment = {e: k + 1 for k, (_, e) in enumerate(layout.boundary)}
    sides = defaultdict(list)
    for t, f in enumerate(layout.faces):
        for s, (_, e) in enumerate(f):
            sides[e].append((t, s))
    I = [0] * b
    nbr = [[0] * 4 for _ in range(p)]
    mate = [[0] * 4 for _ in range(p)]
    for e, occ in sides.items():
        if e in segment:
            (t, s), = occ
            nbr[t][s], mate[t][s] = segment[e], BOUNDARY
            I[segment[e] - 1] = b + 1 + t
        else:
            (t, s), (u, q) = occ
            nbr[t][s], mate[t][s] = b + 1 + u, q
            nbr[u][q], mate[u][q] = b + 1 + t, s
    return PAG(b, p, tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate)))
