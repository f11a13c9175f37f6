"""Valid PAGs counted without listing: ``Cell(b, p).valid_for(pattern).cardinality()`` and
``pagenum count B P --pattern PAT --method formula`` (the pattern filling polynomial of G's
initial region, ``proofs/valid_generation.md``, *Counting the valid PAGs*).

Oracles, independent of the filling recursion: generator G's full listing of the cell filtered by
condition (2) read off each finished code (:meth:`CornerPattern.admits_code`), and the valid-only
listing (``valid.codes()``).  Cells: every cell b <= 10, p <= 7 with seeded random patterns, all-N,
all-C and the examples' patterns; the b = 12 examples up to p = 7."""
import json
import random

import pytest

from pagenum.cell import Cell
from pagenum.cli import main
from pagenum.errors import CellError
from pagenum.generators.canonical_growth import iter_codes
from pagenum.model.cells import check_cell
from pagenum.model.corner_pattern import CornerPattern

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


def test_count_under_a_pattern_beyond_its_reach_is_one_line_exit_2(capsys):
    """The count's time is exponential in p: p beyond the listing limit is refused before any work."""
    from pagenum.cli import main
    from pagenum.cli.listing import P_LIMIT

    assert main(["count", "40", str(P_LIMIT + 1), "--pattern", "NC" * 20]) == 2
    out, err = capsys.readouterr()
    assert out == "" and len(err.strip().splitlines()) == 1 and f"at most p = {P_LIMIT}" in err
