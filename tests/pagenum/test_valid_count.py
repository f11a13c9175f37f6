"""Valid PAGs counted without listing: ``Cell(b, p).valid_for(pattern).cardinality()``,
``pagenum.count(b, p, pattern=...)`` and ``pagenum count B P --pattern PAT --method formula`` (the ear
recursion, :mod:`pagenum.theory.valid_counting`, ``proofs/valid_counting.md``).

Oracles, independent of the ear recursion: generator G's full listing of the cell filtered by
condition (2) read off each finished code (:meth:`CornerPattern.admits_code`), the valid-only
listing (``valid.codes()``), and G's pattern filling polynomial (its own recursion over G's regions,
:func:`pagenum.generators.pattern_rules.count_valid`) where listing is too slow.  Cells: every cell
b <= 10, p <= 7 with seeded random patterns, all-N, all-C and the examples' patterns; every pattern of
b <= 8; the b = 12 examples up to p = 7; the ship's (20, 10) (slow)."""
import json
import random

import pytest

import pagenum
from pagenum.cell import Cell
from pagenum.cli import main
from pagenum.errors import CellError
from pagenum.generators.canonical_growth import iter_codes
from pagenum.model.cells import check_cell
from pagenum.model.corner_pattern import CornerPattern
from pagenum.theory import valid_counting
from pagenum.theory.valid_counting import EarRecursion, valid_row
from tests.helpers import slow_params

# inputs, not results: paramopt's corner_flags of the packaged examples (groups and geometry)
EXAMPLES = {6: ["NCCCNC", "NNNNNC", "NNNNNN", "CCCCCC"], 8: ["NNCCCNNC"],
            12: ["CNNCCCCNNCCC", "NNNNCCNCCNCC", "CCCCCCNCCNCC", "NCNNCCNCCNNC", "NNCNNCNNCNNC"]}


def cells(b_max, p_max):
    out = []
    for b in range(1, b_max + 1):
        for p in range(1, p_max + 1):
            try:
                check_cell(b, p)
            except CellError:
                continue
            out.append((b, p))
    return out


def patterns(b, seed):
    rng = random.Random(1000 * b + seed)
    some = ["".join(rng.choice("NC") for _ in range(b)) for _ in range(5)]
    return ["N" * b, "C" * b] + some + EXAMPLES.get(b, [])


def check(b, p, texts):
    codes = list(iter_codes(b, p))
    for text in texts:
        pattern = CornerPattern.parse(text, b)
        valid = Cell(b, p).valid_for(text)
        want = sum(1 for c in codes if pattern.admits_code(c))
        assert valid.cardinality() == want == sum(1 for _ in valid.codes()), (b, p, text)


@pytest.mark.parametrize("b,p", cells(10, 7))
def test_the_count_is_the_filtered_listing(b, p):
    check(b, p, patterns(b, p))


@pytest.mark.parametrize("p", range(1, 8))
def test_the_b12_examples(p):
    check(12, p, EXAMPLES[12])


def test_a_count_that_is_not_zero_everywhere():
    """The test above could pass with every count 0: make sure it does not."""
    assert Cell(8, 6).valid_for("NCCNCCNC").cardinality() == sum(
        1 for c in iter_codes(8, 6) if CornerPattern.parse("NCCNCCNC").admits_code(c)) > 0


def test_cli_formula_and_listing_agree(capsys):
    got = {}
    for method in ("formula", "G"):
        assert main(["-q", "count", "10", "7", "--pattern", "NCCNCNNCCC", "--json", "--method", method]) == 0
        got[method] = json.loads(capsys.readouterr().out)
    assert got["formula"]["method"] == "formula" and got["G"]["method"] == "G"
    assert got["formula"]["count"] == got["G"]["count"] > 0
    assert main(["-q", "count", "10", "7", "--pattern", "NCCNCNNCCC"]) == 0
    out = capsys.readouterr().out.strip().splitlines()
    assert "no listing" in out[0] and int(out[-1]) == got["G"]["count"]


