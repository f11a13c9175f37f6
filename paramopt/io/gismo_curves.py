"""G+Smo XML curves: a boundary as ``<Geometry type="BSpline">`` and ``type="Nurbs"`` curves, read and written.

The file is checked against ``paramopt/schemas/gismo-curves.schema.json``
(:mod:`pagenum.io.xmldoc`) first, so a structurally wrong file can only end in
a :class:`~paramopt.errors.BoundaryError` naming the file, the element and its
line and what was expected.  The curves are read in document order, directly
under ``<xml>`` or in the one ``<CurveLoop>`` of a ``<PlanarDomain>``
(:func:`curve_elements`); a NURBS curve is kept exact (a rational segment in
standard form, :mod:`paramopt.geometry.rational`) or, with ``rel_tol_nurbs``,
approximated by a B-spline.  :func:`write_boundary` writes the segments back
in the same form.  A multipatch (the result) is
:mod:`paramopt.io.gismo_multipatch`.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from pagenum.io.files import atomic_output
from pagenum.io.limits import MAX_INT_DIGITS, excerpt
from pagenum.io.markers import XML_COMMENT
from pagenum.io.xmldoc import check_document, parse_xml

from ..errors import BoundaryError, located
from ..geometry.boundary import Boundary
from ..geometry.fitting import rational_to_bspline
from ..geometry.limits import MAX_CONTROL_POINTS, check_segment_count
from ..geometry.provenance import Reading
from ..geometry.segments import Segment, check_points, parse_knot

XML_SCHEMA = ("paramopt", "gismo-curves")


def read_boundary(path, rel_tol_nurbs=None, **kw):
    """The :class:`~paramopt.geometry.boundary.Boundary` of a G+Smo XML file of
    curves (see the module docstring); a NURBS curve is kept exact, or with
    ``rel_tol_nurbs`` a number approximated by a B-spline within that times
    the bounding-box diagonal (:func:`read_gismo_curves`; ``meta["notes"]``
    says which); ``kw``: the constructor's keywords."""
    segs, reader_notes, approx = read_gismo_curves(path, rel_tol_nurbs)
    reading = Reading(segs, gismo_infos(path, segs, approx), notes=reader_notes)
    try:
        return Boundary(segs, meta={"source": str(path), "approximations": approx, **reading.meta()}, **kw)
    except BoundaryError as exc:
        raise BoundaryError(located(str(path), exc)) from None


def write_boundary(path, boundary):
    """Write the segments of ``boundary`` as G+Smo ``<Geometry type="BSpline">``
    curves, a NURBS segment as ``type="Nurbs"`` with its weights (atomically)."""
    root = ET.Element("xml")
    root.append(ET.Comment(XML_COMMENT[4:-3]))  # the marker (pagenum.io.markers)
    for k, s in enumerate(boundary.segments):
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
    return f"segment {k + 1}: a NURBS curve, read exactly (rational, degree {seg.degree}, {len(seg.ctrl)} " \
           f"control points{how})"


def gismo_infos(path, segments, approximations):
    """The infos of the curves of a G+Smo XML file (their ``<Geometry>`` element
    and line); a NURBS curve that the reader approximated carries its error
    (the reader's own note says so, so :func:`~paramopt.geometry.provenance.notes`
    does not repeat it)."""
    curves = curve_elements(parse_xml(path, BoundaryError), path)
    approx = {a["segment"]: a for a in approximations}
    out = []
    for k, (g, seg) in enumerate(zip(curves, segments), 1):
        a = approx.get(k)
        fit = None if a is None or not a.get("max_error") else {
            "method": "approximated by the reader", "degree": int(seg.degree), "control_points": len(seg.ctrl),
            "tangents": "exact", "max_error": float(a["max_error"]), "noted_by_reader": True}
        ident = "" if g.get("id") is None else f" id={g.get('id')[:20]!r}"
        out.append({"kind": f"{g.get('type')} curve", "fit": fit, "origin": {
            "file_segment": k, "where": f"<Geometry type={g.get('type')!r}{ident}>", "line": g.line}})
    return out
