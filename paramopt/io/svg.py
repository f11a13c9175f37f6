"""SVG: a boundary from one closed path of a drawing, read with :mod:`svgelements`, in the drawing's own units.

The file must hold exactly one shape with a single closed subpath (a
``<path>``, ``<polygon>``, ``<rect>``, ``<circle>``, ...; a second subpath
would be a hole, which the PAG method does not cover, §2.1).

**Coordinates** are the path's *user units* after the transforms inside the
drawing (``transform`` attributes of the shape and its groups, nested
``<svg>`` viewports), but not the outermost viewport's mapping of the
``viewBox`` to ``width``/``height``: an Inkscape drawing ``width="100mm"
viewBox="0 0 100 80"`` is read in its numbers, 100 x 80.  ``y`` is flipped
(SVG's ``y`` points down), so the domain looks as drawn.  The unit
(:func:`~paramopt.geometry.units.svg_units`): "mm" where the viewport maps
one user unit to one mm, likewise cm, in, pt, pc, px; else "SVG user units".

Every piece of the path is one boundary segment:

* a line: degree 1; a quadratic Bézier: degree 2; a cubic Bézier: degree 3
  (the Bézier control points are the B-spline's), exactly;
* an elliptical arc (also the four arcs of a ``<circle>`` or ``<ellipse>``):
  a cubic B-spline with the arc's exact end points and exact end tangent
  *directions* (by construction, :mod:`paramopt.geometry.fitting`), its knot
  spans halved until it is within :data:`APPROX_REL_TOL` of the diagonal (or
  in the user's space, :mod:`paramopt.geometry.fits`); the error is reported.
  Polynomial, not rational: an exact rational arc would make every patch a
  NURBS with the arc's weights, and an SVG arc is a drawing within a display
  tolerance anyway, which a cubic matches to 10⁻⁵ of the diagonal with a few
  knots;
* the closing ``Z`` line where the path does not end at its start.

A clockwise path is reversed before the arcs are fitted, so the segment
numbers are the solved ones (:mod:`paramopt.geometry.provenance` keeps each
segment's piece of the file).  ``join_smooth`` concatenates pieces that meet
at G1 joints (:mod:`paramopt.geometry.joins`).

The file is read through :func:`pagenum.io.xmldoc.parse_xml` first (no
``<!DOCTYPE``, bounded depth, well-formed; the elements' lines), and every
element's attributes are checked (:mod:`paramopt.io.svg_attributes`: transforms,
path data, viewBox and viewport), so that a bad ``matrix(...)`` is named by its
element, line and attribute; coordinates must be finite and within
:data:`~paramopt.geometry.limits.COORDINATE_LIMIT`.
"""
from __future__ import annotations

import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np

from pagenum.io.limits import clip
from pagenum.io.xmldoc import parse_xml

from ..errors import BoundaryError, located
from ..geometry.boundary import counter_clockwise
from ..geometry.fits import FitChoice
from ..geometry.fitting import approximate
from ..geometry.joins import join_reading
from ..geometry.limits import MIN_EXTENT, coordinate_message, coordinate_problem
from ..geometry.provenance import Reading
from ..geometry.segments import Segment
from ..geometry.spline import SplineSpace
from ..geometry.units import svg_units
from .svg_attributes import attribute_problem, local_name

APPROX_REL_TOL = 1e-5  # arcs: largest error, relative to the bounding-box diagonal of the path
COMMANDS = {"close": ("Z", "closing line"), "line": ("L", "line"), "quadratic": ("Q", "quadratic Bézier"),
            "cubic": ("C", "cubic Bézier"), "arc": ("A", "elliptical arc")}


def read_boundary(path, join_smooth=False, fit: FitChoice | None = None, **kw):
    """The :class:`~paramopt.geometry.boundary.Boundary` of the one closed path
    of an SVG file (:func:`read_svg`: every piece one segment, arcs
    approximated with exact end tangents, the drawing's user units, y flipped,
    clockwise reversed); ``kw``: the constructor's keywords."""
    reading = read_svg(path, join_smooth=join_smooth, fit=fit)
    approx = [{"segment": k, "what": i["kind"], "control_points": i["fit"]["control_points"],
               "max_error": i["fit"]["max_error"]} for k, i in enumerate(reading.info, 1) if i["fit"]]
    kw.setdefault("meta", {}).update(source=str(path), approximations=approx, **reading.meta())
    try:
        return counter_clockwise(reading.segments, **kw)
    except BoundaryError as exc:
        raise BoundaryError(located(str(path), exc)) from None


