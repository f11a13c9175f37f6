"""Crossing-free positions for every PAG and its quad layout (§2.2), for the
pictures of :mod:`pagenum.io.draw` and the layout JSON of :mod:`pagenum.io.exports`.

The quad layout (the dual of the PAG, :class:`~pagenum.model.darts.QuadLayout`)
is a map of the closed disc: the b domain corners on the boundary (corner
``c`` on the unit circle at angle ``2 pi (c + 1/2) / b``), the segments as
boundary edges (arcs), the quads as inner faces, built from the PAG's own
darts and faces (:mod:`pagenum.model.darts`).  :func:`layout_drawing` draws
it by the first of these methods that applies; each but the first
triangulates the layout into a map ``T`` (:func:`star`, :func:`split`) and
takes the first that is a simple graph:

``"tutte"``
    Tutte's barycentric embedding of the layout graph, straight sides (the
    drawing of earlier versions), kept where test (a) below passes.  Where the
    layout graph is 3-connected, Tutte's theorem makes every quad convex; where
    it is not (28 of the 66 layouts of (4, 8)), vertices can collapse onto one
    point, and the next methods are used.
``"stars"``
    ``T``: a vertex inside every quad joined to its four corners (simple unless a
    layout edge is doubled or a quad touches itself).  Straight sides.
``"subdivided"``
    ``T``: the same after splitting every layout edge at a midpoint (the
    barycentric subdivision; simple unless a quad touches itself at a vertex,
    :meth:`~pagenum.model.darts.QuadLayout.pinched_patches`).  A doubled layout
    edge becomes two sides bent at their midpoints.
``"subdivided stars"``
    ``T``: the triangles of ``"stars"`` split and starred again (simple for
    every layout without a loop); sides bent at their midpoints.
``"subdivided twice"``
    ``T``: ``"subdivided"`` split and starred again (always simple).

``T``'s boundary vertices (the corners and the points splitting the arcs) are
fixed on the circle, every other vertex is first put at the mean of its
neighbours (Tutte; where that loses a triangle to rounding, with the
mean-value weights of a grid drawing, :mod:`pagenum.io.disc_maps`) and then
moved apart by :func:`pagenum.io.relax.relax`, which keeps every triangle
positively oriented; the patch's PAG vertex is its star centre, its edges run
through the side midpoints.

Why the result is crossing-free.  (a) A map of the disc drawn with its boundary
a simple counter-clockwise polygon and every triangle of positive signed area
is an embedding: the triangles cover each point inside the boundary as often
as the boundary winds around it, once; so no two triangles overlap, no edges
cross, no two vertices meet.  The ``"tutte"`` drawing is tested so on ``T``
of ``"subdivided"`` (quad centroids joined to the corners and side midpoints,
arc midpoints for segments), every triangle needing at least :data:`MIN_SHARE`
of an equal share of the disc.  (b) For the other methods ``T`` is a simple
triangulation of the disc with its boundary on a strictly convex polygon and
every interior vertex the mean of its neighbours; by Floater's theorem (Math.
Comp. 72 (2003) 685-696: Tutte's theorem for triangulations) its straight-line
drawing is one-to-one with every triangle positively oriented (for any positive
weights: the mean-value ones too; in floating point this is checked, triangle
by triangle), and the relaxation keeps (a) true at every step.  The quads'
sides and the PAG's edges (centre to side midpoint to centre) are paths of
``T``, or, for ``"stars"``,
lie inside one triangle (centre, corner, corner) of their quad (a segment's arc
midpoint is seen from the centre through its chord, since the centre lies
inside the disc on the chord's side): so two of them meet only at common ends.
An orientation-preserving embedding keeps the cyclic order of the edges at
every vertex, so the rotation at every vertex is the PAG's.  Every quad is a
union of positive triangles of ``T`` bounded by a simple polygon, so it has a
positive area; for ``"tutte"``, ``"stars"`` and ``"subdivided"`` they are a fan
around its PAG vertex, which it is star-shaped from; it is convex for
``"tutte"`` on a 3-connected layout graph (Tutte's theorem), not necessarily
elsewhere.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .disc_maps import DiscMap, grid_start, mean_value_weights, split, star, triangles, tutte
from .relax import areas, relax

METHODS = ("tutte", "stars", "subdivided", "subdivided stars", "subdivided twice")
"""The methods of :func:`layout_drawing`, in the order they are tried."""
MIN_SHARE = 1e-3
"""The Tutte drawing is kept where every triangle of its test has at least this
fraction of the disc's area over the number of triangles."""
START_SHARE = 1e-12
"""Below this fraction of an equal share of the disc, a triangle of Tutte's
embedding with equal weights is taken as lost to rounding, and the grid start
of :mod:`pagenum.io.disc_maps` is used."""
ARC_POINTS = 9
"""Points on a segment's arc in an outline."""


