"""Deprecated: the readers of the file formats are in :mod:`paramopt.io`, one module
per format (these names are served from there for one release)."""
from ..deprecation import moved_names

__getattr__ = moved_names(__name__, {
    "check_segment_count": "paramopt.geometry.limits",
    **dict.fromkeys(("SCHEMA", "ORIENTATIONS", "per_segment", "read_geometry_json", "segments_from_json"),
                    "paramopt.io.geometry_json"),
    **dict.fromkeys(("XML_SCHEMA", "curve_elements", "read_gismo_curves"), "paramopt.io.gismo_curves"),
    **dict.fromkeys(("read_csv_rows", "csv_boundary_data"), "paramopt.io.csv_points"),
})
