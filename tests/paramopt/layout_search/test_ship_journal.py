"""The journal of the ship's layer p = 13 (``bench/journals/ship-13.jsonl.gz``, written by
``bench/exact_layer.py``) is evidence the README's exact answer rests on: it is checked here against an
independent computation, not against itself (the count of the ear recursion, fresh solves of sampled rows).
The tests that unrank are slow: the first ``Cell(20, 13).unrank`` of a process builds the cell's ranking tables
(about 2.5 minutes here)."""
import gzip
import json
import pathlib
import random
import re

import pytest

import pagenum
from pagenum import Cell
from paramopt.layout_search.search import corner_pattern
from paramopt.solver.problem import Problem
from paramopt.solver.solve import solve_group

ROOT = pathlib.Path(__file__).resolve().parents[3]
JOURNAL = ROOT / "bench" / "journals" / "ship-13.jsonl.gz"


@pytest.fixture(scope="module")
def journal():
    lines = gzip.decompress(JOURNAL.read_bytes()).decode().splitlines()
    header, chunks = json.loads(lines[0]), [json.loads(line) for line in lines[1:]]
    return header, chunks, [row for rec in chunks for row in rec["rows"]]


@pytest.fixture(scope="module")
def ship():
    return Problem.of("ship")


def test_header_is_the_ships_layer_and_the_rows_distinct_pags_as_many_as_counted(journal, ship):
    header, chunks, rows = journal
    assert header == {"name": "ship", "p": 13, "pattern": str(corner_pattern(ship.boundary, "geometry")),
                      "chunk": 256, "limit": None}
    assert len({rec["chunk"] for rec in chunks}) == len(chunks)
    ids = [row[0] for row in rows]
    assert len(set(ids)) == len(ids)
    assert len(ids) == pagenum.count(20, 13, pattern=header["pattern"])  # the layer is complete
    ordered = sorted(chunks, key=lambda rec: rec["chunk"])  # chunks of 256 consecutive valid PAGs in id order
    spans = [(rec["rows"][0][0], rec["rows"][-1][0]) for rec in ordered]
    assert all(len(rec["rows"]) == 256 for rec in ordered[:-1])
    assert all(a <= b for a, b in spans) and all(b < a for (_, b), (a, _) in zip(spans, spans[1:]))
    assert all(x[0] < y[0] for rec in chunks for x, y in zip(rec["rows"], rec["rows"][1:]))


@pytest.mark.slow
def test_sampled_rows_are_valid_pags_of_the_cell(journal):
    header, _, rows = journal
    ids = [row[0] for row in rows]
    cell = Cell(20, 13)
    for i in random.Random(0).sample(ids, 3) + [min(ids), max(ids)]:
        assert cell.unrank(i - 1).is_valid_for(header["pattern"]), i


@pytest.mark.slow
def test_sampled_rows_and_the_best_certified_solve_again_to_the_same_bits(journal, ship):
    _, _, rows = journal
    best = min((row for row in rows if row[2]), key=lambda row: (row[1], row[0]))
    sample = random.Random(1).sample(rows, 2) + [best]
    solved = solve_group(ship, [Cell(20, 13).unrank(row[0] - 1) for row in sample])
    for row, s in zip(sample, solved):
        assert [s.objective, s.regular, s.regularity] == row[1:4], row[0]


def test_the_readme_and_benchmarks_state_the_journals_optimum_and_counts(journal):
    """The figures the user reads are the journal's (not typed from memory): the best certified-regular row, the
    number certified, and that it beats the p <= 12 optimum the README names."""
    _, _, rows = journal
    certified = sorted((row[1], row[0]) for row in rows if row[2])
    (best, best_id), readme = certified[0], (ROOT / "README.md").read_text()
    bench = (ROOT / "docs" / "benchmarks.md").read_text()
    stated = re.search(r"with at most 13 patches is \(20\|13\|(\d+)\), \(6\) = ([\d.]+)", readme)
    assert stated and int(stated[1]) == best_id and stated[2] == f"{best:.2f}"
    assert f"(20|13|{best_id}), (6) = {best!r} (m), certified regular" in bench
    assert re.search(rf"\| certified regular \| 0 \| 0 \| 0 \| 8 \| {len(certified)} \| {8 + len(certified)} \|", readme)
    assert f"| certified regular | {len(certified)} (the other {len(rows) - len(certified):,} certified singular) |" in bench
    p12 = re.search(r"its best\s+is \(20\|12\|34787360\), (\d+\.\d+)", readme)
    assert p12 and best < float(p12[1])
