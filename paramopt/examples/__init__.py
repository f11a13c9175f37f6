"""The example domains, shipped with the package (package data).

The paper's ten examples (§4.1, §4.2; the numbers of ``shared/geometries``,
checked against it in the tests) and further domains, each one JSON file in
the geometry schema (``paramopt/schemas/geometry.schema.json``); and
:data:`DRAWINGS`, inputs in other formats as users make them, each with what
its file format cannot say (``p_max``, a description, and ``b`` where the
tests check it against the file):

* ``fillet_bracket_mm``: an Inkscape-style SVG in mm (``width="..mm"`` and a
  ``viewBox`` in mm, a ``transform`` on its layer) of an L-shaped bracket with
  a convex and a concave fillet: eight segments, four tangent joints;
* ``cam_points``: a CSV of points per segment (``segment,x,y``), a cam-like
  domain whose curved sides meet at tangent joints;
* ``plate_with_hole``: G+Smo XML NURBS curves of the quarter plate with a hole
  (the IGA benchmark), kept exact.

``paramopt examples`` lists them and ``paramopt solve NAME`` solves one.
"""
from __future__ import annotations

from importlib import resources

DRAWINGS = {
    "fillet_bracket_mm": {"file": "fillet_bracket_mm.svg", "p_max": 5,
                          "description": "L-shaped bracket in mm (Inkscape SVG), a convex and a concave fillet"},
    "cam_points": {"file": "cam_points.csv", "p_max": 4,
                   "description": "cam from points per segment (CSV), tangent joints"},
    "plate_with_hole": {"file": "plate_with_hole.xml", "b": 6, "p_max": 6,
                        "description": "quarter plate with a hole (the IGA benchmark): [0, 4]^2 minus the disc of "
                                       "radius 1, the arc as two exact NURBS halves"},
}
"""The examples that are not JSON files: their file and what it cannot hold."""


def names():
    """The example names, sorted."""
    found = [p.name[:-5] for p in resources.files(__name__).iterdir() if p.name.endswith(".json")]
    return sorted(found + list(DRAWINGS))


def path(name):
    """A path to the example file ``name`` (a :class:`importlib.resources` traversable)."""
    file = DRAWINGS[name]["file"] if name in DRAWINGS else f"{name}.json"
    return resources.files(__name__).joinpath(file)


def meta(name) -> dict:
    """What the file of a drawing cannot say (``name``, ``p_max``, ``description``); {} for a JSON example."""
    if name not in DRAWINGS:
        return {}
    return {"name": name, **{k: v for k, v in DRAWINGS[name].items() if k not in ("file", "b")}}
