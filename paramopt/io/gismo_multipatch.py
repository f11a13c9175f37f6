"""A :class:`~paramopt.geometry.multipatch.MultiPatch` as G+Smo XML (``gsFileData``), and back.

Layout of the file (the one G+Smo's own ``gsFileData.save`` writes for a
``gsMultiPatch``, and what ``splinepy.io.gismo.load`` expects):

* one ``<Geometry type="TensorBSpline2" id="j">`` per patch ``j = 0..p-1``
  (PAG vertex ``b+1+j``): a ``<Basis type="TensorBSplineBasis2">`` of two
  ``<Basis type="BSplineBasis" index="0|1">`` with their ``<KnotVector
  degree="d">``, and ``<coefs geoDim="2">``, one control point a row, ``u``
  running fastest (row ``i + (n+1) k`` is ``C[i, k]``);
* ``<MultiPatch parDim="2" id="p">`` with ``<patches type="id_range">0
  p-1</patches>``, ``<interfaces>`` and the boundary.

NURBS patches (a boundary with NURBS segments) are ``<Geometry
type="TensorNurbs2">`` with a ``<Basis type="TensorNurbsBasis2">`` holding the
``TensorBSplineBasis2`` above and ``<weights>`` (one per control point, in the
order of ``<coefs>``, which hold the Cartesian control points), as G+Smo's
``gsFileData`` writes a ``gsTensorNurbs<2>``; pygismo and splinepy read them
back (``tests/paramopt/io/test_interop.py``).

Sides are G+Smo ``boxSide`` numbers: 1 west (u = 0), 2 east (u = 1), 3 south
(v = 0), 4 north (v = 1); ``direction`` is the fixed parameter (0 for
west/east, 1 for south/north), ``parameter`` its value (0 or 1).

An interface is one row of ``4 + 2 + 2`` integers: ``patch side patch side``,
the direction map (``dirMap[i]``: the direction of the second patch that
direction ``i`` of the first maps to) and the direction orientation
(``dirOr[i]``: whether it maps with the same orientation).  In 2D the map is
``dirMap[d1] = d2``, ``dirMap[1-d1] = 1-d2``; ``dirOr[1-d1]``, along the
interface, is our ``same`` flag.  For the direction across the interface
(``dirOr[d1]``) G+Smo's sources and its output disagree; we write what
``gsMultiPatch.computeTopology`` of the G+Smo the tests run against (pygismo
26.9) writes, ``parameter(side1) == parameter(side2)``
(:func:`interface_maps`), and ``tests/test_interop.py`` compares every
interface row with G+Smo's own.

The boundary is written as one ``<boundary name="segment{k+1}">patch
side</boundary>`` per boundary segment ``k = 0..b-1`` in segment order: G+Smo
reads the named boundary sets (labels), splinepy numbers them 1..b (its
boundary ids), so the segment of every boundary side survives in both.  The
reader accepts any number of ``<boundary>`` elements and numbers their rows
``k = 0, 1, ...`` in document order.

Numbers are written with :func:`repr` (shortest round-tripping decimal), so a
write/read round trip is exact.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from pagenum.io.files import atomic_output
from pagenum.io.gismo_xml import TO_GISMO
from pagenum.io.gismo_xml import TO_OURS as FROM_GISMO
from pagenum.io.markers import XML_COMMENT

from pagenum.io.xmldoc import parse_xml

from ..errors import GismoXMLError, ParamoptError
from ..geometry.limits import DERIVED_LIMIT, coordinate_message, coordinate_problem
from ..geometry.multipatch import MultiPatch
from ..geometry.spline import SplineSpace

HEADER = '<?xml version="1.0" encoding="UTF-8"?>\n' + XML_COMMENT + "\n"  # the marker (pagenum.io.markers)


def direction(side):
    """G+Smo direction of our side: the parameter that is fixed (0 = u for E/W)."""
    return 0 if side in (1, 3) else 1


def parameter(side):
    """Value (0/1) of the fixed parameter on our side."""
    return 1 if side in (1, 2) else 0


def interface_maps(side_a, side_b, same):
    """``(dirMap, dirOr)`` of the interface ``side_a`` (first patch) to
    ``side_b`` (second patch), as G+Smo writes them."""
    da, db = direction(side_a), direction(side_b)
    dir_map = [0, 0]
    dir_map[da], dir_map[1 - da] = db, 1 - db
    dir_or = [0, 0]
    dir_or[da] = int(parameter(side_a) == parameter(side_b))
    dir_or[1 - da] = int(bool(same))
    return dir_map, dir_or


def net_to_coefs(C):
    """Control net ``C[i, k, xy]`` -> G+Smo coefficient rows (u fastest)."""
    C = np.asarray(C, dtype=float)
    return C.transpose(1, 0, 2).reshape(-1, C.shape[-1])


def coefs_to_net(coefs, n_u, n_v=None):
    """G+Smo coefficient rows (u fastest) -> control net ``C[i, k, xy]``."""
    coefs = np.asarray(coefs, dtype=float)
    n_v = n_u if n_v is None else n_v
    return coefs.reshape(n_v, n_u, coefs.shape[-1]).transpose(1, 0, 2)


def _numbers(values):
    return " ".join(repr(float(x)) for x in values)


def _geometry(parent, gid, space, C, w=None):
    g = ET.SubElement(parent, "Geometry", type="TensorBSpline2" if w is None else "TensorNurbs2", id=str(gid))
    outer = g if w is None else ET.SubElement(g, "Basis", type="TensorNurbsBasis2")
    basis = ET.SubElement(outer, "Basis", type="TensorBSplineBasis2")
    if w is not None:
        ET.SubElement(outer, "weights").text = "\n" + "\n".join(
            repr(x) for x in net_to_coefs(np.asarray(w, dtype=float)[..., None])[:, 0].tolist()) + "\n"
    for index in (0, 1):
        b = ET.SubElement(basis, "Basis", type="BSplineBasis", index=str(index))
        ET.SubElement(b, "KnotVector", degree=str(space.degree)).text = _numbers(space.knots)
    coefs = ET.SubElement(g, "coefs", geoDim="2")
    coefs.text = "\n" + "\n".join(f"{x!r} {y!r}" for x, y in net_to_coefs(C).tolist()) + "\n"


def multipatch_element(multipatch, mp_id=None):
    """The ``<xml>`` root element holding the patches and the ``MultiPatch``."""
    nets = np.asarray(multipatch.nets, dtype=float)
    p, n1 = nets.shape[0], multipatch.space.n + 1
    if nets.shape != (p, n1, n1, 2):
        raise ValueError(f"nets have shape {nets.shape}; the space needs ({p}, {n1}, {n1}, 2)")
    if not np.all(np.isfinite(nets)):
        raise ValueError("the control nets have non-finite entries")
    weights = getattr(multipatch, "weights", None)
    root = ET.Element("xml")
    root.append(ET.Comment(f" paramopt multipatch: {p} {'NURBS ' if weights is not None else ''}patches (PAG "
                           f"vertices b+1..b+p), degree {multipatch.space.degree}, {n1}x{n1} control points each "))
    for j in range(p):
        _geometry(root, j, multipatch.space, nets[j], None if weights is None else weights[j])
    mp = ET.SubElement(root, "MultiPatch", parDim="2", id=str(p if mp_id is None else mp_id))
    ET.SubElement(mp, "patches", type="id_range").text = f"0 {p - 1}"
    if multipatch.interfaces:
        rows = []
        for a, sa, q, sq, same in multipatch.interfaces:
            dmap, dor = interface_maps(sa, sq, same)
            rows.append(" ".join(map(str, [a, TO_GISMO[sa], q, TO_GISMO[sq], *dmap, *dor])))
        ET.SubElement(mp, "interfaces").text = "\n" + "\n".join(rows) + "\n"
    for j, s, k in sorted(multipatch.boundary_sides, key=lambda t: t[2]):
        ET.SubElement(mp, "boundary", name=f"segment{k + 1}").text = f"{j} {TO_GISMO[s]}"
    return root


def write_multipatch_xml(path, multipatch):
    """Write ``multipatch`` (a MultiPatch, or anything with ``.multipatch``)
    as G+Smo XML to ``path``, atomically."""
    multipatch = getattr(multipatch, "multipatch", multipatch)
    root = multipatch_element(multipatch)
    ET.indent(root, space=" ")
    text = HEADER + ET.tostring(root, encoding="unicode") + "\n"
    with atomic_output(path, "w") as fh:
        fh.write(text)


# ------------------------------------------------------------------ reading
def _ints(text, where, path):
    try:
        return [int(x) for x in (text or "").split()]
    except ValueError:
        raise GismoXMLError(f"{path}: {where}: expected integers, got {text!r}") from None


def _read_geometry(g, path):
    """``(space, net, weights or None)`` of one ``<Geometry>`` patch."""
    gid = g.get("id")
    where = f"{path}: {g.where()} id={gid}"
    if g.get("type") not in ("TensorBSpline2", "TensorNurbs2"):
        raise GismoXMLError(f"{where}: type {g.get('type')!r}; only 'TensorBSpline2' and 'TensorNurbs2' patches are "
                            "supported")
    outer, wnode = g.find("Basis"), None
    if g.get("type") == "TensorNurbs2":
        wnode = None if outer is None else outer.find("weights")
        if outer is None or outer.get("type") != "TensorNurbsBasis2" or wnode is None:
            raise GismoXMLError(f"{where}: a TensorNurbs2 needs <Basis type=\"TensorNurbsBasis2\"> holding a "
                                "TensorBSplineBasis2 and <weights>")
        outer = outer.find("Basis")
        if outer is None or outer.get("type") != "TensorBSplineBasis2":
            raise GismoXMLError(f"{where}: <Basis type=\"TensorNurbsBasis2\"> needs a <Basis "
                                "type=\"TensorBSplineBasis2\">")
    bases = {b.get("index"): b for b in (outer.findall("Basis") if outer is not None else [])}
    kvs = []
    for index in ("0", "1"):
        b = bases.get(index)
        kv = None if b is None else b.find("KnotVector")
        if kv is None or b.get("type") != "BSplineBasis":
            raise GismoXMLError(f"{where}: no BSplineBasis index={index} with a KnotVector")
        try:
            kvs.append((int(kv.get("degree")), tuple(float(x) for x in kv.text.split())))
        except (TypeError, ValueError):
            raise GismoXMLError(f"{where}, {kv.where()}: expected degree=\"d\" and numbers") from None
    if kvs[0] != kvs[1]:
        raise GismoXMLError(f"{where}: the u and v bases differ; paramopt needs one space for both")
    coefs = g.find("coefs")
    if coefs is None or coefs.get("geoDim", "2") != "2":
        raise GismoXMLError(f"{where}: need <coefs geoDim=\"2\">")
    try:
        vals = np.array(coefs.text.split(), dtype=float)
    except ValueError:
        raise GismoXMLError(f"{where}, {coefs.where()}: expected numbers") from None
    bad = coordinate_problem(vals, DERIVED_LIMIT)
    if bad is not None:
        raise GismoXMLError(f"{where}, {coefs.where()}: coefficient {bad[0][0] + 1} "
                            f"{coordinate_message(bad[1], DERIVED_LIMIT)}")
    try:
        space = SplineSpace(*kvs[0])
    except ParamoptError as exc:
        raise GismoXMLError(f"{where}: {exc}") from None
    n1 = space.n + 1
    if vals.size != 2 * n1 * n1:
        raise GismoXMLError(f"{where}: {vals.size // 2} control points, the basis has {n1 * n1}")
    if wnode is None:
        return space, coefs_to_net(vals.reshape(-1, 2), n1), None
    try:
        w = np.array((wnode.text or "").split(), dtype=float)
    except ValueError:
        raise GismoXMLError(f"{where}, {wnode.where()}: expected numbers") from None
    if w.size != n1 * n1 or not np.all(np.isfinite(w)) or not np.all(w > 0):
        raise GismoXMLError(f"{where}, {wnode.where()}: need {n1 * n1} finite positive weights, got {w.size}")
    return space, coefs_to_net(vals.reshape(-1, 2), n1), coefs_to_net(w[:, None], n1)[..., 0]


def read_multipatch_xml(path):
    """Read a G+Smo 2D multipatch file (ours, or G+Smo's) into a MultiPatch.

    All patches must share one spline space (the same degree and knot vector
    in u and v).  Interfaces come back as ``(patch_a, side_a, patch_b,
    side_b, same)`` with ``(patch_a, side_a) < (patch_b, side_b)``, ``same``
    from the orientation along the interface; boundary sides as ``(patch,
    side, k)`` with ``k`` the row number over all ``<boundary>`` elements.
    ``TensorNurbs2`` patches give a rational MultiPatch (``weights``; a
    ``TensorBSpline2`` beside them has weights 1)."""
    root = parse_xml(path, GismoXMLError)
    geoms = {g.get("id"): g for g in root.findall("Geometry")}
    mp = root.find("MultiPatch")
    if mp is None:
        raise GismoXMLError(f"{path}: no <MultiPatch>")
    if mp.get("parDim") != "2":
        raise GismoXMLError(f"{path}: MultiPatch parDim={mp.get('parDim')!r}; need 2")
    patches = mp.find("patches")
    if patches is None:
        raise GismoXMLError(f"{path}: MultiPatch without <patches>")
    ids = _ints(patches.text, "patches", path)
    if patches.get("type", "id_range") == "id_range":
        if len(ids) != 2:
            raise GismoXMLError(f"{path}: <patches type=\"id_range\"> needs two ids, got {ids}")
        ids = list(range(ids[0], ids[1] + 1))
    index = {gid: j for j, gid in enumerate(ids)}
    space, nets, weights, rational = None, [], [], False
    for gid in ids:
        if str(gid) not in geoms:
            raise GismoXMLError(f"{path}: patch id {gid} has no <Geometry>")
        s, C, w = _read_geometry(geoms[str(gid)], path)
        if space is not None and s != space:
            raise GismoXMLError(f"{path}: Geometry id={gid} has another spline space than the first patch")
        space = s
        nets.append(C)
        weights.append(np.ones(C.shape[:2]) if w is None else w)
        rational |= w is not None
    interfaces = []
    node = mp.find("interfaces")
    vals = _ints(node.text if node is not None else "", "interfaces", path)
    if len(vals) % 8:
        raise GismoXMLError(f"{path}: interfaces: {len(vals)} integers, not rows of 8 (2D)")
    for row in np.array(vals, dtype=int).reshape(-1, 8).tolist():
        a, sa, q, sq, *maps = row
        if a not in index or q not in index or sa not in FROM_GISMO or sq not in FROM_GISMO:
            raise GismoXMLError(f"{path}: interface row {row}: unknown patch or side")
        a, sa, q, sq = index[a], FROM_GISMO[sa], index[q], FROM_GISMO[sq]
        dir_map, dir_or = maps[:2], maps[2:]
        da = direction(sa)
        if dir_map[da] != direction(sq) or sorted(dir_map) != [0, 1]:
            raise GismoXMLError(f"{path}: interface row {row}: direction map does not fit the sides")
        same = bool(dir_or[1 - da])
        if (a, sa) > (q, sq):
            a, sa, q, sq = q, sq, a, sa
        interfaces.append((a, sa, q, sq, same))
    boundary, k = [], 0
    for node in mp.findall("boundary"):
        vals = _ints(node.text, "boundary", path)
        if len(vals) % 2:
            raise GismoXMLError(f"{path}: boundary: odd number of integers")
        for j, s in np.array(vals, dtype=int).reshape(-1, 2).tolist():
            if j not in index or s not in FROM_GISMO:
                raise GismoXMLError(f"{path}: boundary row {j} {s}: unknown patch or side")
            boundary.append((index[j], FROM_GISMO[s], k))
            k += 1
    return MultiPatch(space, np.array(nets), sorted(interfaces), boundary, np.array(weights) if rational else None)
