"""Command line: ``pagenum count | catalog | show | verify | convert | export | table | fewest | diagonals``.

Bad input (odd ``b``, ``b < 2``, ``p < 1``, a missing or damaged file, an
option out of range) gets a one-line message naming the problem and exit code
2, and no output file; outputs are checked before any work and never
overwritten without ``--force`` (:mod:`pagenum.cli_support`,
:mod:`pagenum.io.outputs`).
"""
from __future__ import annotations

import json
import os
import sys

from .cli_pattern import count_valid, parse_pattern, pattern_arg, valid_ids
from .commands import add_parsers
from .cli_support import TABLE_FORCE, add_workers, bounded_int, command_parser, run_cli
from .errors import UsageError
from .model.cells import check_cell

P_LIMIT = 14  # cells beyond this many patches are out of reach of a listing
LISTING_LIMIT = 1_000_000  # larger listings need --yes
FORMULA_LIMIT = 60.0  # seconds: a counting-formula run estimated longer needs --yes (a listing at the limit: ~67 s)
FORMULA_BAR = 2.0  # seconds: a formula run estimated longer shows a progress bar
RATE = {"G": 15_000, "T": 300}  # PAGs listed a second on one core, measured (bench/enumerate.py)
count_arg = bounded_int(0, what="a whole number")
positive = bounded_int(1, what="a whole number >= 1")


def _duration(seconds):
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    if seconds < 3 * 86400:
        return f"{seconds / 3600:.1f} h"
    if seconds < 3e7:
        return f"{seconds / 86400:.0f} days"
    return f"{seconds / 3.15e7:.2g} years"


def announce(cells, yes, what, method="G", workers=1, catalog=False):
    """The number of PAGs a listing of ``cells`` emits (the exact count, from
    :func:`pagenum.count`, before anything is listed); above
    :data:`LISTING_LIMIT` it refuses, with the estimated time (and size of a
    catalog file), unless ``yes``."""
    from . import count

    total = sum(count(b, p) for b, p in cells)
    if total > LISTING_LIMIT and not yes:
        eta = _duration(total / RATE[method] / max(1, min(workers, os.cpu_count() or 1)))
        disk = ""
        if catalog:
            size = sum(count(b, p) * (60 + 6 * b + 40 * p) for b, p in cells)
            disk = f", and the catalog file about {size / 1e9:.1f} GB" if size >= 1e8 else f", and about " \
                   f"{size / 1e6:.0f} MB"
        raise UsageError(f"{what} lists {total:,} PAGs (the exact count): about {eta} with generator {method} "
                         f"on {workers} worker{'s' if workers > 1 else ''}{disk}; add --yes to go ahead")
    return total


def formula_count(b, p, yes, quiet):
    """The count of ``(b, p)`` by the counting formula; a run estimated
    (:func:`pagenum.theory.counting.estimated_seconds`) above
    :data:`FORMULA_LIMIT` is refused with its estimate unless ``yes``, and
    one above :data:`FORMULA_BAR` shows a bar of the estimated share done."""
    from .theory.counting import count_cell, count_cell_with_progress, estimated_seconds

    check_cell(b, p)
    eta = estimated_seconds(b, p)
    if eta > FORMULA_LIMIT and not yes:
        raise UsageError(f"'pagenum count {b} {p}' takes about {_duration(eta)} with the counting formula on one core "
                         f"(estimated from b and p: bench/limits.py); add --yes to go ahead")
    if eta <= FORMULA_BAR:
        return count_cell(b, p)
    from tqdm import tqdm

    with tqdm(total=100, desc=f"formula b={b} p={p}, about {_duration(eta)}", unit="%", disable=quiet, leave=False,
              mininterval=0.5, bar_format="{desc}: {percentage:3.0f}%|{bar}| {elapsed}<{remaining}") as bar:
        return count_cell_with_progress(b, p, lambda f: bar.update(100 * f - bar.n))


def _cell(b, p):
    check_cell(b, p)
    if p > P_LIMIT:
        raise UsageError(f"p = {p} is too large to list (limit {P_LIMIT}); choose a smaller p")


def _progress(desc, disable, total=None):
    from tqdm import tqdm

    return tqdm(desc=desc, unit=" PAG", total=total, disable=disable, leave=False, mininterval=0.5)


METHOD_NAMES = {"formula": "the counting formula, no listing", "G": "generator G, every PAG listed",
                "T": "generator T, the paper's method, every PAG listed"}


