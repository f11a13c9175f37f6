"""The geometry readers: our JSON schema and G+Smo XML curves, each one validation layer.

Both check the file against a schema shipped with the package first
(``paramopt/schemas/geometry.schema.json``, ``gismo-curves.schema.json``;
:mod:`pagenum.io.jsonio`, :mod:`pagenum.io.xmldoc`), so a structurally wrong
file can only end in a :class:`~paramopt.errors.BoundaryError` that names the
file, the place (JSON path, or XML element and line) and what was expected;
then the cross-field rules (one degree or knot vector per segment, knots
that fit the control points) are checked while the segments are built.

Geometry JSON of earlier versions keeps working (:func:`read_geometry_json`):
``null`` means absent, a key the schema does not know is ignored with a
:class:`~paramopt.errors.ParamoptWarning` (:func:`pagenum.io.lenient.tolerate`),
and ``orientation`` is read without regard to case, hyphens and spaces.
"""
from __future__ import annotations

import difflib
import pathlib
import warnings

import numpy as np

from pagenum.io.jsonio import json_path, read_json, validate
from pagenum.io.lenient import tolerate
from pagenum.io.limits import MAX_INT_DIGITS, excerpt
from pagenum.io.xmldoc import check_document, parse_xml

from ..errors import BoundaryError, ParamoptWarning
from .limits import COORDINATE_LIMIT, MAX_CONTROL_POINTS, MAX_SEGMENTS, coordinate_message, coordinate_problem
from .segments import Segment, check_points, parse_knot

SCHEMA = ("paramopt", "geometry")
XML_SCHEMA = ("paramopt", "gismo-curves")
ORIENTATIONS = {"ccw": "ccw", "counterclockwise": "ccw", "anticlockwise": "ccw", "cw": "cw", "clockwise": "cw"}
"""The spellings of ``orientation`` (lower case, without hyphens and spaces) and what they mean."""


def check_segment_count(b, where):
    """At most :data:`~paramopt.geometry.limits.MAX_SEGMENTS` segments."""
    if b > MAX_SEGMENTS:
        raise BoundaryError(f"{where}: {b} segments; at most {MAX_SEGMENTS} are accepted (a domain that can be "
                            "solved has at most 30)")


def per_segment(value, b, name, where):
    """``value`` for every segment: one shared value, or a list of ``b`` values
    (a degree list, or a list of knot vectors)."""
    listed = isinstance(value, list) and (name == "degree" or (bool(value) and (value[0] is None
                                                                               or isinstance(value[0], list))))
    if listed:
        if len(value) != b:
            raise BoundaryError(f"{where}: $.{name} lists {len(value)} values for {b} segments; give one for all "
                                "segments or one per segment")
        return value
    return [value] * b


def read_geometry_json(source):
    """``(data, where)`` of a geometry file (a path) or dict, validated against the
    schema after what earlier versions accepted is read as they read it (nulls
    dropped, unknown keys warned about and dropped, ``orientation`` normalised)."""
    if isinstance(source, dict):
        data, where = source, "geometry"
    else:
        path = pathlib.Path(source)
        data, where = read_json(path, None, BoundaryError), str(path)
    if isinstance(data, dict):
        data = tolerate(data, SCHEMA, where, ParamoptWarning, stacklevel=3)
        if isinstance(data.get("orientation"), str):
            data["orientation"] = _orientation(data["orientation"], where)
        for key in ("weights", "initial_weights"):
            if isinstance(data.get(key), dict):
                data[key] = {name: _number(value) for name, value in data[key].items()}
    return validate(data, SCHEMA, where, BoundaryError), where


def _number(value):
    """A weight written as a decimal string (``"0.1"``, as earlier versions took it) as a number;
    anything else as it is (the schema judges it)."""
    if isinstance(value, str):
        try:
            number = float(value)
        except ValueError:
            return value
        return number if np.isfinite(number) else value
    return value


