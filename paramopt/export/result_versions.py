"""``result.json`` of every earlier schema version, read as the current one (issue 16).

``paramopt show`` and ``paramopt plot`` read a result folder of any version that
``paramopt solve`` ever wrote (the corpus ``tests/data/compat/results`` holds one
of each, written by the commits it names):

* **1**: the unversioned files before the self-describing format (no ``format``,
  ``schema_version``, ``tool``, ``input``, ``boundary``, ``spline_space``, and no
  catalog record of the PAG).  Checked against ``schemas/result-v1.schema.json``;
  read with ``null`` for what it does not record, each candidate's label from
  ``(b, p, pag_id)`` and the PAG of ``best`` rebuilt from its id (the catalog
  order has not changed since the first catalog, so the id names the same PAG;
  ``paramopt plot`` also checks it against ``multipatch.xml``);
* **2**: as 3 without ``pruning`` and the candidates' ``lower_bound``; read with
  both ``null`` (no pruning) and then checked against the current schema;
* **3**: as 4 without the description of the boundary as read (``boundary``'s
  ``units_from``, ``diagonal``, ``file_order``, ``segments`` with their fits,
  ``corners``) and without ``spline_space.rational``; all of them optional in 4,
  so a version-3 file is checked against the current schema as it is;
* **4**: the current version (``schemas/result.schema.json``).

The dict returned has the current shape and says where it came from:
``upgraded_from`` is the file's version (absent for a current file).  A file of
a newer version, or one that is none of these, is a one-line
:class:`~paramopt.errors.ResultError`.
"""
from __future__ import annotations

from pagenum.io.jsonio import validate

from ..errors import ResultError

CURRENT = 4
FORMAT = "paramopt-result"
SCHEMAS = {1: ("paramopt", "result-v1"), CURRENT: ("paramopt", "result")}


def schema_version(res, path) -> int:
    """The schema version of the parsed ``result.json`` ``res`` (1 for the unversioned files)."""
    if not isinstance(res, dict):
        raise ResultError(f"{path}: $: is not of type 'object'; is this a result.json of 'paramopt solve'?")
    if "schema_version" not in res and "format" not in res:
        if "candidates" in res and "b" in res:
            return 1
        raise ResultError(f"{path}: neither a 'format' and 'schema_version' nor the keys of an earlier result.json; "
                          "is this a result.json of 'paramopt solve'?")
    version = res.get("schema_version")
    if res.get("format") != FORMAT or type(version) is not int:
        raise ResultError(f"{path}: $.format, $.schema_version: expected {FORMAT!r} and a version 1 to {CURRENT}, "
                          f"got {str(res.get('format'))[:40]!r} and {str(version)[:20]!r}")
    if version > CURRENT:
        raise ResultError(f"{path}: $.schema_version: {version}, written by a newer paramopt; this one reads "
                          f"versions 1 to {CURRENT}: update paramopt")
    if version < 2:
        raise ResultError(f"{path}: $.schema_version: {version}; the versions are 1 (unversioned) to {CURRENT}")
    return version


def upgrade(res, path) -> dict:
    """``res`` (a parsed ``result.json``) checked against the schema of its version
    and read as the current version (see the module docstring)."""
    version = schema_version(res, path)
    if version == CURRENT:
        return validate(res, SCHEMAS[CURRENT], path, ResultError)
    if version == 3:
        out = validate({**res, "schema_version": CURRENT}, SCHEMAS[CURRENT], path, ResultError)
    elif version == 2:
        out = {**res, "schema_version": CURRENT, "pruning": res.get("pruning")}
        for c in [out.get("best"), out.get("best_uncertified"), *out.get("candidates", [])]:
            if isinstance(c, dict):
                c.setdefault("lower_bound", None)
        out = validate(out, SCHEMAS[CURRENT], path, ResultError)
    else:
        out = _from_version_1(validate(res, SCHEMAS[1], path, ResultError), path)
    out["upgraded_from"] = version
    return out


def _candidate(c, b):
    """A version-1 candidate in the current shape (what it does not record: null)."""
    reg = dict(c["regularity"])
    reg.setdefault("min_det", None)
    reg.setdefault("min_scaled_jacobian", None)
    reg["certified_regular"] = reg["status"] == "certified-regular"
    return {**c, "regularity": reg, "objective_normalised": None, "terms_normalised": None, "lower_bound": None,
            "label": f"({b}|{c['p']}|{c['pag_id']})"}


def _from_version_1(res, path):
    from pagenum.cell import Cell
    from pagenum.errors import PagError
    from pagenum.io.catalog import record

    b = res["b"]
    best = None
    if res["best"] is not None:
        best = _candidate(res["best"], b)
        try:
            pag = Cell(b, best["p"]).unrank(best["pag_id"] - 1)
        except (PagError, IndexError, ValueError) as exc:
            raise ResultError(f"{path}: $.best: the PAG {best['label']} does not exist: {exc}") from None
        best["pag"] = record(pag, best["pag_id"])
    return {
        "format": FORMAT, "schema_version": CURRENT, "tool": {"name": "pagtoolkit", "version": None},
        "input": None, "geometry": res["geometry"], "boundary": None, "spline_space": None, "objective": None,
        "b": b, "p_max": res["p_max"], "nonconvex_corners": res["nonconvex_corners"],
        "valid_pags": res["valid_pags"], "solved": res.get("solved"), "screened": res["screened"], "pruning": None,
        "time_s": res["time_s"], "best": best, "best_uncertified": None,
        "candidates": [_candidate(c, b) for c in res["candidates"]],
    }
