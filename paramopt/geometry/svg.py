"""A boundary from an SVG file: one closed path, read with :mod:`svgelements`.

The file must hold exactly one shape with a single closed subpath (a
``<path>``, ``<polygon>``, ``<rect>``, ``<circle>``, ...; a second subpath
would be a hole, which the PAG method does not cover, §2.1).  Transforms are
applied (:mod:`svgelements` reifies them); coordinates are the SVG's user
units with ``y`` flipped (SVG's ``y`` points down), so the domain looks as
drawn.  Every piece of the path is one boundary segment, exactly:

* a line: degree 1; a quadratic Bézier: degree 2; a cubic Bézier: degree 3
  (the Bézier control points are the B-spline's);
* an elliptical arc: a cubic B-spline approximating it
  (:func:`~paramopt.geometry.fitting.approximate`, error reported);
* the closing ``Z`` line where the path does not end at its start.

With ``join_smooth=True`` consecutive pieces that meet with a common tangent
(a G1 joint, |turning angle| <= :data:`JOIN_ANGLE`) become one segment: the
pieces, degree-elevated to the largest degree, concatenated with knots of
full multiplicity at the joints (exact).  A clockwise path is reversed (and
``meta["orientation"]`` says so).

Before :mod:`svgelements` sees the file, :func:`pagenum.io.xmldoc.screen_xml`
refuses a ``<!DOCTYPE`` (an SVG needs none), deep nesting and badly formed
XML, and every ``transform`` attribute is checked against the SVG grammar
(:func:`transform_problem`), so that a bad ``matrix(...)`` is named by its
element, line and attribute; coordinates must be finite and within
:data:`~paramopt.geometry.limits.COORDINATE_LIMIT`.
"""
from __future__ import annotations

import math
import pathlib
import re
import xml.etree.ElementTree as ET

import numpy as np

from pagenum.io.limits import clip, excerpt
from pagenum.io.xmldoc import screen_xml

from ..errors import BoundaryError
from .fitting import approximate
from .limits import MIN_EXTENT, coordinate_message, coordinate_problem
from .segments import Segment, knot_multiplicities
from .spline import SplineSpace

APPROX_REL_TOL = 1e-4  # arcs: largest error, relative to the bounding-box diagonal of the path
JOIN_ANGLE = math.radians(0.5)  # join_smooth: pieces meeting within this turning angle are joined
TRANSFORM_ARITY = {"matrix": (6,), "translate": (1, 2), "scale": (1, 2), "rotate": (1, 3), "skewx": (1,),
                   "skewy": (1,)}
"""How many numbers each SVG transform takes (SVG 1.1, 7.6)."""
_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?(?:deg|rad|grad|turn|px|pt|pc|mm|cm|in|em|ex|%)?"
_TRANSFORM = re.compile(r"\s*([A-Za-z]+)\s*\(([^()]*)\)\s*,?")


def transform_problem(text):
    """What is wrong with an SVG ``transform`` attribute value, or None."""
    pos, end = 0, len(text.rstrip())
    while pos < end:
        m = _TRANSFORM.match(text, pos)
        if m is None:
            return f"{excerpt(text[pos:].strip(), 40)} is not a transform such as matrix(a b c d e f)"
        name, values = m.group(1), [v for v in re.split(r"[\s,]+", m.group(2).strip()) if v]
        arity = TRANSFORM_ARITY.get(name.lower())
        if arity is None:
            return f"{excerpt(name, 20)}(...) is not an SVG transform (matrix, translate, scale, rotate, skewX, skewY)"
        bad = next((v for v in values if not re.fullmatch(_NUMBER, v)), None)
        if bad is not None:
            return f"{name}(...): {excerpt(bad, 30)} is not a number"
        if len(values) not in arity:
            return f"{name}(...) takes {' or '.join(map(str, arity))} numbers, got {len(values)}"
        pos = m.end()
    return None


def _check_element(tag, attrs):
    """:func:`~pagenum.io.xmldoc.screen_xml`'s check: the ``transform`` attributes."""
    for name in ("transform", "gradientTransform", "patternTransform"):
        value = attrs.get(name)
        if value is not None:
            why = transform_problem(value)
            if why:
                return f"attribute {name}={clip(repr(value), 50)}: {why}"
    return None


def _xy(point):
    return (float(point.x), -float(point.y))


