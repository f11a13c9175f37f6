"""plantri's planar_code: hand-made bytes, the example of plantri's guide, round trips
over catalogs (checked against networkx's own clockwise orders), the 2-byte form,
and damaged files refused with one line."""
import random

import pytest

from pagenum import iter_pags
from pagenum.errors import InvalidPAGError
from pagenum.io.graphs import to_networkx
from pagenum.io.planar_code import (
    HEADER, PlanarCodeError, decode, encode, pag_from_sections, pair_darts, read_planar_code, sections,
    write_planar_code,
)
from pagenum.model.pag import PAG
from pagenum.theory.lemma1 import lemma1

# The PAG (4|1|1): one patch 5 on the four segments, S, E, N, W = 1, 2, 3, 4.
ONE_PATCH = PAG.from_functions(4, I=(5, 5, 5, 5), E=(2,), N=(3,), W=(4,), S=(1,))
ONE_PATCH_BYTES = HEADER + bytes([
    5,            # n = b + p = 5 vertices
    5, 2, 4, 0,   # vertex 1, clockwise from its spoke: I(1) = 5, then k+1 = 2, then k-1 = 4 (ccw: 2, 5, 4)
    5, 3, 1, 0,   # vertex 2: I(2) = 5, 3, 1
    5, 4, 2, 0,   # vertex 3: I(3) = 5, 4, 2
    5, 1, 3, 0,   # vertex 4: I(4) = 5, k+1 = 1, k-1 = 3
    1, 4, 3, 2, 0,  # patch 5 clockwise from S: S = 1, W = 4, N = 3, E = 2 (ccw S, E, N, W = 1, 2, 3, 4)
])

# The PAG (2|6|1), the cube cut open along one edge: the boundary cycle is the double edge 1 - 2.
CUBE = PAG.from_functions(2, I=(3, 7), E=(4, 7, 4, 5, 2, 7), N=(5, 8, 8, 8, 6, 6), W=(6, 5, 6, 7, 8, 5),
                          S=(1, 3, 3, 3, 4, 4), mates=["BSSS", "ESSE", "NWWE", "WWNN", "EBWE", "NWNN"])
CUBE_BYTES = HEADER + bytes([
    8,
    3, 2, 2, 0,     # vertex 1 from its spoke: I(1) = 3, then the edge 1->2 (to k+1), then the edge 2->1 (to k-1)
    1, 7, 1, 0,     # vertex 2 clockwise is I(2) = 7, edge 2->1, edge 1->2; 1 and 2 are joined twice and the first
                    # 2 at vertex 1 is the edge 1->2, so vertex 2 must start at the edge 1->2: 1, 7, 1
    1, 6, 5, 4, 0,  # patch 3: S, W, N, E = 1, 6, 5, 4
    3, 5, 8, 7, 0,  # patch 4: S, W, N, E = 3, 5, 8, 7
    3, 6, 8, 4, 0,  # patch 5
    3, 7, 8, 5, 0,  # patch 6
    4, 8, 6, 2, 0,  # patch 7
    4, 5, 6, 7, 0,  # patch 8
])


def _same_map(a, b):
    return a.I == b.I and a.nbr == b.nbr and a.mate == b.mate


@pytest.mark.parametrize("pag,data", [(ONE_PATCH, ONE_PATCH_BYTES), (CUBE, CUBE_BYTES)], ids=["4-1", "2-6"])
def test_hand_made_bytes(tmp_path, pag, data):
    assert pag.layout_problem() is None
    path = tmp_path / "x.plc"
    assert write_planar_code(path, [pag]) == 1
    assert path.read_bytes() == data
    path.write_bytes(data)
    (back,) = read_planar_code(path)
    assert _same_map(back, pag)


