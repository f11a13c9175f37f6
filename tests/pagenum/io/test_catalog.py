"""JSON Lines catalogs: round trip, refusal of damaged files, atomic writes,
stable ids."""
import hashlib
import json

import pytest

from pagenum import canonical_code, iter_codes, iter_pags
from pagenum.errors import CatalogError, PagWarning
from pagenum.generators.parallel_listing import iter_codes_sharded
from pagenum.io.catalog import pag_from_record, read_catalog, record, record_text, write_catalog, write_records
from pagenum.model.pag import PAG
from pagenum.model.darts import quad_layout


def _write(tmp_path, b, ps, name="cat.jsonl"):
    path = tmp_path / name
    write_catalog(path, b, ((p, iter_codes(b, p)) for p in ps))
    return path


def test_round_trip(tmp_path):
    path = _write(tmp_path, 6, range(2, 7))
    recs = read_catalog(path, verify_codes=True)
    assert len(recs) == sum(1 for p in range(2, 7) for _ in iter_codes(6, p))
    for rec, pag in zip(recs, (x for p in range(2, 7) for x in iter_pags(6, p))):
        back = pag_from_record(rec)
        assert back == pag and canonical_code(back) == tuple(rec["code"])
        assert rec["E"] == list(pag.E) and rec["mates"] == ["".join(m) for m in pag.mate_letters]


def test_ids_are_positions_in_code_order(tmp_path):
    recs = read_catalog(_write(tmp_path, 8, [5]))
    assert [r["id"] for r in recs] == list(range(1, len(recs) + 1))
    assert [r["code"] for r in recs] == sorted(r["code"] for r in recs)


def test_record_fields_agree_with_euler(tmp_path):
    for rec in read_catalog(_write(tmp_path, 8, [6])):
        b, p = rec["b"], rec["p"]
        assert len(rec["interior_valences"]) == p - b // 2 + 1
        assert all(v >= 3 for v in rec["interior_valences"])
        # angle count: every patch has four corners
        assert sum(rec["interior_valences"]) + sum(rec["corner_patches"]) == 4 * p


def test_multi_edge_and_pinched_flags_independently():
    import networkx as nx

    pags = list(iter_pags(2, 8)) + list(iter_pags(2, 7))
    for pag in pags:
        dm = pag.darts
        g = nx.MultiGraph()
        for d in range(dm.n_darts):
            u, v = dm.vert[d], dm.head(d)
            if u < v and u > pag.b:
                g.add_edge(u, v)
        multi = any(g.number_of_edges(u, v) > 1 for u, v in set(g.edges()))
        assert pag.has_multi_edge == multi
        # pinched: a patch visits one face at two of its corners
        pinched = {dm.vert[d] for f in dm.faces for d in f
                   if dm.vert[d] > pag.b and sum(dm.vert[e] == dm.vert[d] for e in f) > 1}
        assert {pag.b + 1 + j for j in quad_layout(pag).pinched_patches()} == pinched
    assert any(pag.has_multi_edge for pag in pags)
    assert any(quad_layout(pag).pinched_patches() for pag in pags)


def test_truncated_file_is_refused(tmp_path):
    path = _write(tmp_path, 6, [6])
    lines = path.read_bytes().splitlines(keepends=True)
    path.write_bytes(b"".join(lines[:-3]))
    with pytest.raises(CatalogError, match="truncated"):
        read_catalog(path)


def test_altered_file_is_refused(tmp_path):
    path = _write(tmp_path, 6, [6])
    text = path.read_text().replace('"orbit":6', '"orbit":5', 1)
    path.write_text(text)
    with pytest.raises(CatalogError, match="altered"):
        read_catalog(path)


def test_not_a_catalog(tmp_path):
    path = tmp_path / "x.jsonl"
    path.write_text('{"hello": 1}\n')
    with pytest.raises(CatalogError, match="not a pagenum catalog"):
        read_catalog(path)


