"""Where each boundary segment comes from, how exactly it was read, and the notes that say so.

A reader returns a :class:`Reading`: the segments *in the order solved*
(counter-clockwise; a clockwise file is reversed by the reader before any
fit, so every number a user reads is the solved one) and one ``info`` dict
per segment::

    {"kind": "elliptical arc", "exact": False,
     "origin": {"file_segment": 7, "where": "<path id='outline'>, piece 7 (A)", "line": 12},
     "fit": {"method": "...", "degree": 3, "control_points": 5, "tangents": "exact", "max_error": 1.2e-4}}

``file_segment`` is the segment's number in the file's own order, so a
reversed file maps segment ``k`` to the file's ``b + 1 - k`` (and corner
``k`` to the file's corner ``b - k``, corner ``b`` to ``b``); ``fit`` is None
for a segment read exactly.  :func:`notes` turns the infos into the lines
that ``paramopt check``/``solve`` print and ``result.json`` stores, errors
in the boundary's unit and relative to its bounding-box diagonal.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from .units import NOT_GIVEN, length_text

REVERSED = "reversed (given clockwise)"


@dataclass
class Reading:
    """What a reader read (see the module docstring)."""

    segments: list
    info: list
    units: str = NOT_GIVEN
    units_from: str = "the format has no unit"
    mm_per_unit: float | None = None
    reversed: bool = False
    notes: list = field(default_factory=list)
    join: dict | None = None  # join_smooth: joints, control points per side without and with joining

    def meta(self, **extra):
        """The :class:`~paramopt.geometry.boundary.Boundary` meta of this reading."""
        out = {"units": self.units, "units_from": self.units_from, "segments": self.info,
               "reader_notes": list(self.notes), **extra}
        if self.mm_per_unit is not None:
            out["mm_per_unit"] = self.mm_per_unit
        if self.reversed:
            out["orientation"] = REVERSED
        if self.join:
            out["join_smooth"] = self.join
        return out


def file_order_note(b):
    return (f"the file runs clockwise and was reversed: segment k here is the file's segment {b + 1} - k, "
            f"corner k the file's corner {b} - k (corner {b} is corner {b})")


def _origin_text(origin):
    if not origin:
        return ""
    where = origin.get("where") or f"file segment {origin.get('file_segment')}"
    line = origin.get("line")
    return f" ({where}{f', line {line}' if line and 'line' not in where else ''})"


def notes(boundary):
    """The notes of ``boundary`` from ``meta["segments"]``: one line per
    segment that is not read exactly, the file order where it was reversed,
    then the reader's own notes (``meta["reader_notes"]``)."""
    meta = boundary.meta
    unit, diag = meta.get("units", NOT_GIVEN), boundary.size
    out = []
    for k, info in enumerate(meta.get("segments") or [], 1):
        fit = info.get("fit")
        if not fit or fit.get("noted_by_reader"):
            continue
        err = fit["max_error"]
        tangents = {"exact": ", end tangents exact", "estimated": ", end tangents estimated from the points",
                    "given": ", end tangents as given", "estimated and given": ", end tangents estimated and as given",
                    "free": ", end tangents free"}.get(fit.get("tangents"), "")
        turned = fit.get("tangent_deviation_deg") or 0.0
        if fit.get("tangents") == "free" and turned >= 1e-3:  # below: rounding, or points on a line
            tangents += f" (turned up to {turned:.2g} deg from the points'; --tangents estimate keeps them)"
        out.append(f"segment {k}{_origin_text(info.get('origin'))}: {info['kind']} as a B-spline of degree "
                   f"{fit['degree']} with {fit['control_points']} control points ({fit['method']}){tangents}, max "
                   f"error {length_text(err, unit, 3)} ({err / diag:.2g} of the diagonal)")
    if meta.get("orientation") == REVERSED and meta.get("segments"):
        out.append(file_order_note(boundary.b))
    return out + list(meta.get("reader_notes", []))


def segment_rows(boundary):
    """Per segment ``{"segment", "kind", "origin", "fit"}`` with the fit's error
    also relative to the bounding-box diagonal (``relative_error``), for
    ``check --json`` and ``result.json``."""
    diag = boundary.size
    rows = []
    infos = boundary.meta.get("segments") or [{} for _ in range(boundary.b)]
    for k, (seg, info) in enumerate(zip(boundary.segments, infos), 1):
        fit = info.get("fit")
        if fit:
            fit = {**fit, "relative_error": fit["max_error"] / diag}
        origin = info.get("origin") or {"file_segment": k, "where": None, "line": None}
        rows.append({"segment": k, "kind": info.get("kind", "B-spline"), "degree": seg.degree,
                     "control_points": len(seg.ctrl), "origin": origin, "exact": fit is None, "fit": fit})
    return rows


def scaled_infos(infos, factor):
    """The infos with every fit error multiplied by ``factor`` (the coordinates were)."""
    out = []
    for info in infos:
        fit = info.get("fit")
        out.append({**info, "fit": None if not fit else {**fit, "max_error": fit["max_error"] * factor}})
    return out