def test_example_of_plantris_guide():
    """plantri-guide.txt, Appendix A: Figure 1 is ``5 3 4 0 3 5 0 1 4 5 2 0 1 5 3 0 2 3 4 0``."""
    data = HEADER + bytes([5, 3, 4, 0, 3, 5, 0, 1, 4, 5, 2, 0, 1, 5, 3, 0, 2, 3, 4, 0])
    (secs,) = decode(data)
    assert secs == [[3, 4], [3, 5], [1, 4, 5, 2], [1, 5, 3], [2, 3, 4]]
    twin = pair_darts(secs)
    assert all(twin[twin[d]] == d for d in twin) and len(twin) == 14
    # faces (next dart: back along the edge, then the next one clockwise): V - E + F = 2
    seen, faces = set(), 0
    for start in twin:
        if start not in seen:
            faces += 1
            d = start
            while d not in seen:
                seen.add(d)
                w, j = twin[d]
                d = (w, (j + 1) % len(secs[w - 1]))
    assert 5 - 7 + faces == 2
    with pytest.raises(PlanarCodeError, match="vertex 1 has degree 2"):
        pag_from_sections(secs)


def _cw_neighbours(pag):
    """Clockwise neighbour orders from networkx's PlanarEmbedding (an independent source)."""
    _, emb = to_networkx(pag)
    return [[next(w for w in emb[m] if w != v) for m in emb.neighbors_cw_order(v)]
            for v in range(1, pag.b + pag.p + 1)]


def _is_rotation(a, b):
    return len(a) == len(b) and any(a == b[i:] + b[:i] for i in range(len(b)))


CELLS = [(2, 6), (2, 7), (2, 8), (2, 9), (4, 5), (4, 6), (4, 7), (4, 8), (6, 4), (6, 6), (6, 7), (8, 5),
         (8, 6)]


@pytest.mark.parametrize("b,p", CELLS)
def test_round_trip_over_cells(b, p):
    pags = list(iter_pags(b, p))
    data = HEADER + b"".join(encode(sections(pag)) for pag in pags)
    graphs = decode(data)
    assert len(graphs) == len(pags)
    for pag, secs in zip(pags, graphs):
        assert secs == sections(pag)
        cw = _cw_neighbours(pag)
        assert all(_is_rotation(s, c) for s, c in zip(secs, cw))
        back = pag_from_sections(secs)
        assert back.code == pag.code
        # the read-back rotation system is the same: every patch's sides are a turn of the original's
        assert back.I == pag.I
        assert all(_is_rotation(list(x), list(y)) for x, y in zip(back.nbr, pag.nbr))


def _turned(pag, rng):
    """The same PAG with each patch's side labels turned at random."""
    b, turn = pag.b, [rng.randrange(4) for _ in range(pag.p)]
    nbr, mate = [], []
    for j in range(pag.p):
        r = turn[j]
        nbr.append(tuple(pag.nbr[j][(s + r) % 4] for s in range(4)))
        mate.append(tuple(-1 if pag.nbr[j][(s + r) % 4] <= b
                          else (pag.mate[j][(s + r) % 4] - turn[pag.nbr[j][(s + r) % 4] - b - 1]) % 4
                          for s in range(4)))
    return PAG(b, pag.p, pag.I, tuple(nbr), tuple(mate))


# A PAG of (2, 10) with its side labels turned so that patches 4 and 5 each have two double edges and the
# first choice of section starts breaks the convention at one of them.
TURNED = PAG(2, 10, (3, 3), ((4, 4, 1, 2), (5, 5, 3, 3), (4, 4, 6, 7), (9, 7, 5, 8), (5, 6, 10, 11),
                            (6, 11, 12, 9), (12, 10, 6, 8), (7, 9, 12, 11), (12, 8, 7, 10), (10, 9, 8, 11)),
             ((2, 3, -1, -1), (0, 1, 0, 1), (0, 1, 2, 0), (2, 1, 2, 0), (3, 1, 0, 2), (3, 1, 2, 3), (1, 1, 0, 3),
              (2, 1, 0, 3), (3, 1, 3, 3), (2, 0, 2, 0)))


