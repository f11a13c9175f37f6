"""Exact pruning (search(method="prune"), paramopt solve --prune): the same best PAG and (6), bit for bit, as
the exhaustive search on paper examples; the stop rule (no unsolved PAG has a lower bound within the tie
tolerance of the best, and each one's solved (6) is above it); the command line and its result.json."""
import json
from concurrent.futures import Executor, Future

import numpy as np
import pytest

from paramopt.cli import main
from paramopt.layout_search.options import Execution, SearchOptions
from paramopt.layout_search.pruned import threshold
from paramopt.layout_search.search import search
from tests.helpers import run_main
from tests.paramopt.io.test_result_file import L_SHAPE, validate

UNDAMPED = {"scheme": "undamped", "steps": 25}  # the authors' scheme


def compare(name, settings):
    how = dict(settings=settings, execution=Execution(workers=1), options=SearchOptions(corners="groups", authors=False))
    full = search(name, **how)
    pruned = search(name, method="prune", **how)
    assert pruned.valid_pags == full.valid_pags
    assert pruned.best.label == full.best.label and pruned.best.objective == full.best.objective
    assert pruned.solved == len(pruned.candidates) == full.valid_pags - pruned.pruning.unsolved
    # the stop rule, checked against the exhaustive run: every unsolved PAG's bound is above the
    # threshold, and its bound is below its own solved (6)
    solved = {(c.p, c.id) for c in pruned.candidates}
    thr = threshold(full.best.objective, 1e-9)
    for c, lb in zip(full.candidates, pruned.pruning.bounds):
        assert lb <= c.objective or not np.isfinite(c.objective)
        if (c.p, c.id) not in solved:
            assert lb > thr
    for c in pruned.candidates:  # a solved PAG: the same bits as in the exhaustive search
        assert c.objective == full.candidates[c.index].objective
    return full, pruned


def test_pruned_equals_exhaustive_hexagon():
    full, pruned = compare("hexagon", UNDAMPED)
    assert pruned.solved < full.valid_pags


@pytest.mark.slow
@pytest.mark.parametrize("name", ["jet", "muffin", "puzzle_piece_1", "tunnel", "yacht"])
def test_pruned_equals_exhaustive(name):
    compare(name, UNDAMPED)


@pytest.mark.slow
def test_cli_prune_writes_a_valid_result(tmp_path):
    geo = tmp_path / "L.csv"
    geo.write_text(L_SHAPE)
    code, out, err = run_main(main, ["-q", "solve", str(geo), "--p-max", "4", "--prune", "--no-times",
                                     "-o", str(tmp_path / "out")])
    assert code == 0, err
    res = json.loads((tmp_path / "out" / "result.json").read_text())
    validate(res, "result")
    assert res["pruning"]["exact"] is True and res["solved"] == len(res["candidates"])
    assert res["solved"] + res["pruning"]["unsolved"] == res["valid_pags"]
    assert all(c["lower_bound"] <= c["objective"] for c in res["candidates"])
    stop = res["pruning"]["stop_bound"]
    best = res["best"]["objective"]
    assert stop is None or stop > best
    code, out2, err = run_main(main, ["-q", "solve", str(geo), "--p-max", "4", "--no-times", "-o", str(tmp_path / "full")])
    full = json.loads((tmp_path / "full" / "result.json").read_text())
    assert full["best"]["label"] == res["best"]["label"] and full["best"]["objective"] == best
    assert full["pruning"] is None and all(c["lower_bound"] is None for c in full["candidates"])


def test_prune_and_screen_exclude_each_other(tmp_path):
    code, out, err = run_main(main, ["solve", "hexagon", "--prune", "--screen", "3", "-o", str(tmp_path / "o")])
    assert code == 2 and "--prune and --screen exclude each other" in err and not (tmp_path / "o").exists()
    assert len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_pruned_result_does_not_depend_on_the_workers():
    from paramopt.io.result_json import result_json

    one, two = (search("jet", method="prune", settings=UNDAMPED, execution=Execution(workers=w),
                       options=SearchOptions(corners="groups")) for w in (1, 2))
    assert json.dumps(result_json(one, times=False)) == json.dumps(result_json(two, times=False))



class Immediate(Executor):
    """Runs each task at once."""

    def submit(self, fn, *args):
        f = Future()
        f.set_result(fn(*args))
        return f


def test_rounds_solved_ahead_give_the_rounds_result(monkeypatch):
    """With 16 workers the rounds' groups (here of 2 PAGs: rounds of 8) go out 16 ahead (Lookahead); the
    solved set, the bounds, the best and its bits are those of the rounds one after the other (in-process),
    and groups went out before their round."""
    from paramopt.layout_search import pruned

    how = {"settings": UNDAMPED, "options": SearchOptions(corners="groups", authors=False, group=2)}
    one = search("hexagon", method="prune", execution=Execution(workers=1), **how)
    early, solutions = [], pruned.Lookahead.solutions

    def recording(self, lo, hi, wanted):
        out = solutions(self, lo, hi, wanted)
        early.append(self.next - 1 - (hi - 1) // self.group)  # groups out beyond this round
        return out

    monkeypatch.setattr(pruned.Lookahead, "solutions", recording)
    many = search("hexagon", method="prune", execution=Execution(executor=Immediate(), workers=16), **how)
    assert [(c.p, c.id, c.objective) for c in many.candidates] == [(c.p, c.id, c.objective) for c in one.candidates]
    assert np.array_equal(many.pruning.bounds, one.pruning.bounds)
    assert (many.pruning.unsolved, many.pruning.stop_bound, many.pruning.rounds) == \
        (one.pruning.unsolved, one.pruning.stop_bound, one.pruning.rounds)
    assert many.best.label == one.best.label and many.best.objective == one.best.objective
    assert one.pruning.rounds > 1 and max(early) > 0
