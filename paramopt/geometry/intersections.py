"""The test of §2.1 that the boundary segments meet only where neighbours join.

Each segment is sampled to a polyline (:meth:`Segment.samples
<paramopt.geometry.segments.Segment.samples>`); two edges "meet" when they
cross or touch within the tolerances (orientation tests, robust to
collinear overlaps).  The edges are compared in blocks of :data:`CHUNK`
whose bounding boxes overlap, so a segment of 1000 control points (32000
edges) takes memory of ``CHUNK^2`` per block and time near linear in the
edges, where an all-pairs test would need tens of gigabytes.
"""
from __future__ import annotations

import numpy as np

from ..errors import BoundaryError

CHUNK = 64  # edges per block


def _crossings(P, Q, eps, eps_area):
    """Boolean matrix: edge i of polyline P meets (crosses or touches) edge j
    of polyline Q; ``eps`` a length, ``eps_area`` the orientation tolerance."""
    p1, p2, q1, q2 = P[:-1, None], P[1:, None], Q[None, :-1], Q[None, 1:]
    orient = lambda a, b, c: (b - a)[..., 0] * (c - a)[..., 1] - (b - a)[..., 1] * (c - a)[..., 0]  # noqa: E731
    sgn = [np.where(np.abs(o) <= eps_area, 0.0, np.sign(o))
           for o in (orient(p1, p2, q1), orient(p1, p2, q2), orient(q1, q2, p1), orient(q1, q2, p2))]
    box = np.all((np.maximum(p1, p2) >= np.minimum(q1, q2) - eps) & (np.maximum(q1, q2) >= np.minimum(p1, p2) - eps),
                 axis=-1)
    return (sgn[0] * sgn[1] <= 0) & (sgn[2] * sgn[3] <= 0) & box


def _chunk_boxes(P, eps):
    """``(starts, lo, hi)``: the polyline's edges in chunks of :data:`CHUNK`, each with its bounding box."""
    starts = np.arange(0, len(P) - 1, CHUNK)
    lo = np.array([P[s:s + CHUNK + 1].min(axis=0) for s in starts]) - eps
    hi = np.array([P[s:s + CHUNK + 1].max(axis=0) for s in starts]) + eps
    return starts, lo, hi


def _first_crossing(P, Q, eps, eps_area, allowed):
    """The first pair ``(e, f)`` (edge ``e`` of P, edge ``f`` of Q, in index
    order) that meet and are not ``allowed(e, f)`` to, or None.  The edges are
    compared in chunks whose bounding boxes overlap, so memory stays at
    ``CHUNK^2`` per pair and the time near linear for curves that do not fold."""
    (sp, lp, hp), (sq, lq, hq) = _chunk_boxes(P, eps), _chunk_boxes(Q, eps)
    near = np.all((hp[:, None] >= lq[None]) & (hq[None] >= lp[:, None]), axis=-1)
    found = []
    for a, c in np.argwhere(near):
        s, t = sp[a], sq[c]
        hit = _crossings(P[s:s + CHUNK + 1], Q[t:t + CHUNK + 1], eps, eps_area)
        e, f = np.nonzero(hit)
        e, f = e + s, f + t
        keep = ~allowed(e, f)
        if np.any(keep):
            found.append((int(e[keep][0]), int(f[keep][0])))
    return min(found) if found else None


def _neighbours(i, j, b, last_p, last_q):
    """``allowed(e, f)`` for polylines ``i <= j`` of ``b``: the pairs of edges that may touch."""
    if i == j:
        return lambda e, f: np.abs(e - f) <= 1
    after, wrap = j == i + 1, i == 0 and j == b - 1
    return lambda e, f: ((e == last_p) & (f == 0) & after) | ((e == 0) & (f == last_q) & wrap)


def check_intersections(polys, eps, diam):
    """Raise :class:`BoundaryError` where polyline ``i`` meets polyline ``j``
    other than at the common end point of neighbours (or, ``i == j``, at a
    shared vertex of consecutive edges); ``eps`` a length, ``diam`` the extent."""
    b = len(polys)
    boxes = [(P.min(axis=0) - eps, P.max(axis=0) + eps) for P in polys]
    for i in range(b):
        for j in range(i, b):
            if np.any(boxes[i][1] < boxes[j][0]) or np.any(boxes[j][1] < boxes[i][0]):
                continue
            P, Q = polys[i], polys[j]
            hit = _first_crossing(P, Q, eps, eps * diam, _neighbours(i, j, b, len(P) - 2, len(Q) - 2))
            if hit is not None:
                e, f = hit
                A = np.column_stack([P[e + 1] - P[e], Q[f] - Q[f + 1]])
                st = np.linalg.lstsq(A, Q[f] - P[e], rcond=None)[0]
                where = np.round(P[e] + np.clip(st[0], 0, 1) * (P[e + 1] - P[e]), 6).tolist()
                what = f"segment {i + 1} intersects itself" if i == j else \
                    f"segments {i + 1} and {j + 1} intersect"
                raise BoundaryError(f"{what} near {where}: the segments may meet only at the common end "
                                    "points of neighbours (§2.1); fix the curves")
