"""The commands of catalog files: ``pagenum catalog`` writes the PAGs of cells as
JSON Lines (:mod:`pagenum.io.catalog`), ``show`` prints (and draws) one PAG of a
catalog, ``verify`` checks a catalog completely (also an authors' G+Smo XML
catalog), ``convert`` turns one format into the other and ``export`` writes the
PAGs as GraphML, GML, plantri planar_code or layout JSON.

An output is checked before any work and replaced only with ``--force``
(:mod:`pagenum.io.outputs`).
"""
from __future__ import annotations

from ..errors import UsageError
from .listing import add_stats, add_yes, announce, check_listable, progress, search_counter
from .options import POSITIVE, add_cell, add_force, add_json, add_workers, set_command
from .pattern import add_pattern, parse_pattern, valid_ids


def cmd_catalog(b, p, *, p_min, output, workers, force, yes, pattern, quiet, stats=False):
    """``pagenum catalog B P -o FILE``: the cells ``(b, p_min..p)``, or only the PAGs valid for ``pattern``."""
    from .. import count
    from ..generators.parallel_listing import iter_codes_sharded
    from ..io.catalog import record_text, write_catalog
    from ..io.outputs import check_file

    check_listable(b, p)
    p_min = p_min if p_min is not None else p
    if not 1 <= p_min <= p:
        raise UsageError(f"--p-min {p_min} must lie in 1..{p}")
    pattern = parse_pattern(pattern, b)
    check_file(output, force)
    cell_list = [(b, q) for q in range(p_min, p + 1)]
    if pattern is None:
        total = announce(cell_list, yes, f"'pagenum catalog {b} {p}'", "G", workers, catalog=True)
    else:  # the valid-only listing: its bar runs over the full cells' positions
        total = sum(count(b, q) for b, q in cell_list)
    bar = progress(f"catalog b={b}", quiet, total)

    def cells(counted):
        for q in range(p_min, p + 1):
            bar.set_description(f"catalog b={b} p={q}")
            yield q, (iter_codes_sharded(b, q, workers, progress=bar.update, stats=counted, encode=record_text)
                      if pattern is None else valid_ids(b, q, pattern, workers, bar.update, counted, record_text))

    with search_counter(stats, f"generator G on ({b}, {p_min}..{p})" + (f" under {pattern}" if pattern else "")) \
            as counted, bar:
        header = write_catalog(output, b, cells(counted), pattern=pattern, encoded=True)
    valid = f" valid for {pattern} (ids: positions in the full cells)" if pattern is not None else ""
    print(f"wrote {header['count']} PAGs{valid} ({', '.join(f'p={q}: {n}' for q, n in header['cells'].items())}) "
          f"to {output}")


def find_record(path, p, ident):
    """The record ``(b|p|ident)`` of a catalog (streamed, checked up to it)."""
    from ..io.catalog import iter_records, read_header

    header = read_header(path)
    cells = list(header["cells"])
    if p is None:
        if len(cells) != 1:
            raise UsageError(f"{path} holds cells p = {', '.join(cells)}: say which with --p")
        p = int(cells[0])
    sparse = "pattern" in header  # the valid PAGs of a pattern keep their full-cell ids
    if str(p) not in header["cells"] or not 1 <= ident <= (ident if sparse else header["cells"][str(p)]):
        have = header["cells"].get(str(p), 0)
        raise UsageError(f"{path} has no PAG ({header['b']}|{p}|{ident}): the cell p = {p} holds {have}")
    found = next((r for r in iter_records(path) if r["p"] == p and r["id"] == ident), None)
    if found is None:
        raise UsageError(f"{path} has no PAG ({header['b']}|{p}|{ident}): it holds only the PAGs valid for the "
                         f"corner pattern {header['pattern']}")
    return found


def cmd_show(file, ident, *, p, png, as_json, force):
    """``pagenum show FILE ID``: the PAG as text (or its record as JSON), and its drawing with ``--png``."""
    import json

    from ..io.catalog import pag_from_record

    if png:
        from ..io.outputs import check_file

        check_file(png, force, inputs=[file], option="--png")
    rec = find_record(file, p, ident)
    pag = pag_from_record(rec)
    if as_json:
        print(json.dumps(rec))
    else:
        print(f"PAG ({rec['b']}|{rec['p']}|{rec['id']}) from {file}")
        print(pag.to_text())
        print(f"interior layout-vertex valences: {rec['interior_valences']}")
        print(f"patches at the corners (k, k+1): {rec['corner_patches']}")
        print(f"multi-edge: {rec['multi_edge']}  pinched patches: {rec['pinched'] or 'none'}  "
              f"orbit under boundary rotation: {rec['orbit']}")
    if png:
        from ..io.draw import save_png

        save_png(pag, png, title=f"PAG ({rec['b']}|{rec['p']}|{rec['id']})")
        if not as_json:
            print(f"drawing written to {png}")


