"""One resolver from what a user names to a :class:`~paramopt.geometry.boundary.Boundary`.

A :class:`Boundary` is taken as it is; a dict is read as our JSON schema; a
path is read by its extension (``.json``: our schema, the one of the paper's
example files; ``.xml``: G+Smo curves, B-spline or NURBS; ``.svg``: one SVG
path; ``.csv``: polygon corners or points per segment); any other
string is the name of an example shipped with the package
(:mod:`paramopt.examples`: ``hexagon``, ``jet``, ..., and the drawings
``fillet_bracket_mm`` (SVG) and ``cam_points`` (CSV)).

The reading options: ``units``/``scale`` (:func:`with_units`,
:func:`~paramopt.geometry.units.choose_units`), ``fit`` (how points and arcs
are fitted, :class:`~paramopt.geometry.fits.FitChoice`; it applies to SVG and
CSV files, the other formats are read exactly).
"""
from __future__ import annotations

import dataclasses
import os
import pathlib
from importlib import resources

from pagenum.io.limits import excerpt

from .. import examples
from ..errors import BoundaryError, UsageError
from .boundary import Boundary, file_formats
from .provenance import scaled_infos
from .units import NOT_GIVEN, choose_units


def suffixes():
    """The suffixes of the geometry files (:data:`paramopt.io.BOUNDARY_READERS`)."""
    return tuple(file_formats().BOUNDARY_READERS)


def example_names():
    """The names of the examples shipped with the package."""
    return examples.names()


def load_boundary(spec, join_smooth=False, *, units=None, scale=None, fit=None) -> Boundary:
    """The boundary named by ``spec`` (see the module docstring);
    ``join_smooth``: SVG pieces meeting at G1 joints become one segment."""
    if isinstance(spec, Boundary):
        return with_units(spec, units, scale)
    if isinstance(spec, dict):
        return with_units(file_formats().geometry_json.read_boundary(spec), units, scale)
    if not isinstance(spec, (str, os.PathLike)):
        raise BoundaryError(f"a geometry is a Boundary, a file or an example name, not {type(spec).__name__}")
    path = pathlib.Path(spec)
    if path.exists() and not path.is_file() and str(spec) not in example_names():  # a folder 'hexagon': the example
        kind = "folder" if path.is_dir() else "device, pipe or socket"
        raise BoundaryError(f"{path}: a {kind}, not a geometry file; give a {', '.join(suffixes())} file")
    if path.is_file():
        return with_units(Boundary.from_file(path, join_smooth=join_smooth, fit=fit), units, scale)
    names = example_names()
    if str(spec) in names:
        with resources.as_file(examples.path(str(spec))) as file:
            boundary = Boundary.from_file(file, join_smooth=join_smooth, fit=fit)
        boundary.meta.update({k: v for k, v in examples.meta(str(spec)).items() if k not in boundary.meta})
        boundary.meta["source"] = f"example {spec}"
        return with_units(boundary, units, scale)
    shown = ", ".join(names) if len(", ".join(names)) <= 60 else ", ".join(names[:4]) + ", ..."
    raise BoundaryError(f"no geometry file {excerpt(str(spec), 60)}: give a file ({', '.join(suffixes())}) or an "
                        f"example name ({shown}; 'paramopt examples' lists them)")


def with_units(boundary, units=None, scale=None) -> Boundary:
    """``boundary`` in the unit the user asks for (``units``, ``scale``; see
    :func:`~paramopt.geometry.units.choose_units`): the coordinates and every
    recorded error multiplied by the factor, ``meta["units"]`` and
    ``meta["units_from"]`` saying what was done."""
    meta = boundary.meta
    if units is None and scale is None:
        meta.setdefault("units", NOT_GIVEN)
        meta.setdefault("units_from", "not recorded by the reader")
        return boundary
    choice = choose_units(meta.get("units") or NOT_GIVEN, meta.get("units_from", "the file"),
                          meta.get("mm_per_unit"), units, scale)
    new = {**meta, "units": choice.name, "units_from": choice.units_from}
    if choice.mm_per_unit is not None:
        new["mm_per_unit"] = choice.mm_per_unit
    else:
        new.pop("mm_per_unit", None)
    f = choice.factor
    if f != 1.0:
        for key in ("fit", "approximations"):
            if meta.get(key):
                new[key] = [{**e, "max_error": e["max_error"] * f} for e in meta[key]]
        if meta.get("segments"):
            new["segments"] = scaled_infos(meta["segments"], f)
    try:
        segs = [dataclasses.replace(s, ctrl=s.ctrl * f) for s in boundary.segments]
        return Boundary(segs, meta=new, rel_tol=boundary.rel_tol, samples_per_span=boundary.samples_per_span)
    except BoundaryError as exc:
        raise UsageError(f"--units/--scale: the scaled boundary is out of range: {exc}") from None