def _tree(path):
    """The element tree (lines), every ``transform`` checked (see the module docstring)."""
    root = parse_xml(path, BoundaryError)
    stack = [root]
    while stack:
        node = stack.pop()
        why = attribute_problem(node.tag, node.attrib)
        if why:
            raise BoundaryError(f"{path}: line {node.line}: <{node.tag}> {why}")
        stack.extend(node.children[::-1])
    return root


def _xy(point):
    return (float(point.x), -float(point.y))


def _inner_transform(e, prefix, root_transform):
    """The matrix of ``e``'s transforms inside the drawing: its full transform
    without the outermost viewport's (svgelements writes the viewport first)."""
    import svgelements as se

    full = e.values.get("transform") or ""
    if full.startswith(prefix):
        inner = full[len(prefix):].strip()
        inner = f"{root_transform} {inner}" if root_transform else inner
        return se.Matrix(inner) if inner else se.Matrix()
    return se.Matrix(full) * ~se.Matrix(prefix)  # Matrix("A B") = Matrix(B) * Matrix(A)


def _parse(path):
    """``(svg document, [(element, path in user units)], root attributes)``."""
    import svgelements as se

    try:
        doc = se.SVG.parse(str(path), reify=False)
    except ET.ParseError as exc:
        line, col = getattr(exc, "position", (0, 0))
        raise BoundaryError(f"{path}: line {line}, column {col}: not well-formed SVG/XML") from None
    except OSError as exc:
        raise BoundaryError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except Exception as exc:  # svgelements raises plain errors on bad attribute values
        raise BoundaryError(f"{path}: not a readable SVG file ({type(exc).__name__}: {clip(exc, 80)})") from None
    if not isinstance(doc, se.SVG):
        raise BoundaryError(f"{path}: no <svg> element in the SVG namespace (xmlns=\"http://www.w3.org/2000/svg\")")
    attrs = doc.values.get(se.SVG_STRUCT_ATTRIB) or {}
    root_transform = (attrs.get("transform") or "").strip()
    viewport = doc.viewbox_transform or ""
    prefix = " ".join(t for t in (root_transform, viewport) if t)
    out = []
    try:
        for e in doc.elements():
            if isinstance(e, se.Shape) and not isinstance(e, se.Group):
                e.transform = _inner_transform(e, prefix, root_transform)
                p = e if isinstance(e, se.Path) else se.Path(e)
                p.reify()
                pieces = [s for s in p if not isinstance(s, se.Move) and s.start is not None]
                if pieces:
                    out.append((e, p))
    except Exception as exc:  # svgelements raises plain errors on values it cannot use
        raise BoundaryError(f"{path}: not a usable SVG drawing ({type(exc).__name__}: {clip(exc, 80)})") from None
    return doc, out, attrs


def _arc_function(arc):
    """``(f, (t0, t1))``: the arc as ``s -> (len(s), 2)`` on [0, 1] (y flipped)
    and its exact end tangent directions, from the ellipse through the end
    points: at ``p = c + R (rx cos t, ry sin t)`` the tangent is
    ``R (-rx sin t, ry cos t)``, with ``(cos t, sin t)`` read off ``R^T (p - c)``."""
    c = np.array([float(arc.center.x), float(arc.center.y)])
    rx, ry, rot = float(arc.rx), float(arc.ry), float(arc.get_rotation())
    R = np.array([[math.cos(rot), -math.sin(rot)], [math.sin(rot), math.cos(rot)]])
    sign = 1.0 if float(arc.sweep) > 0 else -1.0

    def tangent(point):
        u = R.T @ (np.array([float(point.x), float(point.y)]) - c)
        v = sign * (R @ np.array([-u[1] * rx / ry, u[0] * ry / rx]))
        return np.array([v[0], -v[1]]) / np.hypot(*v)

    def f(x):
        return np.array([(q[0], -q[1]) for q in arc.npoint(np.asarray(x, dtype=float))], dtype=float)

    return f, (tangent(arc.start), tangent(arc.end))