def _shapes(path):
    """The shapes of the SVG file with at least one drawable piece."""
    import svgelements as se

    screen_xml(path, BoundaryError, _check_element)  # no DTD, bounded depth, the transforms
    try:
        doc = se.SVG.parse(str(path), reify=True)
    except ET.ParseError as exc:
        line, col = getattr(exc, "position", (0, 0))
        raise BoundaryError(f"{path}: line {line}, column {col}: not well-formed SVG/XML") from None
    except OSError as exc:
        raise BoundaryError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except Exception as exc:  # svgelements raises plain errors on bad attribute values
        raise BoundaryError(f"{path}: not a readable SVG file ({type(exc).__name__}: {clip(exc, 80)})") from None
    if not isinstance(doc, se.SVG):
        raise BoundaryError(f"{path}: no <svg> element in the SVG namespace (xmlns=\"http://www.w3.org/2000/svg\")")
    out = []
    try:
        for e in doc.elements():
            if isinstance(e, se.Shape) and not isinstance(e, se.Group):
                p = e if isinstance(e, se.Path) else se.Path(e)
                pieces = [s for s in p if not isinstance(s, se.Move) and s.start is not None]
                if pieces:
                    out.append((e, p))
    except Exception as exc:  # svgelements raises plain errors on values it cannot use
        raise BoundaryError(f"{path}: not a usable SVG drawing ({type(exc).__name__}: {clip(exc, 80)})") from None
    return out


def _piece(s, where):
    """``(kind, points, arc)`` of one path piece: its control points (y
    flipped; for an arc, samples of it), checked to exist, be finite and lie
    in range (an arc's end points and radii before it is evaluated)."""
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
    if kind == "arc":
        try:
            with np.errstate(all="ignore"):
                samples = [(q[0], -q[1]) for q in s.npoint(np.linspace(0, 1, 9))]
            pts = np.vstack([pts[:1], np.array(samples, dtype=float).reshape(-1, 2), pts[1:]])
        except Exception as exc:  # svgelements: an arc it cannot evaluate
            raise BoundaryError(f"{where}: an arc piece that cannot be evaluated ({type(exc).__name__}: "
                                f"{clip(exc, 60)})") from None
        if coordinate_problem(pts) is not None:
            raise BoundaryError(f"{where}: an arc piece whose points are out of range (radii {radii}); check the arc")
    return kind, pts, s if kind == "arc" else None


def _describe(e):
    kind = type(e).__name__.lower()
    ident = e.values.get("id") if hasattr(e, "values") else None
    return f"<{kind}{' id=' + repr(ident) if ident else ''}>"


def read_svg_segments(path, join_smooth=False, rel_tol=APPROX_REL_TOL):
    """``(segments, notes, approximations)``: the boundary segments of the one
    closed path of the SVG file ``path``, notes on what was approximated or
    joined, and per approximated segment ``{"segment", "what",
    "control_points", "max_error"}``."""
    import svgelements as se

    path = pathlib.Path(path)
    shapes = _shapes(path)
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
    segs, notes, approx = [], [], []
    for kind, pts, arc in pieces:
        if kind in ("line", "close"):
            if np.hypot(*(pts[1] - pts[0])) > 1e-9 * diam:
                segs.append(Segment(1, np.array([0.0, 0, 1, 1]), pts))
        elif kind == "arc":
            k = len(segs) + 1
            f = lambda x, arc=arc: np.array([(q[0], -q[1]) for q in arc.npoint(x)], dtype=float)  # noqa: E731
            seg, err = approximate(f, 3, [], rel_tol * diam, f"{where}: arc (segment {k})", "arc")
            segs.append(seg)
            notes.append(f"segment {k}: an elliptical arc, approximated by a cubic B-spline with "
                         f"{len(seg.ctrl)} control points, max error {err:.3g}")
            approx.append({"segment": k, "what": "elliptical arc", "control_points": len(seg.ctrl), "max_error": err})
        else:  # a Bezier piece: its control points are the B-spline's
            d = len(pts) - 1
            segs.append(Segment(d, np.array([0.0] * (d + 1) + [1.0] * (d + 1)), pts))
    if join_smooth:
        segs, joined = join_smooth_pieces(segs)
        if joined:
            notes.append(f"join_smooth: {joined} G1 joints inside segments (segment numbers above are before joining)")
    return segs, notes, approx


def _turning(u, v):
    return abs(math.atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]))


def _end_tangent(seg, at_end):
    P = seg.ctrl[::-1] if at_end else seg.ctrl
    for Q in P[1:]:
        if np.linalg.norm(Q - P[0]) > 0:
            d = (P[0] - Q) if at_end else (Q - P[0])
            return d / np.linalg.norm(d)
    return np.zeros(2)


def join_smooth_pieces(segs):
    """``(segments, joints)``: runs of consecutive segments meeting at G1
    joints concatenated into one segment each (see the module docstring)."""
    b = len(segs)
    smooth = [_turning(_end_tangent(segs[k], True), _end_tangent(segs[(k + 1) % b], False)) <= JOIN_ANGLE
              for k in range(b)]
    if all(smooth):  # a smooth closed curve: keep one joint as a corner
        smooth[-1] = False
    start = next(k for k in range(b) if not smooth[k - 1])  # a run starts after a corner
    runs, run = [], []
    for i in range(b):
        k = (start + i) % b
        run.append(segs[k])
        if not smooth[k]:
            runs.append(run)
            run = []
    return [concatenate(r) for r in runs], sum(len(r) - 1 for r in runs)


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
