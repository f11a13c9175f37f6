"""The domain boundary: b B-spline segments forming a closed loop (§2.1, §3.1).

A :class:`Boundary` holds b segments ``c_k`` (degree, clamped knot vector
normalised to [0, 1], control points ``(m, 2)``) and checks the assumptions of
§2.1: b even (§2.1, (R1): the 4p patch sides and the b segments pair up, so b
is even), a closed loop ``c_k(1) = c_{k+1}(0)``, no intersections except the
common end points of neighbouring segments, no degenerate segment, finite
numbers, and counter-clockwise orientation (the paper's text says clockwise;
the authors' code and G+Smo use counter-clockwise, the domain on the left).

§3.1 needs all segments in one spline space (the patches' space in both
directions): :meth:`Boundary.to_common_space` brings them there, exactly by
knot insertion (Boehm) and degree elevation where the target space contains
a segment's space, else by least squares with the end points kept.  NURBS
segments (G+Smo ``Nurbs`` curves) are kept exact: their weights travel with
them (in standard form, end weights 1) and every operation acts on their
homogeneous form (:mod:`paramopt.geometry.rational`).

Messages number segments 1..b like the paper; corner ``k`` lies between
segments ``k`` and ``k + 1`` (corner ``b`` between ``b`` and ``1``).

One constructor, ``Boundary(segments, meta=None, reverse=False, validate=True,
...)``: ``segments`` are :class:`~paramopt.geometry.segments.Segment` objects
or ``(degree, knots, control points)`` triples.  :meth:`Boundary.from_file`
reads a file by its suffix, else by its contents (the readers are
:mod:`paramopt.io`, one module per format); from data in Python: :func:`polygon` (corners),
:func:`fitted_to_points` (points per segment), :func:`from_control_points`
(control point arrays, default degree and knots) and :func:`counter_clockwise`
(any segments, reversed if clockwise).  ``Boundary.from_json``,
``from_gismo_xml``, ``from_svg``, ``from_csv``, ``from_arrays``, ``polygon``,
``from_points`` and ``to_gismo_xml`` of earlier versions still work for one
release, with a ``DeprecationWarning``.
"""
from __future__ import annotations

import numpy as np

from ..deprecation import warn_renamed
from ..errors import BoundaryError
from .fits import FitChoice
from .fitting import line_segment
from .intersections import check_intersections
from .limits import DERIVED_LIMIT, MAX_CONTROL_POINTS, check_segment_count, extent_problem
from .points import read_points
from .provenance import REVERSED, notes
from .segments import KNOT_TOL, SAMPLES_PER_SPAN, Segment, SpaceReport, check_points
from .spaces import default_space, segment_in_space
from .spline import SplineSpace

REL_TOL = 1e-9  # closure / degeneracy tolerance, relative to the bounding-box diagonal
RATIONAL_AREA_POINTS = 24  # Gauss points per knot span for the area of a NURBS segment


