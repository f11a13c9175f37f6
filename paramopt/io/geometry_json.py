"""Geometry JSON, our schema (``paramopt/schemas/geometry.schema.json``, the one of ``shared/geometries``).

The file is checked against the schema shipped with the package first
(:mod:`pagenum.io.jsonio`), so a structurally wrong file can only end in a
:class:`~paramopt.errors.BoundaryError` that names the file, the place (JSON
path) and what was expected; then the cross-field rules (one degree or knot
vector per segment, knots that fit the control points) are checked while the
segments are built (:func:`~paramopt.geometry.boundary.from_control_points`).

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

from ..errors import BoundaryError, ParamoptWarning, located
from ..geometry.boundary import from_control_points
from ..geometry.limits import (COORDINATE_LIMIT, MAX_CONTROL_POINTS, check_segment_count, coordinate_message,
                               coordinate_problem)
from ..geometry.segments import parse_knot
from ..geometry.units import NOT_GIVEN

SCHEMA = ("paramopt", "geometry")
ORIENTATIONS = {"ccw": "ccw", "counterclockwise": "ccw", "anticlockwise": "ccw", "cw": "cw", "clockwise": "cw"}
"""The spellings of ``orientation`` (lower case, without hyphens and spaces) and what they mean."""


def read_boundary(path_or_dict, **kw):
    """The :class:`~paramopt.geometry.boundary.Boundary` of a geometry file (a
    path) or of its contents (a dict): segments, degree, knots (numbers or
    fractions), orientation, scale_to_square; the other fields go to ``meta``;
    ``kw``: the constructor's keywords."""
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
        return from_control_points(list(points), degree=list(degrees), knots=list(knots), meta=meta, **kw)
    except BoundaryError as exc:
        raise BoundaryError(located(where, exc)) from None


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
