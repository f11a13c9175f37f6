"""The one entry point paramopt.search(boundary, p_max, method=..., settings=, execution=, budget=, progress=,
options=): every method gives one SearchResult; a request that does not combine is one SearchError before any
work (one line, exit 2 at the command line); the calls before method= warn and give the same result."""
import concurrent.futures
import itertools
import json

import pytest

import paramopt
from paramopt import Budget, Execution, SearchOptions, SearchResult
from paramopt.cli import main
from paramopt.errors import ParamoptError, SearchError
from paramopt.io.result_json import result_json
from paramopt.layout_search.search import search
from tests.helpers import run_main

SETTINGS = {"scheme": "undamped", "steps": 25}  # the authors' scheme, the fastest solves
HEX, P = "hexagon", 4  # the paper's hexagon (§4.1), its smallest cells: a few valid PAGs


def same_json(a, b):
    return json.dumps(result_json(a, times=False), sort_keys=True) == json.dumps(result_json(b, times=False),
                                                                               sort_keys=True)


@pytest.fixture(scope="module")
def exhaustive():
    return search(HEX, P, method="exhaustive", settings=SETTINGS, execution=Execution(workers=1))


def test_the_search_takes_at_most_eight_parameters():
    import inspect

    assert len(inspect.signature(search).parameters) <= 8
    assert paramopt.search is search and paramopt.SearchResult is SearchResult


@pytest.mark.parametrize("method, budget, exact", [
    ("prune", None, True), ("screen", Budget(solves=3), False), ("local", Budget(solves=5), False)])
def test_every_method_gives_one_search_result(exhaustive, method, budget, exact):
    r = search(HEX, P, method=method, settings=SETTINGS, execution=Execution(workers=1), budget=budget)
    assert type(r) is type(exhaustive) is SearchResult
    assert (r.method, r.exact, exhaustive.method, exhaustive.exact) == (method, exact, "exhaustive", True)
    assert exhaustive.gap is None and exhaustive.lower_bound is None  # no bound is computed there
    low = min(c.objective for c in exhaustive.candidates if c.regular)
    if exact:  # the exhaustive search's choice, bit for bit, and a proven bound below it
        assert (r.best.p, r.best.id, r.best.objective) == (exhaustive.best.p, exhaustive.best.id, low)
    else:  # a heuristic: a certified-regular layout among the valid ones, never below the optimum
        assert r.best is not None and r.best.regular and r.best.objective >= low
    if method in ("prune", "local"):
        assert r.lower_bound is not None and r.gap == pytest.approx(r.best.objective - r.lower_bound)
        assert 0 <= r.lower_bound <= low
    assert r.solved <= len(r.candidates) <= exhaustive.valid_pags == len(exhaustive.candidates)
    assert str(r).count("\n") == 0


def test_the_exhaustive_search_split_by_prefixes_is_the_same_result(exhaustive):
    r = search(HEX, P, settings=SETTINGS, execution=Execution(workers=1, shards=True))
    assert r.method == "exhaustive" and r.exact
    assert [(c.p, c.id, c.objective) for c in r.candidates] == [(c.p, c.id, c.objective)
                                                                for c in exhaustive.candidates]
    assert same_json(r, exhaustive)


BAD = [
    ({"method": "prune", "budget": Budget(solves=3)}, "takes no"),
    ({"method": "exhaustive", "budget": Budget(seconds=1.0)}, "takes no"),
    ({"method": "screen"}, "needs K"),
    ({"method": "screen", "budget": Budget(solves=3, seconds=1.0)}, "time budget"),
    ({"method": "local"}, "needs a budget"),
    ({"method": "prune", "execution": Execution(shards=True), "options": SearchOptions(catalog="x.jsonl")}, "catalog"),
    ({"method": "screen", "budget": Budget(solves=3), "execution": Execution(shards=True)}, "does not combine"),
    ({"method": "local", "budget": Budget(solves=3), "execution": Execution(scheduler="tcp://127.0.0.1:1")},
     "split the full search"),
    ({"method": "local", "budget": Budget(solves=3), "options": SearchOptions(catalog="x.jsonl")}, "catalog"),
    ({"execution": Execution(shards=True), "options": SearchOptions(catalog="x.jsonl")}, "catalog"),
    ({"options": SearchOptions(order="bound")}, "belong to method='local'"),
    ({"method": "best"}, "one of"),
    ({"execution": Execution(executor=concurrent.futures.ThreadPoolExecutor(1), scheduler="tcp://h:1")},
     "not both"),
    ({"execution": 4}, "Execution"),
]


@pytest.mark.parametrize("request_, words", BAD)
def test_a_request_that_does_not_combine_is_one_error_before_any_work(monkeypatch, request_, words):
    from paramopt.layout_search import cluster

    monkeypatch.setattr(cluster, "executor_for", lambda *a: pytest.fail("work started"))
    with pytest.raises(SearchError, match=words) as e:
        search(HEX, P, settings=SETTINGS, **request_)
    assert "\n" not in str(e.value) and isinstance(e.value, ParamoptError)


@pytest.mark.parametrize("value", [
    lambda: Execution(workers=0), lambda: Execution(executor=object()), lambda: Budget(),
    lambda: Budget(solves=1.5), lambda: Budget(seconds=float("nan")), lambda: SearchOptions(group=0),
    lambda: SearchOptions(tie_rtol=-1)])