class Boundary:
    """b B-spline segments in loop order, counter-clockwise (§2.1)."""

    def __init__(self, segments, meta=None, reverse=False, validate=True, rel_tol=REL_TOL,
                 samples_per_span=SAMPLES_PER_SPAN):
        segs = [s if isinstance(s, Segment) else Segment.make(*s, where=f"segment {k + 1}")
                for k, s in enumerate(segments)]
        for k, s in enumerate(segs):  # a Segment built directly (or fitted, elevated) skipped Segment.make's
            check_points(s.ctrl, f"segment {k + 1}", limit=DERIVED_LIMIT)
        self.meta = dict(meta or {})
        if self.meta.get("segments") is not None and len(self.meta["segments"]) != len(segs):
            self.meta.pop("segments")  # another loop than the reader's: its infos do not apply
        if reverse:
            segs = [s.reversed() for s in segs[::-1]]
            if self.meta.get("corner_groups"):
                self.meta["corner_groups"] = list(self.meta["corner_groups"])[::-1]
            if self.meta.get("segments") is not None:
                self.meta["segments"] = list(self.meta["segments"])[::-1]
        self.segments = segs
        self.rel_tol, self.samples_per_span = rel_tol, samples_per_span
        if validate:
            self.validate()
        if self.meta.get("segments") is not None:
            self.meta["notes"] = notes(self)  # provenance: the solved numbers, errors in the unit

    # ----------------------------------------------------------- from a file
    @classmethod
    def from_file(cls, path, **options):
        """The boundary in the file ``path``, read by the reader of its suffix, else
        of its contents (:func:`paramopt.io.read_boundary`): ``.json`` our schema,
        ``.xml`` G+Smo curves, ``.svg`` one closed path, ``.csv`` polygon corners or
        points per segment.  ``options``: ``fit`` (SVG arcs, CSV points;
        :class:`~paramopt.geometry.fits.FitChoice`), ``join_smooth`` (SVG),
        ``rel_tol_nurbs`` (G+Smo NURBS curves approximated), and the keywords of
        the constructor (``reverse``, ``validate``, ...)."""
        return file_formats().read_boundary(path, **options)

    # ------------------------------------- the constructors of earlier versions
    @classmethod
    def from_json(cls, path_or_dict, **kw):
        """Deprecated: :meth:`from_file` (a dict: :func:`paramopt.io.geometry_json.read_boundary`)."""
        warn_renamed("Boundary.from_json", "Boundary.from_file(path)")
        return file_formats().geometry_json.read_boundary(path_or_dict, **kw)

    @classmethod
    def from_gismo_xml(cls, path, rel_tol_nurbs=None, **kw):
        """Deprecated: :meth:`from_file` (:func:`paramopt.io.gismo_curves.read_boundary`)."""
        warn_renamed("Boundary.from_gismo_xml", "Boundary.from_file(path)")
        return file_formats().gismo_curves.read_boundary(path, rel_tol_nurbs=rel_tol_nurbs, **kw)

    @classmethod
    def from_svg(cls, path, join_smooth=False, fit: FitChoice | None = None, **kw):
        """Deprecated: :meth:`from_file` (:func:`paramopt.io.svg.read_boundary`)."""
        warn_renamed("Boundary.from_svg", "Boundary.from_file(path)")
        return file_formats().svg.read_boundary(path, join_smooth=join_smooth, fit=fit, **kw)

    @classmethod
    def from_csv(cls, path, fit: FitChoice | None = None, **kw):
        """Deprecated: :meth:`from_file` (:func:`paramopt.io.csv_points.read_boundary`)."""
        warn_renamed("Boundary.from_csv", "Boundary.from_file(path)")
        return file_formats().csv_points.read_boundary(path, fit=fit, **kw)

    @classmethod
    def from_arrays(cls, segments, degree=None, knots=None, **kw):
        """Deprecated: :func:`from_control_points`."""
        warn_renamed("Boundary.from_arrays", "paramopt.geometry.boundary.from_control_points")
        return from_control_points(segments, degree, knots, **kw)

    @classmethod
    def polygon(cls, corners, degree=2, n_ctrl=5, **kw):
        """Deprecated: :func:`polygon`."""
        warn_renamed("Boundary.polygon", "paramopt.geometry.boundary.polygon")
        return polygon(corners, degree, n_ctrl, **kw)

    @classmethod
    def from_points(cls, points_per_segment, degree=3, n_ctrl=6, fit: FitChoice | None = None, origins=None, **kw):
        """Deprecated: :func:`fitted_to_points`."""
        warn_renamed("Boundary.from_points", "paramopt.geometry.boundary.fitted_to_points")
        return fitted_to_points(points_per_segment, degree, n_ctrl, fit, origins, **kw)

    def to_gismo_xml(self, path):
        """Deprecated: :func:`paramopt.io.gismo_curves.write_boundary`."""
        warn_renamed("Boundary.to_gismo_xml", "paramopt.io.gismo_curves.write_boundary(path, boundary)")
        file_formats().gismo_curves.write_boundary(path, self)

    # ---------------------------------------------------------------- queries
    b = property(lambda self: len(self.segments))
    name = property(lambda self: self.meta.get("name"))
    corner_groups = property(lambda self: self.meta.get("corner_groups"))
    p_max = property(lambda self: self.meta.get("p_max"))

    @property
    def bbox(self):
        """``(lo, hi)`` of the control points (contains the curves; the box
        the authors scale by)."""
        allp = np.vstack([s.ctrl for s in self.segments])
        return allp.min(axis=0), allp.max(axis=0)

    @property
    def size(self):
        lo, hi = self.bbox
        return float(np.hypot(*(hi - lo)))  # no underflow for tiny domains

    rational = property(lambda self: any(s.rational for s in self.segments))
    """Is some segment a NURBS curve (the patches are then NURBS with fixed weights)?"""

    @property
    def weights(self):
        """The b segments' weights in the common space (ones for a B-spline
        segment), or None if no segment is rational."""
        if not self.rational:
            return None
        self.space
        return [np.ones(len(s.ctrl)) if s.weights is None else s.weights.copy() for s in self.segments]

    @property
    def area(self):
        """Signed enclosed area (> 0 counter-clockwise): Green's theorem with
        Gauss quadrature per knot span, exact for B-spline segments; a NURBS
        segment's integrand is rational, integrated with
        :data:`RATIONAL_AREA_POINTS` points per span (error below 1e-15
        relative for a circle)."""
        total = 0.0
        for s in self.segments:
            xg, wg = np.polynomial.legendre.leggauss(s.degree + 1 if not s.rational else RATIONAL_AREA_POINTS)
            for a, b in zip(s.breaks[:-1], s.breaks[1:]):
                x = (a + b) / 2 + (b - a) / 2 * xg
                c, dc = s(x), s(x, 1)
                total += 0.5 * (b - a) / 2 * np.sum(wg * (c[:, 0] * dc[:, 1] - c[:, 1] * dc[:, 0]))
        return float(total)

    @property
    def in_common_space(self):
        s0 = self.segments[0]
        return all(s.degree == s0.degree and len(s.knots) == len(s0.knots)
                   and np.allclose(s.knots, s0.knots, rtol=0, atol=KNOT_TOL) for s in self.segments)

    @property
    def space(self):
        """The common :class:`SplineSpace` (raises if the segments differ)."""
        if not self.in_common_space:
            desc = "; ".join(f"segment {k + 1}: degree {s.degree}, {len(s.ctrl)} control points"
                             for k, s in enumerate(self.segments))
            raise BoundaryError(f"the segments are not in one spline space ({desc}); "
                                "call Boundary.to_common_space() first (§3.1)")
        return self.segments[0].space()

    @property
    def control_points(self):
        """List of b ``(n + 1, 2)`` arrays in the common space."""
        self.space
        return [s.ctrl.copy() for s in self.segments]

    def reversed(self, validate=True):
        """The same loop run the other way: segment order and each segment's
        control points reversed (corner groups reversed with them)."""
        return Boundary(self.segments, meta=self.meta, reverse=True, validate=validate, rel_tol=self.rel_tol,
                        samples_per_span=self.samples_per_span)

    # ------------------------------------------------------------- validation
    def validate(self):
        """Raise :class:`BoundaryError` on the first violated assumption."""
        b, segs = self.b, self.segments
        if b < 2 or b % 2:
            raise BoundaryError(
                f"{b} boundary segments: b must be even (§2.1 and Lemma 1: (R1) pairs the 4p patch sides and "
                "the b segments, so a valid PAG exists iff b is even); split one segment into two")
        diam = self.size
        problem = extent_problem(self.bbox)
        if problem:
            raise BoundaryError(problem)
        eps = self.rel_tol * diam
        polys = []
        for k, s in enumerate(segs):
            P = s.samples(self.samples_per_span)
            keep = np.r_[True, np.linalg.norm(np.diff(P, axis=0), axis=1) > eps]
            P = P[keep]
            if len(P) < 2:
                raise BoundaryError(f"segment {k + 1} is degenerate (zero length: its points coincide at "
                                    f"{s.ctrl[0].tolist()}); remove it or give it extent")
            polys.append(P)
        for k in range(b):
            gap = float(np.linalg.norm(segs[k].ctrl[-1] - segs[(k + 1) % b].ctrl[0]))
            if gap > eps:
                raise BoundaryError(
                    f"the loop is open at corner {k + 1}: segment {k + 1} ends at {segs[k].ctrl[-1].tolist()} "
                    f"but segment {(k + 1) % b + 1} starts at {segs[(k + 1) % b].ctrl[0].tolist()} "
                    f"(gap {gap:.3g} > tolerance {eps:.3g}); make them meet")
        self._check_intersections(polys, eps, diam)
        A = self.area
        if not A > 0:
            raise BoundaryError(
                f"the loop is clockwise (signed area {A:.6g} <= 0; segment 1 runs from "
                f"{segs[0].ctrl[0].tolist()} to {segs[0].ctrl[-1].tolist()}); the domain must lie on the left: "
                "reverse it with Boundary.reversed() or reverse=True (reverses the segment order and each "
                "segment's control points)")

    def _check_intersections(self, polys, eps, diam):
        check_intersections(polys, eps, diam)

    # ----------------------------------------------------------- common space
    def default_space(self):
        """The space the patches use unless one is given
        (:func:`paramopt.geometry.spaces.default_space`: the smallest space
        containing every segment, closed under reversal, at least quadratic)."""
        return default_space(self.segments)

    def to_common_space(self, space=None, validate=True):
        """``(Boundary, SpaceReport)``: every segment in ``space`` (default
        :meth:`default_space`), exactly where the space contains the segment's
        space, else by least squares (end points kept, so the loop stays closed)."""
        space = space or self.default_space()
        report, out = SpaceReport(space), []
        for k, s in enumerate(self.segments):
            new, method = segment_in_space(s, space)
            report.entries.append({"segment": k + 1, "method": method, "max_error": s.max_deviation(new),
                                   "from": (s.degree, len(s.ctrl))})
            out.append(new)
        return Boundary(out, meta=self.meta, validate=validate, rel_tol=self.rel_tol,
                        samples_per_span=self.samples_per_span), report


