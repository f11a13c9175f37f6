"""Check of proofs/fewest_patches.md: the least p with a PAG valid for a
corner pattern, against brute-force enumeration.

The brute force here lists cells with generator G (``iter_pags``) and asks
``PAG.is_valid_for`` itself; the dissections are enumerated by a plain
recursion written here, independent of the dynamic program in
``pagenum.theory.fewest``.
"""
import itertools
import math
import pathlib
import re
from functools import lru_cache

import pytest

from pagenum import canonical_code, iter_codes, iter_pags, quad_layout
from pagenum.oracles.check import check_pag
from pagenum.theory.fewest import (
    Piece, canonical_rotation, fewest_bounds, fewest_patches, pag_from_dissection, parse_pattern,
    pattern_string, patterns_up_to_rotation, star_dissection,
)
from pagenum.tables.fewest_table import write_fewest_table

TABLE = pathlib.Path(__file__).resolve().parents[2] / "tables" / "fewest_patches.md"
P_MAX = {2: 7, 4: 7, 6: 9, 8: 10, 10: 9}  # brute force lists the cells (b, 1..P_MAX[b])
SHARED_CACHE = {}  # fewest_patches' own cell cache, shared by the tests below


# ------------------------------------------------------------- brute force
@lru_cache(maxsize=None)
def _cell_forbidden(b, p):
    """For each PAG of (b, p): the set of corners k (1-based) where a single
    non-convex corner is refused by is_valid_for."""
    out = []
    for pag in iter_pags(b, p):
        out.append(frozenset(k for k in range(1, b + 1) if not pag.is_valid_for([j == k - 1 for j in range(b)])))
    return tuple(out)


@lru_cache(maxsize=None)
def brute_least_p(b):
    """{pattern: least p <= P_MAX[b]} for every pattern string of b corners
    (all 2^b, not up to rotation); patterns not decided are absent."""
    out = {}
    pats = ["".join(x) for x in itertools.product("cn", repeat=b)]
    for p in range(1, P_MAX[b] + 1):
        cell = set(_cell_forbidden(b, p))
        for s in pats:
            if s in out:
                continue
            n = {k for k in range(1, b + 1) if s[k - 1] == "n"}
            if any(not (n & f) for f in cell):
                out[s] = p
    return out


# ------------------------------------------------------ Theorem 1 (validity)
VALIDITY_CELLS = [(2, p) for p in range(6, 10)] + [(b, p) for b in (4, 6, 8) for p in range(1, 9)]


@pytest.mark.parametrize("b,p", VALIDITY_CELLS)
def test_theorem1_validity_is_corner_valence(b, p):
    n_pinched = 0
    for pag in iter_pags(b, p):
        lay = quad_layout(pag)
        a = [sum(q.count(v) for q in lay.quads) for v in range(b)]  # patch corners at each domain corner
        assert all(a[v] == lay.valence[v] - 1 >= 1 for v in range(b))
        for k in range(1, b + 1):
            same = pag.I[k - 1] == pag.I[k % b]
            if b >= 4:
                assert same == (a[k - 1] == 1)
            else:
                assert same == (min(a) == 1)
                n_pinched += same and max(a) > 1
    if b == 2:  # a single corner's valence does not decide for b = 2
        assert n_pinched == {6: 0, 7: 4, 8: 12, 9: 48}[p]  # 2, 6, 24 PAGs, each counted at both corners


# -------------------------------------------------- Theorem 2 (Gauss-Bonnet)
@pytest.mark.parametrize("b,p", VALIDITY_CELLS)
def test_theorem2_curvature_identity(b, p):
    for pag in iter_pags(b, p):
        lay = quad_layout(pag)
        a = [lay.valence[v] - 1 for v in range(b)]
        assert sum(2 - x for x in a) + sum(4 - d for d in lay.interior_valences) == 4


@pytest.mark.slow
@pytest.mark.parametrize("b", sorted(P_MAX))
def test_theorem2_lower_bound_against_brute_force(b):
    for s, p in brute_least_p(b).items():
        assert p - b // 2 + 1 >= 4 - s.count("c")


# ------------------- Lemma 3, Theorems 4-5 (dissections, i <= 1), Corollary 6
def _dissections(verts, stars_left):
    """All dissections of the polygon ``verts`` (closed by verts[-1]-verts[0])
    into quads and at most ``stars_left`` stars: lists of Pieces."""
    m = len(verts)
    if m == 2:
        yield []
        return
    inner = range(1, m - 1)
    for r in range(2, m, 2):  # the root piece has r + 2 corners
        for cut in itertools.combinations(inner, r):
            idx = (0,) + cut + (m - 1,)
            if any((j - i) % 2 == 0 for i, j in zip(idx, idx[1:])):
                continue
            corners = tuple(verts[i] for i in idx)
            kinds = ["quad"] if len(corners) == 4 else (["star0", "star1"] if stars_left else [])
            for kind in kinds:
                left = stars_left - (kind != "quad")
                subs = [verts[i:j + 1] for i, j in zip(idx, idx[1:])]
                for parts in _product_dissections(subs, left):
                    yield [Piece(corners, kind)] + parts


