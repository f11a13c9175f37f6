"""paramopt.layout_search.search: the search of §3 over all valid PAGs, on the paper's hexagon (§4.1, Table 1)
and jet (Table 2); the same result for every executor; screening; errors."""
import importlib.util
from concurrent.futures import Executor, Future

import numpy as np
import pytest

from pagenum.generators.canonical_growth import iter_codes
from pagenum.io.catalog import write_catalog
from paramopt.errors import SearchError
from paramopt.geometry.boundary import Boundary
from paramopt.geometry.corners import corner_flags
from paramopt.layout_search.options import Budget, Execution, SearchOptions
from paramopt.layout_search.search import search
from paramopt.paper.valid_counts import valid_pags
from paramopt.solver.settings import Status
from paramopt.solver.solve import solve

STEPS = 25  # the authors' scheme: linear start (5), then 25 undamped Gauss-Newton steps on (6)
UNDAMPED = {"scheme": "undamped", "steps": STEPS}
ONE = Execution(workers=1)  # in this process


@pytest.fixture(scope="module")
def hexagon(shared_dir):
    return Boundary.from_file(shared_dir / "geometries" / "hexagon.json")


@pytest.fixture(scope="module")
def full(hexagon, reference_catalogs):
    return search(hexagon, settings=UNDAMPED, execution=ONE, progress=False)


def _key(result):
    return [(c.p, c.id, c.objective, c.solution.status, c.solution.regularity, c.solution.iterations)
            for c in result.candidates]


def test_hexagon_best_is_a_pag_the_paper_names(full, hexagon):
    assert full.valid_pags == len(full.candidates) == hexagon.meta["paper_result"]["valid_pags"] == 34
    assert [(c.p, c.id) for c in full.candidates] == sorted((c.p, c.id) for c in full.candidates)
    best = full.best
    assert best.regular and best.solution is not None and full.multipatch.n_patches == 6
    # the optimum ties between the symmetric images (6|6|4) and (6|6|16) of the authors' Top6
    assert set(best.authors_ids) & {"(6|6|4)", "(6|6|16)"}
    twin = next(c for c in full.candidates if "(6|6|16)" in c.authors_ids)
    assert twin.objective == pytest.approx(best.objective, rel=1e-9)
    assert best.objective == pytest.approx(1467.6, abs=0.05)
    low = min(c.objective for c in full.candidates if c.regular)
    assert best.objective <= low * (1 + 1e-9)
    assert all(c.authors_id == c.authors_ids[0] for c in full.candidates)
    assert {c.solution.regularity for c in full.candidates} <= {"certified-regular", "certified-singular",
                                                                 "undecided"}
    assert full.solved == 34


def test_candidates_equal_solve_run_directly(full, hexagon):
    """A candidate of the search (solved in a group of 16) is what solve() gives alone."""
    for c in (full.best, full.candidates[0], full.candidates[17]):
        direct = solve(hexagon, c.pag, weights=hexagon.meta["weights"],
                       start_weights=hexagon.meta["initial_weights"], scheme="undamped", steps=STEPS)
        got = c.solution
        assert got.objective == pytest.approx(direct.objective, rel=1e-9)
        assert got.start_objective == pytest.approx(direct.start_objective, rel=1e-9)
        assert (got.status, got.iterations) == (direct.status, direct.iterations)
        assert got.regularity == direct.regularity
        assert got.certificate.min_det == pytest.approx(direct.certificate.min_det, rel=1e-6)
        for name, value in direct.terms.items():
            assert got.terms[name] == pytest.approx(value, rel=1e-9, abs=1e-9)


@pytest.mark.slow
def test_same_result_for_every_executor(full, hexagon):
    from distributed import Client, LocalCluster

    two = search(hexagon, settings=UNDAMPED, execution=Execution(workers=2), progress=False)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        dask = search(hexagon, settings=UNDAMPED, execution=Execution(executor=client.get_executor()),
                      progress=False)
    for other in (two, dask):
        assert _key(other) == _key(full)  # bitwise
        assert other.best.label == full.best.label and other.best.objective == full.best.objective
        assert [c.authors_ids for c in other.candidates] == [c.authors_ids for c in full.candidates]


def test_jet_with_corner_groups(shared_dir):
    jet = Boundary.from_file(shared_dir / "geometries" / "jet.json")
    # screening with K = 1: every valid PAG gets its structure and linear start, one Gauss-Newton
    result = search(jet, method="screen", budget=Budget(solves=1), execution=ONE, progress=False,
                    options=SearchOptions(corners="groups", authors=False))
    flags = corner_flags(jet, "groups")
    assert result.p_max == 7 and result.valid_pags == jet.meta["paper_result"]["valid_pags"] == 100
    assert [(c.p, c.id) for c in result.candidates] == [(v.p, v.id) for v in valid_pags(flags, 7)]
    assert result.solved == 1
    assert sum(c.solution.status == Status.SCREENED_OUT for c in result.candidates) == 99
    geometry = search(jet, method="screen", budget=Budget(solves=1), execution=ONE, progress=False,
                      options=SearchOptions(authors=False))
    assert geometry.valid_pags == len(valid_pags(corner_flags(jet, "geometry"), 7)) == 42
    # the count without listing (the ear recursion) against what the search listed
    assert result.valid_total == 100 and geometry.valid_total == 42


