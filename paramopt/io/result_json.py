"""``result.json`` of a search: the one writer, a file that explains itself.

Schema: ``paramopt/schemas/result.schema.json`` (shipped; the tests validate
every written file against it).  The file states

* ``format``, ``schema_version``, ``tool`` (name and installed version);
* ``input``: what was given, its format and the sha256 of its bytes (for an
  example, of the packaged file), and ``boundary_sha256``, a digest of the
  segments in the patches' space (equal for the same segments in any file
  format; a different construction of the same curves may differ in rounding);
* ``boundary``: name, b, ``units`` (the input's length unit: every length is
  in it, areas in its square) and ``units_from``, area, bounding box and its
  diagonal, non-convex corners, orientation and ``file_order`` (how the
  solved numbers relate to the file's order when it was reversed), every
  segment with its origin in the file and its fit (error in the unit and
  relative to the diagonal), every corner with its angle and class
  (:mod:`paramopt.io.check_json`), and the notes of the reader;
* ``spline_space``: degree, control points per side, knots, how the space was
  chosen, and how each segment was brought into it (method, error); for a
  boundary with NURBS segments also ``rational`` (which segments, the weights
  of the patches, the quadrature, whether the boundary is exact; optional, so
  the files of earlier versions are still version 3);
* ``objective``: what (6) is, its weights, how its terms scale with the
  domain (Q_l, Q_u ~ length^2, Q_o, Q_a ~ length^4, Q_s scale-free) and the
  normalisation used for ``terms_normalised`` (the terms divided by
  ``area^(exponent / 2)``, so domains of different size compare);
* ``best``: the certified-regular layout chosen, with its PAG (the catalog
  record: canonical code, I, E, N, W, S, mates, ...) and its ``layout_bound``
  (the proven lower bound of (6) over every map with that layout, the gap to it,
  and whether it is the bound at the solved map, which is tight where that map
  is the layout's global optimum; absent for NURBS patches and in files before
  it, so it is optional in version 4), or null;
  ``best_uncertified``: when nothing is certified, the layout with the
  smallest (6) among the others (the one whose files are written), marked
  ``"certified_regular": false``;
* ``candidates``: every valid PAG, in (p, id) order; after a pruned search
  (``--prune``) only the solved ones, each with its proven ``lower_bound``,
  and ``pruning`` says how many were left unsolved and the lower bound at
  which the search stopped.

With ``times=False`` every time is null, so reruns are byte-identical.

**Earlier versions.** ``paramopt show`` and ``paramopt plot`` read a result
folder of any version that ``paramopt solve`` ever wrote (:func:`read_result`,
:func:`upgrade`; the corpus ``tests/data/compat/results`` holds one of each,
written by the commits it names):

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

A key the schema does not know (the user's ``"comment"``, at any level the schema
describes) is ignored with one :class:`~paramopt.errors.ParamoptWarning` naming it and
the nearest known key, and ``null`` for an optional field means absent
(:func:`pagenum.io.lenient.tolerate`), as for geometry files.

The dict returned has the current shape and says where it came from:
``upgraded_from`` is the file's version (absent for a current file).  A file of
a newer version, or one that is none of these, is a one-line
:class:`~paramopt.errors.ResultError`.
"""
from __future__ import annotations

import hashlib
import json
import pathlib
from importlib import resources

from pagenum.about import DISTRIBUTION, installed_version
from pagenum.io.catalog import record
from pagenum.io.files import atomic_output
from pagenum.io.jsonio import is_valid, read_json, validate
from pagenum.io.lenient import tolerate

from .. import examples
from ..errors import ParamoptWarning, ResultError
from ..solver.settings import NAMES
from .check_json import boundary_json

CURRENT = 4
FORMAT = "paramopt-result"
SCHEMAS = {1: ("paramopt", "result-v1"), CURRENT: ("paramopt", "result")}
SCHEMA_VERSION = CURRENT  # the versions and what each adds: the module docstring
SCALE_EXPONENTS = {"length": 2, "uniformity": 2, "orthogonality": 4, "skewness": 0, "area": 4}


def _sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def input_description(given) -> dict:
    """``{"given", "format", "sha256"}`` of what the user named (a file, an
    example name) or nulls for a geometry built in Python."""
    if isinstance(given, (str, pathlib.Path)):
        path = pathlib.Path(given)
        if path.is_file():
            return {"given": str(given), "format": path.suffix.lower().lstrip(".") or None,
                    "sha256": _sha256_file(path)}
        if str(given) in examples.names():
            with resources.as_file(examples.path(str(given))) as file:
                return {"given": str(given), "format": "example", "sha256": _sha256_file(file)}
    return {"given": None, "format": None, "sha256": None}


