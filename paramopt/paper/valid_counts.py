"""Valid PAGs of the paper's examples, counted as the paper counts them (Table 2, §4.1).

A PAG is valid when ``I(k) != I(k+1)`` at every non-convex corner ``k``
(:meth:`pagenum.PAG.is_valid_for`, condition (2) of §3).  Catalogs:

* ``"ours"``: :func:`pagenum.iter_pags`, every layout once (distinct);
* ``"authors"``: the authors' ``Top{b}.xml`` (:func:`pagenum.shared.authors_catalog_path`),
  counted by rows; some rows repeat a layout with other side labels, so these
  counts are >= ours.  The paper's numbers of valid PAGs (§4.1, Table 2) are
  row counts with the authors' ``corner_groups``.
* a path to a G+Smo catalog file, or a mapping ``{(b, p): [PAG, ...]}``.

IDs are 1-based positions inside the cell (for the authors' catalog the
paper's ``(b|p|id)``).
"""
from __future__ import annotations

import functools
import pathlib
import time
from collections.abc import Mapping
from dataclasses import dataclass, field

from pagenum.deprecation import renamed_names
from pagenum.generators.canonical_growth import iter_pags
from pagenum.io.gismo_xml import read_gismo_catalog
from pagenum.model.pag import PAG
from pagenum.shared import authors_catalog_path

from ..errors import SearchError
from ..geometry.corners import ANGLE_TOL, disagreements, nonconvex_from_geometry, nonconvex_from_groups
from ..geometry.resolve import load_boundary


@dataclass(frozen=True)
class ValidPAG:
    b: int
    p: int
    id: int
    pag: PAG

    @property
    def label(self):
        return f"({self.b}|{self.p}|{self.id})"


@functools.lru_cache(maxsize=8)
def _read(path):
    return read_gismo_catalog(path)


def cell(b, p, catalog="ours"):
    """The PAGs of ``(b, p)`` in catalog order (an iterator for ``"ours"``)."""
    if isinstance(catalog, str) and catalog == "ours":
        return iter_pags(b, p)
    if isinstance(catalog, str) and catalog == "authors":
        path = authors_catalog_path(b)
        if path is None:
            raise SearchError(f"no authors' catalog Top{b}.xml in shared/reference-catalogs "
                              "(b = 12 has none); use catalog='ours'")
        catalog = path
    if isinstance(catalog, (str, pathlib.Path)):
        catalog = _read(str(catalog))
    if not isinstance(catalog, Mapping):
        raise SearchError(f"catalog must be 'ours', 'authors', a path or a mapping, got {type(catalog).__name__}")
    return catalog.get((b, p), [])


def valid_pags(nonconvex, p_max, catalog="ours", p_min=1):
    """All :class:`ValidPAG` with ``p_min <= p <= p_max`` meeting condition (2)
    for the corner flags ``nonconvex`` (index ``k - 1``: corner ``k``)."""
    b = len(nonconvex)
    return [ValidPAG(b, p, i, g) for p in range(p_min, p_max + 1)
            for i, g in enumerate(cell(b, p, catalog), 1) if g.is_valid_for(nonconvex)]


def count_valid_in_catalog(nonconvex, p_max, catalog="ours", p_min=1):
    """``{p: number of valid PAGs}`` (rows for the authors' catalog)."""
    b = len(nonconvex)
    return {p: sum(1 for g in cell(b, p, catalog) if g.is_valid_for(nonconvex))
            for p in range(p_min, p_max + 1)}


@dataclass
class ValidCounts:
    """Valid-PAG counts of one geometry, ``{p: count}`` each (None where the
    authors have no catalog for b)."""

    name: str
    b: int
    p_max: int
    authors_groups: dict | None
    ours_groups: dict
    ours_geometry: dict
    authors_geometry: dict | None = None
    paper: int | None = None
    disagreements: list = field(default_factory=list)
    seconds: dict = field(default_factory=dict)

    @staticmethod
    def _total(d):
        return None if d is None else sum(d.values())

    @property
    def totals(self):
        return {k: self._total(getattr(self, k))
                for k in ("authors_groups", "ours_groups", "ours_geometry", "authors_geometry")}

    def __str__(self):
        t = self.totals
        dis = ", ".join(f"corner {c.k} {c.degrees:.1f} deg (groups: {'non-convex' if g else 'convex'})"
                        for c, g in self.disagreements) or "none"
        return (f"{self.name} (b={self.b}, p<={self.p_max}): authors' rows with groups {t['authors_groups']}, "
                f"ours distinct with groups {t['ours_groups']}, ours with geometry corners "
                f"{t['ours_geometry']}; paper {self.paper}; groups vs geometry: {dis}")


def valid_counts(geometry, p_max=None, tol=ANGLE_TOL, authors=True):
    """Counts for a geometry: authors' rows and our distinct PAGs with the
    ``corner_groups``, ours (and the authors') with corners from the geometry."""
    B = load_boundary(geometry)
    b, p_max = B.b, p_max or B.p_max
    geo = nonconvex_from_geometry(B, tol)
    grp = nonconvex_from_groups(B.corner_groups, b) if B.corner_groups else geo
    out = ValidCounts(B.name or "?", b, p_max, None, {}, {},
                      paper=(B.meta.get("paper_result") or {}).get("valid_pags"),
                      disagreements=disagreements(B, tol) if B.corner_groups else [])
    t0 = time.perf_counter()
    for p in range(1, p_max + 1):
        ng = nc = 0
        for g in iter_pags(b, p):
            ng += g.is_valid_for(grp)
            nc += g.is_valid_for(geo)
        out.ours_groups[p], out.ours_geometry[p] = ng, nc
    out.seconds["ours"] = time.perf_counter() - t0
    if authors and authors_catalog_path(b) is not None:
        t0 = time.perf_counter()
        out.authors_groups = count_valid_in_catalog(grp, p_max, "authors")
        out.authors_geometry = count_valid_in_catalog(geo, p_max, "authors")
        out.seconds["authors"] = time.perf_counter() - t0
    return out


__getattr__ = renamed_names(__name__, {"count_valid": "count_valid_in_catalog"})  # the old name, for one release