def test_failed_write_leaves_nothing(tmp_path):
    def cells():
        yield 6, iter_codes(6, 6)
        raise KeyboardInterrupt

    path = tmp_path / "broken.jsonl"
    with pytest.raises(KeyboardInterrupt):
        write_catalog(path, 6, cells())
    assert list(tmp_path.iterdir()) == []


def test_header_digest(tmp_path):
    path = _write(tmp_path, 6, [5, 6])
    first, body = path.read_bytes().split(b"\n", 1)
    header = json.loads(first)
    assert header["sha256"] == hashlib.sha256(body).hexdigest()
    assert header["cells"] == {"5": 6, "6": 20} and header["count"] == 26


# Golden digests of catalog bodies: the ids (and records) of these cells must
# never change -- catalog order is the sorted canonical code of
# proofs/canonical_form.md.  A failure here means the code definition or the
# record format changed, which breaks every id users have written down.
GOLDEN = {
    (6, 6): "4a91d6e969264b7f53301d960767a8dd15504bfc0b83b55055ea099a21164ae3",
    (8, 5): "587df6bf1dd33d4949df946d578ec7635b0b528ddaf4998a9511cab9b806b80c",
    (10, 6): "175ed35b26b5c9b4a99457e899b3be97a0cc213f2fad3d835724c874a1b88fd0",
    (2, 7): "878d4e62ebc2648134b8f73f9145fe2612824e30772c3640110c56da426aa913",
}


@pytest.mark.parametrize("cell", sorted(GOLDEN))
def test_golden_catalog_digests(tmp_path, cell):
    b, p = cell
    header = write_catalog(tmp_path / "g.jsonl", b, [(p, iter_codes(b, p))])
    assert header["sha256"] == GOLDEN[cell]


def test_golden_ids_small_cell():
    # (6, 4): order by the code of the independent canonical-form module
    codes = list(iter_codes(6, 4))
    assert codes == sorted(canonical_code(x) for x in iter_pags(6, 4))
    first = pag_from_record({"b": 6, "p": 4, "I": [7, 7, 8, 10, 10, 9], "E": [2, 3, 8, 4],
                             "N": [8, 10, 10, 5], "W": [9, 9, 6, 9], "S": [1, 7, 7, 8],
                             "mates": ["BBSS", "NBSE", "WWWB", "NBBN"]})
    assert canonical_code(first) == codes[0]


@pytest.mark.parametrize("cell, workers", [((8, 5), 1), ((10, 6), 2)])
def test_golden_digests_from_lines_written_by_workers(tmp_path, cell, workers):
    """The catalog lines the workers write (:func:`record_text`, the id spliced in
    after) are the bytes of the records written one by one: the golden digests."""
    b, p = cell
    lines = iter_codes_sharded(b, p, workers, depth=4, encode=record_text)
    header = write_catalog(tmp_path / "w.jsonl", b, [(p, lines)], encoded=True)
    assert header["sha256"] == GOLDEN[cell]


def test_valid_only_lines_written_by_workers(tmp_path):
    """Under a pattern: the lines from the workers (ids = full-cell ranks + 1) are the
    records of the valid PAGs written one by one, header and all."""
    b, p, pattern = 8, 7, "NCCNCCCC"
    ranked = list(iter_codes_sharded(b, p, 1, pattern=pattern, ranked=True))
    assert ranked
    one_by_one = write_records(tmp_path / "a.jsonl", b,
                               [(p, (record(PAG.from_code(b, c), r + 1, c) for r, c in ranked))], pattern=pattern)
    lines = ((r + 1, text) for r, text in iter_codes_sharded(b, p, 2, depth=4, pattern=pattern, ranked=True,
                                                            encode=record_text))
    from_workers = write_catalog(tmp_path / "b.jsonl", b, [(p, lines)], pattern=pattern, encoded=True)
    assert from_workers == one_by_one
    assert (tmp_path / "a.jsonl").read_bytes() == (tmp_path / "b.jsonl").read_bytes()


