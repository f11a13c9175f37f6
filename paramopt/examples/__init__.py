"""The example domains, shipped with the package (package data).

The paper's ten examples (§4.1, §4.2; the numbers of ``shared/geometries``,
checked against it in the tests) and further domains; each is one JSON file
in the geometry schema (``paramopt/schemas/geometry.schema.json``), or a
file of another input format (``plate_with_hole.xml``: G+Smo NURBS curves),
whose name, p_max and description are in :data:`DESCRIPTIONS`.
``paramopt examples`` lists them and ``paramopt solve NAME`` solves one.
"""
from __future__ import annotations

from importlib import resources

SUFFIXES = (".json", ".xml")
"""The file formats of the examples (the readers of :mod:`paramopt.geometry.resolve`)."""

DESCRIPTIONS = {
    "plate_with_hole": {
        "name": "plate_with_hole", "b": 6, "p_max": 6,
        "description": "quarter plate with a hole (the IGA benchmark): [0, 4]^2 minus the disc of radius 1, "
                       "the arc as two exact NURBS quarter-halves (issue 17)"},
}
"""What a file other than JSON cannot hold: ``name``, ``b``, ``p_max``, ``description`` (merged into the
boundary's ``meta`` when the example is loaded; the tests check ``b`` against the file)."""


def names():
    """The example names, sorted."""
    return sorted(p.name.rsplit(".", 1)[0] for p in resources.files(__name__).iterdir()
                  if any(p.name.endswith(s) for s in SUFFIXES))


def path(name):
    """A path to the example file ``name`` (a :class:`importlib.resources` traversable)."""
    for suffix in SUFFIXES:
        file = resources.files(__name__).joinpath(f"{name}{suffix}")
        if file.is_file():
            return file
    return resources.files(__name__).joinpath(f"{name}.json")


def meta(name) -> dict:
    """The example's entry of :data:`DESCRIPTIONS` without ``b`` (empty for a JSON example)."""
    return {k: v for k, v in DESCRIPTIONS.get(name, {}).items() if k != "b"}