def cmd_count(args):
    check_cell(args.b, args.p)
    if args.pattern is not None:
        return count_valid(args, _cell)
    if args.method == "formula":
        n = formula_count(args.b, args.p, args.yes, args.quiet)
    else:
        _cell(args.b, args.p)
        total = announce([(args.b, args.p)], args.yes, f"'pagenum count {args.b} {args.p} --method {args.method}'",
                         args.method, args.workers)
        if args.method == "T":
            from .generators.tree_gluing import count_tree

            n = count_tree(args.b, args.p)
        else:
            from .generators.parallel_listing import iter_codes_sharded

            with _progress(f"G b={args.b} p={args.p}", args.quiet, total) as bar:
                n = sum(1 for _ in iter_codes_sharded(args.b, args.p, args.workers, progress=bar.update))
    if args.json:
        print(json.dumps({"b": args.b, "p": args.p, "count": n, "method": args.method}))
        return
    print(f"PAGs with b = {args.b} boundary segments and p = {args.p} patches ({METHOD_NAMES[args.method]}):")
    print(n)


def cmd_catalog(args):
    from . import count
    from .generators.parallel_listing import iter_codes_sharded
    from .io.catalog import write_catalog
    from .io.outputs import check_file

    _cell(args.b, args.p)
    p_min = args.p_min if args.p_min is not None else args.p
    if not 1 <= p_min <= args.p:
        raise UsageError(f"--p-min {p_min} must lie in 1..{args.p}")
    pattern = parse_pattern(args)
    check_file(args.output, args.force)
    cell_list = [(args.b, p) for p in range(p_min, args.p + 1)]
    if pattern is None:
        total = announce(cell_list, args.yes, f"'pagenum catalog {args.b} {args.p}'", "G", args.workers, catalog=True)
    else:  # the valid-only listing: its bar runs over the full cells' positions
        total = sum(count(b, p) for b, p in cell_list)
    bar = _progress(f"catalog b={args.b}", args.quiet, total)

    def cells():
        for p in range(p_min, args.p + 1):
            bar.set_description(f"catalog b={args.b} p={p}")
            yield p, (iter_codes_sharded(args.b, p, args.workers, progress=bar.update) if pattern is None
                      else valid_ids(args.b, p, pattern, args.workers, bar.update))

    with bar:
        header = write_catalog(args.output, args.b, cells(), pattern=pattern)
    valid = f" valid for {pattern} (ids: positions in the full cells)" if pattern is not None else ""
    print(f"wrote {header['count']} PAGs{valid} ({', '.join(f'p={p}: {n}' for p, n in header['cells'].items())}) "
          f"to {args.output}")


def _find(path, p, ident):
    """The record ``(b|p|ident)`` of a catalog (streamed, checked up to it)."""
    from .io.catalog import iter_records, read_header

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


def cmd_show(args):
    from .io.catalog import pag_from_record

    if args.png:
        from .io.outputs import check_file

        check_file(args.png, args.force, inputs=[args.file], option="--png")
    rec = _find(args.file, args.p, args.id)
    pag = pag_from_record(rec)
    if args.json:
        print(json.dumps(rec))
    else:
        print(f"PAG ({rec['b']}|{rec['p']}|{rec['id']}) from {args.file}")
        print(pag.to_text())
        print(f"interior layout-vertex valences: {rec['interior_valences']}")
        print(f"patches at the corners (k, k+1): {rec['corner_patches']}")
        print(f"multi-edge: {rec['multi_edge']}  pinched patches: {rec['pinched'] or 'none'}  "
              f"orbit under boundary rotation: {rec['orbit']}")
    if args.png:
        from .io.draw import save_png

        save_png(pag, args.png, title=f"PAG ({rec['b']}|{rec['p']}|{rec['id']})")
        if not args.json:
            print(f"drawing written to {args.png}")


def cmd_verify(args):
    path = str(args.file)
    if path.lower().endswith(".xml"):
        from .io.gismo_xml import read_gismo_catalog

        cat = read_gismo_catalog(path)
        rows = sum(len(v) for v in cat.values())
        bad = sum(len(v) for v in cat.problems.values())
        print(f"{path}: a G+Smo catalog with {rows} rows in cells "
              + ", ".join(f"(b={b}, p={p}): {len(v)}" for (b, p), v in sorted(cat.items()))
              + f"; every row well formed, {bad} not planar PAG layouts")
        return
    from .io.catalog import iter_records, read_header

    header = read_header(path)
    n = sum(1 for _ in iter_records(path))
    print(f"{path}: a pagenum catalog of b = {header['b']}, {n} PAGs "
          f"({', '.join(f'p={p}: {k}' for p, k in header['cells'].items())}); digest, schema, order, codes "
          "and every derived field checked")