def test_double_edges_need_the_section_starts(monkeypatch):
    """Patches with two double edges (cell (2, 10)), also under random side labels, come
    back; for TURNED the 2-SAT of the section starts must leave its first choice."""
    import pagenum.io.planar_code as pc

    picks = []
    solve = pc._two_sat
    monkeypatch.setattr(pc, "_two_sat", lambda n, forbidden: picks.append(solve(n, forbidden)) or picks[-1])
    assert pag_from_sections(decode(HEADER + encode(sections(TURNED)))[0]).code == TURNED.code
    assert picks and 1 in picks[-1]
    rng = random.Random(0)
    for pag in iter_pags(2, 10):
        if pag.has_multi_edge:
            for _ in range(3):
                turned = _turned(pag, rng)
                assert pag_from_sections(decode(HEADER + encode(sections(turned)))[0]).code == pag.code


def test_two_byte_form(tmp_path):
    big, small = lemma1(104), lemma1(8)  # 104 + 156 = 260 vertices, 8 + 12 = 20
    path = tmp_path / "x.plc"
    write_planar_code(path, [small, big])
    data = path.read_bytes()
    header = b">>planar_code le<<"
    assert data.startswith(header) and data[len(header)] == 20
    second = data.index(b"\0\x04\x01", len(header))  # the 0 byte, then n = 260 = 0x0104 little-endian
    assert second == len(header) + len(encode(sections(small)))
    assert [g.code for g in read_planar_code(path)] == [small.code, big.code]


def _le(values):
    return b"".join(v.to_bytes(2, "little") for v in values)


def test_two_byte_form_by_hand():
    entries = [5, 5, 2, 4, 0, 5, 3, 1, 0, 5, 4, 2, 0, 5, 1, 3, 0, 1, 4, 3, 2, 0]
    for header, order in ((b">>planar_code le<<", "little"), (b">>planar_code be<<", "big")):
        data = header + b"\0" + b"".join(v.to_bytes(2, order) for v in entries)
        (secs,) = decode(data)
        assert _same_map(pag_from_sections(secs), ONE_PATCH)
    with pytest.raises(PlanarCodeError, match="need the header"):
        decode(HEADER + b"\0" + _le(entries))


def _damage(data, i, value):
    return data[:i] + bytes([value]) + data[i + 1:]


H = len(HEADER)


@pytest.mark.parametrize("data,words", [
    (ONE_PATCH_BYTES[:-1], "truncated"),
    (ONE_PATCH_BYTES[:H + 3], "truncated"),
    (b">>planar_cod<<" + ONE_PATCH_BYTES[H:], "not a planar_code file"),
    (b"", "not a planar_code file"),
    (_damage(ONE_PATCH_BYTES, H + 2, 9), "neighbour 9 outside 1..5"),
    (_damage(ONE_PATCH_BYTES, H + 3, 3), "vertex 1 lists 3 1 times, but 3 lists 1 0 times"),
    (_damage(ONE_PATCH_BYTES, H + 2, 1), "loop"),
    (_damage(ONE_PATCH_BYTES, H, 0), "need the header"),
    (HEADER + bytes([5, 5, 4, 2, 0, 5, 1, 3, 0, 5, 2, 4, 0, 5, 3, 1, 0, 2, 3, 4, 1, 0]), "mirrored"),
    (CUBE_BYTES[:H + 5] + bytes([7, 1, 1, 0]) + CUBE_BYTES[H + 9:], "rotation at boundary vertex 1"),
], ids=["truncated", "cut", "header", "empty", "range", "asymmetric", "loop", "wide", "mirrored", "convention"])
def test_damaged_files_are_refused_with_one_line(tmp_path, data, words):
    path = tmp_path / "bad.plc"
    path.write_bytes(data)
    with pytest.raises(PlanarCodeError) as info:
        read_planar_code(path)
    message = str(info.value)
    assert words in message and str(path) in message and "\n" not in message
    assert isinstance(info.value, InvalidPAGError)


def test_a_loop_cannot_be_written():
    looped = PAG(4, 2, (5, 5, 5, 6), ((1, 2, 3, 6), (4, 5, 6, 6)), ((-1, -1, -1, 1), (-1, 3, 3, 2)))
    with pytest.raises(InvalidPAGError, match="loop"):
        sections(looped)


def test_empty_file_of_no_graphs(tmp_path):
    path = tmp_path / "none.plc"
    assert write_planar_code(path, []) == 0
    assert path.read_bytes() == HEADER and read_planar_code(path) == []