def _piece(s, where):
    """``(kind, points, curve)`` of one path piece: its control points (y
    flipped), checked to exist, be finite and lie in range; for an arc,
    samples of it as points and ``(f, tangents)`` as ``curve``."""
    import svgelements as se

    kinds = [(se.Close, "close", ("start", "end")), (se.Line, "line", ("start", "end")),
             (se.QuadraticBezier, "quadratic", ("start", "control", "end")),
             (se.CubicBezier, "cubic", ("start", "control1", "control2", "end")), (se.Arc, "arc", ("start", "end"))]
    for cls, kind, names in kinds:
        if isinstance(s, cls):
            break
    else:
        raise BoundaryError(f"{where}: unsupported path piece {type(s).__name__}")
    points = [getattr(s, n, None) for n in names]
    if any(q is None for q in points):
        raise BoundaryError(f"{where}: a {kind} piece without a start point; does the path begin with M?")
    pts = np.array([_xy(q) for q in points], dtype=float)
    radii = [float(getattr(s, r, 0.0) or 0.0) for r in ("rx", "ry")] if kind == "arc" else []
    for what, values in (("a point", pts), ("a radius", np.array(radii))):
        bad = coordinate_problem(values)
        if bad is not None:
            raise BoundaryError(f"{where}: {'an' if kind == 'arc' else 'a'} {kind} piece: {what} "
                                f"{coordinate_message(bad[1])}")
    if kind != "arc":
        return kind, pts, None
    if min(radii) <= 0 or float(s.sweep) == 0:
        return "line", pts, None  # SVG: an arc with a zero radius is a straight line
    try:
        with np.errstate(all="ignore"):
            f, tangents = _arc_function(s)
            samples = f(np.linspace(0, 1, 9))
        if not (np.all(np.isfinite(samples)) and all(np.all(np.isfinite(t)) for t in tangents)):
            raise ValueError("not finite")
    except Exception as exc:  # svgelements: an arc it cannot evaluate
        raise BoundaryError(f"{where}: an arc piece that cannot be evaluated ({type(exc).__name__}: "
                            f"{clip(exc, 60)})") from None
    pts = np.vstack([pts[:1], samples, pts[1:]])
    if coordinate_problem(pts) is not None:
        raise BoundaryError(f"{where}: an arc piece whose points are out of range (radii {radii}); check the arc")
    return kind, pts, (f, tangents)


def _describe(e):
    kind = type(e).__name__.lower()
    ident = e.values.get("id") if hasattr(e, "values") else None
    return f"<{kind}{' id=' + repr(ident) if ident else ''}>"


def _line_of(tree, e):
    """The line of ``e``'s start tag: the element of its tag with its id, or the only one of its tag."""
    tag, ident = type(e).__name__.lower(), e.values.get("id")
    same = []
    stack = [tree]
    while stack:
        node = stack.pop()
        if local_name(node.tag).lower() == tag:
            same.append(node)
        stack.extend(node.children)
    if ident is not None:
        same = [n for n in same if n.get("id") == ident]
    return same[0].line if len(same) == 1 else None


def _reversed_piece(kind, pts, curve):
    if curve is None:
        return kind, pts[::-1].copy(), None
    f, (t0, t1) = curve
    return kind, pts[::-1].copy(), ((lambda x, f=f: f(1.0 - np.asarray(x, dtype=float))), (-t1, -t0))


