"""Catalog files: JSON Lines, one header line and then one PAG a line.

Header (first line)::

    {"format": "pagenum-catalog", "version": 1, "b": 6, "cells": {"4": 3, ...},
     "count": N, "sha256": "<hex digest of every byte after the header line>"}

Record (one a line, in catalog order: by ``p``, then by canonical code)::

    {"b", "p", "id", "I", "E", "N", "W", "S", "mates", "code",
     "interior_valences", "corner_patches", "multi_edge", "pinched", "orbit"}

``E[j]`` is the vertex across the east side of patch ``b+1+j`` (paper's
numbering, canonical labelling); ``mates[j]`` the sides S, E, N, W of patch
``b+1+j`` meet, as letters (``B`` = boundary segment); ``code`` the canonical
code; ``interior_valences`` the sorted valences of the interior layout
vertices; ``corner_patches[k-1]`` how many patches meet at the domain corner
between segments ``k`` and ``k+1``; ``pinched`` the patches two of whose corners
are one layout vertex; ``orbit`` the orbit size under rotating the boundary
labels.  JSON is written with sorted-free fixed key order and no spaces, so
the same cells give byte-identical files.  Writing is atomic (temporary file,
then rename); reading checks the header, the count and the digest.  Reading
is bounded: no line may exceed :data:`~pagenum.io.limits.MAX_LINE_BYTES`
(64 KiB, some 90 times the longest record) and no more lines are read than
the header promises, so a wrong file (``/dev/zero``) ends in one line at once;
a cell ``p`` and ``b`` are bounded (:data:`~pagenum.io.limits.MAX_CATALOG_P`).

Earlier files and the user's own keys (:mod:`pagenum.io.lenient`): a key the
format does not know (``"comment"``) in the header or a record is ignored with
one :class:`~pagenum.errors.PagWarning` (once per key and file) naming it and the
nearest known key; ``null`` for an optional field means absent, and a derived
field absent is computed from the PAG.
"""
from __future__ import annotations

import hashlib
import json
import os
import tempfile
import warnings

from ..errors import CatalogError, PagError, PagWarning
from ..model.canonical import canonical_code
from ..model.pag import PAG
from .claims import user_name
from .files import atomic_output, naming
from .jsonio import is_valid, loads, read_head, validate
from .lenient import unknown_key_message, unknown_keys
from .limits import MAX_CATALOG_B, MAX_CATALOG_P, MAX_LINE_BYTES, clip, excerpt, size_text

FORMAT = "pagenum-catalog"
VERSION = 1


def record(pag: PAG, ident: int, code=None) -> dict:
    """The JSON object of one catalog line."""
    code = tuple(code) if code is not None else canonical_code(pag)
    layout = pag.layout()
    b = pag.b
    return {
        "b": b,
        "p": pag.p,
        "id": ident,
        "I": list(pag.I),
        "E": list(pag.E),
        "N": list(pag.N),
        "W": list(pag.W),
        "S": list(pag.S),
        "mates": ["".join(row) for row in pag.mate_letters],
        "code": list(code),
        "interior_valences": list(layout.interior_valences),
        "corner_patches": [layout.valence[k] - 1 for k in range(b)],
        "multi_edge": pag.has_multi_edge,
        "pinched": [b + 1 + j for j in layout.pinched_patches()],
        "orbit": pag.orbit_size(),
    }


def pag_from_record(rec: dict) -> PAG:
    """The PAG of a catalog record (mates taken from the record)."""
    return PAG.from_functions(rec["b"], rec["I"], rec["E"], rec["N"], rec["W"], rec["S"],
                              mates=[list(m) for m in rec["mates"]])


def _dumps(obj) -> str:
    return json.dumps(obj, separators=(",", ":"), ensure_ascii=True)


def record_text(b: int, code) -> str:
    """The catalog line of the PAG with canonical ``code`` after its id: ``"I":...}``
    (the line is ``{"b":B,"p":P,"id":N,`` and this text).  The record of :func:`record`;
    a function of the code alone, so worker processes can write it
    (:func:`pagenum.generators.parallel_listing.iter_codes_sharded`'s ``encode``)."""
    code = tuple(code)
    p = len(code) // 4
    line = _dumps(record(PAG.from_code(b, code), 0, code))
    head = _line_head(b, p, 0)
    if not line.startswith(head):  # the record's first keys are b, p, id (the format)
        raise AssertionError(f"a catalog record starts with {line[:len(head)]!r}, not {head!r}")
    return line[len(head):]


