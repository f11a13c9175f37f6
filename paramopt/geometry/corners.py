"""Convex and non-convex corners of the boundary (§2.1, condition (2) of §3).

Corner ``k`` (1-based) lies between segment ``k`` and ``k + 1``, corner ``b``
between segment ``b`` and ``1``; the flag tuples used with
:meth:`pagenum.PAG.is_valid_for` have the flag of corner ``k`` at index
``k - 1``.

From the geometry: with ``a`` the end tangent of segment ``k`` and ``c`` the
start tangent of segment ``k + 1`` (directions of travel), the turning angle is
``theta = atan2(a x c, a . c)`` in (-pi, pi] and, the loop running
counter-clockwise, the interior angle is ``pi - theta``.  §2.1: a corner is
convex if the interior angle is smaller than pi, non-convex otherwise, G1
joints included (a fillet's two tangent joints, concave or convex, are
non-convex).  Numerically a corner is non-convex when
``theta <= ANGLE_TOL`` (interior angle >= pi - ANGLE_TOL, ``ANGLE_TOL = 1e-5``
rad), so a G1 joint given to rounding counts as non-convex.  Tangent directions come from the end control
points (a clamped B-spline's end tangent is parallel to the first non-zero
control point difference, also where the derivative vanishes,
:func:`~paramopt.geometry.fitting.end_direction`).  A cusp
(theta = +-pi) is reported as interior angle 0.

Why 1e-5 rad is enough: every approximation of the readers keeps the end
tangent directions by construction (SVG arcs, NURBS curves, points with
``--tangents``, least squares into the patches' space;
:mod:`paramopt.geometry.fitting`), so they are exact up to the rounding of one
addition (measured below 1e-12 rad), and data given to 6 digits leave G1
joints a few 1e-6 rad off.  A points fit with free end tangents (the
default, as earlier versions) turns a tangent by up to a few degrees (its
``tangent_deviation_deg``, measured against the points' own end directions,
is reported): at a corner next to such a fit the tolerance is the sum of the
two sides' measured deviations (:func:`corner_tolerance`), so a tangent joint
of the points stays non-convex however the fit turned it; ``paramopt check``
states that tolerance.  What no tolerance can judge is a true corner that
turns less than the fit's error.  Hence every corner within :data:`NEAR_STRAIGHT_DEG` of 180 degrees is listed by
``paramopt check`` with its angle, and :func:`corner_choice` lets the user
set any corner: ``--corners`` takes ``geometry``, ``groups``, a pattern of
``N``/``C`` letters (as ``pagenum --pattern``: letter k is corner k) or a list
of overrides on top of the geometry (or of ``groups``): ``3=N,5=C`` or
``groups,3=nonconvex``.

From the authors' ``corner_groups`` (see ``shared/geometries/README.md``):
groups of consecutive segments starting at segment 1; inside a group the
corners are non-convex, the corners between groups (the last one included)
count as convex.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


from pagenum.io.limits import excerpt

from ..errors import BoundaryError, SettingsError, UsageError, conflict
from .boundary import Boundary
from .fitting import end_direction

# radians: |turning angle| up to this is a G1 joint (non-convex).  Data given
# to ~6 digits leave G1 joints a few 1e-6 rad off (flow passage corner 8:
# 2.7e-6 rad); every true corner of the example geometries is >= 45 deg.
ANGLE_TOL = 1e-5
NEAR_STRAIGHT_DEG = 5.0  # corners this close to 180 degrees are listed by 'paramopt check'
CLASSES = {"n": True, "nonconvex": True, "non-convex": True, "c": False, "convex": False}


@dataclass(frozen=True)
class Corner:
    """Corner ``k`` between segments ``k`` and ``k + 1`` (1-based)."""

    k: int
    angle: float  # interior angle, radians in [0, 2 pi)
    nonconvex: bool
    g1: bool  # |turning angle| <= tol
    tol: float = ANGLE_TOL  # radians: the tolerance used here (corner_tolerance)

    @property
    def degrees(self):
        return math.degrees(self.angle)


def _direction(ctrl, at_end, tol):
    """Unit tangent (direction of travel) at the start or end of a segment."""
    v = end_direction(ctrl, at_end, tol)
    if v is None:
        raise BoundaryError("degenerate segment: all control points coincide")
    return v


def fit_deviations(boundary: Boundary):
    """Per segment, radians: how far its fit may have turned an end tangent from the data's (the
    reader's ``tangent_deviation_deg``; 0 where the tangents are exact, estimated or given)."""
    infos = boundary.meta.get("segments") or []
    if len(infos) != boundary.b:
        return [0.0] * boundary.b
    fits = [(info or {}).get("fit") or {} for info in infos]
    return [math.radians(f.get("tangent_deviation_deg") or 0.0) if f.get("tangents") == "free" else 0.0
            for f in fits]