def test_each_value_checks_its_fields(value):
    with pytest.raises(SearchError) as e:
        value()
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("args", [
    ["--screen", "3", "--shards"], ["--screen", "3", "--scheduler", "tcp://127.0.0.1:1"],
    ["--local-search", "4", "--shards"], ["--anytime", "5", "--prune"], ["--prune", "--screen", "3"],
    ["--screen", "3", "--local-search", "4"]])
def test_the_command_line_says_it_in_one_line_and_exits_2(tmp_path, args):
    code, _out, err = run_main(main, ["-q", "solve", HEX, "--p-max", str(P), *args, "-o", str(tmp_path / "o")])
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and args[0] in lines[0] and "Traceback" not in err, err
    assert not (tmp_path / "o").exists()


def test_methods_asked_by_flags_are_one_or_one_error():
    from paramopt.layout_search.options import METHODS
    from paramopt.layout_search.plan import one_method

    assert one_method([]) == "exhaustive"
    assert all(one_method([m]) == m for m in METHODS)
    for pair in itertools.combinations(("prune", "screen", "local"), 2):
        for asked in (pair, pair[::-1]):
            with pytest.raises(SearchError) as e:
                one_method(asked)
            assert "\n" not in str(e.value) and all(f"method='{m}'" in str(e.value) for m in pair), str(e.value)


def test_the_old_keywords_warn_and_give_the_same_result(exhaustive):
    with pytest.warns(DeprecationWarning, match="deprecated"):
        old = search(HEX, p_max=P, steps=25, workers=1)
    assert same_json(old, exhaustive)
    with pytest.warns(DeprecationWarning):
        old = search(HEX, P, steps=25, workers=1, screen=3)
    new = search(HEX, P, method="screen", settings=SETTINGS, execution=Execution(workers=1), budget=Budget(solves=3))
    assert old.method == "screen" and same_json(old, new)
    with pytest.warns(DeprecationWarning), pytest.raises(SearchError, match="screen = 0"):
        search(HEX, P, screen=0, workers=1)  # the error names the keyword the caller wrote


@pytest.mark.parametrize("typo, near", [("mehtod", "method"), ("exectuion", "execution"), ("wokers", "workers"),
                                        ("colour", None)])
def test_a_misspelt_keyword_is_a_type_error_of_search(typo, near):
    with pytest.raises(TypeError) as e:
        search(HEX, P, **{typo: 1})
    assert str(e.value).startswith(f"search() got an unexpected keyword argument {typo!r}")
    assert (f"did you mean {near!r}" in str(e.value)) if near else "did you mean" not in str(e.value)


def test_the_old_local_search_warns_and_gives_the_same_result():
    from paramopt.layout_search import local

    with pytest.warns(DeprecationWarning):
        old = local.local_search(HEX, p_max=P, steps=25, workers=1, max_solves=5, batch=4)
    new = search(HEX, P, method="local", settings=SETTINGS, execution=Execution(workers=1), budget=Budget(solves=5),
                 options=SearchOptions(batch=4))
    assert same_json(old, new) and new.walk.start_solves >= 1
    with pytest.warns(DeprecationWarning):
        assert local.LocalSearchResult is SearchResult
    with pytest.warns(DeprecationWarning, match="solved"):
        assert old.solves == new.solved == 5
    with pytest.warns(DeprecationWarning), pytest.raises(SearchError, match="max_seconds = -1"):
        local.local_search(HEX, p_max=P, max_seconds=-1)


def test_generation_limits_of_p_max():
    """G lists up to p = 12 for a search that keeps a Solution per PAG; the pruned search, which keeps only
    compact codes of the valid PAGs, up to G's listing limit 14; one line each beyond."""
    from paramopt.layout_search.plan import plan
    from paramopt.layout_search.search import corner_pattern, problem_of

    problem = problem_of("ship", None)
    pattern = corner_pattern(problem.boundary, "geometry")
    for how in (plan("exhaustive"), plan("exhaustive", Execution(shards=True))):
        with pytest.raises(SearchError, match=r"at most 12 \(14 for --prune") as e:
            how.check(problem, 13, pattern)
        assert "\n" not in str(e.value)
    plan("prune").check(problem, 14, pattern)
    plan("prune", Execution(shards=True)).check(problem, 14, pattern)
    with pytest.raises(SearchError, match="at most 14;"):
        plan("prune").check(problem, 15, pattern)


def test_the_pool_is_sized_by_the_tasks_where_they_are_counted(monkeypatch):
    """A search of a few PAGs asks for no more processes than it has solve groups (the valid PAGs, counted
    without listing, over the group size): 8 workers asked, one group of the hexagon's p <= 3."""
    import paramopt.layout_search.search as search_module

    real, asked = search_module.executor_for, []

    def recording(execution, tasks=None):
        asked.append(tasks)
        return real(execution, tasks)

    monkeypatch.setattr(search_module, "executor_for", recording)
    r = search(HEX, 3, settings=SETTINGS, execution=Execution(workers=8), options=SearchOptions(group=2))
    assert asked == [-(-r.valid_pags // 2)] and 0 < asked[0] < 8
    search(HEX, 3, method="local", settings=SETTINGS, execution=Execution(workers=2), budget=Budget(solves=2))
    assert asked[-1] is None  # the local search's solves are not known ahead
