"""Independent check of :mod:`pagenum.theory.symmetry`: the orbits, one by one.

Each PAG of the cell is closed under the generators of the group (the
rotation by one, and for D_b the mirror image) by a plain search over
canonical codes; the classes are counted as the orbits met.  No stabiliser,
no ``orbit_size``, no Burnside: only the group action itself.  Used by the
tests only.
"""
from __future__ import annotations

from ..generators.canonical_growth import iter_pags


def orbits(b: int, p: int, dihedral: bool = False, pags=None) -> list:
    """The orbits of the cell under C_b (or D_b), each a sorted list of codes,
    in the order of their smallest code."""
    seen = set()
    out = []
    for pag in iter_pags(b, p) if pags is None else pags:
        if pag.code in seen:
            continue
        orbit = {pag.code: pag}
        todo = [pag]
        while todo:
            x = todo.pop()
            images = [x.relabel_boundary(1)] + ([x.mirrored()] if dihedral else [])
            for y in images:
                if y.code not in orbit:
                    orbit[y.code] = y
                    todo.append(y)
        seen.update(orbit)
        out.append(sorted(orbit))
    return sorted(out)
