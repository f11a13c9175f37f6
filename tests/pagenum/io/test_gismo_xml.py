"""The authors' G+Smo XML catalogs: reading, writing, orientation, reconciliation."""
import os
import xml.etree.ElementTree as ET

import pytest

from pagenum.model.canonical import canonical_code
from pagenum.generators.canonical_growth import iter_codes, iter_pags
from pagenum.errors import GismoFormatError
from pagenum.io.gismo_xml import parse_row, read_gismo_catalog, row_values, write_gismo_catalog
from pagenum.model.pag import PAG
from pagenum.errors import InvalidPAGError
from pagenum.io.reconcile import AuthorsIndex, reconcile

SMALL = (  # one authors' Matrix for (b, p) = (4, 1) and one for (4, 5)
    '<?xml version="1.0" encoding="UTF-8"?>\n<xml>\n'
    ' <Matrix rows="1" cols="18" id="0">5 4 0 3 4 4 1 3 4 1 2 3 4 3 3 3 4 2 \n</Matrix>\n'
    ' <Matrix rows="1" cols="50" id="1">9 4 0 3 4 3 1 3 5 3 2 3 6 3 3 3 7 2 4 2 5 1 4 1 7 4 '
    '4 4 8 2 5 2 6 1 5 4 8 4 6 2 7 3 6 4 8 1 7 1 8 3 \n</Matrix>\n</xml>\n'
)
ROW45 = [int(x) for x in SMALL.split('id="1">')[1].split("\n")[0].split()]


@pytest.fixture(scope="module")
def authors(reference_catalogs):
    """{b: GismoCatalog} for b = 2, 4, 6, 8."""
    return {b: read_gismo_catalog(reference_catalogs / f"Top{b}.xml") for b in (2, 4, 6, 8)}