def _orientation(text, where):
    """``"ccw"`` or ``"cw"`` for a spelling of :data:`ORIENTATIONS`; any other text
    is read as counter-clockwise, as earlier versions did, with a warning."""
    key = "".join(text.lower().replace("-", "").split())
    if key in ORIENTATIONS:
        return ORIENTATIONS[key]
    near = difflib.get_close_matches(key, ORIENTATIONS, n=1, cutoff=0.6)
    hint = f"; did you mean {near[0]!r}?" if near else ""
    warnings.warn(f"{where}: {json_path(('orientation',))}: {text[:40]!r} is not ccw or cw; read as ccw (as earlier "
                  f"versions did){hint}", ParamoptWarning, stacklevel=4)
    return "ccw"


def segments_from_json(data, where):
    """The segments' ``(degree, knots, control points)`` of validated geometry data
    (``scale_to_square`` applied; default knots: clamped uniform, default degree: one Bézier piece)."""
    check_segment_count(len(data["segments"]), where)
    segs = []
    for k, s in enumerate(data["segments"]):
        if len(s) > MAX_CONTROL_POINTS:
            raise BoundaryError(f"{where}: $.segments[{k}]: {len(s)} control points; at most {MAX_CONTROL_POINTS} "
                                "per segment are accepted")
        segs.append(np.asarray(s, dtype=float))  # the schema made them pairs of numbers of <= 40 digits
        bad = coordinate_problem(segs[-1])
        if bad is not None:
            (i, j), value = bad
            raise BoundaryError(f"{where}: $.segments[{k}][{i}][{j}] {coordinate_message(value)}")
    b = len(segs)
    size = data.get("scale_to_square")
    if size is not None:  # the authors scale the bounding box of the control points
        if not 0 < float(size) <= COORDINATE_LIMIT:
            raise BoundaryError(f"{where}: $.scale_to_square: {float(size):.6g} must lie in (0, {COORDINATE_LIMIT:g}]")
        allp = np.vstack(segs)
        lo, ext = allp.min(axis=0), np.ptp(allp, axis=0).max()
        if not ext > 0:
            raise BoundaryError(f"{where}: $.scale_to_square: all control points coincide")
        segs = [(P - lo) * (float(size) / ext) for P in segs]
    degrees = per_segment(data.get("degree"), b, "degree", where)
    knots = per_segment(data.get("knots"), b, "knots", where)
    out = []
    listed = isinstance(data.get("knots"), list) and bool(data["knots"]) and isinstance(data["knots"][0], list)
    for k, (d, t, P) in enumerate(zip(degrees, knots, segs)):
        values = []
        for i, x in enumerate(t or []):
            try:
                values.append(parse_knot(x))
            except ValueError as exc:
                raise BoundaryError(f"{where}: $.knots{f'[{k}]' if listed else ''}[{i}]: {exc}") from None
        out.append((d, None if t is None else values, P))
    return out


def curve_elements(root, path):
    """The ``<Geometry>`` curves in loop order: the children of ``<xml>``, or
    of the one ``<CurveLoop>`` of a ``<PlanarDomain>`` (a second loop is a hole)."""
    domains = root.findall("PlanarDomain")
    if domains and root.findall("Geometry"):
        raise BoundaryError(f"{path}: {domains[0].where()}: both a <PlanarDomain> and <Geometry> curves beside it; "
                            "keep one of them")
    if not domains:
        return root.findall("Geometry")
    loops = domains[0].findall("CurveLoop")
    if len(loops) > 1:
        raise BoundaryError(f"{path}: {loops[1].where()}: a second <CurveLoop> (a hole); the PAG method "
                            "parameterizes simply connected domains (§2.1): give the outer loop only")
    return loops[0].findall("Geometry")