def corner_tolerance(boundary: Boundary, tol=ANGLE_TOL):
    """Per corner, radians: ``tol``, or the fits' measured tangent deviations on its two sides where they
    are larger (module doc)."""
    dev, b = fit_deviations(boundary), boundary.b
    return [max(tol, dev[k] + dev[(k + 1) % b]) for k in range(b)]


def classify_corners(boundary: Boundary, tol=ANGLE_TOL):
    """The b corners of ``boundary`` from its end tangents (see module doc)."""
    segs, b = boundary.segments, boundary.b
    eps = boundary.rel_tol * boundary.size
    out = []
    for k, tol_k in enumerate(corner_tolerance(boundary, tol)):
        a = _direction(segs[k].ctrl, True, eps)
        c = _direction(segs[(k + 1) % b].ctrl, False, eps)
        theta = math.atan2(a[0] * c[1] - a[1] * c[0], float(a @ c))
        interior = (math.pi - theta) % (2 * math.pi)
        out.append(Corner(k + 1, interior, theta <= tol_k, abs(theta) <= tol_k, tol_k))
    return out


def corner_choice(boundary: Boundary, spec="geometry", tol=ANGLE_TOL):
    """``(flags, sources)`` of ``--corners spec`` (see the module docstring):
    per corner whether it is non-convex and where that came from
    (``"geometry"``, ``"groups"``, ``"pattern"``, ``"given"``)."""
    b = boundary.b
    text = str(spec).strip()
    letters = text.replace(" ", "").upper()
    if letters and set(letters) <= {"N", "C"} and text.lower() not in CLASSES:
        if len(letters) != b:
            raise UsageError(f"--corners {excerpt(text, 40)}: a pattern of {len(letters)} letters for b = {b} "
                             "corners; write one N (non-convex) or C (convex) per corner, corner 1 first")
        return tuple(ch == "N" for ch in letters), ["pattern"] * b
    items = [t.strip() for t in text.split(",") if t.strip()]
    base = "geometry"
    if items and items[0].lower() in ("geometry", "groups"):
        base = items.pop(0).lower()
    flags = list(corner_flags(boundary, base, tol))
    sources = [base] * b
    given = []
    for item in items:
        key, eq, value = item.partition("=")
        k = int(key) if key.strip().isdigit() and len(key.strip()) < 6 else 0
        cls = CLASSES.get(value.strip().lower())
        if not eq or cls is None or not 1 <= k <= b:
            raise UsageError(f"--corners {excerpt(item, 40)}: write geometry, groups, a pattern of N/C letters, or "
                             f"K=nonconvex / K=convex (or K=N / K=C) for corners K in 1..{b}, e.g. "
                             "--corners 3=nonconvex,5=C")
        given.append((k, cls))
        flags[k - 1], sources[k - 1] = cls, "given"
    twice = conflict(given)
    if twice:
        raise UsageError(f"--corners {excerpt(text, 40)}: corner {twice[0]} is given twice, as convex and as "
                         "non-convex; keep one")
    return tuple(flags), sources


