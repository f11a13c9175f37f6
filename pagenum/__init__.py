"""pagenum: exact, certified enumeration of patch adjacency graphs (PAGs).

Buchegger & Jüttler, *Planar multi-patch domain parameterization via patch
adjacency graphs*, §2.2 and Appendix A.  The subpackages read as the layers:

* :mod:`pagenum.model`: a PAG (the five functions I, E, N, W, S and the
  mates), its canonical code, its dart form, faces and quad layout, condition (2);
* :mod:`pagenum.generators`: generator G (production; under a corner pattern
  it builds only the valid PAGs) and generator T (the paper's Appendix A.2
  method, the independent check), sharding, ranking;
* :mod:`pagenum.io`: catalogs (JSON Lines, the authors' G+Smo XML), networkx,
  pictures, atomic files;
* :mod:`pagenum.theory`: exact counts without listing (the substitution over
  general layouts), uniform sampling, symmetry classes, Lemma 1, fewest
  patches, closed forms along the diagonals and their independent kernel count;
* :mod:`pagenum.tables`: the generated tables (Table A.3 and the others);
* :mod:`pagenum.oracles`: independent checks used by the tests.

See the README for the command line.
"""
from .cell import Cell, PAGSet, ValidCell
from .errors import CatalogError, CellError, InvalidPAGError, PagError, PatternError
from .deprecation import renamed_names
from .generators.canonical_growth import iter_codes, iter_pags, iter_ranked_codes
from .model import PAG, SIDES, CornerPattern, DartMap, QuadLayout, canonical_code, quad_layout
from .theory.counting import count_cell
from .theory.sampling import random_pag


def count(b: int, p: int, pattern=None) -> int:
    """Number of PAGs of ``(b, p)``, exact, without listing (the substitution
    (S) of :mod:`pagenum.theory.counting`, ``proofs/counting.md``); with a corner
    ``pattern`` (``"NCNC..."``, flags or a :class:`CornerPattern`) only those valid
    for it (the ear recursion, ``proofs/valid_counting.md``).  Generator G's own
    count is :func:`pagenum.generators.canonical_growth.count_filling`.

    >>> count(20, 14, pattern="NNNCCNNCCNNCCNCNCCNC")  # the ship's corners
    1010809
    """
    if pattern is None:
        return count_cell(b, p)
    return Cell(b, p).valid_for(pattern).cardinality()


def from_code(b: int, code) -> PAG:
    """The PAG of a canonical code (:meth:`PAG.from_code`)."""
    return PAG.from_code(b, code)


__all__ = [
    "PAG", "SIDES", "Cell", "PAGSet", "ValidCell", "CornerPattern", "DartMap", "QuadLayout", "quad_layout",
    "canonical_code", "from_code", "count", "iter_codes", "iter_pags", "iter_ranked_codes", "random_pag",
    "PagError", "CellError", "InvalidPAGError", "PatternError", "CatalogError",
]

__getattr__ = renamed_names(__name__, {"PAGError": "InvalidPAGError"})  # the old name, for one release
