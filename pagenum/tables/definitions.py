"""``tables/definitions.{md,csv}``: the counts under every reading of the definition.

Per cell of Table A.3: the paper's number, the authors' catalog rows and how
many distinct plane maps they are, and our counts as plane maps, without
multi-edges, without pinched patches, and as abstract graphs
(:mod:`pagenum.theory.variants`).  Below, why the authors' catalog misses PAGs:
the missing PAGs whose multigraph is that of a PAG in the catalog (the
de-duplication by edge lists of Appendix A.2 collapses them), listed pair by
pair, and the rest.  ``pagenum definitions``.  Where the paper's text or the
authors' catalogs are not there, their columns and the section computed from
them are kept from the existing table (:mod:`pagenum.tables.kept`).
"""
from __future__ import annotations

import os

from tqdm import tqdm

from ..generators.canonical_growth import iter_pags
from ..io.files import atomic_output, csv_text
from ..io.gismo_xml import read_gismo_catalog
from ..io.reconcile import reconcile
from ..shared import authors_catalog_path, paper_table_a3
from ..theory.variants import abstract_classes, pinched_at_corner, pinched_at_interior, variant_counts
from .kept import Kept, Needs

VARIANTS = ["plane", "plane_no_multi_edge", "plane_no_pinch", "plane_neither", "abstract", "abstract_no_multi_edge"]
COLUMNS = ["b", "p", "paper", "authors_rows", "authors_distinct"] + VARIANTS + ["variants_equal_to_paper"]
NEEDS = Needs(csv="definitions.csv", header=",".join(COLUMNS),
              columns={"paper": ["paper"], "authors": ["authors_rows", "authors_distinct"]},
              md="definitions.md", sections={"authors": ["## Why the authors' catalog misses PAGs"]})
"""The parts of the table that the paper's text and the authors' catalogs give."""
TITLES = {"plane": "plane maps (ours)", "plane_no_multi_edge": "no multi-edge",
          "plane_no_pinch": "no pinched patch", "plane_neither": "neither",
          "abstract": "abstract graphs", "abstract_no_multi_edge": "abstract, no multi-edge"}


def collapse(pags, row_to_id):
    """The authors' missing PAGs against the multigraph classes of the cell:
    ``{"pairs": [(missing id, [present ids with the same multigraph])],
    "unexplained": [missing ids whose class has no row], "both_present": classes
    with two or more present members}`` (ids are our 1-based catalog ids)."""
    present = {i for i in row_to_id if i is not None}
    out = {"pairs": [], "unexplained": [], "both_present": []}
    for members in abstract_classes(pags):
        ids = [m + 1 for m in members]
        here = [i for i in ids if i in present]
        if len(here) > 1:
            out["both_present"].append(here)
        for i in ids:
            if i not in present:
                (out["pairs"].append((i, here)) if here else out["unexplained"].append(i))
    left = [pags[i - 1] for i in out["unexplained"]]
    codes = {g.code for g in left}
    images = {h.code for g in left for j in range(g.b) for h in (g.relabel_boundary(j), g.mirrored().relabel_boundary(j))}
    out["closed_under_D_b"] = images == codes
    out["flags"] = {"multi-edge": sum(g.has_multi_edge for g in left), "interior pinch": sum(map(pinched_at_interior, left)),
                    "corner pinch": sum(map(pinched_at_corner, left))}
    return out


def definition_rows(b_range, p_range, quiet=True):
    paper = paper_table_a3()
    rows, collapses = [], {}
    catalogs = {b: read_gismo_catalog(path) if (path := authors_catalog_path(b)) else None for b in b_range}
    cells = [(b, p) for b in b_range for p in p_range]
    for b, p in tqdm(cells, desc="definitions", disable=quiet, leave=False):
        pags = list(iter_pags(b, p))
        row = variant_counts(b, p, pags)
        row["paper"] = paper.get((b, p), "")
        row["authors_rows"] = row["authors_distinct"] = ""
        if catalogs[b] is not None:
            rec = reconcile(catalogs[b].get((b, p), []), b, p, {g.code: k for k, g in enumerate(pags, 1)})
            row["authors_rows"], row["authors_distinct"] = rec.rows, rec.distinct
            if rec.missing:
                collapses[(b, p)] = (collapse(pags, rec.row_to_id), pags)
        rows.append(row)
    return equal_to_paper(rows), collapses


