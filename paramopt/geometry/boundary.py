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
"""
from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from pagenum.io.files import atomic_output
from pagenum.io.markers import XML_COMMENT

from ..errors import BoundaryError
from .fits import FitChoice
from .fitting import line_segment
from .intersections import check_intersections
from .limits import DERIVED_LIMIT, MAX_CONTROL_POINTS, extent_problem
from .points import read_points
from .provenance import REVERSED, Reading, gismo_infos, notes
from .readers import check_segment_count, csv_boundary_data, read_geometry_json, read_gismo_curves, segments_from_json
from .segments import KNOT_TOL, SAMPLES_PER_SPAN, Segment, SpaceReport, check_points
from .spaces import default_space, segment_in_space
from .spline import SplineSpace
from .svg import read_svg
from .units import NOT_GIVEN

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

    # ----------------------------------------------------------- constructors
    @classmethod
    def from_arrays(cls, segments, degree=None, knots=None, **kw):
        """Control point arrays; ``degree``/``knots`` shared or one per segment,
        None where unknown (default: one Bézier piece of degree m - 1; clamped
        uniform knots for a degree)."""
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
        return cls(out, **kw)

    @classmethod
    def from_json(cls, path_or_dict, **kw):
        """Our JSON schema (``paramopt/schemas/geometry.schema.json``, the one of
        ``shared/geometries``): segments, degree, knots (numbers or fractions),
        orientation, scale_to_square; the other fields go to ``meta``."""
        data, where = read_geometry_json(path_or_dict)
        meta = {k: v for k, v in data.items() if k not in ("segments", "degree", "knots")}
        meta.setdefault("units", NOT_GIVEN)
        meta["units_from"] = "the file's units field" if "units" in data else "the file has no units field"
        meta["segments"] = [{"kind": "B-spline", "fit": None, "origin": {"file_segment": k, "where":
                             f"$.segments[{k - 1}]", "line": None}} for k in range(1, len(data["segments"]) + 1)]
        meta["reader_notes"] = []
        if where != "geometry":
            meta["source"] = where
        if str(data.get("orientation", "ccw")).lower() in ("cw", "clockwise"):
            kw.setdefault("reverse", True)
            meta["orientation"] = "reversed (given clockwise)"
        else:
            meta.pop("orientation", None)
        try:
            degrees, knots, points = zip(*segments_from_json(data, where))
            return cls.from_arrays(list(points), degree=list(degrees), knots=list(knots), meta=meta, **kw)
        except BoundaryError as exc:
            raise BoundaryError(_located(where, exc)) from None

    @classmethod
    def from_gismo_xml(cls, path, rel_tol_nurbs=None, **kw):
        """G+Smo XML: ``<Geometry type="BSpline">`` and ``type="Nurbs"`` curves
        in document order, directly under ``<xml>`` or in the one
        ``<CurveLoop>`` of a ``<PlanarDomain>``; a NURBS curve is kept exact
        (a rational segment), or with ``rel_tol_nurbs`` a number approximated
        by a B-spline within that times the bounding-box diagonal
        (:func:`~paramopt.geometry.readers.read_gismo_curves`; ``meta["notes"]``
        says which)."""
        segs, reader_notes, approx = read_gismo_curves(path, rel_tol_nurbs)
        reading = Reading(segs, gismo_infos(path, segs, approx), notes=reader_notes)
        try:
            return cls(segs, meta={"source": str(path), "approximations": approx, **reading.meta()}, **kw)
        except BoundaryError as exc:
            raise BoundaryError(_located(str(path), exc)) from None

    @classmethod
    def polygon(cls, corners, degree=2, n_ctrl=5, **kw):
        """The polygon through ``corners`` (k, 2) in order, one straight
        segment per side, each in the uniform space of ``degree`` with
        ``n_ctrl`` control points (:func:`~paramopt.geometry.fitting.line_segment`);
        a clockwise polygon is reversed (``meta["orientation"]`` says so)."""
        P = np.asarray(corners, dtype=float)
        if P.ndim != 2 or P.shape[1] != 2 or len(P) < 3:
            raise BoundaryError(f"a polygon needs at least 3 corners as a (k, 2) array, got shape {P.shape}")
        check_segment_count(len(P), "the polygon")
        check_points(P, "the polygon", "corner")
        if extent_problem(P):
            raise BoundaryError(f"the polygon: {extent_problem(P)}")
        if len(P) > 3 and _repeated_first(P):
            P = P[:-1]  # the first corner repeated at the end
        segs = [line_segment(P[k], P[(k + 1) % len(P)], degree, n_ctrl) for k in range(len(P))]
        return cls._counter_clockwise(segs, kw)

    @classmethod
    def from_points(cls, points_per_segment, degree=3, n_ctrl=6, fit: FitChoice | None = None, origins=None, **kw):
        """A least-squares fit of each segment's points
        (:func:`~paramopt.geometry.points.read_points`: chord length, end
        points kept) of ``degree`` with ``n_ctrl`` control points, or as
        ``fit`` chooses per segment, with the end tangents it keeps; segment
        ``k`` ends at the first point of segment ``k + 1``.  A clockwise loop
        is reversed before the fit; ``meta["fit"]`` holds the largest error per segment."""
        reading = read_points(points_per_segment, fit or FitChoice(degree=degree, n_ctrl=n_ctrl), origins)
        fitted = [{"segment": k, "points": int(i["kind"].split()[0]), "max_error": i["fit"]["max_error"]}
                  for k, i in enumerate(reading.info, 1)]
        meta = {**kw.pop("meta", {}), "fit": fitted, **reading.meta()}
        return cls._counter_clockwise(reading.segments, {**kw, "meta": meta})

    @classmethod
    def from_svg(cls, path, join_smooth=False, fit: FitChoice | None = None, **kw):
        """One closed path of an SVG file (:mod:`paramopt.geometry.svg`: every
        piece one segment, arcs approximated with exact end tangents, the
        drawing's user units, y flipped, clockwise reversed)."""
        reading = read_svg(path, join_smooth=join_smooth, fit=fit)
        approx = [{"segment": k, "what": i["kind"], "control_points": i["fit"]["control_points"],
                   "max_error": i["fit"]["max_error"]} for k, i in enumerate(reading.info, 1) if i["fit"]]
        kw.setdefault("meta", {}).update(source=str(path), approximations=approx, **reading.meta())
        try:
            return cls._counter_clockwise(reading.segments, kw)
        except BoundaryError as exc:
            raise BoundaryError(_located(str(path), exc)) from None

    @classmethod
    def from_csv(cls, path, fit: FitChoice | None = None, **kw):
        """A CSV file: rows ``x,y`` are the corners of a polygon (straight
        segments of degree 1, so the patches' space is chosen later, by
        default degree 2 with 5 control points); rows ``segment,x,y`` are
        points of each segment, fitted by :meth:`from_points` (``fit``)."""
        kind, data, lines = csv_boundary_data(path)
        meta = {"source": str(path), "units_from": "a CSV file has no unit"}
        try:
            if kind == "polygon":
                if len(data) > 3 and _repeated_first(data):
                    data, lines = data[:-1], lines[:-1]
                if len(data) < 3:
                    raise BoundaryError(f"{len(data)} corner rows: a polygon needs at least 3 corners")
                if fit is not None and (fit.per_segment or fit.estimate or fit.given):
                    raise BoundaryError("--fit and --tangents apply to fitted segments (segment,x,y points); "
                                        "the sides of an x,y polygon are exact")
                b = len(data)
                segs = [Segment(1, np.array([0.0, 0, 1, 1]), data[[k, (k + 1) % b]]) for k in range(b)]
                infos = [{"kind": "polygon side", "fit": None, "origin": {
                    "file_segment": k + 1, "where": f"rows of lines {lines[k]} and {lines[(k + 1) % b]}",
                    "line": lines[k]}} for k in range(b)]
                meta.update(Reading(segs, infos).meta(), units_from="a CSV file has no unit")
                return cls._counter_clockwise(segs, {"meta": meta, **kw})
            origins = [{"file_segment": k, "label": label, "where": f"segment {label!r}, lines {first}-{last}",
                        "line": first} for k, (label, first, last) in enumerate(lines, 1)]
            B = cls.from_points(data, fit=fit, origins=origins, meta=meta, **kw)
            B.meta["units_from"] = "a CSV file has no unit"
            return B
        except BoundaryError as exc:
            raise BoundaryError(_located(str(path), exc)) from None

    @classmethod
    def _counter_clockwise(cls, segs, kw):
        """The boundary of ``segs``, reversed (and noted in ``meta``) if it runs clockwise."""
        if len(segs) >= 2 and Boundary(segs, validate=False).area < 0:
            kw = {**kw, "reverse": True, "meta": {**kw.get("meta", {}), "orientation": REVERSED}}
        return cls(segs, **kw)

    def to_gismo_xml(self, path):
        """Write the segments as G+Smo ``<Geometry type="BSpline">`` curves, a
        NURBS segment as ``type="Nurbs"`` with its weights (atomically)."""
        root = ET.Element("xml")
        root.append(ET.Comment(XML_COMMENT[4:-3]))  # the marker (pagenum.io.markers)
        for k, s in enumerate(self.segments):
            g = ET.SubElement(root, "Geometry", type="Nurbs" if s.rational else "BSpline", id=str(k))
            basis = ET.SubElement(g, "Basis", type="NurbsBasis" if s.rational else "BSplineBasis")
            inner = ET.SubElement(basis, "Basis", type="BSplineBasis") if s.rational else basis
            kv = ET.SubElement(inner, "KnotVector", degree=str(s.degree))
            kv.text = " ".join(repr(float(x)) for x in s.knots)
            if s.rational:
                ET.SubElement(basis, "weights").text = " ".join(repr(float(x)) for x in s.weights)
            ET.SubElement(g, "coefs", geoDim="2").text = "\n" + "\n".join(
                f"{x!r} {y!r}" for x, y in s.ctrl.tolist()) + "\n"
        with atomic_output(path, "wb") as fh:
            ET.ElementTree(root).write(fh, encoding="UTF-8", xml_declaration=True)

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


def _repeated_first(P):
    """Is the last corner of the polygon ``P`` its first again (relative to its extent, at any scale)?"""
    extent = np.hypot(*np.ptp(P, axis=0))
    return bool(extent > 0 and np.hypot(*(P[0] - P[-1])) <= REL_TOL * extent)


def _located(where, exc):
    """``exc``'s message prefixed with the file, unless it names it already."""
    msg = str(exc)
    return msg if msg.startswith(where) else f"{where}: {msg}"