def cmd_verify(file):
    """``pagenum verify FILE``: a catalog read completely, every check of its reader (.jsonl or .xml)."""
    path = str(file)
    if path.lower().endswith(".xml"):
        from ..io.gismo_xml import read_gismo_catalog

        cat = read_gismo_catalog(path)
        rows = sum(len(v) for v in cat.values())
        bad = sum(len(v) for v in cat.problems.values())
        print(f"{path}: a G+Smo catalog with {rows} rows in cells "
              + ", ".join(f"(b={b}, p={p}): {len(v)}" for (b, p), v in sorted(cat.items()))
              + f"; every row well formed, {bad} not planar PAG layouts")
        return
    from ..io.catalog import iter_records, read_header

    header = read_header(path)
    n = sum(1 for _ in iter_records(path))
    print(f"{path}: a pagenum catalog of b = {header['b']}, {n} PAGs "
          f"({', '.join(f'p={p}: {k}' for p, k in header['cells'].items())}); digest, schema, order, codes "
          "and every derived field checked")


def cmd_convert(input, output, *, force):
    """``pagenum convert INPUT OUTPUT``: G+Smo XML <-> JSON Lines, by the file extensions."""
    from ..io.convert import convert
    from ..io.outputs import check_file

    check_file(output, force, inputs=[input], option="OUTPUT")
    print(convert(input, output))


def cmd_export(catalog, format, *, output, p, ident, force, quiet):
    """``pagenum export CATALOG FORMAT -o OUT`` (:func:`pagenum.io.exports.export`)."""
    from ..io.exports import export

    print(export(catalog, format, output, force=force, p=p, ident=ident, progress=not quiet))


def add_catalog(sub):
    c = sub.add_parser("catalog", help="write the catalog of cells (b, p_min..p) as JSON Lines")
    add_cell(c)
    c.add_argument("--p-min", type=POSITIVE, default=None, help="write all cells p-min..p (default: p only)")
    c.add_argument("-o", "--output", required=True, help="the catalog file to write (.jsonl)")
    add_workers(c)
    add_force(c, "catalog file")
    add_yes(c)
    add_pattern(c, "write only the PAGs valid for it (generator G under the pattern), with their ids in the full "
                   "cell; the header records it")
    add_stats(c)
    set_command(c, cmd_catalog)


def add_show(sub):
    c = sub.add_parser("show", help="print one PAG of a catalog file (and draw it)")
    c.add_argument("file", help="a catalog file (.jsonl) written by 'pagenum catalog' or 'pagenum convert'")
    c.add_argument("ident", metavar="id", type=POSITIVE, help="the PAG's id (its 1-based position in its cell)")
    c.add_argument("--p", type=POSITIVE, default=None, help="the cell, where the file holds several")
    c.add_argument("--png", default=None, help="write a drawing of the PAG beside its quad layout to this file")
    add_json(c, "the catalog record")
    add_force(c, "--png file")
    set_command(c, cmd_show)


def add_verify(sub):
    c = sub.add_parser("verify", help="check a catalog file completely (a .jsonl catalog or an authors' .xml)")
    c.add_argument("file", help="a catalog file (.jsonl) or an authors' G+Smo catalog (.xml)")
    set_command(c, cmd_verify)


def add_convert(sub):
    c = sub.add_parser("convert", help="authors' G+Smo XML <-> JSON Lines (by file extension)")
    c.add_argument("input", help="the file to read (.xml or .jsonl)")
    c.add_argument("output", metavar="OUTPUT", help="the file to write (.jsonl or .xml)")
    add_force(c, "OUTPUT file")
    set_command(c, cmd_convert)


def add_export(sub):
    from ..io.exports import FORMATS

    c = sub.add_parser("export", help="write the PAGs of a catalog as GraphML, GML, plantri planar_code or layout JSON")
    c.add_argument("catalog", metavar="CATALOG", help="a catalog file (.jsonl) or an authors' G+Smo catalog (.xml)")
    c.add_argument("format", metavar="FORMAT", choices=FORMATS,
                   help="graphml or gml (OUT is a folder, one file per PAG, readable by networkx and Gephi), "
                        "planar_code (one plantri binary file) or layout-json (one JSON file of quad-layout "
                        "coordinates)")
    c.add_argument("-o", "--output", metavar="OUT", required=True,
                   help="where to write: a folder for graphml and gml, a file for planar_code and layout-json")
    c.add_argument("--p", type=POSITIVE, default=None, help="only the cell p (default: every cell of the file)")
    c.add_argument("--id", dest="ident", metavar="ID", type=POSITIVE, default=None,
                   help="only the PAG with this id (its 1-based position in its cell; needs --p where the file "
                        "holds several cells)")
    add_force(c, "output (a folder is replaced as a whole)")
    set_command(c, cmd_export)


PARSERS = {"catalog": add_catalog, "show": add_show, "verify": add_verify, "convert": add_convert,
           "export": add_export}