def equal_to_paper(rows):
    """Each row's ``variants_equal_to_paper``: the readings that give the paper's number (in place)."""
    for row in rows:
        equal = [v for v in VARIANTS if row["paper"] != "" and row[v] == row["paper"]]
        row["variants_equal_to_paper"] = "all" if len(equal) == len(VARIANTS) else " ".join(equal)
    return rows


def _functions(pag):
    return "\n".join(f"    {k} = {v}" for k, v in (("I", list(pag.I)), ("E", list(pag.E)), ("N", list(pag.N)),
                                                     ("W", list(pag.W)), ("S", list(pag.S)),
                                                     ("mates", ["".join(m) for m in pag.mate_letters])))


def to_markdown(rows, collapses, command):
    corrected = [r for r in rows if r["paper"] != "" and r["paper"] != r["plane"]]
    hits = [r for r in corrected if r["variants_equal_to_paper"]]  # never "all": plane differs
    out = ["# Table A.3 under every reading of the definition", "", f"Generated by `{command}`; do not edit by hand.",
           "", "The paper (§2.2) defines a PAG by (G1)–(G3) on a planar graph. We count *plane maps* with the "
           "boundary labels fixed. The other readings: forget the embedding (*abstract graphs*: the multigraph "
           "with boundary vertices 1..b labelled and patches unlabelled); forbid two patches to share two or "
           "more sides (*no multi-edge*, Fig. 3 of the paper has one); forbid a patch with two corners at one "
           "interior layout vertex (*no pinched patch*); or both (*neither*). `rows` are the authors' catalog "
           "rows (Top{b}.xml), `distinct` the plane maps among them. The last column names the readings that "
           "give the paper's number.", "",
           "| b | p | paper | rows | distinct | " + " | ".join(TITLES[v] for v in VARIANTS) + " | = paper |",
           "|---|---|---|---|---|" + "---|" * len(VARIANTS) + "---|"]
    for r in rows:
        if r["plane"] or r["paper"] not in ("", 0):
            bold = r in corrected
            cells = [str(r[c]) for c in COLUMNS]
            if bold:
                cells[2] = f"**{cells[2]}**"
            out.append("| " + " | ".join(cells) + " |")
    out += ["", f"The paper's number differs from the plane-map count in {len(corrected)} cells (bold). In "
            f"{len(hits)} of them some other reading gives the paper's number"
            + (": " + ", ".join(f"({r['b']}, {r['p']}) by {r['variants_equal_to_paper']}" for r in hits) if hits
               else "; the corrections hold whichever reading is taken") + ". "
            "Every reading counts a subset or a quotient of the plane maps, so none can exceed our count, while the "
            "paper's number exceeds it in "
            f"{sum(1 for r in corrected if r['paper'] > r['plane'])} of these cells.", ""]
    out += _collapse_section(collapses)
    return "\n".join(out) + "\n"