def _line_head(b, p, ident) -> str:
    return f'{{"b":{b},"p":{p},"id":{ident},'


def write_catalog(path, b: int, cells, pattern=None, encoded=False) -> dict:
    """Write a catalog of boundary size ``b``.

    ``cells``: iterable of ``(p, codes)`` with the codes of each cell in
    catalog order (e.g. from :func:`pagenum.generators.canonical_growth.iter_codes`), streamed.
    ``pattern``: a corner pattern; then ``codes`` are ``(id, code)`` pairs of
    the valid PAGs only, ``id`` the position in the full cell
    (:func:`pagenum.generators.canonical_growth.iter_ranked_codes` plus one), and the header
    records the pattern.  ``encoded``: the codes come as their :func:`record_text`
    already (written by worker processes).  Returns the header.
    """
    text = (lambda c: c) if encoded else (lambda c: record_text(b, c))

    def lines(p, items):
        for n, item in (items if pattern is not None else enumerate(items, 1)):
            yield _line_head(b, p, n) + text(item)

    fields = {} if pattern is None else {"pattern": str(pattern)}
    return _write_lines(path, b, ((p, lines(p, items)) for p, items in cells), fields)


def write_records(path, b: int, cells, **header_fields) -> dict:
    """Write records (dicts from :func:`record`, possibly with more fields),
    ``cells`` an iterable of ``(p, records)``.  ``header_fields`` are added
    to the header (e.g. where the rows came from)."""
    return _write_lines(path, b, ((p, map(_dumps, records)) for p, records in cells), header_fields)


def _write_lines(path, b: int, cells, header_fields) -> dict:
    """Write ``cells``, an iterable of ``(p, lines)`` (JSON texts, no newline).  The
    body goes to a temporary file first (streaming, memory flat), then the header and
    the body to a temporary file that is renamed to ``path``."""
    counts = {}
    digest = hashlib.sha256()
    directory = os.path.dirname(os.path.abspath(os.fspath(path)))
    with naming(user_name(path)), tempfile.TemporaryFile("w+b", dir=directory) as body:
        for p, lines in cells:
            n = 0
            for text in lines:
                n += 1
                line = (text + "\n").encode("ascii")
                digest.update(line)
                body.write(line)
            counts[str(p)] = n
        header = {"format": FORMAT, "version": VERSION, "b": b, "cells": counts,
                  "count": sum(counts.values()), "sha256": digest.hexdigest(), **header_fields}
        body.seek(0)
        with atomic_output(path, "wb") as out:
            out.write((_dumps(header) + "\n").encode("ascii"))
            while chunk := body.read(1 << 20):
                out.write(chunk)
    return header


HEADER_SCHEMA = ("pagenum", "catalog-header")
RECORD_SCHEMA = ("pagenum", "catalog-record")
DERIVED = ("interior_valences", "corner_patches", "multi_edge", "pinched", "orbit")


def _lines(fh, path, lineno=2):
    """``(line number, line)`` of the rest of ``fh``, each at most :data:`MAX_LINE_BYTES`."""
    while line := fh.readline(MAX_LINE_BYTES + 1):
        if len(line) > MAX_LINE_BYTES:
            raise CatalogError(f"{path}:{lineno}: a line longer than {size_text(MAX_LINE_BYTES)}; no catalog line "
                               "is that long (a damaged file, or not a catalog)")
        yield lineno, line
        lineno += 1


