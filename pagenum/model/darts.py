"""Dart (half-edge) form of a PAG, its faces and its dual quad layout.

Darts: boundary vertex ``k`` (1-based) owns darts ``3(k-1) + 0`` (to ``k+1``),
``+1`` (to ``I(k)``), ``+2`` (to ``k-1``), counter-clockwise in that order;
patch ``b+1+j`` owns darts ``3b + 4j + s`` for its sides ``s = S, E, N, W``.
``twin`` is the edge involution, ``ccw`` the rotation.  Faces are the orbits
of ``phi(d) = ccw^{-1}(twin(d))``: the face on the left of each dart.

The dual of the PAG is the quad layout (§2.2, "dual layout"): every inner
face is a layout vertex.  The face on the left of boundary dart ``k -> k+1`` is
the domain corner between segments ``k`` and ``k+1``; the other inner faces
are the interior layout vertices, whose valence is the face degree.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property


class DartMap:
    """Rotation system of a :class:`~pagenum.model.pag.PAG` (see module docstring)."""

    def __init__(self, pag):
        b, p = pag.b, pag.p
        self.b, self.p = b, p
        base = 3 * b
        n = self.n_darts = base + 4 * p
        vert = [k for k in range(1, b + 1) for _ in range(3)] + [v for v in range(b + 1, b + p + 1) for _ in range(4)]
        ccw, cw = [], []
        for d in range(0, base, 3):
            ccw += (d + 1, d + 2, d)
            cw += (d + 2, d, d + 1)
        for d in range(base, n, 4):
            ccw += (d + 1, d + 2, d + 3, d)
            cw += (d + 3, d, d + 1, d + 2)
        twin = [0] * n
        for d in range(0, base, 3):  # boundary edge k -> k+1: dart 3(k-1) against dart 3k + 2 of vertex k+1
            e = (d + 5) % base
            twin[d], twin[e] = e, d
        d = base
        for row, mrow in zip(pag.nbr, pag.mate):
            for v, m in zip(row, mrow):
                partner = 3 * v - 2 if v <= b else base + 4 * (v - b - 1) + m
                twin[d] = partner
                twin[partner] = d
                d += 1
        self.vert, self.twin, self.ccw, self.cw = vert, twin, ccw, cw

    def head(self, d):
        """The vertex dart ``d`` points to."""
        return self.vert[self.twin[d]]

    def phi(self, d):
        return self.cw[self.twin[d]]

    @cached_property
    def faces(self):
        """All faces as lists of darts (face on the left), in order of their
        smallest dart."""
        cw = self.cw
        return permutation_cycles([cw[t] for t in self.twin])

    @cached_property
    def face_of(self):
        out = [0] * self.n_darts
        for f, face in enumerate(self.faces):
            for d in face:
                out[d] = f
        return out

    @cached_property
    def outer_face(self):
        return self.face_of[2]

    @property
    def euler_characteristic(self):
        n_edges = self.n_darts // 2
        return (self.b + self.p) - n_edges + len(self.faces)

    def layout_problem(self):
        """Why the map is not a planar PAG layout, or None.  Checks: the
        patches are connected, Euler characteristic 2, the outer face is
        exactly the boundary cycle, every other face has degree >= 3 and at
        most one boundary edge."""
        b, p = self.b, self.p
        first = self.vert[self.twin[1]]  # I(1): the head of the spoke dart of segment 1
        seen, stack = {first}, [first]
        while stack:
            v = stack.pop()
            for s in range(4):
                w = self.head(3 * b + 4 * (v - b - 1) + s)
                if w > b and w not in seen:
                    seen.add(w)
                    stack.append(w)
        if len(seen) != p:
            return f"patches not connected: {p - len(seen)} of {p} not reached from I(1)"
        chi = self.euler_characteristic
        if chi != 2:
            return f"not planar: Euler characteristic {chi} (genus {(2 - chi) / 2:g})"
        if sorted(self.faces[self.outer_face]) != [3 * k + 2 for k in range(b)]:
            return "the outer face is not bounded by the boundary cycle alone"
        for f, face in enumerate(self.faces):
            if f == self.outer_face:
                continue
            nb = sum(1 for d in face if d < 3 * b and d % 3 == 0)
            if len(face) < 3:
                return f"a face of degree {len(face)} (a layout vertex of valence < 3)"
            if nb > 1:
                return f"a face with {nb} boundary edges"
        return None

    def quad_layout(self) -> "QuadLayout":
        """The dual quad layout (layout vertices = inner faces)."""
        b, faces, face_of = self.b, self.faces, self.face_of
        outer = face_of[2]
        corner = face_of[0:3 * b:3]  # the face at the corner between segments k and k+1
        corners = set(corner)
        interior = [f for f in range(len(faces)) if f != outer and f not in corners]
        order = corner + interior
        index = {f: i for i, f in enumerate(order)}
        quads = tuple(tuple([index[f] for f in face_of[d:d + 4]]) for d in range(3 * b, self.n_darts, 4))
        # a corner face has the boundary edge k -> k+1, which is not a layout edge
        # around the vertex; its two spokes stand for the two segments there.
        valence = tuple([len(faces[f]) - 1 for f in corner] + [len(faces[f]) for f in interior])
        return QuadLayout(b, len(index), quads, valence)


def permutation_cycles(perm):
    """The cycles of a permutation given as a list (``perm[i]`` is the image
    of ``i``), each a list starting at its smallest element, in that order."""
    seen = bytearray(len(perm))
    cycles = []
    for start in range(len(perm)):
        if seen[start]:
            continue
        cycle = [start]
        seen[start] = 1
        x = perm[start]
        while x != start:
            seen[x] = 1
            cycle.append(x)
            x = perm[x]
        cycles.append(cycle)
    return cycles


@dataclass(frozen=True)
class QuadLayout:
    """The dual quad layout of a PAG.

    ``vertices``: number of layout vertices, corners first (vertex ``k-1`` is
    the corner between segments ``k`` and ``k+1``), interior ones after.
    ``quads[j]``: layout vertices at the corners of patch ``b+1+j``, in the
    order ``(u,v) = (1,0), (1,1), (0,1), (0,0)``, i.e. the corner at the end
    of side S, E, N, W going counter-clockwise.
    ``valence[v]``: number of layout edges at ``v``.
    """

    b: int
    vertices: int
    quads: tuple
    valence: tuple

    @property
    def interior(self):
        return range(self.b, self.vertices)

    @property
    def interior_valences(self):
        return tuple(sorted(self.valence[v] for v in self.interior))

    @property
    def n_edges(self):
        return sum(self.valence) // 2

    def pinched_patches(self):
        """Patches (0-based) two of whose corners are the same layout vertex."""
        return [j for j, q in enumerate(self.quads) if len(set(q)) < 4]


def quad_layout(pag) -> QuadLayout:
    """The dual quad layout of ``pag`` (:meth:`DartMap.quad_layout`)."""
    return pag.darts.quad_layout()