def cmd_convert(args):
    from .io.convert import convert
    from .io.outputs import check_file

    check_file(args.output, args.force, inputs=[args.input], option="OUTPUT")
    print(convert(args.input, args.output))


def cmd_export(args):
    from .io.exports import export

    print(export(args.catalog, args.format, args.output, force=args.force, p=args.p, ident=args.id,
                 progress=not args.quiet))


def cmd_table(args):
    from .tables.table_a3 import write_table

    for name in ("b_min", "b_max"):
        check_cell(getattr(args, name), 1)
    if args.b_min > args.b_max or args.p_min > args.p_max:
        raise UsageError("need --b-min <= --b-max and --p-min <= --p-max")
    announce([(b, p) for b in range(args.b_min, args.b_max + 1, 2) for p in range(args.p_min, args.p_max + 1)],
             args.yes, "'pagenum table'", "G", args.workers)
    for path in write_table(args.out_dir, b_range=range(args.b_min, args.b_max + 1, 2),
                            p_range=range(args.p_min, args.p_max + 1), t_limit=args.t_limit, t_p_max=args.t_p_max,
                            workers=args.workers, quiet=args.quiet, force=args.force):
        print(f"wrote {path}")


def cmd_fewest(args):
    from .tables.fewest_table import write_fewest_table

    check_cell(args.b_max, 1)
    print(f"wrote {write_fewest_table(args.out_dir, b_max=args.b_max, force=args.force, quiet=args.quiet)}")


def cmd_diagonals(args):
    from .tables.diagonals_table import write_diagonal_table

    kw = {} if args.n_max is None else {"n_max": args.n_max}
    out = write_diagonal_table(args.out_dir, workers=args.workers, quiet=args.quiet, force=args.force, **kw)
    for path in out if isinstance(out, (list, tuple)) else [out]:
        print(f"wrote {path}")


def _cell_args(c):
    c.add_argument("b", type=bounded_int(what="a whole number"), help="number of boundary segments (even, >= 2)")
    c.add_argument("p", type=bounded_int(what="a whole number"), help="number of patches (>= 1)")


def _workers(c):
    add_workers(c, "worker processes (default 1); the output is the same for every number")


def _force(c, what="output"):
    c.add_argument("--force", action="store_true", help=f"replace an existing {what} that pagtoolkit wrote (never "
                                                        "anything else)")


def _yes(c):
    c.add_argument("--yes", action="store_true",
                   help=f"go ahead with a listing of more than {LISTING_LIMIT:,} PAGs (refused otherwise, with an "
                        "estimate of its time)")