def read_header(path) -> dict:
    """The header of a catalog file, checked against its schema."""
    first = read_head(path, MAX_LINE_BYTES, CatalogError, line=True)
    if len(first) > MAX_LINE_BYTES:
        raise CatalogError(f"{path} is not a pagenum catalog: its first line is longer than "
                           f"{size_text(MAX_LINE_BYTES)} (a header is one short line)")
    try:
        header = loads(first.decode("utf-8"), f"{path}:1", CatalogError)
    except UnicodeDecodeError:
        header = None
    except CatalogError:
        if f'"format":"{FORMAT}"'.encode() in first.replace(b" ", b""):
            raise  # a damaged header: say what is wrong with it
        header = None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise CatalogError(f"{path} is not a pagenum catalog (its first line is not a pagenum-catalog header)")
    if header.get("version") != VERSION:
        shown = clip(json.dumps(header.get("version")), 30)
        raise CatalogError(f"{path}: catalog format version {shown}; this pagenum reads {VERSION}")
    where = f"{path}:1 (header)"
    if not is_valid(header, HEADER_SCHEMA):
        header = validate(_tolerated(header, HEADER_SCHEMA, where, set()), HEADER_SCHEMA, where, CatalogError)
    _check_bounds(header, where)
    if sum(header["cells"].values()) != header["count"]:
        raise CatalogError(f"{path}:1 (header): the cells add up to {sum(header['cells'].values())} PAGs, "
                           f"count says {header['count']}")
    return header


def _tolerated(obj, schema_ref, where, seen):
    """``obj`` (which failed the schema) without unknown keys and optional nulls, warning once
    per key not yet in ``seen``."""
    out, found = unknown_keys(obj, schema_ref)
    for parts, key, known in found:
        if (parts, key) not in seen:
            seen.add((parts, key))
            warnings.warn(unknown_key_message(where, parts, str(key), known), PagWarning, stacklevel=4)
    return out


def _check_bounds(header, where):
    """The header's ``b`` and cells within :data:`MAX_CATALOG_B`, :data:`MAX_CATALOG_P`."""
    if header["b"] > MAX_CATALOG_B:
        raise CatalogError(f"{where}: $.b: b = {excerpt(header['b'], 30)}; a catalog has b <= {MAX_CATALOG_B} "
                           f"(a cell of b > 2p + 2 is empty, and p <= {MAX_CATALOG_P})")
    for key in header["cells"]:
        if len(key) > len(str(MAX_CATALOG_P)) or int(key) > MAX_CATALOG_P:
            raise CatalogError(f"{where}: $.cells: a cell p = {excerpt(key, 30)}; a catalog has p <= "
                               f"{MAX_CATALOG_P} (a record of more patches is longer than a "
                               f"{size_text(MAX_LINE_BYTES)} line)")


def _check_digest(path, header):
    digest = hashlib.sha256()
    count, n, last, lineno = header["count"], 0, b"\n", 1
    with open(path, "rb") as fh:
        fh.readline(MAX_LINE_BYTES + 1)
        for lineno, line in _lines(fh, path):
            n += 1
            if n > count:
                raise CatalogError(f"{path}:{lineno}: more lines than the {count} PAGs its header promises (lines "
                                   "added, or the header altered); regenerate it with 'pagenum catalog'")
            digest.update(line)
            last = line
    if not last.endswith(b"\n"):
        raise CatalogError(f"{path}:{lineno}: the last line stops without its newline: the file is truncated (cut "
                           "inside a record); regenerate it with 'pagenum catalog'")
    if n < count:
        raise CatalogError(f"{path} is truncated: its header promises {count} PAGs, the file has {n} lines after "
                           "it; regenerate it with 'pagenum catalog'")
    if digest.hexdigest() != header["sha256"]:
        raise CatalogError(f"{path} was altered: its body does not match the sha256 in its header; regenerate it")