def _collapse_section(collapses):
    if not collapses:
        return ["## Why the authors' catalog misses PAGs", "",
                "The authors' catalogs were not found here (../shared or $PAG_SHARED), or they miss nothing."]
    n_pairs = sum(len(c["pairs"]) for c, _ in collapses.values())
    n_left = sum(len(c["unexplained"]) for c, _ in collapses.values())
    n_both = sum(len(c["both_present"]) for c, _ in collapses.values())
    closed = all(c["closed_under_D_b"] for c, _ in collapses.values())
    flags = {k: sum(c["flags"][k] for c, _ in collapses.values()) for k in ("multi-edge", "interior pinch", "corner pinch")}
    words = {"multi-edge": "a multi-edge", "interior pinch": "a patch pinched at an interior vertex",
             "corner pinch": "a patch with two corners at one domain corner"}
    out = ["## Why the authors' catalog misses PAGs", "",
           "Appendix A.2 removes duplicates by \"assigning a unique numbering to the inner vertices and comparing "
           "edge lists\": an edge list does not record the rotation at a patch, so two different plane maps with "
           f"the same multigraph can be taken for one. Of the {n_pairs + n_left} PAGs missing from the catalogs, "
           f"**{n_pairs}** have the multigraph of a PAG that is in the catalog: they collapsed onto it. The "
           f"other {n_left} have a multigraph of which the catalog has no PAG at all, so the de-duplication cannot "
           "have removed them: they were not generated. Per cell they are "
           + ("" if closed else "not ") + "closed under rotation and reflection of the labels; "
           + ", ".join(f"{v} have {words[k]}" for k, v in flags.items())
           + "; what the authors' generator does differently is not visible in the data. The numbering is not "
           f"canonical either: {n_both} multigraph classes have two or more "
           "different plane maps in the catalog (not collapsed), besides the duplicates of Table A.3.", "",
           "| b | p | missing | collapsed onto a row's PAG | no row with that multigraph | classes with ≥ 2 "
           "maps present |", "|---|---|---|---|---|---|"]
    for (b, p), (c, _) in sorted(collapses.items()):
        out.append(f"| {b} | {p} | {len(c['pairs']) + len(c['unexplained'])} | {len(c['pairs'])} | "
                   f"{len(c['unexplained'])} | {len(c['both_present'])} |")
    out += ["", "The pairs, as our catalog ids (`missing → present`; ids as in `pagenum catalog`):", ""]
    for (b, p), (c, _) in sorted(collapses.items()):
        pairs = ", ".join(f"{m}→{'/'.join(map(str, h))}" for m, h in c["pairs"])
        out.append(f"* ({b}, {p}): {pairs}" + (f"; no row: {', '.join(map(str, c['unexplained']))}"
                                                if c["unexplained"] else ""))
    (b, p), (c, pags) = min(collapses.items())
    m, here = c["pairs"][0]
    out += ["", f"First pair: our ({b}|{p}|{m}) is missing, our ({b}|{p}|{here[0]}) is in the catalog; their "
            "multigraphs are the same, their rotation systems are not:", "",
            f"  ({b}|{p}|{m}):", _functions(pags[m - 1]), "", f"  ({b}|{p}|{here[0]}):", _functions(pags[here[0] - 1])]
    return out


def write_definitions_table(out_dir, b_max: int = 12, p_max: int = 9, quiet: bool = True, report=print):
    """Write ``definitions.md`` and ``definitions.csv`` into ``out_dir``; ``report``
    gets the line saying what was kept where an input is not there."""
    b_range, p_range = range(2, b_max + 1, 2), range(1, p_max + 1)
    command = f"pagenum definitions --b-max {b_max} --p-max {p_max}"
    kept = Kept(out_dir, NEEDS, command, [(b, p) for b in b_range for p in p_range])
    rows, collapses = definition_rows(b_range, p_range, quiet)
    equal_to_paper(kept.fill(rows))
    os.makedirs(out_dir, exist_ok=True)
    paths = [os.path.join(out_dir, "definitions.md"), os.path.join(out_dir, "definitions.csv")]
    csv_rows = [{c: r[c] for c in COLUMNS} for r in rows]
    md = kept.splice_md(to_markdown(rows, collapses, command))
    for path, text in zip(paths, (md, csv_text(csv_rows, COLUMNS))):
        with atomic_output(path) as fh:
            fh.write(text)
    if kept.note() and report:
        report(kept.note())
    return paths
