"""The length unit of a boundary: what the file says, and what the user asks for (``--units``, ``--scale``).

Every reader records a unit in ``meta["units"]`` and how it was found in
``meta["units_from"]``; every length the user reads (area, bounding box,
errors) is printed with it (:func:`length_text`, :func:`area_text`):

* SVG: the coordinates are the path's *user units* after the transforms
  inside the drawing, never scaled by the viewport (``width``/``height``
  against ``viewBox``).  The unit is ``"mm"`` when the viewport maps one user
  unit to exactly one millimetre (as Inkscape writes ``width="100mm"
  viewBox="0 0 100 80"``), and likewise ``cm``, ``in``, ``pt``, ``pc``,
  ``px``; otherwise :data:`USER_UNITS`, with the viewport's physical size in
  ``units_from`` (:func:`svg_units`);
* JSON: its ``units`` field, else :data:`NOT_GIVEN`; CSV and G+Smo XML:
  :data:`NOT_GIVEN` (the formats have no unit).

:func:`choose_units` applies the options: ``--units NAME`` converts the
coordinates when the file's unit is a known length (or the SVG viewport says
how long a user unit is) and NAME is one of :data:`LENGTH_UNITS`, else it
only names the file's numbers; ``--scale FACTOR`` multiplies the
coordinates by FACTOR (then NAME, if given, names the scaled numbers).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

from ..errors import UsageError

NOT_GIVEN = "not given"
USER_UNITS = "SVG user units"
LENGTH_UNITS = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "pt": 25.4 / 72, "pc": 25.4 / 6,
                "px": 25.4 / 96, "q": 0.25, "um": 1e-3, "km": 1e6, "ft": 304.8}
"""Millimetres per unit (CSS: 1 in = 96 px = 72 pt = 6 pc = 2.54 cm; 1 Q = 1/4 mm)."""
SVG_UNITS = ("mm", "cm", "in", "pt", "pc", "px", "q")
"""The units an SVG viewport can name (CSS absolute lengths); a number without unit is px."""
EXACT = 1e-9  # relative: a viewport maps one user unit to one unit when the ratio is 1 within this
_LENGTH = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*([A-Za-z%]*)\s*$")


def _length(text):
    """``(value, unit)`` of an SVG length (``"100mm"``, ``"40"`` -> px), or None if it has no physical size."""
    if text is None:
        return None
    m = _LENGTH.match(str(text))
    if not m:
        return None
    unit = m.group(2).lower() or "px"
    value = float(m.group(1))
    if unit not in SVG_UNITS or not (math.isfinite(value) and value > 0):
        return None  # %, em, ex, a bad or zero value: no physical size
    return value, unit


def _shown(value, unit):
    return f"{value:.6g} {unit}"


def _named(mm):
    """The unit of :data:`SVG_UNITS` that is ``mm`` millimetres long (within :data:`EXACT`), or None."""
    return next((u for u in SVG_UNITS if abs(mm / LENGTH_UNITS[u] - 1) <= EXACT), None)


def svg_units(width, height, viewbox):
    """``(unit, mm_per_unit or None, units_from)`` of an SVG root's ``width``,
    ``height`` and ``viewBox`` attribute values (see the module docstring)."""
    w, h = _length(width), _length(height)
    box = None
    if viewbox is not None:
        try:
            box = [float(v) for v in re.split(r"[\s,]+", str(viewbox).strip())]
        except ValueError:
            box = None
        if box is not None and (len(box) != 4 or not all(math.isfinite(v) for v in box) or min(box[2:]) <= 0):
            box = None
    if box is None:
        if w or h:
            return "px", LENGTH_UNITS["px"], ("no usable viewBox: one user unit is one CSS px (1/96 in) by the SVG "
                                              f"rules (width {width!s:.20}, height {height!s:.20})")
        return USER_UNITS, None, ("no viewBox and no width/height in physical units: the drawing states no "
                                  "physical size")
    scales = [(v[0] * LENGTH_UNITS[v[1]] / extent, v) for v, extent in ((w, box[2]), (h, box[3])) if v]
    size = " x ".join(_shown(*v) for _, v in scales)
    vb = f"viewBox {box[2]:.6g} x {box[3]:.6g}"
    if not scales:
        return USER_UNITS, None, f"{vb} without width/height in physical units: the drawing states no physical size"
    mm = scales[0][0]
    if any(abs(s / mm - 1) > EXACT for s, _ in scales):
        return USER_UNITS, None, (f"the viewport {size} maps the {vb} unequally in x and y "
                                  f"({' and '.join(f'{s:.6g} mm' for s, _ in scales)} per user unit)")
    unit = _named(mm)
    if unit is not None:
        return unit, LENGTH_UNITS[unit], f"the viewport {size} maps the {vb} one user unit to one {unit}"
    return USER_UNITS, mm, (f"the viewport {size} maps the {vb} one user unit to {mm:.6g} mm, no unit of its own "
                            "(the coordinates are the user units; --units mm converts them)")


@dataclass(frozen=True)
class UnitChoice:
    """What to do with the file's coordinates: multiply by ``factor`` and call the unit ``name``."""

    factor: float
    name: str
    units_from: str
    mm_per_unit: float | None