def test_cli_stats_needs_generator_g_under_a_pattern(capsys):
    assert main(["-q", "count", "8", "6", "--pattern", "NCCNCCNC", "--stats"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "--method G" in captured.err and len(captured.err.strip().splitlines()) == 1


def test_count_under_a_pattern_beyond_a_minute_needs_yes(capsys):
    """A count estimated above a minute is refused before any work, with its estimate."""
    assert main(["count", "120", "80", "--pattern", "NC" * 60]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and "--yes" in err and "min" in err


@pytest.mark.parametrize("b,p_max", [(2, 9), (4, 8), (6, 7), (8, 7)])
def test_every_pattern_of_small_b(b, p_max):
    """All 2^b patterns, every p <= p_max, against the filtered listing of the full cell."""
    import itertools

    listed = {p: list(iter_codes(b, p)) for p in range(1, p_max + 1)}
    for flags in itertools.product((False, True), repeat=b):
        pattern = CornerPattern(flags)
        row = valid_row(flags, p_max)
        assert row == (0,) + tuple(sum(1 for c in listed[p] if pattern.admits_code(c)) for p in range(1, p_max + 1))


def test_the_counts_do_not_depend_on_where_the_recursion_starts():
    """The recursion starts at the first non-convex corner; a rotated or mirrored pattern gives another path of
    words to the same count (the layouts of a rotated or mirrored polygon correspond one to one)."""
    rng = random.Random(7)
    for b, p in [(16, 12), (24, 16), (30, 18)]:
        flags = tuple(rng.random() < 0.5 for _ in range(b))
        want = valid_row(flags, p)
        for k in (1, 5, b - 1):
            assert valid_row(flags[k:] + flags[:k], p) == want
        assert valid_row(flags[::-1], p) == want and want[p] > 0


def test_the_words_stay_polynomially_many():
    """§3 of the proof: at most 2 b^3 marked words (plus one unmarked word per length)."""
    rng = random.Random(11)
    for b in (12, 20, 30, 40):
        for flags in [(True,) * b, tuple(rng.random() < 0.5 for _ in range(b))]:
            ears = EarRecursion(b // 2 + 4)
            ears.series(flags)
            assert 0 < sum(True in w for w in ears.memo) <= 2 * b ** 3


def test_without_the_cut_term_the_counts_are_wrong(monkeypatch):
    """The oracle can tell: dropping the case 'apex on the boundary' of (E) changes the counts."""
    codes = list(iter_codes(8, 6))
    pattern = CornerPattern.parse("NCCNCCNC")
    want = sum(1 for c in codes if pattern.admits_code(c))
    valid_row.cache_clear()
    monkeypatch.setattr(EarRecursion, "_apex_on_boundary", lambda self, w: [0] * self.p_max)
    assert valid_counting.valid_row(pattern.flags, 6)[6] != want
    valid_row.cache_clear()


def test_the_ship_counts_in_milliseconds():
    """pagenum.count with a pattern: the b = 20 ship's (20, 14) without listing."""
    import time

    ship = "NNNCCNNCCNNCCNCNCCNC"
    valid_row.cache_clear()
    start = time.perf_counter()
    n = pagenum.count(20, 14, pattern=ship)
    assert time.perf_counter() - start < 2.0 and n > 0
    assert pagenum.count(20, 14) > n and pagenum.count(20, 14, pattern="C" * 20) == pagenum.count(20, 14)


@pytest.mark.slow
def test_the_ship_against_the_pattern_filling_polynomial():
    """(20, 9..10) under the ship's corners by G's own pattern filling polynomial (an independent recursion)."""
    from pagenum.generators.pattern_rules import count_valid

    ship = CornerPattern.parse("NNNCCNNCCNNCCNCNCCNC")
    for p in (9, 10):
        assert Cell(20, p).valid_for(ship).cardinality() == count_valid(20, p, ship) > 0


def ear_fewest(flags):
    """The least p with a valid PAG from the ear recursion's counts (:func:`least_valid_p`)."""
    from pagenum.theory.valid_counting import least_valid_p

    return least_valid_p(CornerPattern(tuple(flags)))


@pytest.mark.parametrize("b", slow_params([4, 6, 8, 10], [8, 10]))
def test_fewest_patches_two_ways(b):
    """`pagenum fewest` (a dissection program, the curvature bound and G's listing, proofs/fewest_patches.md)
    and the ear recursion's counts give the same least p for every pattern up to rotation."""
    from pagenum.theory.fewest import fewest_patches, patterns_up_to_rotation

    cache = {}
    for text in patterns_up_to_rotation(b):
        flags = tuple(ch == "n" for ch in text)
        assert fewest_patches(flags, cache)[0] == ear_fewest(flags), text


def test_fewest_bounds_hold_for_large_patterns():
    """Corollary 6's bounds (no listing) bracket the ear recursion's least p on random patterns up to b = 24, and
    equal it where the dissection program decides (at most one star)."""
    from pagenum.theory.fewest import fewest_bounds

    rng = random.Random(19)
    for b in (12, 16, 20, 24):
        for _ in range(6):
            flags = tuple(rng.random() < 0.5 for _ in range(b))
            bounds, p = fewest_bounds(flags), ear_fewest(flags)
            assert bounds.lower <= p <= bounds.upper, (b, flags)
            if bounds.exact:
                assert p == bounds.lower


def test_least_valid_p_of_a_large_all_nonconvex_pattern_is_quick():
    """b = 20, every corner non-convex: `fewest_patches` lists cell after cell for minutes; the counts decide at
    once, between Corollary 6's bounds, and the count at that p is positive and below it zero."""
    import time

    from pagenum.theory.fewest import fewest_bounds

    flags = (True,) * 20
    start = time.perf_counter()
    p = ear_fewest(flags)
    assert time.perf_counter() - start < 5.0
    bounds = fewest_bounds(flags)
    assert bounds.lower <= p <= bounds.upper
    row = valid_row(flags, p)
    assert row[p] > 0 and not any(row[:p])