def _spline_parts(g, where):
    """``(knot vector element, weights or None)`` of a ``<Geometry>`` curve."""
    kind, basis = g.get("type"), g.find("Basis")
    if kind == "BSpline":
        if basis.get("type") != "BSplineBasis":
            raise BoundaryError(f"{where}: a BSpline curve needs <Basis type=\"BSplineBasis\">, "
                                f"got {basis.get('type')!r}")
        weights = None
    else:
        inner, w = basis.find("Basis"), basis.find("weights")
        if basis.get("type") != "NurbsBasis" or inner is None or inner.get("type") != "BSplineBasis" or w is None:
            raise BoundaryError(f"{where}: a Nurbs curve needs <Basis type=\"NurbsBasis\"> holding "
                                "<Basis type=\"BSplineBasis\"> and <weights>")
        basis, weights = inner, np.array(w.text.split(), dtype=float)
    kv = basis.find("KnotVector")
    if kv is None:
        raise BoundaryError(f"{where}: <Basis> has no <KnotVector degree=...>")
    return kv, weights


def read_gismo_curves(path, rel_tol=None):
    """``(segments, notes, approximations)`` of a G+Smo XML file of ``BSpline`` and ``Nurbs``
    curves (:class:`Segment`).  A NURBS curve is kept exactly (a rational
    segment in standard form, end weights 1; ``notes`` say where the end weights
    were brought to 1); with ``rel_tol`` a number it is approximated by a
    B-spline instead, within ``rel_tol`` times the diagonal of the control
    points' bounding box (:func:`~paramopt.geometry.fitting.rational_to_bspline`;
    ``approximations`` per NURBS curve ``{"segment", "what", "control_points",
    "max_error"}``)."""
    from .fitting import rational_to_bspline

    root = parse_xml(path, BoundaryError)
    check_document(root, XML_SCHEMA, str(path), BoundaryError)
    raw = []
    curves = curve_elements(root, path)
    check_segment_count(len(curves), str(path))
    for k, g in enumerate(curves):
        ident = g.get("id")
        ident = ident if ident is None or len(ident) < 20 else excerpt(ident, 20)
        where = f"{path}: {g.where()} (curve {k + 1}, id={ident})"
        kv, weights = _spline_parts(g, where)
        coefs = g.find("coefs")
        vals = np.array(coefs.text.split(), dtype=float)  # the schema made them numbers
        if vals.size % 2:
            raise BoundaryError(f"{where}: <coefs geoDim=\"2\"> holds {vals.size} numbers, not pairs (x y)")
        if vals.size > 2 * MAX_CONTROL_POINTS:
            raise BoundaryError(f"{where}: {vals.size // 2} control points; at most {MAX_CONTROL_POINTS} per curve "
                                "are accepted")
        check_points(vals.reshape(-1, 2), f"{path}: line {coefs.line}, <coefs> (curve {k + 1})", "point")
        if not np.all(np.isfinite(np.array(kv.text.split(), dtype=float))):
            raise BoundaryError(f"{where}: <KnotVector>: a knot is too large (not finite)")
        degree = kv.get("degree").strip()
        if len(degree) > MAX_INT_DIGITS:
            raise BoundaryError(f"{where}: <KnotVector degree=...> has {len(degree)} digits; no degree is that large")
        raw.append((where, int(degree), kv.text.split(), vals.reshape(-1, 2), weights))
    allp = np.vstack([r[3] for r in raw])
    tol = None if rel_tol is None else rel_tol * float(np.linalg.norm(np.ptp(allp, axis=0)))
    segs, notes, approx = [], [], []
    for k, (where, d, knots, P, w) in enumerate(raw):
        if w is None:
            segs.append(Segment.make(d, knots, P, where))
            continue
        if tol is None:
            seg = Segment.make(d, knots, P, where, weights=w)
            segs.append(seg)
            notes.append(_nurbs_note(k, seg, w))
            continue
        seg, err = rational_to_bspline(d, [parse_knot(x) for x in knots], P, w, tol, where)
        segs.append(seg)
        approx.append({"segment": k + 1, "what": "NURBS curve", "control_points": len(seg.ctrl), "max_error": err})
        notes.append(f"segment {k + 1}: a NURBS curve, approximated by a B-spline of degree {d} with "
                     f"{len(seg.ctrl)} control points, max error {err:.3g}" if err > 0 else
                     f"segment {k + 1}: a NURBS curve with equal weights, read exactly as a B-spline")
    return segs, notes, approx


