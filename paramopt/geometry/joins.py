"""Joining consecutive segments that meet with a common tangent into one (``--join-smooth``).

:func:`join_smooth_pieces` concatenates every run of consecutive segments
whose joints are G1 (|turning angle| <= :data:`JOIN_ANGLE`) into one segment:
the pieces, degree-elevated to the largest degree (exact), concatenated
with knots of full multiplicity at the joints and parameter intervals
proportional to the pieces' chord lengths (:func:`concatenate`), so the
curve is unchanged.  The cost: all patches share one knot vector in both
directions (§3.1), so every joint's knot of multiplicity D enters every
patch side; ``paramopt check`` prints the space with and without joining.
"""
from __future__ import annotations

import math

import numpy as np

from .fitting import end_direction
from .segments import Segment, knot_multiplicities
from .spaces import default_space
from .spline import SplineSpace

JOIN_ANGLE = math.radians(0.5)  # join_smooth: pieces meeting within this turning angle are joined


def _turning(u, v):
    return abs(math.atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]))


def _end_tangent(seg, at_end):
    d = end_direction(seg.ctrl, at_end)
    return np.zeros(2) if d is None else d


def join_smooth_pieces(segs):
    """``(segments, runs)``: runs of consecutive segments meeting at G1
    joints concatenated into one segment each (see the module docstring);
    ``runs`` lists the indices of the segments each new one is made of."""
    b = len(segs)
    smooth = [_turning(_end_tangent(segs[k], True), _end_tangent(segs[(k + 1) % b], False)) <= JOIN_ANGLE
              for k in range(b)]
    if all(smooth):  # a smooth closed curve: keep one joint as a corner
        smooth[-1] = False
    start = next(k for k in range(b) if not smooth[k - 1])  # a run starts after a corner
    runs, run = [], []
    for i in range(b):
        k = (start + i) % b
        run.append(k)
        if not smooth[k]:
            runs.append(run)
            run = []
    return [concatenate([segs[k] for k in r]) for r in runs], runs


def _elevated(seg, D):
    """``seg`` degree-elevated to ``D`` (exact: every interior knot's
    multiplicity raised by the elevation)."""
    if seg.degree == D:
        return seg
    inner = [x for x, m in knot_multiplicities(seg.knots, seg.degree).items() for _ in range(m + D - seg.degree)]
    return seg.projected(SplineSpace(D, tuple([0.0] * (D + 1) + inner + [1.0] * (D + 1))))


def concatenate(pieces):
    """One segment from consecutive pieces: degree-elevated to the largest
    degree (exact), knots of full multiplicity at the joints, the parameter
    intervals proportional to the pieces' chord lengths."""
    if len(pieces) == 1:
        return pieces[0]
    D = max(s.degree for s in pieces)
    elevated = [_elevated(s, D) for s in pieces]
    length = np.array([np.linalg.norm(s.ctrl[-1] - s.ctrl[0]) for s in elevated])
    length = np.where(length > 0, length, length.max() or 1.0)
    cuts = np.r_[0.0, np.cumsum(length) / length.sum()]
    cuts[-1] = 1.0
    knots = [0.0] * (D + 1)
    for i, s in enumerate(elevated):
        a, b = cuts[i], cuts[i + 1]
        knots += [a + (b - a) * float(x) for x in s.knots[D + 1:-D - 1]]
        if i + 1 < len(elevated):
            knots += [float(b)] * D
    knots += [1.0] * (D + 1)
    ctrl = np.vstack([elevated[0].ctrl] + [s.ctrl[1:] for s in elevated[1:]])
    return Segment(D, np.array(knots), ctrl)


def join_reading(reading, shape):
    """``reading`` (a :class:`~paramopt.geometry.provenance.Reading` of the path ``shape``) with its G1
    runs joined (:func:`join_smooth_pieces`), and a note of what that does to the patches' space."""
    before = default_space(reading.segments)
    segs, runs = join_smooth_pieces(reading.segments)
    joints = sum(len(r) - 1 for r in runs)
    if not joints:
        return
    infos = []
    for run in runs:
        parts = [reading.info[k] for k in run]
        if len(run) == 1:
            infos.append(parts[0])
            continue
        fits = [p["fit"] for p in parts if p["fit"]]
        first, last = parts[0]["origin"], parts[-1]["origin"]
        fit = None if not fits else {**fits[0], "method": f"{len(run)} pieces joined (exact), arcs by "
                                                          f"{fits[0]['method']}",
                                     "control_points": int(len(segs[len(infos)].ctrl)),
                                     "degree": int(segs[len(infos)].degree),
                                     "max_error": max(f["max_error"] for f in fits)}
        infos.append({"kind": f"{len(run)} pieces joined at G1 joints", "fit": fit,
                      "origin": {"file_segment": first["file_segment"], "line": first["line"],
                                 "where": f"{shape}, {first['where'].split(', ')[-1]} to "
                                          f"{last['where'].split(', ')[-1]}"}})
    after = default_space(segs)
    reading.segments, reading.info = segs, infos
    reading.join = {"joints": joints, "control_points_without": before.n + 1, "control_points_with": after.n + 1}
    reading.notes.append(f"--join-smooth: {joints} G1 joints joined inside segments; each joint's knot of "
                         f"multiplicity {after.degree} enters every patch in both directions: the default space "
                         f"has {after.n + 1} control points per side instead of {before.n + 1} "
                         f"({(after.n + 1) ** 2} instead of {(before.n + 1) ** 2} per patch)")
