"""One resolver from what a user names to a :class:`~paramopt.geometry.boundary.Boundary`.

A :class:`Boundary` is taken as it is; a dict is read as our JSON schema; a
path is read by its extension (``.json``: our schema, the one of the paper's
example files; ``.xml``: G+Smo curves, B-spline or NURBS; ``.svg``: one SVG
path; ``.csv``: polygon corners or points per segment); any other
string is the name of an example shipped with the package
(:mod:`paramopt.examples`: ``hexagon``, ``jet``, ...).
"""
from __future__ import annotations

import os
import pathlib
from importlib import resources

from pagenum.io.limits import excerpt

from .. import examples
from ..errors import BoundaryError
from .boundary import Boundary

READERS = {".json": Boundary.from_json, ".xml": Boundary.from_gismo_xml, ".svg": Boundary.from_svg,
           ".csv": Boundary.from_csv}


def example_names():
    """The names of the examples shipped with the package."""
    return examples.names()


def load_boundary(spec, join_smooth=False) -> Boundary:
    """The boundary named by ``spec`` (see the module docstring);
    ``join_smooth``: SVG pieces meeting at G1 joints become one segment."""
    if isinstance(spec, Boundary):
        return spec
    if isinstance(spec, dict):
        return Boundary.from_json(spec)
    if not isinstance(spec, (str, os.PathLike)):
        raise BoundaryError(f"a geometry is a Boundary, a file or an example name, not {type(spec).__name__}")
    path = pathlib.Path(spec)
    if path.exists() and not path.is_file() and str(spec) not in example_names():  # a folder 'hexagon': the example
        kind = "folder" if path.is_dir() else "device, pipe or socket"
        raise BoundaryError(f"{path}: a {kind}, not a geometry file; give a {', '.join(READERS)} file")
    if path.is_file():
        reader = READERS.get(path.suffix.lower())
        if reader is None:
            raise BoundaryError(f"{path}: cannot tell the geometry format from the extension "
                                f"{path.suffix or '(none)'}; use {' or '.join(READERS)}")
        return reader(path, join_smooth=join_smooth) if path.suffix.lower() == ".svg" else reader(path)
    names = example_names()
    if str(spec) in names:
        with resources.as_file(examples.path(str(spec))) as file:
            boundary = READERS[file.suffix](file)
        boundary.meta.update(examples.meta(str(spec)), source=f"example {spec}")
        return boundary
    shown = ", ".join(names) if len(", ".join(names)) <= 60 else ", ".join(names[:4]) + ", ..."
    raise BoundaryError(f"no geometry file {excerpt(str(spec), 60)}: give a file ({', '.join(READERS)}) or an "
                        f"example name ({shown}; 'paramopt examples' lists them)")