def write(tmp_path, text, name="cat.xml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def same_map(a, c):
    """Independent isomorphism test fixing the boundary labels: the patch map
    and side rotation are forced from segment 1 outward."""
    if (a.b, a.p) != (c.b, c.p):
        return False
    b = a.b
    pa, pc = a.I[0], c.I[0]
    f = {pa: (pc, (c.nbr[pc - b - 1].index(1) - a.nbr[pa - b - 1].index(1)) % 4)}
    todo = [pa]
    while todo:
        P = todo.pop()
        Q, rot = f[P]
        for s in range(4):
            v, m = a.nbr[P - b - 1][s], a.mate[P - b - 1][s]
            w, n = c.nbr[Q - b - 1][(s + rot) % 4], c.mate[Q - b - 1][(s + rot) % 4]
            if v <= b:
                if w != v:
                    return False
                continue
            if w <= b:
                return False
            if v not in f:
                f[v] = (w, (n - m) % 4)
                todo.append(v)
            if f[v] != (w, (n - m) % 4):
                return False
    return len(f) == a.p and len({q for q, _ in f.values()}) == a.p


# ---------------------------------------------------------------- reading
def test_small_file(tmp_path):
    cat = read_gismo_catalog(write(tmp_path, SMALL))
    assert sorted(cat) == [(4, 1), (4, 5)]
    assert cat.matrix_ids == {(4, 1): "0", (4, 5): "1"}
    (one,) = cat[(4, 1)]
    # boundary k0 -> k0 + 1, patch 4 -> 5, sides 3 S, 2 E, 4 N, 1 W
    assert one.I == (5, 5, 5, 5)
    assert one.nbr == ((3, 4, 1, 2),)  # segments 1..4 meet N, W, S, E: counter-clockwise
    assert cat.problems == {}


def test_direct_orientation_is_planar(authors):
    rows = [pag for cat in authors.values() for cell in cat.values() for pag in cell]
    assert len(rows) == 130 + 672 + 1958 + 5019
    assert all(pag.darts.euler_characteristic == 2 for pag in rows)
    assert all(not cat.problems for cat in authors.values())


@pytest.mark.parametrize("mirror", ["sides", "boundary"])
def test_mirrored_readings_are_not_planar(authors, mirror):
    cat = authors[6]
    for row_pag in cat[(6, 5)] + cat[(6, 6)]:
        vals = row_values(row_pag)
        b = vals[1]
        for i in range(2, len(vals), 2):
            if mirror == "sides" and vals[i] >= b:
                vals[i + 1] = {1: 2, 2: 1}.get(vals[i + 1], vals[i + 1])
            if mirror == "boundary" and vals[i] < b:
                vals[i] = (b - vals[i]) % b
        assert parse_row(vals).darts.euler_characteristic != 2


def test_truncated_catalog_raises(reference_catalogs, tmp_path):
    text = (reference_catalogs / "Top6.xml").read_text()
    path = write(tmp_path, text[: len(text) // 2], "Top6.xml")
    with pytest.raises(GismoFormatError, match="Top6.xml.*not well-formed XML"):
        read_gismo_catalog(path)


def test_missing_file(tmp_path):
    with pytest.raises(GismoFormatError, match="cannot read"):
        read_gismo_catalog(tmp_path / "nope.xml")


def test_truncated_rows_inside_matrix(tmp_path):
    text = SMALL.replace("7 1 8 3 \n", "7 1 \n")
    with pytest.raises(GismoFormatError, match=r"Matrix id=1, row 1: has 48 entries.*cols=50"):
        read_gismo_catalog(write(tmp_path, text))


def test_row_count_mismatch(tmp_path):
    text = SMALL.replace('rows="1" cols="50"', 'rows="2" cols="50"')
    with pytest.raises(GismoFormatError, match=r"cat.xml:5, Matrix id=1: <Matrix rows=...> is '2', but the matrix "
                                               r"has 1 rows \(lines 5 to 5\)"):
        read_gismo_catalog(write(tmp_path, text))


def test_row_vertex_count_mismatch(tmp_path):
    row2 = "5 4 0 3 4 4 1 3 4 1 2 3 4 3 3 3 4 2 " + "-1 " * 32
    text = SMALL.replace('rows="1" cols="50"', 'rows="2" cols="50"').replace(
        "7 1 8 3 \n", "7 1 8 3 \n" + row2 + "\n")
    with pytest.raises(GismoFormatError, match=r"id=1, row 2: row has v=5 b=4.*v=9 b=4"):
        read_gismo_catalog(write(tmp_path, text))


def test_padding(tmp_path):
    padded = SMALL.replace('cols="18"', 'cols="22"').replace("4 3 3 3 4 2 \n", "4 3 3 3 4 2 -1 -1 -1 -1 \n")
    assert len(read_gismo_catalog(write(tmp_path, padded))[(4, 1)]) == 1
    bad = SMALL.replace('cols="18"', 'cols="22"').replace("4 3 3 3 4 2 \n", "4 3 3 3 4 2 -1 -1 7 -1 \n")
    with pytest.raises(GismoFormatError, match=r"id=0, row 1: .*padding -1"):
        read_gismo_catalog(write(tmp_path, bad, "bad.xml"))
    inside = ROW45[:-1] + [-1]
    with pytest.raises(GismoFormatError, match="padding -1 at entry 50"):
        parse_row(inside)


def _set(pos, value):
    def change(vals):
        vals[pos] = value
    return change


# ROW45 = 9 4 | 0 3 4 3 | 1 3 5 3 | 2 3 6 3 | 3 3 7 2 | 4 2 5 1 | ...; quadruple q at 2 + 4 q
@pytest.mark.parametrize("change, message", [
    (_set(2 + 4 * 4 + 1, 3), r"quadruple 5: side S of patch 4 \(0-based\) is given twice"),
    (_set(3, 1), "quadruple 1: boundary vertex 0 uses side 1, not 3"),
    (_set(4, 9), "quadruple 1: vertex 9 outside 0..8"),
    (_set(5, 5), "quadruple 1: side 5 is not 1..4"),
    (_set(4, 1), "quadruple 1: edge between boundary vertices 0 and 1"),
    (_set(2 + 4, 0), "quadruple 2: boundary vertex 0 has a second spoke"),
    (_set(1, 9), r"needs b >= 1 and p = v - b >= 1"),
])
def test_inconsistent_rows(change, message):
    vals = list(ROW45)
    change(vals)
    with pytest.raises(GismoFormatError, match=message):
        parse_row(vals)


def test_inconsistent_row_in_file_names_location(tmp_path):
    text = SMALL.replace("4 2 5 1 4 1 7 4", "4 2 5 1 4 2 7 4")
    with pytest.raises(GismoFormatError, match=r"cat.xml:5, Matrix id=1, row 1: .*side E of patch 4"):
        read_gismo_catalog(write(tmp_path, text))
    assert issubclass(GismoFormatError, InvalidPAGError) and issubclass(GismoFormatError, ValueError)


def test_nonplanar_row_is_reported_not_fatal(tmp_path):
    mirrored = list(ROW45)  # swap W and E on every patch: a consistent but toroidal row
    for i in range(2, len(mirrored), 2):
        if mirrored[i] >= 4:
            mirrored[i + 1] = {1: 2, 2: 1}.get(mirrored[i + 1], mirrored[i + 1])
    good = " ".join(map(str, ROW45))
    text = SMALL.replace('rows="1" cols="50"', 'rows="2" cols="50"').replace(
        good + " \n", good + " \n" + " ".join(map(str, mirrored)) + " \n")
    path = write(tmp_path, text)
    cat = read_gismo_catalog(path)
    assert len(cat[(4, 5)]) == 2
    assert [r for r, _ in cat.problems[(4, 5)]] == [2]
    assert "Euler characteristic" in cat.problems[(4, 5)][0][1]
    with pytest.raises(GismoFormatError, match=r"id=1, row 2: not planar"):
        read_gismo_catalog(path, strict=True)
    rec = reconcile(cat[(4, 5)], 4, 5)
    assert rec.row_to_id == (1, None) and [r for r, _ in rec.invalid] == [2]


def test_layout_problem_disconnected():
    # two patches glued to themselves; the second is not reached from I(1)
    pag = PAG(2, 2, (3, 3), ((1, 3, 2, 3), (4, 4, 4, 4)), ((-1, 3, -1, 1), (2, 3, 0, 1)))
    assert "not connected" in pag.layout_problem()


# --------------------------------------------------------------- writing
@pytest.mark.parametrize("b, ps", [(2, (6, 7, 8)), (4, (1, 5, 6, 7)), (6, range(1, 8)), (8, (3, 4, 5))])
def test_round_trip_ours(tmp_path, b, ps):
    cells = {(b, p): list(iter_pags(b, p)) for p in ps}
    path = tmp_path / f"Top{b}.xml"
    write_gismo_catalog(path, cells)
    back = read_gismo_catalog(path)
    nonempty = sorted(c for c in cells if cells[c])
    assert sorted(back) == nonempty
    assert [back.matrix_ids[c] for c in nonempty] == [str(i) for i in range(len(nonempty))]
    for cell, pags in cells.items():
        if pags:
            assert [canonical_code(q) for q in back[cell]] == [canonical_code(q) for q in pags]
            assert [q.nbr for q in back[cell]] == [q.nbr for q in pags]  # same labelling too
    root = ET.parse(path).getroot()
    for m in root.findall("Matrix"):
        first = [int(x) for x in m.text.split("\n")[0].split()]
        b_, p_ = first[1], first[0] - first[1]
        assert int(m.get("cols")) == 2 + 2 * b_ + 8 * p_ == len(first)
    assert path.read_text().startswith('<?xml version="1.0" encoding="UTF-8"?>\n<!--')


@pytest.mark.slow
def test_round_trip_authors_rows(authors, tmp_path):
    cat = authors[6]
    path = tmp_path / "Top6.xml"
    write_gismo_catalog(path, cat)
    back = read_gismo_catalog(path)
    for cell, pags in cat.items():
        assert [q.code for q in back[cell]] == [q.code for q in pags]


def test_writer_reproduces_authors_rows(reference_catalogs, authors):
    """Byte for byte except the order of two edges joining the same patches."""
    root = ET.parse(reference_catalogs / "Top8.xml").getroot()
    same = ties = 0
    for m in root.findall("Matrix"):
        for line in m.text.strip().split("\n"):
            vals = [int(x) for x in line.split()]
            ours = row_values(parse_row(vals))
            if ours == vals:
                same += 1
            else:
                quads = lambda r: sorted(zip(*[iter(r[2:])] * 4))  # noqa: E731
                assert quads(ours) == quads(vals)
                ties += 1
    assert same + ties == 5019 and ties < 20


def test_write_is_atomic(tmp_path):
    path = tmp_path / "Top4.xml"
    path.write_text("old")
    bad = {(4, 5): list(iter_pags(4, 5)) + list(iter_pags(4, 1))}
    with pytest.raises(ValueError, match=r"cell \(4, 5\) entry 1 is a PAG of \(4, 1\)"):
        write_gismo_catalog(path, bad)
    with pytest.raises(ValueError, match="one b per file"):
        write_gismo_catalog(path, {(4, 1): list(iter_pags(4, 1)), (6, 2): list(iter_pags(6, 2))})
    assert path.read_text() == "old"
    assert os.listdir(tmp_path) == ["Top4.xml"]


# ---------------------------------------------------------- reconciliation
@pytest.mark.slow
def test_every_row_maps_b_le_8(authors):
    for b, cat in authors.items():
        for p in range(1, 10):
            rows = cat.get((b, p), [])
            ours = len(list(iter_codes(b, p)))
            rec = reconcile(rows, b, p)
            assert rec.invalid == () and rec.unmatched == (), (b, p)
            assert all(i is not None for i in rec.row_to_id)
            assert rec.distinct + len(rec.duplicates) == rec.rows == len(rows)
            assert rec.distinct + len(rec.missing) == ours == rec.ours
            for r, first in rec.duplicates:
                assert first < r and rec.row_to_id[r - 1] == rec.row_to_id[first - 1]
                assert same_map(rows[r - 1], rows[first - 1])
            codes = list(iter_codes(b, p))
            for r, i in enumerate(rec.row_to_id, 1):
                assert codes[i - 1] == canonical_code(rows[r - 1])
            hit = set(rec.row_to_id)
            assert set(rec.missing) == set(range(1, ours + 1)) - hit


@pytest.mark.parametrize("b, p, rows, distinct, duplicates, missing", [
    (2, 6, 5, 1, 4, 0), (2, 9, 99, 21, 78, 31), (4, 7, 39, 18, 21, 0), (4, 9, 511, 176, 335, 59),
    (6, 6, 20, 20, 0, 0), (6, 8, 382, 240, 142, 0), (6, 9, 1476, 787, 689, 63),
    (8, 8, 825, 810, 15, 0), pytest.param(8, 9, 3792, 2808, 984, 0, marks=pytest.mark.slow),
])
def test_reconcile_counts(authors, b, p, rows, distinct, duplicates, missing):
    rec = reconcile(authors[b][(b, p)], b, p)
    assert (rec.rows, rec.distinct, len(rec.duplicates), len(rec.missing)) == (
        rows, distinct, duplicates, missing)


def test_authors_index(authors):
    index = AuthorsIndex({cell: rows for cat in authors.values() for cell, rows in cat.items()})
    assert index.our_id(8, 8, 179) == index.our_id(8, 8, 34) is not None
    rows = index.authors_rows(authors[8][(8, 8)][178])
    assert 34 in rows and 179 in rows
    assert index.cell(6, 9).missing[0] == 3
    missing = next(q for i, q in enumerate(iter_pags(6, 9), 1) if i == 3)
    assert index.authors_rows(missing) == []
    assert not any(same_map(missing, q) for q in authors[6][(6, 9)])
    with pytest.raises(IndexError):
        index.our_id(6, 9, 1477)


def test_same_map_is_not_trivial(authors):
    rows = authors[6][(6, 6)]
    assert same_map(rows[0], rows[0]) and not same_map(rows[0], rows[1])
    a = rows[0]
    rotated = PAG(a.b, a.p, a.I, tuple(r[1:] + r[:1] for r in a.nbr),
                  tuple(tuple((m - 1) % 4 if m >= 0 else m for m in r[1:] + r[:1]) for r in a.mate))
    assert same_map(a, rotated) and canonical_code(a) == canonical_code(rotated)


def test_orientation_evidence_puzzle_piece(authors, shared_dir):
    """The paper's best PAG (8|6|25) for puzzle piece 1 meets condition (2)
    in the direct reading only, not in the mirror image (both mirrored)."""
    import json

    geo = json.loads((shared_dir / "geometries" / "puzzle_piece_1.json").read_text())
    assert geo["paper_result"]["best_pag"] == "(8|6|25)"
    nonconvex = [i < g - 1 for g in geo["corner_groups"] for i in range(g)]
    vals = row_values(authors[8][(8, 6)][24])
    b = vals[1]
    for i in range(2, len(vals), 2):
        if vals[i] < b:
            vals[i] = (b - vals[i]) % b
        else:
            vals[i + 1] = {1: 2, 2: 1}.get(vals[i + 1], vals[i + 1])
    mirror = parse_row(vals)
    assert mirror.darts.euler_characteristic == 2
    assert authors[8][(8, 6)][24].is_valid_for(nonconvex) and not mirror.is_valid_for(nonconvex)


# ------------------------------------------------- rows/cols attributes and bad entries (pagenum verify)
def verify_refuses(path):
    """``pagenum verify path``: exit 2 and the one line of stderr."""
    from pagenum.cli import main
    from tests.helpers import run_main

    code, out, err = run_main(main, ["verify", str(path)])
    assert code == 2, (code, out, err[-300:])
    (line,) = err.strip().splitlines()
    assert "Traceback" not in err and len(line.replace(str(path), "")) <= 200, line
    return line


@pytest.mark.parametrize("attrs, words", [
    ('rows="' + "9" * 5000 + '" cols="18"', ["<Matrix rows=...>", "5000 digits", "has 1 rows (lines 3 to 3)"]),
    ('rows="1000000000" cols="18"', ["<Matrix rows=...> is '1000000000'", "has 1 rows"]),
    ('rows="0" cols="18"', ["<Matrix rows=...> is '0'", "has 1 rows"]),
    ('rows="one" cols="18"', ["'one', not a whole number", "has 1 rows"]),
    ('rows="1" cols="100000000000"', ["<Matrix cols=...> is '100000000000'", "18 entries in row 1 (line 3)"]),
    ('rows="1" cols="' + "7" * 5000 + '"', ["<Matrix cols=...>", "5000 digits", "18 entries in row 1"]),
    ('rows="1" cols="19"', ["<Matrix cols=...> is '19'", "18 entries"]),
])
def test_rows_and_cols_must_be_the_matrix_shape(tmp_path, attrs, words):
    text = SMALL.replace('rows="1" cols="18"', attrs)
    line = verify_refuses(write(tmp_path, text))
    assert "cat.xml:3, Matrix id=0: " in line, line  # the file, the Matrix's line (SMALL's line 3), the matrix
    assert all(w in line for w in words), (words, line)


def test_leading_zeros_in_rows_and_cols_still_read(tmp_path):
    cat = read_gismo_catalog(write(tmp_path, SMALL.replace('rows="1" cols="18"', 'rows=" 01" cols="018"')))
    assert len(cat[(4, 1)]) == 1


@pytest.mark.parametrize("token", ["3x", "1_0", "\u0663", "4.0", "--3", "9" * 41])
def test_a_bad_entry_is_quoted_with_its_row(tmp_path, token):
    """int() alone would take '1_0' and the Arabic-Indic digit three: the row reader must not."""
    text = SMALL.replace("4 1 7 4 4 4 8 2", f"4 1 7 {token} 4 4 8 2")
    line = verify_refuses(write(tmp_path, text))
    assert "cat.xml:5, Matrix id=1, row 1: entry 26 " in line, line  # ROW45[25]: the 4th of '4 1 7 4' (quadruple 6)
    assert repr(token)[:12].rstrip("'") in line or "41 digits" in line, line


def test_one_bad_token_in_top10_names_token_row_and_line(reference_catalogs, tmp_path):
    lines = (reference_catalogs / "Top10.xml").read_text().split("\n")
    assert lines[192].startswith(' <Matrix rows="330" cols="70" id="2">')  # line 193: its row 1
    tokens = lines[300].split()  # line 301: row 109 of that matrix
    tokens[7] = "3x"
    lines[300] = " ".join(tokens)
    line = verify_refuses(write(tmp_path, "\n".join(lines), "Top10.xml"))
    assert line.endswith("Top10.xml:301, Matrix id=2, row 109: entry 8 '3x' is not an integer"), line
