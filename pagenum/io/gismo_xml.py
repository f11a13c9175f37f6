"""The authors' PAG catalogs in G+Smo ``gsFileData`` XML (``Top{b}.xml``).

Format: one ``<Matrix rows= cols= id=>`` per total vertex count ``v = b + p``
(ids ``0, 1, ...`` in increasing ``v``, empty cells omitted), one row per PAG:
``v b``, then one quadruple ``vertex side vertex side`` per PAG edge except the
implicit boundary-cycle edges, padded with ``-1`` to ``cols``.  Vertices are
0-based (``0..b-1`` boundary, ``b..v-1`` patches), sides are G+Smo
``boxSide`` numbers ``1 W, 2 E, 3 S, 4 N``; a boundary vertex always writes
side 3.  The authors write the ``b`` spokes ``k 3 P s`` for ``k = 0..b-1``
first, then the inner edges with ``v1 < v2`` sorted by ``(v1, v2)``; their
order between two edges joining the same two patches follows no side rule
(of 39 such ties, 10 have the first side ascending and 29 the second), we
write ties by ascending first side.

Mapping to :class:`~pagenum.model.pag.PAG`: boundary ``k0 -> k0 + 1``, patch
``b + k -> b + 1 + k``, sides ``3 S -> 0, 2 E -> 1, 4 N -> 2, 1 W -> 3``.

Orientation (checked from the data, all 20843 rows of Top2..Top10): read
this way (patch sides counter-clockwise S, E, N, W and boundary ``0..b-1``
counter-clockwise) every row is planar (Euler characteristic 2) and passes
:meth:`~pagenum.model.pag.PAG.layout_problem`.  Mirroring only the sides (S, W, N, E) or only the
boundary order (``k -> -k mod b``) leaves 0 of the 20713 rows with ``b >= 4``
planar (for ``b = 2`` the boundary rotation has no orientation, so all 130
rows are planar in every reading).  Mirroring both is planar too (the mirror
image), but it is not the authors' labelling: the paper's best PAG (8|6|25)
of puzzle piece 1 meets condition (2) for its corner groups only in the
direct reading.

Non-planar rows: a row that is well formed and consistent but fails
:meth:`~pagenum.model.pag.PAG.layout_problem` is kept (a PAG object) and listed in
``GismoCatalog.problems``; ``strict=True`` raises instead.  Malformed files
and rows always raise :class:`GismoFormatError`.
"""
from __future__ import annotations

import re

from ..errors import GismoFormatError, InvalidPAGError, PagError
from ..model.pag import BOUNDARY, PAG, SIDES
from .files import atomic_output
from .limits import MAX_INT_DIGITS, excerpt
from .xmldoc import check_document, parse_xml

TO_OURS = {3: 0, 2: 1, 4: 2, 1: 3}
"""Our side index (S, E, N, W = 0..3) of a G+Smo ``boxSide`` number."""
TO_GISMO = (3, 2, 4, 1)
"""G+Smo ``boxSide`` number of our sides S, E, N, W (0..3)."""
HEADER = '<?xml version="1.0" encoding="UTF-8"?>\n<!--This file was created by pagenum-->\n<xml>\n'


class GismoCatalog(dict):
    """``{(b, p): [PAG, ...]}`` in the file's row order (row ``r`` at index
    ``r - 1``).  ``matrix_ids[(b, p)]``: the Matrix id; ``problems[(b, p)]``:
    ``[(row, reason), ...]`` for rows that are not planar PAG layouts."""

    def __init__(self, path):
        super().__init__()
        self.path = str(path)
        self.matrix_ids = {}
        self.problems = {}