def test_the_listing_bar_has_its_total_at_once(hexagon, monkeypatch):
    """In this process the valid PAGs are listed under a bar whose total, the count without listing (the ear
    recursion), is there before the first PAG and equals what was listed."""
    from paramopt.layout_search import valid_stream

    bars = []
    real = valid_stream.progress_bar

    def recording(progress, desc, total=None, unit=" PAG"):
        bar = real(True, desc, total, unit)
        bars.append((desc, bar))
        return bar

    monkeypatch.setattr(valid_stream, "progress_bar", recording)
    result = search(hexagon, method="screen", budget=Budget(solves=1), execution=ONE, progress=True)
    (bar,) = [b for d, b in bars if "listing" in d]
    assert bar.total == bar.n == result.valid_pags == len(result.candidates) == 34


@pytest.mark.slow
def test_catalog_input_gives_the_same_candidates(full, hexagon, tmp_path):
    path = tmp_path / "b6.jsonl"
    write_catalog(path, 6, ((p, iter_codes(6, p)) for p in range(1, 7)))
    via = search(hexagon, settings=UNDAMPED, execution=ONE, progress=False, options=SearchOptions(catalog=[path]))
    assert _key(via) == _key(full)


def test_screening(full, hexagon):
    wide = search(hexagon, method="screen", settings=UNDAMPED, execution=ONE, progress=False, budget=Budget(solves=8))
    # other groups than the full search's: the same to rounding
    assert wide.best.label == full.best.label and wide.best.objective == pytest.approx(full.best.objective, rel=1e-12)
    assert wide.solved == 8
    assert sum(c.solution.status != Status.SCREENED_OUT for c in wide.candidates) == 8
    one = search(hexagon, method="screen", settings=UNDAMPED, execution=ONE, progress=False, budget=Budget(solves=1))
    solved = [c for c in one.candidates if c.solution.status != Status.SCREENED_OUT]
    assert len(solved) == 1 and solved[0].solution.certificate is not None
    assert one.valid_pags == 34
    lowest = min(full.candidates, key=lambda c: c.solution.start_objective).solution.start_objective
    assert solved[0].solution.start_objective == pytest.approx(lowest, rel=1e-12)
    out = [c for c in one.candidates if c.solution.status == Status.SCREENED_OUT]
    assert all(not c.regular and c.solution.start_objective >= solved[0].solution.start_objective for c in out)
    assert all(c.solution.regularity == "screened-out" for c in out)
    assert one.best is solved[0] or one.best is None


@pytest.mark.parametrize("screen", [0, -2, 1.5, True])
def test_screen_must_be_a_positive_count(hexagon, screen):
    with pytest.raises(SearchError, match=r"Budget\(solves="):
        search(hexagon, method="screen", budget=Budget(solves=screen), execution=ONE)


def test_no_valid_pag_is_a_clear_error(hexagon):
    with pytest.raises(SearchError) as info:
        search(hexagon, p_max=2, execution=ONE, progress=False, options=SearchOptions(corners=[True] * 6))
    msg = str(info.value)
    assert "p_max" in msg and "NNNNNN" in msg and "p <= 2" in msg
    if importlib.util.find_spec("pagenum.theory.fewest"):
        assert "p_max >= 8" in msg  # pagenum.theory.fewest: six non-convex corners need 8 patches


def test_p_max_too_large_to_generate(hexagon):
    with pytest.raises(SearchError, match="catalog"):
        search(hexagon, p_max=13, progress=False)


def test_ctrl_c_cancels_and_reraises(hexagon):
    class Interrupting(Executor):
        """Runs the listing, then the first solving task, then 'Ctrl-C' at the next submit."""

        def __init__(self):
            self.futures = []

        def submit(self, fn, *args):
            if fn.__name__ == "packed_units":  # pass 1, the listing
                f = Future()
                f.set_result(fn(*args))
                return f
            if self.futures:
                raise KeyboardInterrupt
            f = Future()
            self.futures.append(f)
            return f  # never finishes: it must be cancelled

    ex = Interrupting()
    with pytest.raises(KeyboardInterrupt):
        search(hexagon, settings=UNDAMPED, execution=Execution(executor=ex), options=SearchOptions(group=4),
               progress=False)
    assert ex.futures and all(f.cancelled() for f in ex.futures)


def test_damped_mode_no_worse_than_25_steps(full, hexagon):
    damped = search(hexagon, p_max=6, execution=ONE, progress=False)
    assert damped.best.regular
    assert damped.best.objective <= full.best.objective * (1 + 1e-6)
    assert np.isfinite([c.objective for c in damped.candidates]).all()


def test_catalog_must_cover_the_cells(hexagon, tmp_path):
    path = tmp_path / "b6.jsonl"
    write_catalog(path, 6, ((p, iter_codes(6, p)) for p in range(1, 5)))
    with pytest.raises(SearchError, match=r"p = \[5, 6\]"):
        search(hexagon, options=SearchOptions(catalog=path), progress=False)
