"""``pagenum export``: the PAGs of a catalog as GraphML, GML, plantri planar_code or layout JSON.

Where the output goes (``-o OUT``):

* ``graphml``, ``gml``: OUT is a folder with one file per PAG,
  ``pag-{b}-{p}-{id:06d}.graphml`` (``.gml``), because networkx reads one
  graph per file (``nx.read_graphml`` takes only a file's first ``<graph>``)
  and Gephi opens one graph per file.  Each holds the graph of
  :func:`pagenum.io.graphs.to_scalar_graph` (str/int attributes only: per
  edge its kind and its darts ``u, su, v, sv``; graph attributes ``b``, ``p``,
  ``pagid``, ``code``); :func:`read_graph_file` rebuilds the PAG.
* ``planar_code``: OUT is one binary file with every PAG in catalog order
  (:mod:`pagenum.io.planar_code`).
* ``layout-json``: OUT is one JSON file (schema
  ``pagenum/schemas/layout.schema.json``): per PAG its id, b, p, code, the
  five functions and mates, and the coordinates of its quad layout, which
  are those of :func:`pagenum.io.plane_embedding.layout_drawing` (§2.2, the
  dual layout: domain corners on the unit circle, the interior without
  crossings, every quad of positive area; per patch its four sides as
  polylines, bent where the drawing bends them), rounded to 12 digits; the
  same catalog gives the same bytes.

A catalog is a JSON Lines file (checked completely as it streams,
:func:`pagenum.io.catalog.iter_records`) or an authors' G+Smo ``.xml``
(:func:`pagenum.io.gismo_xml.read_gismo_catalog`; ids are the authors' rows,
labels theirs).  Outputs are checked before any work and replaced only as a
whole (:mod:`pagenum.io.outputs`, :mod:`pagenum.io.files`).
"""
from __future__ import annotations

import json
import os

from ..errors import CatalogError, InvalidPAGError, UsageError
from .limits import clip

FORMATS = ("graphml", "gml", "planar_code", "layout-json")
"""The formats of ``pagenum export``."""
FOLDER_FORMATS = {"graphml": ".graphml", "gml": ".gml"}
"""Formats written as a folder of one file per PAG, with their extensions."""
LAYOUT_FORMAT = "pagenum-layout"
DIGITS = 12


# ------------------------------------------------------------------ catalogs
def _select(path, cells, p, ident, dense=True):
    """Check the ``--p`` / ``--id`` selection against the cells ``{p: count}``
    (``dense``: the ids of a cell are 1..count; not so in a catalog of the PAGs
    valid for a corner pattern, whose ids are the full-cell ones)."""
    if p is None and ident is not None:
        if len(cells) != 1:
            raise UsageError(f"{path} holds cells p = {', '.join(map(str, cells))}: say which with --p")
        p = next(iter(cells))
    if p is not None and p not in cells:
        raise UsageError(f"{path} has no cell p = {p} (its cells: p = {', '.join(map(str, cells)) or 'none'})")
    if ident is not None and dense and not 1 <= ident <= cells[p]:
        raise UsageError(f"{path} has no PAG with id {ident} in the cell p = {p}: it holds {cells[p]}")
    return p