# ------------------------------------------------------------------- reading
def parse_row(values, b_expected=None, where=None):
    """One row (ints, padding included) to a PAG; ``where`` is a function
    ``reason -> GismoFormatError``."""
    err = where or (lambda reason: GismoFormatError("<row>", reason))
    if len(values) < 2:
        raise err(f"row has {len(values)} entries, needs at least 'v b'")
    v, b = values[0], values[1]
    p = v - b
    if b < 1 or p < 1:
        raise err(f"row starts 'v={v} b={b}': needs b >= 1 and p = v - b >= 1")
    if b_expected is not None and b != b_expected:
        raise err(f"row has b={b}, matrix has b={b_expected}")
    need = 2 + 2 * b + 8 * p
    if len(values) < need:
        raise err(f"row has {len(values)} entries, a row of (b={b}, p={p}) needs {need}")
    body, pad = values[2:need], values[need:]
    if any(x != -1 for x in pad):
        raise err(f"entries after position {need} must be padding -1, got {pad[:8]}")
    if -1 in body:
        raise err(f"padding -1 at entry {2 + body.index(-1) + 1}, inside the {need} data entries")
    I = [0] * b
    nbr = [[0] * 4 for _ in range(p)]
    mate = [[None] * 4 for _ in range(p)]

    def put(P, s, w, m, q):
        j = P - b - 1
        if mate[j][s] is not None:
            raise err(f"quadruple {q}: side {SIDES[s]} of patch {P - 1} (0-based) is given twice")
        nbr[j][s], mate[j][s] = w, m

    for q in range(len(body) // 4):
        a, sa, c, sc = body[4 * q:4 * q + 4]
        for x, s in ((a, sa), (c, sc)):
            if not 0 <= x < v:
                raise err(f"quadruple {q + 1}: vertex {x} outside 0..{v - 1}")
            if s not in TO_OURS:
                raise err(f"quadruple {q + 1}: side {s} is not 1..4")
        if a < b and c < b:
            raise err(f"quadruple {q + 1}: edge between boundary vertices {a} and {c}")
        if c < b:
            a, sa, c, sc = c, sc, a, sa
        if a < b:
            if sa != 3:
                raise err(f"quadruple {q + 1}: boundary vertex {a} uses side {sa}, not 3")
            if I[a]:
                raise err(f"quadruple {q + 1}: boundary vertex {a} has a second spoke")
            I[a] = c + 1
            put(c + 1, TO_OURS[sc], a + 1, BOUNDARY, q + 1)
        else:
            s1, s2 = TO_OURS[sa], TO_OURS[sc]
            put(a + 1, s1, c + 1, s2, q + 1)
            put(c + 1, s2, a + 1, s1, q + 1)
    free = [(b + j, SIDES[s]) for j in range(p) for s in range(4) if mate[j][s] is None]
    if free:
        raise err(f"patch sides (0-based patch, side) not in any quadruple: {free[:6]}")
    try:
        return PAG(b, p, tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate)))
    except InvalidPAGError as e:
        raise err(f"inconsistent: {e}") from None


SCHEMA = ("pagenum", "gismo-catalog")


def _integer(text, what, err):
    """``int(text)`` for an entry of a row or a Matrix attribute, at most
    :data:`MAX_INT_DIGITS` digits; ``err(reason)`` makes the error, quoting an excerpt."""
    t = text.strip()
    digits = t.lstrip("+-")
    if not digits.isdigit() or not digits.isascii() or len(t) - len(digits) > 1:
        raise err(f"{what} {excerpt(t)} is not an integer")
    if len(digits) > MAX_INT_DIGITS:
        raise err(f"{what} is an integer of {len(digits)} digits ({excerpt(t, 30)}); at most {MAX_INT_DIGITS} "
                  "are accepted")
    return int(t)


_PLAIN = re.compile(r"[\s0-9+-]*")  # a row the fast path may read (int() also takes '1_0' and other digits)


def _check_count(m, name, actual, what, merr):
    """The attribute ``name`` of the Matrix ``m`` states ``actual`` (its rows, a row's entries);
    compared as text, so that no integer of thousands of digits is converted."""
    text = m.get(name).strip()
    if text.isascii() and text.isdigit() and (text.lstrip("0") or "0") == str(actual):
        return
    digits = text.lstrip("0")
    if text.isascii() and text.isdigit() and len(digits) > MAX_INT_DIGITS:
        shown = f"an integer of {len(digits)} digits ({excerpt(text, 30)})"
    else:
        shown = excerpt(text, 30) + ("" if text.isascii() and text.isdigit() else ", not a whole number")
    raise merr(f"<Matrix {name}=...> is {shown}, but the matrix has {actual} {what}")


def _width(m, values, lineno, err, merr):
    """``cols`` of the Matrix ``m``, which must be the length of its first row ``values``: where it is
    not, the attribute is at fault if the row is whole (as long as its ``v b`` need), else the row."""
    text = m.get("cols").strip()
    v, b = values[:2] if len(values) >= 2 else (0, 0)
    if b < 1 or v <= b or len(values) >= 2 + 2 * b + 8 * (v - b):
        _check_count(m, "cols", len(values), f"entries in row 1 (line {lineno})", merr)
        return len(values)
    if text.isascii() and text.isdigit() and (text.lstrip("0") or "0") == str(len(values)):
        return len(values)
    raise err(f"has {len(values)} entries, the matrix declares cols={text if len(text) <= 20 else excerpt(text, 20)}")