def corner_angle(b, c):
    """Angle of corner ``c`` (0-based: between segments ``c+1`` and ``c+2``)."""
    return 2 * np.pi * (c + 0.5) / b


def segment_arc(b, k, n=ARC_POINTS):
    """``n`` points on the unit circle along segment ``k``, from corner
    ``k-2`` to corner ``k-1`` (counter-clockwise, domain on the left)."""
    t = np.linspace(corner_angle(b, k - 2), corner_angle(b, k - 1), n)
    return np.column_stack([np.cos(t), np.sin(t)])


def side_ends(quad, s):
    """Layout vertices at the two ends of side ``s`` of a quad (corners in the
    order ``(1,0), (1,1), (0,1), (0,0)``): side ``s`` runs from
    ``quad[s-1]`` to ``quad[s]``."""
    return quad[(s - 1) % 4], quad[s]


def layout_map(pag, layout):
    """The quad layout as a :class:`DiscMap` and ``side_darts[j][s]``, the dart
    of side ``s`` of patch ``b+1+j`` (running ``quad[s-1] -> quad[s]``);
    layout edges ``0..b-1`` are the segments ``1..b``."""
    b = pag.b
    edges, side_darts = [None] * b, [[None] * 4 for _ in range(pag.p)]
    for j, quad in enumerate(layout.quads):
        for s in range(4):
            if side_darts[j][s] is not None:
                continue
            u, v = side_ends(quad, s)
            k = pag.nbr[j][s]
            e = k - 1 if k <= b else len(edges)
            if k <= b:
                edges[e] = (u, v)
            else:
                edges.append((u, v))
                side_darts[k - b - 1][pag.mate[j][s]] = 2 * e + 1
            side_darts[j][s] = 2 * e
    faces = [list(row) for row in side_darts]
    return DiscMap(layout.vertices, edges, faces, [2 * e for e in range(b)]), side_darts


# -------------------------------------------------------------------- drawing
@dataclass(frozen=True)
class LayoutDrawing:
    """A crossing-free drawing of a PAG's quad layout and of the PAG on it.

    ``xy[v]``: layout vertex ``v`` (corners first).  ``sides[j][s]``: side ``s``
    of patch ``b+1+j`` from ``quad[s-1]`` to ``quad[s]`` as a polyline (points
    of the arc for a segment).  ``centres[j]``: the PAG vertex of the patch,
    ``mids[j][s]`` the point where its edge crosses side ``s``, ``spokes[j][s]``
    the polyline from ``centres[j]`` to ``mids[j][s]``.  ``method``: one of
    :data:`METHODS`."""

    layout: object
    xy: np.ndarray
    sides: tuple
    centres: np.ndarray
    mids: np.ndarray
    spokes: tuple
    method: str

    def outline(self, j):
        """Closed outline of patch ``b+1+j`` (its first point not repeated)."""
        return np.vstack([side[1:] for side in self.sides[j]])


def _spring_positions(pag, layout):
    """Tutte's barycentric embedding of the layout graph (method ``"tutte"``).  For
    ``b = 2`` the two corners alone span no polygon, so each segment's arc
    midpoint also pulls on the two far corners of the patch on it."""
    b, n = pag.b, layout.vertices
    xy = np.zeros((n, 2))
    xy[:b] = [(np.cos(corner_angle(b, c)), np.sin(corner_angle(b, c))) for c in range(b)]
    m = n - b
    if not m:
        return xy
    diag, rhs = np.zeros(m), np.zeros((m, 2))
    rows, cols, vals = [], [], []

    def spring(x, y, w, fixed=None):
        for a, c in ((x, y), (y, x)):
            if a is None or a < b:
                continue
            diag[a - b] += w
            if c is not None and c >= b:
                rows.append(a - b)
                cols.append(c - b)
                vals.append(-w)
            else:
                rhs[a - b] += w * (xy[c] if c is not None else fixed)

    for j, quad in enumerate(layout.quads):  # an inner layout edge lies on two quads
        for s in range(4):
            u, v = side_ends(quad, s)
            segment = pag.nbr[j][s] <= b
            spring(u, v, 1.0 if segment else 0.5)
            if segment and b == 2:
                mid = segment_arc(b, pag.nbr[j][s], 3)[1]
                for far in (quad[(s + 1) % 4], quad[(s + 2) % 4]):
                    spring(far, None, 1.0, fixed=mid)
    A = sp.csr_matrix((vals, (rows, cols)), shape=(m, m)) + sp.diags(diag)
    solve = spla.factorized(A.tocsc())
    xy[b:, 0], xy[b:, 1] = solve(rhs[:, 0]), solve(rhs[:, 1])
    return xy