def _nurbs_note(k, seg, w):
    """The note on NURBS curve ``k`` (0-based) read exactly as ``seg`` from the weights ``w``."""
    if not seg.rational:
        return f"segment {k + 1}: a NURBS curve with equal weights, read exactly as a B-spline"
    how = "" if (w[0], w[-1]) == (1.0, 1.0) else (
        f"; end weights {w[0]:.6g}, {w[-1]:.6g} brought to 1 by scaling" + (
            "" if w[0] == w[-1] else " and the reparameterisation u = s / (s + c (1 - s)) (the same curve)"))
    return f"segment {k + 1}: a NURBS curve, kept exact (rational, degree {seg.degree}, {len(seg.ctrl)} " \
           f"control points{how})"


def read_csv_rows(path):
    """The numeric rows of a CSV file: ``(rows, width)`` with ``rows`` a list of
    ``(line, [fields])``; comment lines (``#``) and blank lines are skipped, a
    first row that is not numeric is a header.  Every row must have the same
    number of fields, 2 (x, y) or 3 (segment, x, y)."""
    import csv

    path = pathlib.Path(path)
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            lines = list(enumerate(csv.reader(fh), 1))
    except (OSError, UnicodeDecodeError) as exc:
        raise BoundaryError(f"{path}: cannot read as UTF-8 text: {getattr(exc, 'strerror', None) or exc}") from None
    except csv.Error as exc:
        raise BoundaryError(f"{path}: not a CSV file ({exc})") from None
    rows = [(n, [f.strip() for f in r]) for n, r in lines if r and any(f.strip() for f in r)
            and not r[0].lstrip().startswith("#")]
    if not rows:
        raise BoundaryError(f"{path}: no rows; expected x,y corner rows or segment,x,y point rows")
    width = len(rows[0][1])
    if width not in (2, 3):
        raise BoundaryError(f"{path}: line {rows[0][0]}: {width} columns; expected 2 (x,y: the corners of a "
                            "polygon) or 3 (segment,x,y: points of each segment)")
    for n, r in rows:
        if len(r) != width:
            raise BoundaryError(f"{path}: line {n}: {len(r)} columns where the file has {width}")

    def number(n, text, what):
        try:
            x = float(text)
        except ValueError:
            raise BoundaryError(f"{path}: line {n}: {what} {excerpt(text)} is not a number") from None
        if not abs(x) <= COORDINATE_LIMIT:
            raise BoundaryError(f"{path}: line {n}: {what} {coordinate_message(x)}")
        return x

    def numeric(r):
        try:
            [float(f) for f in r[width - 2:]]
            return True
        except ValueError:
            return False

    if not numeric(rows[0][1]):
        rows = rows[1:]  # a header
    out = [(n, r[:width - 2] + [number(n, r[-2], "x"), number(n, r[-1], "y")]) for n, r in rows]
    if not out:
        raise BoundaryError(f"{path}: a header but no data rows")
    return out, width


def csv_boundary_data(path):
    """``("polygon", corners, lines)`` or ``("points", [points of each segment],
    [(label, first line, last line)])`` of a CSV file (:func:`read_csv_rows`);
    segments by their label in the first column, in the order of first
    appearance, each label in one run of rows."""
    rows, width = read_csv_rows(path)
    if width == 2:
        return "polygon", np.array([r for _, r in rows], dtype=float), [n for n, _ in rows]
    groups, seen = [], set()
    for n, (label, x, y) in rows:
        if not groups or groups[-1][0] != label:
            if label in seen:
                raise BoundaryError(f"{path}: line {n}: segment {label!r} appears again after other segments; "
                                    "give each segment's points in one run of rows, in loop order")
            seen.add(label)
            groups.append((label, [], [n]))
        groups[-1][1].append((x, y))
        groups[-1][2].append(n)
    lines = [(label, ns[0], ns[-1]) for label, _, ns in groups]
    return "points", [np.array(g, dtype=float) for _, g, _ in groups], lines