def read_gismo_catalog(path, strict=False) -> GismoCatalog:
    """Read a ``Top{b}.xml`` file: ``{(b, p): [PAG, ...]}`` in row order (see
    :class:`GismoCatalog`).  The file is checked against
    ``pagenum/schemas/gismo-catalog.schema.json`` first; a malformed file or row
    raises :class:`GismoFormatError` naming the file, its line, the matrix and
    the row (a bad entry quoted, a ``rows``/``cols`` attribute that is not the matrix's
    shape); rows failing :meth:`~pagenum.model.pag.PAG.layout_problem` go to
    ``problems``, or raise when ``strict``."""
    root = parse_xml(path, GismoFormatError.plain)
    if root.tag != "xml":
        raise GismoFormatError(path, f"expected the root element <xml>, got <{root.tag}> (line {root.line})")
    check_document(root, SCHEMA, str(path), GismoFormatError.plain)
    out = GismoCatalog(path)
    for m in root.findall("Matrix"):
        mid = m.get("id")
        shown = mid if mid is None or len(mid) <= 20 else excerpt(mid, 20)  # the id as messages quote it

        def merr(reason, m=m, shown=shown):
            return GismoFormatError(path, reason, shown, line=m.line)
        raw = m.text.split("\n")
        numbered = [(m.text_line + i, ln) for i, ln in enumerate(raw) if ln.strip()]
        span = f" (lines {numbered[0][0]} to {numbered[-1][0]})" if numbered else ""
        _check_count(m, "rows", len(numbered), "rows" + span, merr)
        ncols = None
        cell = None
        pags = []
        for r, (lineno, line) in enumerate(numbered, 1):
            def err(reason, r=r, lineno=lineno):
                return GismoFormatError(path, reason, shown, r, line=lineno)
            tokens = line.split()
            values = None
            if _PLAIN.fullmatch(line) and max(map(len, tokens)) <= MAX_INT_DIGITS:
                try:  # the fast path; the slow one names the bad entry
                    values = list(map(int, tokens))
                except ValueError:
                    pass
            if values is None:
                values = [_integer(x, f"entry {k}", err) for k, x in enumerate(tokens, 1)]
            if ncols is None:  # the first row: the matrix's width
                ncols = _width(m, values, lineno, err, merr)
            if len(values) != ncols:
                raise err(f"has {len(values)} entries, the matrix declares cols={ncols}")
            if cell is None and len(values) >= 2:
                cell = (values[1], values[0] - values[1])
            if cell is not None and values[:2] != [cell[0] + cell[1], cell[0]]:
                raise err(f"row has v={values[0]} b={values[1]}, the matrix's first row has "
                          f"v={sum(cell)} b={cell[0]}")
            pag = parse_row(values, where=err)
            problem = pag.layout_problem()
            if problem:
                if strict:
                    raise err(problem)
                out.problems.setdefault(cell, []).append((r, problem))
            pags.append(pag)
        if cell is None:
            raise merr("empty Matrix")
        if cell in out:
            raise merr(f"second Matrix for (b={cell[0]}, p={cell[1]})")
        out[cell] = pags
        out.matrix_ids[cell] = mid
    return out


# ------------------------------------------------------------------- writing
def row_values(pag: PAG):
    """The authors' row of ``pag`` in its own labelling, without padding."""
    b = pag.b
    vals = [b + pag.p, b]
    for k in range(1, b + 1):
        P = pag.I[k - 1]
        s = pag.nbr[P - b - 1].index(k)
        vals += [k - 1, 3, P - 1, TO_GISMO[s]]
    inner = []
    for j in range(pag.p):
        P = b + 1 + j
        for s in range(4):
            w, m = pag.nbr[j][s], pag.mate[j][s]
            if w > b and (P, s) < (w, m):
                inner.append((P - 1, TO_GISMO[s], w - 1, TO_GISMO[m]))
    inner.sort(key=lambda e: (e[0], e[2], e[1]))
    for e in inner:
        vals += e
    return vals


def write_gismo_catalog(path, cells):
    """Write ``cells`` (``{(b, p): [PAG, ...]}``, one ``b``) as a ``Top{b}.xml``
    file: one Matrix per non-empty cell in increasing ``p``, ids ``0, 1, ...``.
    Atomic: a temporary file beside ``path``, then ``os.replace``."""
    bs = {b for b, _ in cells}
    if len(bs) > 1:
        raise PagError(f"one b per file (a Matrix per v = b + p), got b in {sorted(bs)}")
    parts = [HEADER]
    mid = 0
    for (b, p) in sorted(cells):
        pags = list(cells[(b, p)])
        if not pags:
            continue
        ncols = 2 + 2 * b + 8 * p
        lines = []
        for i, pag in enumerate(pags):
            if (pag.b, pag.p) != (b, p):
                raise PagError(f"cell ({b}, {p}) entry {i} is a PAG of ({pag.b}, {pag.p})")
            vals = row_values(pag)
            vals += [-1] * (ncols - len(vals))
            lines.append(" ".join(map(str, vals)) + " \n")
        parts.append(f' <Matrix rows="{len(lines)}" cols="{ncols}" id="{mid}">')
        parts += lines
        parts.append("</Matrix>\n")
        mid += 1
    parts.append("</xml>\n")
    with atomic_output(path) as fh:
        fh.write("".join(parts))
