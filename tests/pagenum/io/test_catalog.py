"""JSON Lines catalogs: round trip, refusal of damaged files, atomic writes,
stable ids."""
import hashlib
import json

import pytest

from pagenum import canonical_code, iter_codes, iter_pags
from pagenum.errors import CatalogError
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