def choose_units(file_unit, units_from, mm_per_unit=None, units=None, scale=None) -> UnitChoice:
    """The :class:`UnitChoice` for a file whose unit is ``file_unit`` (see the module docstring)."""
    if mm_per_unit is None and file_unit in LENGTH_UNITS:
        mm_per_unit = LENGTH_UNITS[file_unit]
    if scale is not None:
        if not (math.isfinite(scale) and scale > 0):
            raise UsageError(f"--scale {scale!r}: give a positive finite factor")
        if units is not None:
            mm = None if mm_per_unit is None else mm_per_unit / scale
            return UnitChoice(scale, units, f"{units_from}; scaled by {scale:.6g} (--scale) and named {units} "
                                            "(--units)", mm)
        if mm_per_unit is None:
            name = NOT_GIVEN if file_unit == NOT_GIVEN else f"{1 / scale:.6g} {file_unit}"
            return UnitChoice(scale, name, f"{units_from}; scaled by {scale:.6g} (--scale)", None)
        mm = mm_per_unit / scale
        name = next((u for u, v in LENGTH_UNITS.items() if abs(mm / v - 1) <= EXACT), f"{mm:.6g} mm")
        return UnitChoice(scale, name, f"{units_from}; scaled by {scale:.6g} (--scale)", mm)
    if units is None:
        return UnitChoice(1.0, file_unit, units_from, mm_per_unit)
    if units in LENGTH_UNITS and mm_per_unit is not None:
        factor = mm_per_unit / LENGTH_UNITS[units]
        if abs(factor - 1) <= EXACT:
            return UnitChoice(1.0, units, units_from, LENGTH_UNITS[units])
        return UnitChoice(factor, units, f"{units_from}; converted to {units} (--units), factor {factor:.6g}",
                          LENGTH_UNITS[units])
    if file_unit != NOT_GIVEN and file_unit != USER_UNITS and units != file_unit:
        known = ", ".join(LENGTH_UNITS)
        raise UsageError(f"--units {units}: the file is in {file_unit}, which cannot be converted to {units!r} "
                         f"(known units: {known}); give --scale FACTOR as well to scale and name the numbers")
    return UnitChoice(1.0, units, f"{units_from}; named {units} by --units (no conversion)",
                      LENGTH_UNITS.get(units))


def symbol(unit):
    """How a length is labelled: the unit itself, "units" where none is given."""
    if unit in (None, NOT_GIVEN):
        return "units"
    if unit == USER_UNITS:
        return "user units"
    return unit if unit in LENGTH_UNITS or " " not in unit else f"({unit})"


def lengths_note(unit) -> str:
    """What the numbers of (6) are measured in: ``"lengths in mm"``, or the file's own units."""
    return "lengths in the file's units" if unit in (None, NOT_GIVEN) else f"lengths in {symbol(unit)}"


def length_text(x, unit, digits=4):
    return f"{x:.{digits}g} {symbol(unit)}"


def area_text(x, unit, digits=6):
    return f"{x:.{digits}g} {symbol(unit)}²"
