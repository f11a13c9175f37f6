"""pagenum: exact, certified enumeration of patch adjacency graphs (PAGs).

Buchegger & Jüttler, *Planar multi-patch domain parameterization via patch
adjacency graphs*, §2.2 and Appendix A.  See the README for the command line.
"""
from .canonical import canonical_code, canonical_form, from_code, orbit_size
from .darts import DartMap, QuadLayout, quad_layout
from .generate import count, iter_codes, iter_pags
from .pag import PAG, PAGError, SIDES

__all__ = [
    "PAG", "PAGError", "SIDES", "DartMap", "QuadLayout", "quad_layout",
    "canonical_code", "canonical_form", "from_code", "orbit_size",
    "count", "iter_codes", "iter_pags",
]