def iter_catalog(path, p=None, ident=None):
    """Yield ``(pag, id)`` for the PAGs of a catalog file in file order, only
    the cell ``p`` and only the id ``ident`` where given.  An authors' row that
    is not a planar PAG layout is refused (it has no plane embedding)."""
    if os.fspath(path).lower().endswith(".xml"):
        from .gismo_xml import read_gismo_catalog

        catalog = read_gismo_catalog(path)
        if len({b for b, _ in catalog}) > 1:
            raise CatalogError(f"{path} holds cells of several b; export one b at a time")
        p = _select(path, {q: len(rows) for (_, q), rows in sorted(catalog.items())}, p, ident)
        for (b, q), rows in sorted(catalog.items()):
            problems = dict(catalog.problems.get((b, q), []))
            for row, pag in enumerate(rows, 1):
                if (p is None or q == p) and (ident is None or row == ident):
                    if row in problems:
                        raise CatalogError(f"{path}: the row ({b}|{q}|{row}) is not a planar PAG layout "
                                           f"({problems[row]}); it cannot be exported")
                    yield pag, row
        return
    from .catalog import iter_records, pag_from_record, read_header

    header = read_header(path)
    dense = "pattern" not in header
    p = _select(path, {int(q): k for q, k in header["cells"].items()}, p, ident, dense)
    if not dense and ident is not None and not any(r["p"] == p and r["id"] == ident
                                                   for r in iter_records(path, verify_codes=False)):
        raise UsageError(f"{path} has no PAG with id {ident} in the cell p = {p}: it holds only the PAGs valid "
                         f"for the corner pattern {header['pattern']}")
    for rec in iter_records(path):
        if (p is None or rec["p"] == p) and (ident is None or rec["id"] == ident):
            yield pag_from_record(rec), rec["id"]


def selected_count(path, p=None, ident=None):
    """How many PAGs :func:`iter_catalog` yields (the progress bar's total)."""
    if ident is not None:
        return 1
    if os.fspath(path).lower().endswith(".xml"):
        from .gismo_xml import read_gismo_catalog

        return sum(len(rows) for (_, q), rows in read_gismo_catalog(path).items() if p is None or q == p)
    from .catalog import read_header

    cells = {int(q): k for q, k in read_header(path)["cells"].items()}
    return cells.get(p, 0) if p is not None else sum(cells.values())


# --------------------------------------------------------- GraphML and GML
def pag_file_name(pag, ident, ext):
    """The file name of one PAG in an export folder."""
    return f"pag-{pag.b}-{pag.p}-{ident:06d}{ext}"


def write_graph_files(folder, items, fmt):
    """One GraphML or GML file per ``(pag, id)`` of ``items`` in ``folder``;
    returns how many."""
    import networkx as nx

    from .graphs import to_scalar_graph

    from .claims import user_name
    from .files import naming

    write = {"graphml": nx.write_graphml, "gml": nx.write_gml}[fmt]
    n = 0
    for pag, ident in items:
        path = os.path.join(folder, pag_file_name(pag, ident, FOLDER_FORMATS[fmt]))
        with naming(user_name(path)):
            write(to_scalar_graph(pag, ident), path)
        n += 1
    return n


def read_graph_file(path):
    """The PAG of a ``.graphml`` or ``.gml`` file written by ``pagenum export``
    (read with networkx, rebuilt by :func:`pagenum.io.graphs.from_scalar_graph`)."""
    import xml.etree.ElementTree as ET

    import networkx as nx

    from .graphs import from_scalar_graph

    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext not in (".graphml", ".gml"):
        raise InvalidPAGError(f"{path}: cannot tell the format from the extension; use .graphml or .gml")
    if ext == ".graphml":
        from .xmldoc import screen_xml

        head = f"{path}: "  # no DTD, bounded depth, whatever the XML library allows
        screen_xml(path, lambda m: InvalidPAGError(m.replace(head, f"{head}not a readable graphml file: ", 1)))
    try:
        if ext == ".graphml":
            graph = nx.read_graphml(path, force_multigraph=True)
        else:
            graph = nx.read_gml(path)
    except OSError as exc:
        raise InvalidPAGError(f"{path}: cannot read: {exc.strerror or exc}") from None
    except (nx.NetworkXError, ET.ParseError, ValueError, KeyError, TypeError, IndexError) as exc:
        detail = clip(" ".join(str(exc).split()) or type(exc).__name__, 100)
        raise InvalidPAGError(f"{path}: not a readable {ext[1:]} file: {detail}") from None
    return from_scalar_graph(graph, str(path))


