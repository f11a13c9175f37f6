"""The anytime local search (search(..., method="local"), paramopt.layout_search.local_walk): on the paper's
small examples it finds the optimum
of the exhaustive search (paramopt.layout_search.search, which lists every valid PAG with generator G), its
bound is below the best, a solve budget gives the same result for any number of workers, and the command line
writes the usual files with a "search" note."""
import json

import pytest
from jsonschema import Draft7Validator

from pagenum.io.jsonio import schema
from paramopt import Budget, Execution, SearchOptions, SearchResult, polygon
from paramopt.cli import main
from paramopt.errors import SearchError
from paramopt.layout_search.search import search
from tests.helpers import run_main


def zero_bound(problem, p):
    """A stand-in lower bound, proven: (6) is a sum of weighted squares, so never below 0."""
    return 0.0


def local_search(boundary, p_max=None, *, max_solves=None, max_seconds=None, workers=1, **walk):
    """The local search by the one entry point (its old keywords spelled out once, here)."""
    budget = None if max_solves is None and max_seconds is None else Budget(solves=max_solves, seconds=max_seconds)
    return search(boundary, p_max, method="local", execution=Execution(workers=workers), budget=budget,
                  options=SearchOptions(**walk))


def exhaustive(boundary, p_max=None, workers=1):
    return search(boundary, p_max, execution=Execution(workers=workers), options=SearchOptions(authors=False))


L_SHAPE = polygon([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)], degree=2, n_ctrl=5)


def agree(local, full):
    assert full.best is not None and local.best is not None
    assert local.best.objective == pytest.approx(full.best.objective, rel=1e-9)
    assert local.lower_bound <= local.best.objective
    assert 0 <= local.gap_relative <= 1
    solved = {c.pag: c.objective for c in full.candidates}
    for c in local.candidates:  # every layout it solved is a valid one of the full search, same (6)
        assert c.pag in solved and c.objective == pytest.approx(solved[c.pag], rel=1e-9)
        assert c.id is not None and full.candidates[[g.pag for g in full.candidates].index(c.pag)].id == c.id


@pytest.mark.slow
def test_l_shape_finds_the_exhaustive_optimum():
    full = exhaustive(L_SHAPE, 4)
    local = local_search(L_SHAPE, p_max=4, max_solves=100, workers=1, bound=zero_bound)
    assert isinstance(local, SearchResult) and local.method == "local" and local.status in ("exhausted", "optimal")
    agree(local, full)
    w = local.walk
    assert w.solves_to_first <= w.solves_to_best <= local.solved
    assert w.time_to_first_s <= w.time_to_best_s <= local.time_s


@pytest.mark.slow
def test_solve_budget_is_deterministic_for_any_number_of_workers():
    runs = [local_search("hexagon", max_solves=9, workers=w, bound=zero_bound, batch=4) for w in (1, 2)]
    assert all(r.status == "solve-budget" and r.solved == 9 for r in runs)
    a, b = runs
    assert [c.pag for c in a.candidates] == [c.pag for c in b.candidates]
    assert [c.objective for c in a.candidates] == [c.objective for c in b.candidates]
    assert a.best.pag == b.best.pag and a.walk.trace[-1][::2] == b.walk.trace[-1][::2]
    assert a.deterministic


def test_budget_and_order_are_checked():
    with pytest.raises(SearchError, match="budget"):
        local_search(L_SHAPE, p_max=4)
    with pytest.raises(SearchError, match="seconds"):
        local_search(L_SHAPE, p_max=4, max_seconds=-1)
    with pytest.raises(SearchError, match="order"):
        local_search(L_SHAPE, p_max=4, max_solves=3, order="random")
    with pytest.raises(SearchError, match="valid"):
        local_search(L_SHAPE, p_max=1, max_solves=3, corners="NNNNNN")


def test_a_bound_that_meets_the_best_stops_the_search():
    full = exhaustive(L_SHAPE, 4)
    tight = full.best.objective  # a stand-in "bound" equal to the optimum: the search may stop there
    r = local_search(L_SHAPE, p_max=4, max_solves=100, workers=1, bound=lambda problem, p: tight)
    assert r.status == "optimal" and r.best.objective == pytest.approx(tight) and r.gap == pytest.approx(0, abs=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["hexagon", "muffin", "puzzle_piece_1"])  # jet and the rest: bench/local_search.py
def test_paper_example_local_search_finds_the_exhaustive_optimum(name):
    full = exhaustive(name, workers=2)
    local = local_search(name, max_solves=full.valid_pags, workers=2, bound=zero_bound)
    agree(local, full)


@pytest.mark.slow
def test_cli_local_search_writes_the_result_files(tmp_path):
    out = tmp_path / "hex"
    code, stdout, err = run_main(main, ["solve", "hexagon", "--local-search", "6", "--no-times", "-q", "-o",
                                        str(out)])
    assert code == 0, err
    assert "local search (solve-budget): 6 solves of the 34 valid PAGs (p <= 6)" in stdout  # 34: the paper's
    assert " s; files in" not in stdout  # --no-times: no seconds on stdout either (byte-identical reruns)
    code2, stdout2, _ = run_main(main, ["solve", "hexagon", "--local-search", "6", "--no-times", "-q", "-o",
                                        str(tmp_path / "again")])
    assert code2 == 0 and stdout2.replace(str(tmp_path / "again"), str(out)) == stdout
    res = json.loads((out / "result.json").read_text())
    errors = list(Draft7Validator(schema("paramopt", "result")).iter_errors(res))
    assert not errors, errors[0].message
    assert res["search"]["mode"] == "local" and res["search"]["budget"] == {"max_solves": 6}
    assert res["solved"] == 6 == len(res["candidates"])
    assert {"multipatch.xml", "multipatch.vtu", "layout.png"} <= {p.name for p in out.iterdir()}


@pytest.mark.parametrize("args,expected", [
    (["--anytime", "-3"], "number of seconds"),
    (["--anytime", "nan"], "number of seconds"),
    (["--local-search", "0"], "out of range"),
    (["--local-search", "4", "--screen", "2"], "--screen belongs to the full search"),
])
def test_cli_bad_local_search_options(tmp_path, args, expected):
    code, out, err = run_main(main, ["solve", "hexagon", *args, "-q", "-o", str(tmp_path / "x")])
    assert code == 2 and expected in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()