def centroid(pts):
    """Area centroid of a polygon (the vertex mean if it is degenerate)."""
    x, y = pts[:, 0], pts[:, 1]
    cross = x * np.roll(y, -1) - np.roll(x, -1) * y
    area = cross.sum() / 2
    if abs(area) < 1e-12:
        return pts.mean(axis=0)
    return np.array([((x + np.roll(x, -1)) * cross).sum(), ((y + np.roll(y, -1)) * cross).sum()]) / (6 * area)


def straight_drawing(pag, layout, xy, centres=None, method="tutte"):
    """The drawing with straight sides through the layout positions ``xy``;
    patch centres the quad centroids unless given."""
    b = pag.b
    sides, mids = [], np.zeros((pag.p, 4, 2))
    for j, quad in enumerate(layout.quads):
        row = []
        for s in range(4):
            k = pag.nbr[j][s]
            u, v = side_ends(quad, s)
            row.append(segment_arc(b, k) if k <= b else xy[[u, v]])
            mids[j, s] = segment_arc(b, k, 3)[1] if k <= b else (xy[u] + xy[v]) / 2
        sides.append(tuple(row))
    if centres is None:
        centres = np.array([centroid(np.vstack([side[1:] for side in row])) for row in sides])
    spokes = tuple(tuple(np.array([centres[j], mids[j, s]]) for s in range(4)) for j in range(pag.p))
    return LayoutDrawing(layout, xy, tuple(sides), centres, mids, spokes, method)


def _tutte_is_proper(pag, layout, drawing):
    """Test (a) of the module docstring on the Tutte drawing."""
    m, side_darts = layout_map(pag, layout)
    t, _ = split(m)
    t, _, _ = star(t)
    pts = np.zeros((t.n, 2))
    pts[:layout.vertices] = drawing.xy
    for j in range(pag.p):
        pts[layout.vertices + len(m.edges) + j] = drawing.centres[j]
        for s in range(4):
            pts[layout.vertices + (side_darts[j][s] >> 1)] = drawing.mids[j, s]
    a = areas(pts, triangles(t))
    return bool(a.min() >= MIN_SHARE * a.sum() / len(a))


@dataclass
class Triangulation:
    """The map ``T`` of a method: ``fixed`` its boundary points on the circle,
    ``centres[j]`` the vertex of patch ``b+1+j``, ``sides[d]`` the dart path of
    the layout side with dart ``d`` (:func:`layout_map`), ``spokes[j][s]`` the
    dart path from the centre to the midpoint of side ``s`` (None: straight)."""

    t: DiscMap
    fixed: dict
    centres: list
    sides: dict
    spokes: list
    side_darts: list


def triangulation(pag, method, layout=None):
    """The :class:`Triangulation` of a method other than ``"tutte"``, or None where
    it is not a simple graph."""
    layout = layout or pag.layout()
    b, p = pag.b, pag.p
    m, side_darts = layout_map(pag, layout)
    sides = {d: [d] for row in side_darts for d in row}
    spokes = None
    if method in ("subdivided", "subdivided twice"):
        m, refine = split(m)
        sides = {d: refine(path) for d, path in sides.items()}
    t, centres, fan = star(m)
    if method in ("subdivided", "subdivided twice"):  # the side midpoint is angle 2s+1 of face j
        spokes = [[[2 * fan[j][2 * s + 1]] for s in range(4)] for j in range(p)]
    if method in ("subdivided stars", "subdivided twice"):
        t, refine = split(t)
        sides = {d: refine(path) for d, path in sides.items()}
        if spokes is None:  # triangle 4j+s of the fan is (centre, quad[s-1], quad[s]), now a hexagon
            t, _, fan = star(t)  # whose angle 0 is the centre and angle 3 the side midpoint
            spokes = [[[2 * fan[4 * j + s][0] + 1, 2 * fan[4 * j + s][3]] for s in range(4)] for j in range(p)]
        else:
            spokes = [[refine(path) for path in row] for row in spokes]
            t, _, _ = star(t)
    if not t.is_simple():
        return None
    fixed = {}
    for k in range(1, b + 1):  # the boundary: corners, and the points splitting each arc evenly
        path = t.path_vertices(sides[2 * (k - 1)])
        fixed.update(zip(path, segment_arc(b, k, len(path))))
    return Triangulation(t, fixed, centres, sides, spokes, side_darts)


