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
  (:mod:`paramopt.export.boundary_report`), and the notes of the reader;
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
  record: canonical code, I, E, N, W, S, mates, ...), or null;
  ``best_uncertified``: when nothing is certified, the layout with the
  smallest (6) among the others (the one whose files are written), marked
  ``"certified_regular": false``;
* ``candidates``: every valid PAG, in (p, id) order; after a pruned search
  (``--prune``) only the solved ones, each with its proven ``lower_bound``,
  and ``pruning`` says how many were left unsolved and the lower bound at
  which the search stopped.

With ``times=False`` every time is null, so reruns are byte-identical.
"""
from __future__ import annotations

import hashlib
import json
import pathlib
from importlib import resources

from pagenum.about import DISTRIBUTION, installed_version
from pagenum.io.catalog import record
from pagenum.io.files import atomic_output

from .. import examples
from ..solver.settings import NAMES
from .result_versions import CURRENT, FORMAT, upgrade

SCHEMA_VERSION = CURRENT  # the versions and what each adds: paramopt.export.result_versions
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


def _boundary_json(result, corner_sources=None):
    from .boundary_report import boundary_json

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
    """``spline_space.rational`` of a boundary with NURBS segments (issue 17)."""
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
        "best": _chosen(result.best, A, times) if result.best else None,
        "best_uncertified": _chosen(fallback, A, times) if fallback else None,
        "candidates": [candidate_json(c, A, times) for c in result.candidates],
    }
    if result.method == "local":  # the anytime local search (paramopt.layout_search.local)
        out["search"] = _local_search_json(result, times)
    return out


def read_result(folder):
    """The ``result.json`` of a folder written by ``paramopt solve`` (any version),
    checked against the schema of its version and read as the current one
    (:func:`paramopt.export.result_versions.upgrade`); anything else is a one-line
    :class:`~paramopt.errors.ResultError` (``paramopt show`` and ``plot`` read it here)."""
    import os

    from pagenum.io.jsonio import read_json

    from ..errors import ResultError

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