def _product_dissections(subs, stars_left):
    if not subs:
        yield []
        return
    for first in _dissections(subs[0], stars_left):
        used = sum(pc.kind != "quad" for pc in first)
        for rest in _product_dissections(subs[1:], stars_left - used):
            yield first + rest


@lru_cache(maxsize=None)
def all_dissections(b, max_stars):
    return tuple(tuple(d) for d in _dissections(tuple(range(b)), max_stars))


def _covered(b, pieces):
    out = set()
    for pc in pieces:
        z = pc.corners
        for u, v in zip(z, z[1:] + z[:1]):
            if (v - u) % b not in (1, b - 1):
                out |= {u, v}  # a diagonal
        out |= set(pc.hubs)
    return out


@pytest.mark.parametrize("b", [4, 6, 8, 10, 12])
def test_theorems4_5_layouts_with_at_most_one_interior_vertex_are_dissections(b):
    by_i = {0: set(), 1: set()}
    for pieces in all_dissections(b, 1):
        s = sum(pc.kind != "quad" for pc in pieces)
        pag = pag_from_dissection(b, pieces)
        if b <= 8:
            assert check_pag(pag).ok
            lay = quad_layout(pag)
            assert {v for v in range(b) if lay.valence[v] >= 3} == _covered(b, pieces)
        assert pag.p == b // 2 - 1 + s
        by_i[s].add(canonical_code(pag))
    n_dissections = [sum(1 for d in all_dissections(b, 1) if sum(pc.kind != "quad" for pc in d) == s) for s in (0, 1)]
    for s in (0, 1):
        codes = set(iter_codes(b, b // 2 - 1 + s))
        assert by_i[s] == codes  # every layout with i = s is a dissection, each once
        assert n_dissections[s] == len(codes)
    n = b // 2 - 1
    assert n_dissections[0] == math.comb(3 * n, n) // (2 * n + 1)  # quadrangulations of a (2n+2)-gon


def test_pag_from_dissection_layout_is_the_dissection():
    b = 10
    pieces = (Piece((0, 1, 2, 3, 4, 9), "star1"), Piece((4, 5, 6, 9), "quad"), Piece((6, 7, 8, 9), "quad"))
    pag = pag_from_dissection(b, pieces)
    assert check_pag(pag).ok and pag.p == 5
    lay = quad_layout(pag)
    assert lay.interior_valences == (3,)
    assert [lay.valence[v] for v in range(b)] == [2, 3, 2, 3, 3, 2, 3, 2, 2, 5]  # 9: two segments, diagonals to 4 and 6, a star edge


# ------------------------------------------------------ Theorem 7 (the DP)
@pytest.mark.parametrize("b", [4, 6, 8, 10])
def test_theorem7_dp_is_the_least_number_of_stars(b):
    best = {}
    for pieces in all_dissections(b, b):
        cov = _covered(b, pieces)
        s = sum(pc.kind != "quad" for pc in pieces)
        mask = sum(1 << v for v in cov)
        best[mask] = min(best.get(mask, math.inf), s)
    for m in range(1 << b):
        flags = [bool(m >> j & 1) for j in range(b)]
        want = min((s for cov, s in best.items() if cov & m == m), default=math.inf)
        s, pieces = star_dissection(flags)
        assert s == want, (pattern_string(flags), s, want)
        if s < math.inf:
            pag = pag_from_dissection(b, pieces)
            assert pag.is_valid_for(flags) and pag.p == b // 2 - 1 + s


# --------------------------------------------- Theorem 8 (the algorithm)
@pytest.mark.parametrize("b", [2, 4, 6, pytest.param(8, marks=pytest.mark.slow)])
def test_theorem8_algorithm_equals_brute_force_for_every_pattern(b):
    brute = brute_least_p(b)
    for s in patterns_up_to_rotation(b):
        flags = parse_pattern(s)
        p, pag = fewest_patches(flags, SHARED_CACHE)
        assert p == brute[s], s
        assert (pag.b, pag.p) == (b, p) and pag.is_valid_for(flags) and check_pag(pag).ok
        bounds = fewest_bounds(flags)
        assert bounds.lower <= p <= bounds.upper
        if bounds.stars <= 1:
            assert p == b // 2 - 1 + bounds.stars


@pytest.mark.slow
def test_theorem8_algorithm_equals_brute_force_b10():
    """b = 10: every pattern whose least p is at most 9 (all but two up to
    rotation); the two others must have bounds and brute force beyond 9."""
    b = 10
    brute = brute_least_p(b)
    beyond = []
    for s in patterns_up_to_rotation(b):
        flags = parse_pattern(s)
        bounds = fewest_bounds(flags)
        if s not in brute:
            beyond.append(s)
            assert bounds.stars == math.inf and bounds.upper > 9
            continue
        assert bounds.lower <= brute[s] <= bounds.upper, s
        p, pag = fewest_patches(flags, SHARED_CACHE)
        assert p == brute[s] and pag.is_valid_for(flags) and pag.p == p, s
    assert beyond == ["cnnnnnnnnn", "nnnnnnnnnn"]


@pytest.mark.parametrize("b", [6, 8])
def test_rotations_and_reflections_agree(b):
    brute = brute_least_p(b)
    for s, p in brute.items():
        assert brute[canonical_rotation(s)] == p == brute[s[::-1]]
        assert fewest_bounds(parse_pattern(s)).stars == fewest_bounds(parse_pattern(s[::-1])).stars


def test_odd_or_tiny_b_is_refused():
    for flags in ([True] * 3, [False], []):
        with pytest.raises(ValueError, match="even"):
            fewest_patches(flags)


# ------------------------------------------------------------- observations
def _runs(pattern):
    """The multisets of the cyclic runs of c and of n."""
    k = next(i for i in range(len(pattern)) if pattern[i] != pattern[i - 1])
    s = pattern[k:] + pattern[:k]
    runs = {"c": [], "n": []}
    for ch, grp in itertools.groupby(s):
        runs[ch].append(len(list(grp)))
    return sorted(runs["c"]), sorted(runs["n"])


def test_least_p_is_not_a_function_of_counts_and_runs():
    """What "no closed form" means here, exactly: two patterns of the same b with the same
    numbers of c and n and the same multisets of c-runs and n-runs need different p.  So no
    formula in these statistics exists; formulas in other terms are not ruled out."""
    a, c = "ccncncnn", "ccncnncn"
    assert len(a) == len(c) and a.count("c") == c.count("c") and _runs(a) == _runs(c) == ([1, 1, 2], [1, 1, 2])
    brute = brute_least_p(8)
    assert (brute[a], brute[c]) == (4, 5)


def test_all_corners_non_convex():
    assert [brute_least_p(b)["n" * b] for b in (2, 4, 6, 8)] == [6, 5, 8, 10]


@pytest.mark.parametrize("b", [6, 8, 10])
def test_single_run_of_non_convex_corners(b):
    """Observed (b = 6..10): one run of r non-convex corners and b - r >= 2
    convex ones: i = 0 for r <= b/2 - 2, else min(4, r - b/2 + 3); for a
    single convex corner i = b/2 + 1."""
    brute = brute_least_p(b)
    for r in range(0, b):
        s = "c" * (b - r) + "n" * r
        if s not in brute:
            continue
        i = brute[s] - b // 2 + 1
        if b - r >= 2:
            assert i == (0 if r <= b // 2 - 2 else min(4, r - b // 2 + 3)), s
        else:
            assert i == b // 2 + 1, s


# --------------------------------------------------------------- the table
def test_table_function_small(tmp_path):
    path = write_fewest_table(tmp_path, b_max=6)
    text = pathlib.Path(path).read_text()
    rows = _table_rows(text)
    assert [r[0] for r in rows] == [s for b in (2, 4, 6) for s in patterns_up_to_rotation(b)]
    for s, p, alg in rows:
        assert p == alg == brute_least_p(len(s))[s]
    assert not list(tmp_path.glob(".tmp-*"))


def _table_rows(text):
    return [(m.group(1), int(m.group(2)), int(m.group(3)))
            for m in re.finditer(r"^\| `([cn]+)` \| \d+ \| \d+ \| (\d+) \|.*\| (\d+) \| [^|]+ \|$", text, re.M)]


def test_committed_table_matches_brute_force():
    if not TABLE.is_file():
        pytest.skip(f"{TABLE} not generated yet")
    rows = _table_rows(TABLE.read_text())
    assert len(rows) == sum(len(patterns_up_to_rotation(b)) for b in range(2, 11, 2))
    for s, p, alg in rows:
        assert p == alg
        brute = brute_least_p(len(s))
        if s in brute:
            assert brute[s] == p, s
        else:
            assert p > P_MAX[len(s)]
    # the numbers quoted in the proof
    text = TABLE.read_text()
    assert text.count("| dissection (i <= 1) |") == 81 and text.count("| bounds meet |\n") == 4
    assert len(re.findall(r"\| (∞) \| \d+ \| \d+ \| \d+ \| [^|]+ \|$", text, re.M)) == 167 - 84  # s* finite in 84 rows (none for b = 2)
    # the all-non-convex row of b = 10 is beyond the brute force here
    assert dict((s, p) for s, p, _ in rows)["n" * 10] == 12
