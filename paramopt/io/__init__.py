"""The file formats: one module per format, its reader and its writer side by side.

* :mod:`~paramopt.io.geometry_json`: a boundary in our JSON schema (read);
* :mod:`~paramopt.io.gismo_curves`: a boundary as G+Smo XML curves, B-spline or NURBS (read and write);
* :mod:`~paramopt.io.svg`: a boundary as one closed path of an SVG drawing (read);
* :mod:`~paramopt.io.csv_points`: a boundary as CSV polygon corners or points per segment (read);
* :mod:`~paramopt.io.gismo_multipatch`: the parameterization as a G+Smo multipatch (write and read back);
* :mod:`~paramopt.io.vtk`: the parameterization sampled for ParaView (write);
* :mod:`~paramopt.io.result_json`: ``result.json`` of a search, every version (write and read);
* :mod:`~paramopt.io.check_json`: the boundary as read, for ``paramopt check --json`` and ``result.json``.

The readers build :class:`~paramopt.geometry.boundary.Boundary` objects and
the writers take :class:`~paramopt.geometry.multipatch.MultiPatch` objects and
results, so this package sits above the mathematics (:mod:`paramopt.geometry`
never imports it).  :func:`read_boundary` (and
:meth:`Boundary.from_file <paramopt.geometry.boundary.Boundary.from_file>`)
picks the reader by the file's suffix, else by its first bytes.
"""
from __future__ import annotations

import pathlib

from ..errors import BoundaryError
from ..geometry.limits import check_file_size
from . import check_json, csv_points, geometry_json, gismo_curves, gismo_multipatch, result_json, svg, vtk

BOUNDARY_READERS = {".json": geometry_json, ".xml": gismo_curves, ".svg": svg, ".csv": csv_points}
"""The reader of a boundary by the file's suffix (lower case)."""
FITTED = (svg, csv_points)
"""The formats with segments that may be fitted (SVG arcs, CSV points): they take ``fit``."""

__all__ = ["BOUNDARY_READERS", "check_json", "csv_points", "geometry_json", "gismo_curves", "gismo_multipatch",
           "read_boundary", "result_json", "svg", "vtk"]


def read_boundary(path, *, join_smooth=False, fit=None, **options):
    """The :class:`~paramopt.geometry.boundary.Boundary` in the file ``path``, read
    by the reader of its suffix (:data:`BOUNDARY_READERS`), else of its contents
    (:func:`format_by_content`).  ``fit`` (a
    :class:`~paramopt.geometry.fits.FitChoice`) applies to SVG arcs and CSV
    points; for an exact format a fit that names segments or tangents is an
    error, a degree or control point count is the patches' and is left to
    them.  ``join_smooth`` applies to SVG.  ``options`` go to the reader (e.g.
    ``rel_tol_nurbs`` for G+Smo XML, ``reverse``, ``validate``)."""
    path = pathlib.Path(path)
    check_file_size(path)
    suffix = path.suffix.lower()
    reader = BOUNDARY_READERS.get(suffix) or format_by_content(path)
    if reader is None:
        raise BoundaryError(f"{path}: cannot tell the geometry format from the extension "
                            f"{path.suffix or '(none)'}; use {' or '.join(BOUNDARY_READERS)}")
    suffix = next(s for s, r in BOUNDARY_READERS.items() if r is reader)
    if reader is svg:
        return reader.read_boundary(path, join_smooth=join_smooth, fit=fit, **options)
    if reader in FITTED:
        return reader.read_boundary(path, fit=fit, **options)
    if fit is not None and (fit.per_segment or fit.estimate or fit.given):
        raise BoundaryError(f"{path}: --fit and --tangents apply to fitted segments (SVG arcs, CSV points); a "
                            f"{suffix} file is read exactly")
    return reader.read_boundary(path, **options)


def format_by_content(path, head=4096):
    """The reader of a file without a known suffix by its first bytes: a JSON object
    (geometry JSON), an ``<svg>`` element (SVG), or G+Smo ``<xml>`` / ``<Geometry>``
    (G+Smo curves); None for anything else (CSV is not told by its contents)."""
    try:
        with open(path, "rb") as fh:
            text = fh.read(head).lstrip(b"\xef\xbb\xbf \t\r\n")
    except OSError:
        return None
    if text.startswith(b"{"):
        return geometry_json
    if text.startswith(b"<"):
        if b"<svg" in text:
            return svg
        if b"<xml" in text or b"<Geometry" in text:
            return gismo_curves
    return None
