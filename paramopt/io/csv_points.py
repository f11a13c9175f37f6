"""CSV: rows ``x,y`` (the corners of a polygon) or ``segment,x,y`` (points of each segment, fitted).

Comment lines (``#``) and blank lines are skipped, a first row that is not
numeric is a header; every row has the same number of fields.  A polygon's
sides are exact straight segments of degree 1 (the patches' space is chosen
later, by default degree 2 with 5 control points); the points of a segment
are fitted by least squares (:func:`~paramopt.geometry.boundary.fitted_to_points`,
:class:`~paramopt.geometry.fits.FitChoice`).  A CSV file has no unit.
"""
from __future__ import annotations

import csv
import pathlib

import numpy as np

from pagenum.io.limits import excerpt

from ..errors import BoundaryError, located
from ..geometry.boundary import counter_clockwise, fitted_to_points, repeats_first_corner
from ..geometry.fits import FitChoice
from ..geometry.limits import COORDINATE_LIMIT, coordinate_message
from ..geometry.provenance import Reading
from ..geometry.segments import Segment


def read_boundary(path, fit: FitChoice | None = None, **kw):
    """The :class:`~paramopt.geometry.boundary.Boundary` of a CSV file (see the
    module docstring); ``fit``: how the points are fitted; ``kw``: the
    constructor's keywords."""
    kind, data, lines = csv_boundary_data(path)
    meta = {"source": str(path), "units_from": "a CSV file has no unit"}
    try:
        if kind == "polygon":
            if len(data) > 3 and repeats_first_corner(data):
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
            return counter_clockwise(segs, **{"meta": meta, **kw})
        origins = [{"file_segment": k, "label": label, "where": f"segment {label!r}, lines {first}-{last}",
                    "line": first} for k, (label, first, last) in enumerate(lines, 1)]
        B = fitted_to_points(data, fit=fit, origins=origins, meta=meta, **kw)
        B.meta["units_from"] = "a CSV file has no unit"
        return B
    except BoundaryError as exc:
        raise BoundaryError(located(str(path), exc)) from None


def read_csv_rows(path):
    """The numeric rows of a CSV file: ``(rows, width)`` with ``rows`` a list of
    ``(line, [fields])``; comment lines (``#``) and blank lines are skipped, a
    first row that is not numeric is a header.  Every row must have the same
    number of fields, 2 (x, y) or 3 (segment, x, y)."""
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
        found = [name for sep, name in ((";", "semicolons"), ("\t", "tabs")) if width == 1 and sep in rows[0][1][0]]
        hint = f" (the fields are separated by {found[0]}: separate them by commas)" if found else ""
        raise BoundaryError(f"{path}: line {rows[0][0]}: {width} column{'s' * (width != 1)}; expected 2 (x,y: the "
                            f"corners of a polygon) or 3 (segment,x,y: points of each segment){hint}")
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