# ------------------------------------------------------ boundaries from data
def from_control_points(segments, degree=None, knots=None, **kw) -> Boundary:
    """The boundary of control point arrays ``segments``; ``degree``/``knots``
    shared or one per segment, None where unknown (default: one Bézier piece
    of degree m - 1; clamped uniform knots for a degree); ``kw``: the
    constructor's keywords."""
    b = len(segments)
    degrees = list(degree) if isinstance(degree, (list, tuple)) else [degree] * b
    per = knots is not None and len(knots) > 0 and (knots[0] is None or np.ndim(knots[0]) > 0)
    vectors = list(knots) if per else [knots] * b
    if len(degrees) != b or len(vectors) != b:
        raise BoundaryError(f"{len(degrees) if len(degrees) != b else len(vectors)} degrees or knot vectors "
                            f"for {b} segments: give one for all segments or one per segment")
    check_segment_count(b, "the geometry")
    out = []
    for k, (P, d, t) in enumerate(zip(segments, degrees, vectors)):
        m = len(P)
        if m > MAX_CONTROL_POINTS:
            raise BoundaryError(f"segment {k + 1}: {m} control points; at most {MAX_CONTROL_POINTS} per segment "
                                "are accepted")
        if d is None:
            d = m - 1 if t is None else len(t) - m - 1
        if t is None:
            if not 1 <= d < m:
                raise BoundaryError(f"segment {k + 1}: degree {d} with {m} control points: need 1 <= degree <= "
                                    f"{m - 1} (or give the knots)")
            t = SplineSpace.uniform(d, m).knots
        out.append(Segment.make(d, t, P, where=f"segment {k + 1}"))
    return Boundary(out, **kw)