# ------------------------------------------- bounds of the header, the user's keys, null as absent
def _reseal(path, header_change=None, record_change=None):
    """Rewrite the catalog ``path`` with its header and first record changed; the header's sha256
    recomputed here as the format defines it (of every byte after the header line)."""
    head, *lines = path.read_text().splitlines(keepends=True)
    if record_change:
        rec = json.loads(lines[0])
        record_change(rec)
        lines[0] = json.dumps(rec, separators=(",", ":")) + "\n"
    header = json.loads(head)
    header["sha256"] = hashlib.sha256("".join(lines).encode()).hexdigest()
    if header_change:
        header_change(header)
    path.write_text(json.dumps(header, separators=(",", ":")) + "\n" + "".join(lines))
    return path


def _verify(path):
    from pagenum.cli import main
    from tests.helpers import run_main

    return run_main(main, ["verify", str(path)])


@pytest.mark.parametrize("key", ["9" * 5000, "9" * 400, "2850"])
def test_a_cell_beyond_the_bound_is_one_line(tmp_path, key):
    path = _reseal(_write(tmp_path, 6, [4]), lambda h: h["cells"].update({key: 0}))
    code, out, err = _verify(path)
    (line,) = err.splitlines()
    assert code == 2 and "Traceback" not in err and len(line.replace(str(path), "")) < 200, err
    assert f"{path}:1 (header): $.cells: a cell p = " in line and "p <= 2849" in line, line


def test_the_bounds_refuse_no_catalog_that_can_exist(tmp_path):
    """The bound p <= 2849 says a record of more patches exceeds a 64 KiB line: every record has
    more than 23 bytes a patch (measured here on real records, independent of the bound's code)."""
    for b, p in [(2, 1), (2, 8), (6, 2), (6, 7), (10, 4), (12, 6)]:
        for rec in read_catalog(_write(tmp_path, b, [p], f"{b}-{p}.jsonl")):
            assert len(json.dumps(rec, separators=(",", ":"))) > 23 * p
    edge = _reseal(_write(tmp_path, 6, [4]), lambda h: h["cells"].update({"2849": 0}))
    assert _verify(edge)[0] == 0
    assert _verify(_reseal(_write(tmp_path, 6, [4], "b.jsonl"), lambda h: h.update(b=5702)))[0] == 2


def test_unknown_keys_warn_once_with_the_nearest_key(tmp_path):
    path = _write(tmp_path, 6, [4])
    lines = path.read_text().splitlines(keepends=True)
    lines[1:] = [ln[:-2] + ',"comment":"mine"}\n' for ln in lines[1:]]  # the same key on every record
    path.write_text("".join(lines))
    path = _reseal(path, lambda h: h.update(sorce="me", comment="x"))
    with pytest.warns(PagWarning) as caught:
        recs = read_catalog(path)
    messages = [str(w.message) for w in caught]
    assert f"{path}:1 (header): $.sorce: unknown key, ignored; did you mean 'source'?" in messages
    assert messages.count(f"{path}:2: $.comment: unknown key, ignored") == 1  # once per key and file
    assert len(messages) == 3, messages
    assert [r["code"] for r in recs] == [list(c) for c in iter_codes(6, 4)] and "comment" not in recs[0]


@pytest.mark.parametrize("field", ["multi_edge", "orbit", "pinched", "interior_valences", "corner_patches"])
def test_a_null_derived_field_is_absent_and_computed(tmp_path, field):
    path = _write(tmp_path, 6, [4])
    want = read_catalog(path)[0][field]
    _reseal(path, record_change=lambda r: r.update({field: None}))
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # null is no unknown key: no warning
        for verify in (True, False):
            assert read_catalog(path, verify_codes=verify)[0][field] == want


def test_a_null_required_field_says_null(tmp_path):
    path = _reseal(_write(tmp_path, 6, [4]), record_change=lambda r: r.update(I=None))
    with pytest.raises(CatalogError, match=r"cat.jsonl:2: \$.I: null is not of type 'array'") as info:
        read_catalog(path)
    assert "None" not in str(info.value)
    _reseal(path, lambda h: h.update(version=None))
    with pytest.raises(CatalogError, match="catalog format version null;"):
        read_catalog(path)
