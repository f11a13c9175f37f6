"""What is wrong with an SVG element's attributes, told before svgelements reads the file
(:mod:`paramopt.io.svg`): a ``transform`` that is no SVG transform or is singular, path data with a
character that is no command or number (svgelements stops there and keeps what came before), an
``<svg>`` viewBox of zero width or height, or a zero or infinite viewport beside a viewBox (svgelements
divides by the first and drops every shape for the second).  Each function returns the reason in
words, or None.
"""
from __future__ import annotations

import math
import re

from pagenum.io.limits import clip, excerpt

TRANSFORM_ARITY = {"matrix": (6,), "translate": (1, 2), "scale": (1, 2), "rotate": (1, 3), "skewx": (1,),
                   "skewy": (1,)}
"""How many numbers each SVG transform takes (SVG 1.1, 7.6)."""
_VALUE = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"  # a number as SVG writes it
_NUMBER = _VALUE + r"(?:deg|rad|grad|turn|px|pt|pc|mm|cm|in|em|ex|%)?"
_TRANSFORM = re.compile(r"\s*([A-Za-z]+)\s*\(([^()]*)\)\s*,?")
_PATH_TOKEN = re.compile(rf"[MmLlHhVvCcSsQqTtAaZz]|{_VALUE}|[\s,]+")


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
        if _singular(name.lower(), values):
            return f"{name}({clip(m.group(2).strip(), 30)}) is singular: it maps the drawing onto a line or a point"
        pos = m.end()
    return None


def _singular(name, values):
    """Whether a transform of numbers ``values`` (units ignored) has determinant 0."""
    try:
        v = [float(re.match(_VALUE, x).group()) for x in values]
    except (AttributeError, ValueError, OverflowError):
        return False
    if name == "matrix":
        return v[0] * v[3] - v[1] * v[2] == 0
    return name == "scale" and (v[0] == 0 or v[-1] == 0)


def path_data_problem(d):
    """What is wrong with a path's ``d`` attribute (a character that is no command, number or separator), or None
    (svgelements stops at it and keeps what came before)."""
    pos = 0
    while pos < len(d):
        m = _PATH_TOKEN.match(d, pos)
        if m is None:
            return (f"{excerpt(d[pos:pos + 12], 20)} at character {pos + 1} is not a path command or a number "
                    f"(expected M, L, H, V, C, S, Q, T, A, Z and numbers)")
        pos = m.end()
    return None


def viewbox_problem(value):
    """What is wrong with an ``<svg>``'s ``viewBox`` whose width or height, as svgelements reads it (the first
    four numbers in it), is zero: svgelements divides by them; or None.  Any other value it cannot use is
    ignored, as the units' rules do (:func:`~paramopt.geometry.units.svg_units`)."""
    import svgelements as se

    if value is None:
        return None
    try:
        box = se.Viewbox(str(value))
        read = [box.x, box.y, box.width, box.height]
    except Exception:  # noqa: BLE001 - svgelements' own reading; what it cannot read it does not use
        return None
    if None in read or (read[2] != 0 and read[3] != 0):
        return None
    return (f"a zero width or height (read as {' '.join(f'{v:g}' for v in read)}) draws nothing (the viewBox "
            "needs a positive width and height); fix or remove it")


def _extent_read(value):
    """A viewport ``width``/``height`` as svgelements reads it (``auto`` is 0, ``1e999mm`` is inf), or None."""
    import svgelements as se

    try:
        return None if value is None else float(se.Length(str(value)).amount)
    except Exception:  # noqa: BLE001 - what svgelements cannot read it does not use
        return None


def attribute_problem(tag, attrs):
    """What is wrong with an element's attributes (its transforms; an ``<svg>``'s viewBox and viewport; a
    ``<path>``'s data), or None.  ViewBox and viewport are judged as svgelements reads them."""
    for name in ("transform", "gradientTransform", "patternTransform"):
        value = attrs.get(name)
        if value is not None:
            why = transform_problem(value)
            if why:
                return f"attribute {name}={clip(repr(value), 50)}: {why}"
    if local_name(tag) == "svg":  # (a marker's viewBox is not used)
        why = viewbox_problem(attrs.get("viewBox"))
        if why:
            return f"attribute viewBox={clip(repr(attrs['viewBox']), 50)}: {why}"
        for name in ("width", "height"):
            extent = _extent_read(attrs.get(name)) if attrs.get("viewBox") is not None else None
            if extent is not None and (extent == 0 or not math.isfinite(extent)):
                return (f"attribute {name}={clip(repr(attrs[name]), 30)}: with a viewBox, a zero or infinite {name} "
                        f"(read as {extent:g}) draws nothing (the drawing would be empty); fix or remove it")
    if local_name(tag) == "path" and attrs.get("d") is not None:
        why = path_data_problem(attrs["d"])
        if why:
            return f"attribute d: {why}"
    return None


def local_name(tag):
    """A tag without its namespace (``{http://www.w3.org/2000/svg}path`` -> ``path``)."""
    return tag.rpartition(":")[2].rpartition("}")[2]