def triangulation_positions(tr):
    """Positions of all vertices of ``tr.t``: Tutte's embedding (with the grid
    start where equal weights lose a triangle to rounding), relaxed; None where
    no start gives every triangle a positive area."""
    t, fixed = tr.t, tr.fixed
    free = [v for v in range(t.n) if v not in fixed]
    tri = triangles(t)
    pts = tutte(t, fixed)
    if not areas(pts, tri).min() > START_SHARE * np.pi / len(tri):
        grid = grid_start(t)
        if grid is None:
            return None
        pts = tutte(t, fixed, mean_value_weights(t, grid, free))
        if not areas(pts, tri).min() > 0:
            return None
    return relax(pts, tri, free)


def _refined(pag, layout, method):
    """The drawing of a method other than ``"tutte"``, or None where it does not apply."""
    b, p = pag.b, pag.p
    tr = triangulation(pag, method, layout)
    pts = None if tr is None else triangulation_positions(tr)
    if pts is None:
        return None
    xy, centre_pts = pts[:layout.vertices], pts[tr.centres]
    if tr.spokes is None:
        return straight_drawing(pag, layout, xy, centre_pts, method)
    side_pts = tuple(tuple(segment_arc(b, pag.nbr[j][s]) if pag.nbr[j][s] <= b
                           else pts[tr.t.path_vertices(tr.sides[tr.side_darts[j][s]])] for s in range(4))
                     for j in range(p))
    spoke_pts = tuple(tuple(pts[tr.t.path_vertices(path)] for path in row) for row in tr.spokes)
    mids = np.array([[row[s][-1] for s in range(4)] for row in spoke_pts])
    return LayoutDrawing(layout, xy, side_pts, centre_pts, mids, spoke_pts, method)


def layout_drawing(pag, method=None):
    """The :class:`LayoutDrawing` of ``pag`` by the first method of :data:`METHODS`
    that applies (see the module docstring), or by ``method`` if given (None if
    that method does not apply)."""
    layout = pag.layout()
    if method in (None, "tutte"):
        drawing = straight_drawing(pag, layout, _spring_positions(pag, layout))
        if method == "tutte" or _tutte_is_proper(pag, layout, drawing):
            return drawing
    for name in METHODS[1:] if method is None else (method,):
        drawing = _refined(pag, layout, name)
        if drawing is not None:
            return drawing
    if method is None:  # "subdivided twice" is always simple and the grid start always proper
        raise RuntimeError(f"no drawing without crossings found for the PAG {pag!r}")
    return None


def cycle_edge(b, k, n=25):
    """``n`` points of the PAG's boundary edge from vertex ``k`` to ``k+1``, drawn
    outside the disc: from the midpoint of segment ``k`` to that of segment
    ``k+1`` along the radius ``1 + 0.15 sin(pi t)`` (``t`` from 0 to 1), out at
    radius 1.15 where it passes corner ``k-1``.  Its chords stay outside the
    closed unit disc but for the two ends: a chord between points at radii
    ``r0, r1 > 1``, ``delta`` apart in angle, does so if
    ``min(r0, r1) cos(delta / 2) > 1``, and a chord from a point ``P`` of the
    circle to ``Q`` if ``P . Q >= 1``; with ``n = 25`` both hold down to
    ``b = 2``.  So it crosses nothing inside the disc."""
    t = np.linspace(0.0, 1.0, n)
    start = corner_angle(b, k - 1) - np.pi / b
    angle = start + t * 2 * np.pi / b
    radius = 1 + 0.15 * np.sin(np.pi * t)
    return np.column_stack([radius * np.cos(angle), radius * np.sin(angle)])


def layout_positions(pag):
    """``(layout, xy)``: the :class:`~pagenum.model.darts.QuadLayout` of ``pag``
    and the positions of its vertices in :func:`layout_drawing` (whose sides
    may bend: take the quads' outlines from there)."""
    drawing = layout_drawing(pag)
    return drawing.layout, drawing.xy
