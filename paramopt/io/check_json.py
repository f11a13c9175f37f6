"""The boundary as read, one description for ``paramopt check`` (text and ``--json``) and ``result.json``.

:func:`boundary_json` gives the unit and how it was found, area, bounding
box and diagonal, the orientation and how the solved numbers relate to the
file's own order, every segment with its origin in the file (element or rows,
line), how it was read (exactly, or fitted: method, control points, end
tangents, largest error in the unit and relative to the diagonal) and how it
was brought into the patches' space, and every corner with its interior
angle, its class from the geometry, the class used and where that came from
(``--corners``).  :func:`check_json` wraps it with the spline space for
``paramopt check --json`` (schema ``paramopt/schemas/check.schema.json``).
"""
from __future__ import annotations

import math

from ..geometry.corners import classify_corners, kind, near_straight
from ..geometry.provenance import REVERSED, file_order_note, segment_rows
from ..geometry.units import NOT_GIVEN, area_text, length_text

CHECK_FORMAT, CHECK_VERSION = "paramopt-check", 1
INTERNAL = ("noted_by_reader",)


def _segments(problem):
    B = problem.boundary
    rep = problem.space_report
    entries = {e["segment"]: e for e in rep.entries} if rep is not None else {}
    rows = []
    for row in segment_rows(B):
        if row["fit"]:
            row["fit"] = {k: v for k, v in row["fit"].items() if k not in INTERNAL}
        e = entries.get(row["segment"])
        row["space"] = ({"method": "unchanged", "max_error": 0.0} if rep is None else  # already in the space
                        None if e is None else {"method": e["method"], "max_error": e["max_error"]})
        rows.append({k: v for k, v in row.items() if k not in ("degree", "control_points")})
    return rows


def corners_json(boundary, flags, sources):
    """Per corner: angle, the geometry's class, the class used (``flags``) and its source."""
    b = boundary.b
    return [{"corner": c.k, "between": [c.k, c.k % b + 1], "angle_deg": c.degrees, "geometry": kind(c),
             "used": "non-convex" if flags[c.k - 1] else "convex", "source": sources[c.k - 1],
             "near_180": near_straight(c), "tolerance_deg": math.degrees(c.tol)} for c in classify_corners(boundary)]


def boundary_json(problem, flags, sources):
    """The boundary fields (see the module docstring) of ``problem`` for the corner ``flags`` used."""
    B = problem.boundary
    lo, hi = B.bbox
    meta = B.meta
    turned = meta.get("orientation") == REVERSED
    return {
        "name": B.name, "b": B.b, "units": meta.get("units", NOT_GIVEN),
        "units_from": meta.get("units_from", "not recorded"),
        "area": B.area, "bbox": [lo.tolist(), hi.tolist()], "diagonal": B.size,
        "nonconvex_corners": [k + 1 for k, nc in enumerate(flags) if nc],
        "orientation": meta.get("orientation", "counter-clockwise as given"),
        "file_order": {"reversed": turned, "rule": file_order_note(B.b) if turned else
                       "segment k and corner k are the file's own"},
        "segments": _segments(problem),
        "corners": corners_json(B, flags, sources),
        "notes": list(meta.get("notes", [])),
    }


def check_json(problem, flags, sources, given, space):
    """The object ``paramopt check --json`` prints (schema ``check``): ``given`` the
    input's description and ``space`` the spline space's (as in ``result.json``)."""
    s = problem.settings
    out = {"format": CHECK_FORMAT, "schema_version": CHECK_VERSION, "input": given,
           "boundary": boundary_json(problem, flags, sources), "spline_space": space,
           "p_max": problem.boundary.p_max, "weights": s.weights.as_dict(), "start_weights": s.start_weights.as_dict()}
    per_p = valid_per_p(problem.boundary.b, problem.boundary.p_max, flags)
    if per_p is not None:
        out["valid_pags"] = {"per_p": {str(p): n for p, n in per_p.items()}, "total": sum(per_p.values())}
    return out


def valid_per_p(b, p_max, flags):
    """``{p: valid PAGs}`` for the non-empty cells p <= ``p_max`` under the corner flags (the ear
    recursion, :mod:`pagenum.theory.valid_counting`, no listing); None without ``p_max``, for odd b, or
    where the count would not be quick (:func:`~pagenum.theory.valid_counting.quick`)."""
    from pagenum.theory.valid_counting import quick, valid_row

    if p_max is None or b % 2 or not quick(b, p_max):
        return None

    row = valid_row(tuple(bool(f) for f in flags), p_max)
    return {p: row[p] for p in range(1, p_max + 1) if row[p]}


def valid_line(b, p_max, flags):
    """The line of ``paramopt check`` on the valid PAGs (None without ``p_max``)."""
    per_p = valid_per_p(b, p_max, flags)
    if per_p is None:
        return None
    cells = ", ".join(f"p = {p}: {n:,}" for p, n in per_p.items()) or "none"
    return (f"valid PAGs for these corners (condition (2), counted without listing): {cells}; "
            f"{sum(per_p.values()):,} with p <= {p_max}")


def summary_line(problem):
    """``b = .., area .. mm², bbox .., diagonal ..`` with the unit."""
    B = problem.boundary
    unit = B.meta.get("units", NOT_GIVEN)
    lo, hi = (v + 0.0 for v in B.bbox)  # no -0
    box = f"[{lo[0]:.6g}, {hi[0]:.6g}] x [{lo[1]:.6g}, {hi[1]:.6g}]"
    return (f"b = {B.b} segments, counter-clockwise, area {area_text(B.area, unit)}, bounding box {box} "
            f"{length_text(0, unit).split(' ', 1)[1]}, diagonal {length_text(B.size, unit, 6)}; units: {unit} "
            f"({B.meta.get('units_from', 'not recorded')})")
