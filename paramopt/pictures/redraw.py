"""The picture of a result folder, drawn again (what ``paramopt plot DIR`` runs).

``paramopt solve GEOMETRY -o DIR`` writes ``DIR/result.json`` and
``DIR/multipatch.xml``; :func:`redraw` reads them back and draws the layout
picture of :mod:`paramopt.pictures.plot` (by default to ``DIR/layout.png``):

* the multi-patch parameterization from ``multipatch.xml``
  (:func:`paramopt.io.gismo_multipatch.read_multipatch_xml`);
* the layout from ``result.json`` (read and checked against its schema by
  :func:`paramopt.io.result_json.read_result`): ``best`` (or, where nothing was
  certified regular, ``best_uncertified``), its PAG from the catalog record
  ``pag`` it carries;
* the certificate computed again from the control nets (``multipatch.xml``
  holds them exactly), so the title says what is proven about the file as it is.

The PAG and the XML must fit together: as many patches as the PAG has, and
every boundary side of the XML on the segment the PAG puts there.  A missing,
unreadable or damaged folder, or files that do not fit, end in one line: a
:class:`~paramopt.errors.ResultError` (folder, ``result.json``, the fit), a
:class:`~paramopt.errors.UsageError` (an option) or a
:class:`~paramopt.errors.GismoXMLError` (``multipatch.xml``).  The output is
checked before any work (:func:`pagenum.io.outputs.check_file`): an existing
file is replaced only with ``force``, and it is written atomically.
"""
from __future__ import annotations

import math
from pathlib import Path

from pagenum.errors import PagError
from pagenum.io.claims import scope
from pagenum.io.outputs import check_file

from ..errors import ResultError, UsageError
from ..io.result_json import read_result

PICTURE = "layout.png"


def chosen(res):
    """``(candidate, key)``: ``best``, else ``best_uncertified``."""
    for key in ("best", "best_uncertified"):
        if res.get(key) is not None:
            return res[key], key
    raise ResultError("result.json names no layout to draw (no 'best' and no 'best_uncertified')")


def chosen_pag(chosen, where):
    """The PAG of the chosen candidate, from its catalog record (checked: the
    record's code is the canonical code of its functions)."""
    from pagenum.io.catalog import pag_from_record

    rec = chosen["pag"]
    try:
        pag = pag_from_record(rec)
    except (PagError, KeyError, TypeError, ValueError) as exc:
        raise ResultError(f"{where}: the PAG {chosen['label']} cannot be rebuilt: {exc}") from None
    if list(pag.code) != rec["code"] or (pag.p, rec["id"]) != (chosen["p"], chosen["pag_id"]):
        raise ResultError(f"{where}: 'pag' does not fit: its code is not the canonical code of its I, E, N, W, S, "
                          "or it is not the candidate's (p, id)")
    return pag


def check_fit(pag, mp, xml_path):
    """The XML's patches and boundary sides are those of the PAG (patch ``j``
    is PAG vertex ``b+1+j``, its side ``s`` on segment ``nbr[j][s]``)."""
    if mp.n_patches != pag.p:
        raise ResultError(f"{xml_path}: {mp.n_patches} patches, but the PAG in result.json has {pag.p}; "
                         "the two files are not from one run")
    sides = sorted((j, s, k) for j, s, k in mp.boundary_sides)
    expected = sorted((j, s, v - 1) for j in range(pag.p) for s, v in enumerate(pag.nbr[j]) if v <= pag.b)
    if sides != expected:
        raise ResultError(f"{xml_path}: the boundary sides do not lie on the segments where the PAG in "
                         "result.json puts them; the two files are not from one run")


def redraw(folder, out=None, force=False, quantity="scaled", dpi=110) -> Path:
    """Draw the picture of the result folder ``folder`` to ``out`` (default
    ``folder/layout.png``); an existing ``out`` is replaced only with
    ``force``.  ``quantity``: ``"scaled"`` (the scaled Jacobian, default) or
    ``"det"`` (:func:`paramopt.pictures.plot.draw_jacobian`).  Returns the path."""
    from .plot import QUANTITIES

    folder = Path(folder)
    if not folder.is_dir():
        read_result(folder)  # the one message for a missing folder
    if quantity not in QUANTITIES:
        raise UsageError(f"quantity {quantity!r}: expected one of {', '.join(sorted(QUANTITIES))}")
    if not (isinstance(dpi, (int, float)) and math.isfinite(dpi) and 10 <= dpi <= 1000):
        raise UsageError(f"dpi {dpi!r}: expected a number from 10 to 1000")
    res_path, xml_path = folder / "result.json", folder / "multipatch.xml"
    with scope():  # the claim of check_file is let go if the folder turns out damaged
        target = check_file(folder / PICTURE if out is None else out, force, inputs=(res_path, xml_path),
                            option="-o" if out is not None else "output")
        res = read_result(folder)
        pick, key = chosen(res)
        pag = chosen_pag(pick, f"{res_path}: {key}")
        if not xml_path.is_file():
            raise ResultError(f"{folder}: no multipatch.xml (result.json names the layout {pick['label']}, "
                              "but its patches are not there)")
        from ..io.gismo_multipatch import read_multipatch_xml
        from .plot import save_layout_png

        mp = read_multipatch_xml(xml_path)
        check_fit(pag, mp, xml_path)
        certificate = mp.certify()
        name = res["geometry"] or folder.name
        title = (f"{name}: best PAG {pick['label']}" if key == "best" else
                 f"{name}: NOT certified regular ({pick['regularity']['status']}): {pick['label']}")
        save_layout_png(target, mp, pag=pag, certificate=certificate, title=title, dpi=dpi, quantity=quantity)
    return target