def build_parser():
    ap, sub = command_parser("pagenum", "Exact enumeration of patch adjacency graphs (PAGs).")

    c = sub.add_parser("count", help="number of PAGs of a cell (b, p); the count is the last line")
    _cell_args(c)
    c.add_argument("--method", choices=["formula", "G", "T"], default="formula",
                   help="formula (default: the exact count without listing, proofs/counting.md), or list every PAG "
                        "with generator G or with the paper's method T")
    _workers(c)
    c.add_argument("--yes", action="store_true",
                   help=f"go ahead with a listing of more than {LISTING_LIMIT:,} PAGs, or a formula run estimated "
                        f"above {FORMULA_LIMIT:.0f} s (refused otherwise, with the estimate)")
    c.add_argument("--json", action="store_true", help="print one JSON object instead")
    pattern_arg(c, "count only the PAGs valid for it")
    c.set_defaults(func=cmd_count)

    c = sub.add_parser("catalog", help="write the catalog of cells (b, p_min..p) as JSON Lines")
    _cell_args(c)
    c.add_argument("--p-min", type=positive, default=None, help="write all cells p-min..p (default: p only)")
    c.add_argument("-o", "--output", required=True, help="the catalog file to write (.jsonl)")
    _workers(c)
    _force(c, "catalog file")
    _yes(c)
    pattern_arg(c, "write only the PAGs valid for it, with their ids in the full cell; the header records it")
    c.set_defaults(func=cmd_catalog)

    c = sub.add_parser("show", help="print one PAG of a catalog file (and draw it)")
    c.add_argument("file", help="a catalog file (.jsonl) written by 'pagenum catalog' or 'pagenum convert'")
    c.add_argument("id", type=positive, help="the PAG's id (its 1-based position in its cell)")
    c.add_argument("--p", type=positive, default=None, help="the cell, where the file holds several")
    c.add_argument("--png", default=None, help="write a drawing of the PAG beside its quad layout to this file")
    c.add_argument("--json", action="store_true", help="print the catalog record as JSON instead")
    _force(c, "--png file")
    c.set_defaults(func=cmd_show)

    c = sub.add_parser("verify", help="check a catalog file completely (a .jsonl catalog or an authors' .xml)")
    c.add_argument("file", help="a catalog file (.jsonl) or an authors' G+Smo catalog (.xml)")
    c.set_defaults(func=cmd_verify)

    c = sub.add_parser("convert", help="authors' G+Smo XML <-> JSON Lines (by file extension)")
    c.add_argument("input", help="the file to read (.xml or .jsonl)")
    c.add_argument("output", metavar="OUTPUT", help="the file to write (.jsonl or .xml)")
    _force(c, "OUTPUT file")
    c.set_defaults(func=cmd_convert)

    from .io.exports import FORMATS

    c = sub.add_parser("export", help="write the PAGs of a catalog as GraphML, GML, plantri planar_code or layout JSON")
    c.add_argument("catalog", metavar="CATALOG", help="a catalog file (.jsonl) or an authors' G+Smo catalog (.xml)")
    c.add_argument("format", metavar="FORMAT", choices=FORMATS,
                   help="graphml or gml (OUT is a folder, one file per PAG, readable by networkx and Gephi), "
                        "planar_code (one plantri binary file) or layout-json (one JSON file of quad-layout "
                        "coordinates)")
    c.add_argument("-o", "--output", metavar="OUT", required=True,
                   help="where to write: a folder for graphml and gml, a file for planar_code and layout-json")
    c.add_argument("--p", type=positive, default=None, help="only the cell p (default: every cell of the file)")
    c.add_argument("--id", type=positive, default=None,
                   help="only the PAG with this id (its 1-based position in its cell; needs --p where the file "
                        "holds several cells)")
    _force(c, "output (a folder is replaced as a whole)")
    c.set_defaults(func=cmd_export)

    c = sub.add_parser("table", help="regenerate tables/table_a3.md and .csv (Table A.3, corrected)")
    c.add_argument("--b-min", type=bounded_int(2), default=2, help="smallest b (default 2)")
    c.add_argument("--b-max", type=bounded_int(2), default=12, help="largest b (default 12)")
    c.add_argument("--p-min", type=positive, default=1, help="smallest p (default 1)")
    c.add_argument("--p-max", type=bounded_int(1, P_LIMIT), default=9, help="largest p (default 9)")
    c.add_argument("--t-limit", type=count_arg, default=3000,
                   help="confirm a cell with generator T when it has at most this many PAGs (0: never; default 3000)")
    c.add_argument("--t-p-max", type=positive, default=8,
                   help="... and at most this many patches (default 8; 9 adds the p = 9 cells, about 3 more minutes)")
    _workers(c)
    c.add_argument("--out-dir", default="tables", help="folder of the tables (default tables)")
    c.add_argument("--force", action="store_true", help=TABLE_FORCE)
    _yes(c)
    c.set_defaults(func=cmd_table)

    c = sub.add_parser("fewest", help="regenerate tables/fewest_patches.md (least p per corner pattern)")
    c.add_argument("--b-max", type=bounded_int(2, 12), default=10, help="largest b (default 10)")
    c.add_argument("--out-dir", default="tables", help="folder of the tables (default tables)")
    c.add_argument("--force", action="store_true", help=TABLE_FORCE)
    c.set_defaults(func=cmd_fewest)

    c = sub.add_parser("diagonals", help="regenerate tables/diagonals.{md,csv} (closed forms along i = const)")
    c.add_argument("--n-max", type=bounded_int(2, 12), default=None, help="largest n = b/2 listed by generator G")
    _workers(c)
    c.add_argument("--out-dir", default="tables", help="folder of the tables (default tables)")
    c.add_argument("--force", action="store_true", help=TABLE_FORCE)
    c.set_defaults(func=cmd_diagonals)
    add_parsers(sub)  # random, counts, asymptotics, symmetry, definitions (pagenum.commands)
    return ap


def main(argv=None):
    return run_cli("pagenum", build_parser(), argv)


if __name__ == "__main__":
    sys.exit(main())