# ---------------------------------------------------------------- layout JSON
def _num(x):
    v = round(float(x), DIGITS)
    return 0.0 if v == 0 else v


def layout_record(pag, ident):
    """The layout-JSON object of one PAG (see ``layout.schema.json``)."""
    from .plane_embedding import layout_drawing

    drawing = layout_drawing(pag)
    layout, b = drawing.layout, pag.b
    points = [[_num(x), _num(y)] for x, y in drawing.xy]

    def side(j, s):  # a segment's side is its arc, named by its two ends
        u, v = layout.quads[j][(s - 1) % 4], layout.quads[j][s]
        if pag.nbr[j][s] <= b:
            return [points[u], points[v]]
        inner = drawing.sides[j][s][1:-1]
        return [points[u]] + [[_num(x), _num(y)] for x, y in inner] + [points[v]]

    return {
        "id": ident, "b": b, "p": pag.p, "code": list(pag.code),
        "I": list(pag.I), "S": list(pag.S), "E": list(pag.E), "N": list(pag.N), "W": list(pag.W),
        "mates": ["".join(row) for row in pag.mate_letters],
        "vertices": points,
        "boundary": points[:b],
        "segments": [{"segment": k, "from": (k - 2) % b, "to": (k - 1) % b, "patch": pag.I[k - 1]}
                     for k in range(1, b + 1)],
        "patches": [{"patch": b + 1 + j, "vertices": list(quad), "corners": [points[v] for v in quad],
                     "sides": [side(j, s) for s in range(4)]}
                    for j, quad in enumerate(layout.quads)],
    }


def _dumps(obj):
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def write_layout_json(path, items, source):
    """The layout JSON of ``(pag, id)`` pairs, one PAG a line, atomically;
    returns how many.  Byte-identical for the same input."""
    from .files import atomic_output

    n = 0
    with atomic_output(path) as fh:
        fh.write(f'{{"format":"{LAYOUT_FORMAT}","version":1,"source":{_dumps(source)},\n"pags":[')
        for pag, ident in items:
            fh.write(("\n" if n == 0 else ",\n") + _dumps(layout_record(pag, ident)))
            n += 1
        fh.write("\n]}\n")
    return n


# ------------------------------------------------------------------- command
def export(catalog, fmt, out, force=False, p=None, ident=None, progress=False):
    """Write the PAGs of ``catalog`` (all, the cell ``p``, or the PAG ``ident``)
    to ``out`` in ``fmt`` (one of :data:`FORMATS`); returns a one-line summary.
    ``out`` is checked before any work and written as a whole or not at all;
    ``progress`` shows a bar with the total."""
    from tqdm import tqdm

    from .claims import scope
    from .outputs import check_file, output_folder

    if fmt not in FORMATS:
        raise UsageError(f"unknown export format {fmt!r}: choose one of {', '.join(FORMATS)}")
    total = selected_count(catalog, p, ident) if progress else None
    items = tqdm(iter_catalog(catalog, p, ident), total=total, disable=not progress, unit=" PAG",
                 desc=f"export {fmt}", leave=False)
    if fmt in FOLDER_FORMATS:
        with output_folder(out, force, inputs=[catalog], command=f"pagenum export {fmt}") as tmp:
            n = write_graph_files(tmp, items, fmt)
        where = f"{out}/ (one {FOLDER_FORMATS[fmt]} file per PAG)"
    else:
        with scope():  # the claim of check_file is let go if reading the catalog fails
            check_file(out, force, inputs=[catalog])
            if fmt == "planar_code":
                from .planar_code import write_planar_code

                n = write_planar_code(out, (pag for pag, _ in items))
            else:
                n = write_layout_json(out, items, os.path.basename(os.fspath(catalog)))
        where = str(out)
    return f"wrote {n} PAG{'s' if n != 1 else ''} of {catalog} as {fmt} to {where}"