def nonconvex_from_geometry(boundary: Boundary, tol=ANGLE_TOL):
    """Flags for condition (2): index ``k - 1`` says whether corner ``k`` is non-convex."""
    return tuple(c.nonconvex for c in classify_corners(boundary, tol))


def nonconvex_from_groups(groups, b=None):
    """Flags for condition (2) from the authors' ``corner_groups``."""
    groups = [int(g) for g in groups]
    if any(g < 1 for g in groups) or (b is not None and sum(groups) != b):
        raise BoundaryError(f"corner_groups {groups} must be positive and add up to b = {b}")
    flags = []
    for g in groups:
        flags += [True] * (g - 1) + [False]
    return tuple(flags)


def corner_flags(boundary: Boundary, source="groups", tol=ANGLE_TOL):
    """``source='groups'`` (the authors' ``corner_groups``; an error where the
    boundary has none) or ``'geometry'``."""
    if source == "geometry":
        return nonconvex_from_geometry(boundary, tol)
    if source != "groups":
        raise SettingsError(f"source must be 'groups' or 'geometry', got {source!r}")
    if not boundary.corner_groups:
        raise BoundaryError(f"{boundary.name or 'this boundary'} has no corner_groups; use source='geometry'")
    return nonconvex_from_groups(boundary.corner_groups, boundary.b)


def disagreements(boundary: Boundary, tol=ANGLE_TOL):
    """Corners where the geometry and ``corner_groups`` differ:
    ``[(corner, group_flag), ...]``."""
    groups = corner_flags(boundary, "groups")
    return [(c, g) for c, g in zip(classify_corners(boundary, tol), groups) if c.nonconvex != g]


def kind(corner: Corner):
    """``"convex"``, ``"non-convex"`` or ``"non-convex (G1)"`` from the geometry."""
    return ("non-convex (G1)" if corner.g1 else "non-convex") if corner.nonconvex else "convex"


def near_straight(corner: Corner):
    """Is the interior angle within :data:`NEAR_STRAIGHT_DEG` of 180 degrees?"""
    return abs(corner.degrees - 180.0) <= NEAR_STRAIGHT_DEG


def describe(boundary: Boundary, tol=ANGLE_TOL, chosen=None):
    """One line a corner: angle, geometry class, group class, and the class
    used where ``chosen`` (:func:`corner_choice`) sets it otherwise; then the
    corners near 180 degrees and the rule."""
    b = boundary.b
    groups = corner_flags(boundary, "groups") if boundary.corner_groups else [None] * b
    lines, near = [], []
    for c, g in zip(classify_corners(boundary, tol), groups):
        note = "" if g is None else f", groups: {'non-convex' if g else 'convex'}" + ("" if g == c.nonconvex else " (!)")
        if chosen is not None and chosen[1][c.k - 1] not in ("geometry",):
            used = "non-convex" if chosen[0][c.k - 1] else "convex"
            note += f"; used: {used} ({chosen[1][c.k - 1]})"
        lines.append(f"corner {c.k} ({c.k}/{c.k % b + 1}): {c.degrees:8.3f} deg, {kind(c)}{note}")
        if near_straight(c):
            near.append(f"{c.k} ({c.degrees:.4f} deg, {kind(c)})")
    corners = classify_corners(boundary, tol)
    wider = [f"{c.k}: {math.degrees(c.tol):.2g} deg" for c in corners if c.tol > tol]
    widened = (f"; next to fits with free end tangents, by the fits' measured tangent deviation ({', '.join(wider)})"
               if wider else "")
    lines.append(f"corners: non-convex where the interior angle is >= 180 deg - {tol:g} rad (§2.1; the readers keep "
                 "tangents exact to rounding){}; within {:g} deg of 180: {}".format(
                     widened, NEAR_STRAIGHT_DEG, ", ".join(near) or "none")
                 + ("; set any corner with --corners K=convex|nonconvex" if near else ""))
    return "\n".join(lines)