def _signed_area(polygon):
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def read_svg(path, join_smooth=False, rel_tol=APPROX_REL_TOL, fit: FitChoice | None = None) -> Reading:
    """The :class:`~paramopt.geometry.provenance.Reading` of the one closed path
    of the SVG file ``path`` (see the module docstring): segments in the
    solved (counter-clockwise) order with each one's piece of the file, fit
    and error, and the drawing's unit."""
    import svgelements as se

    path = pathlib.Path(path)
    fit = fit or FitChoice()
    tree = _tree(path)
    _, shapes, attrs = _parse(path)
    if len(shapes) != 1:
        found = ", ".join(_describe(e) for e, _ in shapes[:5]) or "none"
        raise BoundaryError(f"{path}: {len(shapes)} shapes with a path ({found}); the domain must be exactly one "
                            "closed path (delete or merge the others)")
    elem, p = shapes[0]
    where = f"{path}: {_describe(elem)}"
    moves = [s for s in p if isinstance(s, se.Move)]
    if len(moves) > 1:
        raise BoundaryError(f"{where}: {len(moves)} subpaths (M commands); the domain must be one closed loop "
                            "without holes (§2.1): draw it as a single subpath")
    pieces = [_piece(s, where) for s in p if not isinstance(s, se.Move)]
    allp = np.vstack([pts for _, pts, _ in pieces])
    diam = float(np.hypot(*np.ptp(allp, axis=0)))
    if not diam > 0:
        raise BoundaryError(f"{where}: the path has no extent")
    if diam < MIN_EXTENT:
        raise BoundaryError(f"{where}: the path's extent {diam:.3g} is below {MIN_EXTENT:g}: the 4th powers of "
                            "lengths in (6) would underflow; scale the drawing")
    first, last = pieces[0][1][0], pieces[-1][1][-1]
    closed = pieces[-1][0] == "close" or np.linalg.norm(first - last) <= 1e-9 * diam
    if not closed:
        raise BoundaryError(f"{where}: the path is open (it starts at {first.tolist()} and ends at {last.tolist()}); "
                            "close it with Z or end it at its start")
    line = _line_of(tree, elem)
    kept = [(n, piece) for n, piece in enumerate(pieces, 1)
            if piece[0] not in ("line", "close") or np.hypot(*(piece[1][-1] - piece[1][0])) > 1e-9 * diam]
    origins = [{"file_segment": k, "where": f"{_describe(elem)}, piece {n} ({COMMANDS[piece[0]][0]})", "line": line}
               for k, (n, piece) in enumerate(kept, 1)]
    kept = [piece for _, piece in kept]
    turned = len(kept) >= 2 and _signed_area(np.vstack([pts[:-1] for _, pts, _ in kept])) < 0
    if turned:  # clockwise: reversed before the fits, so that every number is the solved one
        kept = [_reversed_piece(*piece) for piece in kept[::-1]]
        origins = origins[::-1]
    b = len(kept)
    arcs = {k for k, (kind, _, _) in enumerate(kept, 1) if kind == "arc"}
    if fit.estimate or fit.given:
        raise BoundaryError(f"{path}: --tangents applies to CSV points; an SVG's arcs keep their exact tangents and "
                            "its lines and Béziers are exact")
    if fit.per_segment and join_smooth:
        raise BoundaryError(f"{where}: --fit numbers the segments before joining; leave out --join-smooth or --fit")
    fit.check_keys(str(path), set(range(1, b + 1)), fitted=arcs)
    segs, infos = [], []
    for k, ((kind, pts, curve), origin) in enumerate(zip(kept, origins), 1):
        info = {"kind": COMMANDS[kind][1], "origin": origin, "fit": None}
        if kind in ("line", "close"):
            segs.append(Segment(1, np.array([0.0, 0, 1, 1]), pts))
        elif kind == "arc":
            f, tangents = curve
            d, n = fit.choice(k)
            d = 3 if d is None else d
            space = None if n is None else SplineSpace.uniform(d, n)
            seg, err = approximate(f, d, [], rel_tol * diam, f"{where}: arc (segment {k})", "arc", tangents, space)
            segs.append(seg)
            how = ("least squares in the space chosen" if space is not None else
                   f"least squares, knot spans halved to {rel_tol:g} of the diagonal")
            info["fit"] = {"method": how, "degree": d, "control_points": len(seg.ctrl), "tangents": "exact",
                           "max_error": err}
        else:  # a Bezier piece: its control points are the B-spline's
            d = len(pts) - 1
            segs.append(Segment(d, np.array([0.0] * (d + 1) + [1.0] * (d + 1)), pts))
        infos.append(info)
    units, mm_per_unit, units_from = svg_units(attrs.get("width"), attrs.get("height"), attrs.get("viewBox"))
    reading = Reading(segs, infos, units, units_from, mm_per_unit, reversed=turned)
    if join_smooth:
        join_reading(reading, _describe(elem))
    return reading