class _Order:
    """The order rules of a catalog body: cells in the header's order, ids
    1, 2, ... in each cell, codes increasing (catalog order) or, for the
    authors' rows, duplicates pointing back at an earlier row of the same PAG.
    A catalog of the PAGs valid for a corner pattern (``"pattern"`` in the
    header) keeps the full-cell ids: increasing, with gaps, and every PAG
    valid for the pattern (condition (2))."""

    def __init__(self, path, header):
        self.path, self.header = path, header
        self.cells = [int(p) for p in header["cells"]]
        self.authors = header.get("order") == "authors-rows"
        self.pattern = None
        if "pattern" in header:
            from ..model.corner_pattern import CornerPattern

            self.pattern = CornerPattern.parse(header["pattern"])
            if self.pattern.b != header["b"]:
                raise CatalogError(f"{path}:1 (header): the pattern {header['pattern']} has "
                                   f"{self.pattern.b} corners, b = {header['b']}")
        self.k, self.p, self.n, self.last, self.codes = -1, None, 0, None, {}

    def __call__(self, lineno, rec):
        where = f"{self.path}:{lineno}"
        if rec["b"] != self.header["b"]:
            raise CatalogError(f"{where}: a PAG with b = {rec['b']} in a catalog of b = {self.header['b']}")
        if rec["p"] != self.p:
            self.finish()
            later = self.cells[self.k + 1:]
            if rec["p"] not in later:
                raise CatalogError(f"{where}: a PAG of p = {rec['p']} where the header's cells "
                                   f"{self.cells} allow only p in {later or 'none'}")
            self.k = self.cells.index(rec["p"], self.k + 1)
            self.p, self.n, self.last, self.codes, self.ident = rec["p"], 0, None, {}, 0
        self.n += 1
        code = tuple(rec["code"])
        if self.pattern is not None:
            if rec["id"] <= self.ident:
                raise CatalogError(f"{where}: id {rec['id']} after id {self.ident} (records out of order or repeated)")
            self.ident = rec["id"]
            if not self.pattern.admits_code(code):
                raise CatalogError(f"{where}: the PAG breaks condition (2) for the catalog's corner pattern "
                                   f"{self.pattern}")
        elif rec["id"] != self.n:
            raise CatalogError(f"{where}: id {rec['id']}, expected {self.n} (records out of order, missing or repeated)")
        if self.authors:
            first = rec.get("duplicate_of")
            if first is not None and (first >= rec["id"] or self.codes.get(first) != code):
                raise CatalogError(f"{where}: duplicate_of {first} is not an earlier row of the same PAG")
            self.codes[rec["id"]] = code
        elif self.last is not None and code <= self.last:
            raise CatalogError(f"{where}: the codes are not increasing (records swapped or repeated)")
        self.last = code

    def finish(self):
        if self.p is not None and self.n != self.header["cells"][str(self.p)]:
            raise CatalogError(f"{self.path}: cell p = {self.p} has {self.n} records, the header says "
                               f"{self.header['cells'][str(self.p)]}")


def check_record(rec, where) -> PAG:
    """The PAG of a record whose fields were checked against the schema;
    raises :class:`CatalogError` where the PAG is inconsistent or a field that
    follows from it (code, valences, corners, multi-edge, pinched, orbit) differs;
    a derived field ``rec`` lacks is filled in."""
    try:
        pag = pag_from_record(rec)
    except PagError as exc:
        raise CatalogError(f"{where}: {exc}") from None
    if pag.p != rec["p"]:
        raise CatalogError(f"{where}: p is {rec['p']}, the functions on that line name {pag.p} patches")
    expect = record(pag, rec["id"])
    if list(rec["code"]) != expect["code"]:
        raise CatalogError(f"{where}: the code does not match the PAG on that line")
    for field in DERIVED:
        if field not in rec:  # absent (or null): computed
            rec[field] = expect[field]
        elif rec[field] != expect[field]:
            raise CatalogError(f"{where}: {field} is {rec[field]!r}, the PAG on that line has {expect[field]!r}")
    return pag


def iter_records(path, verify_codes=True):
    """Yield the records of a catalog, checked as they stream by: count and
    digest first, then per line its JSON, the record schema, the order (cells,
    ids, codes) and, unless ``verify_codes`` is False, the PAG and every field
    derived from it (:func:`check_record`)."""
    header = read_header(path)
    _check_digest(path, header)
    order, seen = _Order(path, header), set()
    with open(path, "rb") as fh:
        fh.readline(MAX_LINE_BYTES + 1)
        for lineno, line in _lines(fh, path):
            where = f"{path}:{lineno}"
            try:
                rec = loads(line.decode("utf-8"), where, CatalogError)
            except UnicodeDecodeError:
                raise CatalogError(f"{where}: not UTF-8 text") from None
            if not is_valid(rec, RECORD_SCHEMA):  # the fast path of every valid line is this one check
                rec = validate(_tolerated(rec, RECORD_SCHEMA, where, seen), RECORD_SCHEMA, where, CatalogError)
            order(lineno, rec)
            if verify_codes or not all(field in rec for field in DERIVED):
                check_record(rec, where)
            yield rec
    order.finish()


def read_catalog(path, verify_codes=True):
    """All records of a catalog as a list (see :func:`iter_records`)."""
    return list(iter_records(path, verify_codes))
