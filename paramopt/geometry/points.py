"""A boundary from points per segment (CSV ``segment,x,y``, :func:`~paramopt.geometry.boundary.fitted_to_points`),
fitted visibly.

Each segment's points are fitted by least squares
(:func:`~paramopt.geometry.fitting.fit_points`: chord length, end points
kept) in the space the user chose (:class:`~paramopt.geometry.fits.FitChoice`:
degree 3 with 6 control points unless ``--degree``/``--ctrl``/``--fit`` say
otherwise), with the end tangents ``--tangents`` keeps
(:func:`~paramopt.geometry.fits.point_tangents`).  Segment ``k`` ends at the
first point of segment ``k + 1`` (appended where it is not repeated), so the
loop closes.  A clockwise loop (the points' polygon has a negative area) is
reversed *before* the fit, so the numbers of ``--fit`` and ``--tangents`` and
of every message are the solved ones.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import BoundaryError
from .fits import FitChoice, point_tangents
from .fitting import end_direction, estimate_tangent, fit_points
from .limits import MAX_POINTS, check_segment_count, extent_problem
from .provenance import Reading
from .segments import check_points

REL_TOL = 1e-9  # a segment's last point is the next one's first within this, relative to the extent


def read_points(points_per_segment, fit: FitChoice, origins=None) -> Reading:
    """The :class:`~paramopt.geometry.provenance.Reading` of the point lists (see the module docstring);
    ``origins``: per list ``{"file_segment", "where", "line", "label"}`` (CSV)."""
    lists = [np.asarray(P, dtype=float) for P in points_per_segment]
    b = len(lists)
    if b < 2:
        raise BoundaryError(f"{b} point lists: give the points of at least 2 segments")
    check_segment_count(b, "the point lists")
    for k, P in enumerate(lists):
        if P.ndim != 2 or P.shape[1:] != (2,) or len(P) == 0:
            raise BoundaryError(f"segment {k + 1}: points must be a non-empty (m, 2) array, got shape {P.shape}")
        check_points(P, f"segment {k + 1}", "point")
        if len(P) > MAX_POINTS:
            raise BoundaryError(f"segment {k + 1}: {len(P):,} points; a fitted segment takes at most {MAX_POINTS:,} "
                                "(thin them out: the fit has at most 1000 control points)")
    allp = np.vstack(lists)
    if extent_problem(allp):
        raise BoundaryError(extent_problem(allp))
    eps = REL_TOL * float(np.linalg.norm(np.ptp(allp, axis=0)))
    closed = [P if np.linalg.norm(P[-1] - lists[(k + 1) % b][0]) <= eps else np.vstack([P, lists[(k + 1) % b][:1]])
              for k, P in enumerate(lists)]
    origins = list(origins) if origins is not None else [
        {"file_segment": k, "where": f"point list {k}", "line": None} for k in range(1, b + 1)]
    poly = np.vstack([P[:-1] for P in closed])
    turned = float(np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])) < 0
    if turned:
        closed, origins = [P[::-1] for P in closed[::-1]], origins[::-1]
    labels = [o.get("label") for o in origins]
    fit.check_keys("the points", set(range(1, b + 1)), [x for x in labels if x is not None])
    tangents, how = point_tangents(closed, fit)
    segs, infos = [], []
    for k, P in enumerate(closed):
        d, n = fit.points_space(k + 1, labels[k])
        label = f" ({labels[k]!r})" if labels[k] is not None else ""
        seg, err = fit_points(P, d, n, where=f"segment {k + 1}{label}", tangents=tangents[k])
        segs.append(seg)
        infos.append({"kind": f"{len(P)} points", "origin": origins[k], "fit": {
            "method": "least squares, chord length", "degree": d, "control_points": n, "tangents": how[k],
            "max_error": err, "tangent_deviation_deg": _deviation(seg, P)}})
    return Reading(segs, infos, reversed=turned)


def _deviation(seg, P):
    """The largest angle (degrees) between the fit's end tangents and the points' own (:func:`estimate_tangent`)."""
    out = 0.0
    for at_end in (False, True):
        u, v = end_direction(seg.ctrl, at_end), estimate_tangent(P, at_end)
        if u is not None:
            out = max(out, math.degrees(abs(math.atan2(u[0] * v[1] - u[1] * v[0], float(u @ v)))))
    return out