def polygon(corners, degree=2, n_ctrl=5, **kw) -> Boundary:
    """The polygon through ``corners`` (k, 2) in order, one straight segment
    per side, each in the uniform space of ``degree`` with ``n_ctrl`` control
    points (:func:`~paramopt.geometry.fitting.line_segment`); a clockwise
    polygon is reversed (``meta["orientation"]`` says so)."""
    P = np.asarray(corners, dtype=float)
    if P.ndim != 2 or P.shape[1] != 2 or len(P) < 3:
        raise BoundaryError(f"a polygon needs at least 3 corners as a (k, 2) array, got shape {P.shape}")
    check_segment_count(len(P), "the polygon")
    check_points(P, "the polygon", "corner")
    if extent_problem(P):
        raise BoundaryError(f"the polygon: {extent_problem(P)}")
    if len(P) > 3 and repeats_first_corner(P):
        P = P[:-1]  # the first corner repeated at the end
    segs = [line_segment(P[k], P[(k + 1) % len(P)], degree, n_ctrl) for k in range(len(P))]
    return counter_clockwise(segs, **kw)


def fitted_to_points(points_per_segment, degree=3, n_ctrl=6, fit: FitChoice | None = None, origins=None,
                     **kw) -> Boundary:
    """A least-squares fit of each segment's points
    (:func:`~paramopt.geometry.points.read_points`: chord length, end points
    kept) of ``degree`` with ``n_ctrl`` control points, or as ``fit`` chooses
    per segment, with the end tangents it keeps; segment ``k`` ends at the
    first point of segment ``k + 1``.  A clockwise loop is reversed before the
    fit; ``meta["fit"]`` holds the largest error per segment."""
    reading = read_points(points_per_segment, fit or FitChoice(degree=degree, n_ctrl=n_ctrl), origins)
    fitted = [{"segment": k, "points": int(i["kind"].split()[0]), "max_error": i["fit"]["max_error"]}
              for k, i in enumerate(reading.info, 1)]
    meta = {**kw.pop("meta", {}), "fit": fitted, **reading.meta()}
    return counter_clockwise(reading.segments, **{**kw, "meta": meta})


def counter_clockwise(segments, **kw) -> Boundary:
    """The boundary of ``segments``, reversed (and noted in ``meta``) if it runs clockwise."""
    if len(segments) >= 2 and Boundary(segments, validate=False).area < 0:
        kw = {**kw, "reverse": True, "meta": {**kw.get("meta", {}), "orientation": REVERSED}}
    return Boundary(segments, **kw)


def repeats_first_corner(P) -> bool:
    """Is the last corner of the polygon ``P`` its first again (relative to its extent, at any scale)?"""
    extent = np.hypot(*np.ptp(P, axis=0))
    return bool(extent > 0 and np.hypot(*(P[0] - P[-1])) <= REL_TOL * extent)


def file_formats():
    """:mod:`paramopt.io`, the readers and writers of the file formats.  They build
    Boundaries, so they sit above this module, which imports them only when a
    method that reads or writes a file is called (the one import upwards:
    ``tests/test_architecture.py`` allows it from this module and the resolver)."""
    from .. import io

    return io