def boundary_digest(boundary) -> str:
    """sha256 of the segments (degree, knots, control points and a NURBS segment's weights, shortest
    round-trip floats)."""
    text = json.dumps([[s.degree, s.knots.tolist(), s.ctrl.tolist()] + ([s.weights.tolist()] if s.rational else [])
                       for s in boundary.segments], separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def normalised_terms(terms, area) -> dict:
    """The terms divided by ``area^(exponent / 2)`` (scale-free)."""
    return {f: terms[f] / area ** (SCALE_EXPONENTS[f] / 2) for f in NAMES}


def candidate_json(c, area, times=True) -> dict:
    """The JSON object of one candidate (a :class:`~paramopt.layout_search.candidates.Candidate`);
    for a candidate screened out, ``terms`` are those of its linear start."""
    sol = c.solution
    cert = sol.certificate
    norm = normalised_terms(sol.terms, area)
    w = sol.weights.as_dict()
    return {
        "p": c.p, "pag_id": c.id, "authors_id": c.authors_id,
        "objective": None if cert is None else sol.objective,
        "objective_normalised": None if cert is None else sum(w[f] * norm[f] for f in NAMES),
        "start_objective": sol.start_objective,
        "terms": {name: sol.terms[name] for name in NAMES},
        "terms_normalised": norm,
        "regularity": {"status": sol.regularity, "certified_regular": sol.regular,
                       "min_det": None if cert is None else cert.min_det,
                       "min_scaled_jacobian": None if cert is None else cert.min_scaled_jacobian},
        "iterations": sol.iterations, "status": str(sol.status),
        "time_s": round(sol.time_s, 6) if times else None,
        "lower_bound": c.lower_bound,
    }


def _chosen(c, area, times):
    out = candidate_json(c, area, times)
    out["pag"] = record(c.pag, c.id)
    out["label"] = c.label
    return out


def _best_json(result, area, times):
    """``best``, with its ``layout_bound`` where one is proven (not for NURBS patches)."""
    out = _chosen(result.best, area, times)
    bound = result.layout_bound
    if bound is not None:
        out["layout_bound"] = {
            "lower_bound": bound.value, "gap_relative": bound.gap_relative, "at_solved_map": bound.at_solved_map,
            "meaning": "no map with this layout has a smaller (6) (in the input's units); at_solved_map: the bound "
                       "at the solved map's own multipliers, which meets (6) where the relaxation's Hessian is "
                       "positive definite there and then proves that map the layout's global optimum; else the "
                       "ascent's; proofs/lower_bounds.md section 5"}
    return out


def _boundary_json(result, corner_sources=None):
    flags = result.pattern.flags
    sources = corner_sources or ["given to the search"] * len(flags)
    return boundary_json(result.problem, flags, sources)


def space_json(problem):
    choice = problem.space_choice
    space = problem.space
    out = choice.as_dict() if choice is not None else {
        "degree": space.degree, "control_points_per_side": space.n + 1,
        "knots": [float(x) for x in space.knots], "chosen": "given with the boundary"}
    rep = problem.space_report
    out["segments"] = [] if rep is None else [
        {"segment": e["segment"], "method": e["method"], "max_error": e["max_error"]} for e in rep.entries]
    if problem.boundary.rational:
        out["rational"] = rational_json(problem)
    return out


def rational_json(problem) -> dict:
    """``spline_space.rational`` of a boundary with NURBS segments (NURBS patches with fixed weights)."""
    from ..solver.rational_kernel import rational_points

    rep, space = problem.space_report, problem.space
    return {"segments": [k + 1 for k, s in enumerate(problem.boundary.segments) if s.rational],
            "weights": "fixed: a boundary side carries its segment's weights (standard form, end weights 1), every "
                       "other control point weight 1",
            "quadrature": {"nurbs_patches": rational_points(space), "bspline_patches": 2 * space.degree},
            "exact": rep is None or rep.exact}


def _pruning_json(result, times):
    pr = result.pruning
    if pr is None:
        return None
    return {"exact": True, "unsolved": pr.unsolved, "stop_bound": pr.stop_bound,
            "bound_time_s": round(pr.bound_time_s, 6) if times else None,
            "bound": "proven lower bounds on (6) per layout, proofs/lower_bounds.md; the PAGs were solved in "
                     "increasing bound order until the next bound exceeded the best certified-regular (6) "
                     "by more than the tie tolerance, so every unsolved PAG has a larger (6)"}


def _local_search_json(result, times):
    """The ``search`` object of a local search's ``result.json`` (its walk, budget, bound and gap)."""
    t = (lambda x: None if x is None else round(x, 6)) if times else (lambda x: None)
    walk, budget = result.walk, result.budget
    return {"mode": "local", "status": result.status.value, "message": result.message, "order": walk.order,
            "budget": {k: v for k, v in (("max_solves", budget.solves), ("max_seconds", budget.seconds))
                       if v is not None},
            "deterministic": result.deterministic, "p_min": walk.p_min, "start_solves": walk.start_solves,
            "valid_pags_met": walk.met, "pruned_by_bound": walk.pruned, "lower_bound": result.lower_bound,
            "bound_source": result.bound_source, "gap": result.gap, "gap_relative": result.gap_relative,
            "solves_to_first": walk.solves_to_first, "solves_to_best": walk.solves_to_best,
            "time_to_first_s": t(walk.time_to_first_s), "time_to_best_s": t(walk.time_to_best_s)}


def result_json(result, times=True, given=None, corner_sources=None) -> dict:
    """The JSON object of a :class:`~paramopt.layout_search.search.SearchResult`;
    ``given``: the geometry as the user named it (for ``input``); ``corner_sources``:
    per corner where its class came from (``paramopt solve --corners``)."""
    problem = result.problem
    B = problem.boundary
    A = B.area
    fallback = result.best_uncertified if result.best is None else None
    out = {
        "format": FORMAT, "schema_version": SCHEMA_VERSION,
        "tool": {"name": DISTRIBUTION, "version": installed_version()},
        "input": {**input_description(given), "boundary_sha256": boundary_digest(B)},
        "geometry": B.name,
        "boundary": _boundary_json(result, corner_sources),
        "spline_space": space_json(problem),
        "objective": {
            "definition": "(6): the sum over the terms of weight times term, integrated over all patches, "
                          "in the input's units",
            "weights": problem.settings.weights.as_dict(),
            "scale_exponents": SCALE_EXPONENTS,
            "normalisation": "terms_normalised = term / area^(exponent/2), area = the domain's area; scale-free",
        },
        "b": B.b, "p_max": result.p_max,
        "nonconvex_corners": [k + 1 for k, nc in enumerate(result.pattern.flags) if nc],
        "valid_pags": result.valid_pags, "solved": result.solved, "screened": result.screened,
        "pruning": _pruning_json(result, times),
        "time_s": round(result.time_s, 6) if times else None,
        "best": _best_json(result, A, times) if result.best else None,
        "best_uncertified": _chosen(fallback, A, times) if fallback else None,
        "candidates": [candidate_json(c, A, times) for c in result.candidates],
    }
    if result.method == "local":  # the anytime local search (paramopt.layout_search.local_walk)
        out["search"] = _local_search_json(result, times)
    return out


def read_result(folder):
    """The ``result.json`` of a folder written by ``paramopt solve`` (any version),
    checked against the schema of its version and read as the current one
    (:func:`upgrade`); anything else is a one-line
    :class:`~paramopt.errors.ResultError` (``paramopt show`` and ``plot`` read it here)."""
    import os

    if not os.path.isdir(folder):
        what = "is not a folder" if os.path.exists(folder) else "no such folder"
        raise ResultError(f"{folder}: {what} (give a folder written by 'paramopt solve')")
    path = os.path.join(folder, "result.json")
    if not os.path.isfile(path):
        raise ResultError(f"{folder}: no result.json; is this a folder written by 'paramopt solve'?")
    return upgrade(read_json(path, None, ResultError), path)


def write_result_json(path, result, times=True, given=None, corner_sources=None):
    """Write ``result.json`` atomically; returns the JSON object."""
    obj = result_json(result, times, given, corner_sources)
    with atomic_output(path) as fh:
        json.dump(obj, fh, indent=1)
        fh.write("\n")
    return obj


# ------------------------------------------------------- earlier versions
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
    and read as the current version (the module docstring: earlier versions)."""
    version = schema_version(res, path)
    ref = SCHEMAS[1 if version == 1 else CURRENT]
    if not is_valid(res, ref):  # unknown keys: a warning each; null optional fields: absent
        res = tolerate(res, ref, path, ParamoptWarning, stacklevel=3)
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
