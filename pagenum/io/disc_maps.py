"""Maps of the closed disc and their straight-line drawings without crossings:
refining a map (:func:`split`, :func:`star`), Tutte's embedding with any
positive weights (:func:`tutte`), and a start that never collapses
(:func:`grid_start`, :func:`mean_value_weights`), for
:mod:`pagenum.io.plane_embedding`.

Tutte's (and Floater's) theorem makes the barycentric drawing of a simple
triangulation of the disc with its boundary on a strictly convex polygon
one-to-one, for every choice of positive weights.  With equal weights it
shrinks parts of the map that hang on a few vertices by a constant factor per
level of nesting, so deep nests fall below double precision (areas of 1e-25
in PAGs of 24 patches).  The grid start avoids that: the drawing of
de Fraysseix, Pach and Pollack (``networkx.combinatorial_embedding_to_pos``,
Chrobak and Payne's linear-time version) puts every vertex on an integer grid
of side about twice the number of vertices with the boundary as its outer
face, so every triangle has an area of at least 1/2 there; the mean-value
weights of that drawing (Floater 2003, positive because every vertex sees its
whole one-ring) then give a Tutte embedding with the boundary on the circle
whose triangles keep comparable sizes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .relax import areas


@dataclass
class DiscMap:
    """A map of the closed disc: ``edges[e] = (u, v)``; dart ``2e`` runs
    ``u -> v`` and ``2e+1`` back; ``faces`` are the inner faces as dart cycles
    (face on the left); ``boundary`` the boundary cycle, counter-clockwise."""

    n: int
    edges: list
    faces: list
    boundary: list

    def tail(self, d):
        return self.edges[d >> 1][d & 1]

    def head(self, d):
        return self.edges[d >> 1][1 - (d & 1)]

    def path_vertices(self, darts):
        return [self.tail(darts[0])] + [self.head(d) for d in darts]

    def is_simple(self):
        pairs = [frozenset(e) for e in self.edges]
        return all(len(q) == 2 for q in pairs) and len(set(pairs)) == len(pairs)


def split(m):
    """Every edge split at a new vertex: ``(map, refine)``, ``refine(darts)`` the
    same path in the new map.  Edge ``e`` becomes ``2e`` (to the new vertex
    ``n + e``) and ``2e+1`` (from it)."""
    edges = []
    for e, (u, v) in enumerate(m.edges):
        edges += [(u, m.n + e), (m.n + e, v)]

    def refine(darts):
        out = []
        for d in darts:
            e = d >> 1
            out += [4 * e, 4 * e + 2] if d & 1 == 0 else [4 * e + 3, 4 * e + 1]
        return out

    return DiscMap(m.n + len(m.edges), edges, [refine(f) for f in m.faces], refine(m.boundary)), refine


def star(m):
    """A new vertex in every inner face joined to each of its angles: ``(map,
    centres, spokes)``, ``spokes[f][i]`` the edge from centre ``centres[f]`` to
    the tail of dart ``i`` of face ``f``.  The faces become triangles."""
    edges, faces, centres, spokes = list(m.edges), [], [], []
    for f, face in enumerate(m.faces):
        c = m.n + f
        first = len(edges)
        edges += [(c, m.tail(d)) for d in face]
        k = len(face)
        spokes.append([first + i for i in range(k)])
        faces += [[2 * (first + i), d, 2 * (first + (i + 1) % k) + 1] for i, d in enumerate(face)]
        centres.append(c)
    return DiscMap(m.n + len(m.faces), edges, faces, list(m.boundary)), centres, spokes


def triangles(m):
    """The faces of ``m`` (triangles) as rows of three vertices."""
    return np.array([[m.tail(d) for d in face] for face in m.faces])


def rotation(m):
    """``{v: neighbours counter-clockwise}`` of a triangulated disc ``m`` (simple):
    in a triangle ``(a, b, c)`` the neighbour after ``b`` around ``a`` is ``c``;
    at a boundary vertex the list starts after the boundary's outer face."""
    after = [{} for _ in range(m.n)]
    for a, b, c in triangles(m).tolist():
        after[a][b], after[b][c], after[c][a] = c, a, b
    first = {m.tail(d): m.head(d) for d in m.boundary}  # the disc lies left of the boundary dart
    out = {}
    for v in range(m.n):
        start = first.get(v, next(iter(after[v])))
        ring = [start]
        while ring[-1] in after[v] and after[v][ring[-1]] != start:
            ring.append(after[v][ring[-1]])
        out[v] = ring
    return out


def tutte(m, fixed, weights=None):
    """Positions of all vertices of ``m``: ``fixed`` ({vertex: point}) kept, every
    other vertex ``v`` the convex combination of its neighbours with the
    weights ``weights[v]`` ({neighbour: weight > 0}; equal weights if None),
    a sparse linear system."""
    free = [v for v in range(m.n) if v not in fixed]
    index = {v: i for i, v in enumerate(free)}
    xy = np.zeros((m.n, 2))
    for v, pt in fixed.items():
        xy[v] = pt
    rows, cols, vals, rhs, diag = [], [], [], np.zeros((len(free), 2)), np.zeros(len(free))
    for u, v in m.edges:
        for a, c in ((u, v), (v, u)):
            if a in index:
                w = 1.0 if weights is None else weights[a][c]
                diag[index[a]] += w
                if c in index:
                    rows.append(index[a])
                    cols.append(index[c])
                    vals.append(w)
                else:
                    rhs[index[a]] += w * xy[c]
    if free:
        A = sp.diags(diag) - sp.csr_matrix((vals, (rows, cols)), shape=(len(free),) * 2)
        solve = spla.factorized(A.tocsc())
        xy[free, 0], xy[free, 1] = solve(rhs[:, 0]), solve(rhs[:, 1])
    return xy


def grid_start(m):
    """Integer grid positions of a simple triangulated disc ``m``, counter-clockwise,
    its boundary the outer face (de Fraysseix-Pach-Pollack by networkx), or None
    where they do not give every triangle a positive area."""
    import networkx as nx

    emb = nx.PlanarEmbedding()
    emb.set_data({v: ring[::-1] for v, ring in rotation(m).items()})  # set_data takes clockwise lists
    emb.check_structure()
    pos = nx.combinatorial_embedding_to_pos(emb, fully_triangulate=False)
    xy = np.array([pos[v] for v in range(m.n)], dtype=float)
    tri = triangles(m)
    a = areas(xy, tri)
    if np.all(a < 0):
        xy[:, 0] *= -1
        a = -a
    return xy if np.all(a > 0) else None


def mean_value_weights(m, xy, free):
    """``{v: {w: weight}}`` for the vertices ``free`` of a drawing ``xy`` of ``m``
    with every triangle positively oriented: Floater's mean-value weights
    ``(tan(a_{i-1}/2) + tan(a_i/2)) / |w_i - v|``, ``a_i`` the angle at ``v`` of
    the triangle ``(v, w_i, w_{i+1})``; positive because each ``a_i`` is in (0, pi)."""
    ring_of = rotation(m)
    out = {}
    for v in free:
        ring = ring_of[v]
        e = xy[ring] - xy[v]
        f = np.roll(e, -1, axis=0)
        length = np.hypot(*e.T)
        cross = e[:, 0] * f[:, 1] - e[:, 1] * f[:, 0]
        half_tan = (length * np.roll(length, -1) - (e * f).sum(axis=1)) / cross  # tan(a_i / 2)
        w = (np.roll(half_tan, 1) + half_tan) / length
        out[v] = dict(zip(ring, w))
    return out
