"""paramopt.layout_search.shards and .cluster: the search split by generator prefixes.

The units cover the catalog in order (checked against the serial listing and the valid PAGs read from the
catalog files, condition (2) on the PAG rather than on its code); the map pass gives every valid PAG's
value under its catalog id; the sharded search equals the in-process search; tasks carry no PAGs; the
same result.json for 1 worker, 2 workers and a dask LocalCluster; a bad scheduler address is one line,
exit 2, no files.
"""
import contextlib
import json
import pickle
import random
import socket
import threading
from concurrent.futures import Executor, Future

import numpy as np
import pytest

from pagenum.generators.canonical_growth import iter_codes
from pagenum.model.corner_pattern import CornerPattern
from pagenum.model.pag import PAG
from paramopt.cli import main
from paramopt.errors import SearchError
from paramopt.geometry.corners import corner_flags
from paramopt.layout_search import cluster
from paramopt.layout_search.options import Budget, Execution, SearchOptions
from paramopt.layout_search.search import corner_pattern, search
from paramopt.layout_search.shards import Unit, map_valid, plan_units, slices, valid_codes
from paramopt.paper.valid_counts import valid_pags
from paramopt.solver.problem import Problem

STEPS = 25
UNDAMPED = {"scheme": "undamped", "steps": STEPS}  # the authors' scheme


def rows(result):
    return [(c.p, c.id, c.objective, c.solution.start_objective, c.solution.terms, c.solution.status,
             c.solution.regularity, c.solution.iterations) for c in result.candidates]


def listed(b, p, units, flags=None):
    return [item for u in units for item in valid_codes(b, u, flags)]


def filtered(b, p, flags):
    """The oracle: the full cell listed, condition (2) read on each PAG (not on its code), ids by position."""
    return [(i, c) for i, c in enumerate(iter_codes(b, p), 1) if flags is None or PAG.from_code(b, c).is_valid_for(flags)]


@pytest.mark.parametrize("b, p, unit_codes", [(6, 6, 50), (8, 7, 100), (12, 5, 10), (8, 5, 2000)])
def test_units_are_the_catalog_in_order(b, p, unit_codes):
    units = plan_units(b, p, None, unit_codes)
    serial = list(iter_codes(b, p))
    if unit_codes < len(serial):
        assert len(units) >= len(serial) / unit_codes  # as many units as asked for
    else:
        assert units == [Unit(p)]
    assert listed(b, p, units) == list(enumerate(serial, 1))


@pytest.mark.parametrize("b, p, flags", [(8, 7, "NCNCCNCC"), (10, 7, "NNCCNCCCNC"), (12, 7, "NNCCCNCCNCCC")])
def test_units_under_a_pattern_are_the_valid_pags_with_their_catalog_ids(b, p, flags):
    """G's valid-only units: the valid codes of the cell, in order, with their full-cell ids."""
    flags = tuple(CornerPattern.parse(flags, b).flags)
    units = plan_units(b, p, flags, 10)
    assert len(units) > 1
    assert listed(b, p, units, flags) == filtered(b, p, flags)


def test_units_of_early_codes(b=12, p=5):
    """(12, 5) cut at depth 6: five codes are complete before it and form units of their own."""
    units = plan_units(b, p, None, 4)
    assert any(u.codes for u in units) and any(u.codes is None for u in units)
    assert listed(b, p, units) == filtered(b, p, None)


def code_sum(problem, pags):
    """A stand-in for a bound pass: one number per PAG, checkable from its code alone."""
    return [sum(g.code) + 1000 * g.p for g in pags]


@pytest.fixture(scope="module")
def jet():
    return Problem.of("jet", scheme="undamped", steps=STEPS)


def test_map_pass_gives_each_valid_pag_its_value_and_catalog_id(jet, shared_dir):
    pattern = corner_pattern(jet.boundary, "groups")
    res = map_valid(jet, pattern, 7, code_sum, unit_codes=40)
    want = valid_pags(corner_flags(jet.boundary, "groups"), 7)  # the catalog files, condition (2) on the PAG
    assert [(int(p), int(i)) for p, i in zip(res.p, res.id)] == [(v.p, v.id) for v in want] and len(res) == 100
    cells = {p: list(iter_codes(jet.boundary.b, p)) for p in set(res.p.tolist())}
    assert res.value.tolist() == [sum(cells[p][i - 1]) + 1000 * p for p, i in zip(res.p.tolist(), res.id.tolist())]
    two = map_valid(jet, pattern, 7, code_sum, unit_codes=40, execution=Execution(workers=2))
    assert np.array_equal(two.id, res.id) and np.array_equal(two.value, res.value)


def test_map_function_must_give_one_value_per_pag(jet):
    with pytest.raises(ValueError, match="values for"):
        map_valid(jet, corner_pattern(jet.boundary, "groups"), 6, lambda problem, pags: [0.0])


class Recording(Executor):
    """Runs each task at once and records the pickled size of what it carries."""

    def __init__(self):
        self.sizes, self.pags = [], 0

    def submit(self, fn, *args):
        data = pickle.dumps((fn, args))
        self.sizes.append(len(data))
        self.pags += b"pagenum.model.pag" in data  # a pickled PAG names its module
        f = Future()
        f.set_result(fn(*args))
        return f


@pytest.fixture(scope="module")
def hexagon_full():
    return search("hexagon", settings=UNDAMPED, execution=Execution(workers=1), progress=False)


@pytest.mark.slow
def test_sharded_search_equals_the_in_process_search(hexagon_full):
    ex = Recording()
    sharded = search("hexagon", settings=UNDAMPED, execution=Execution(shards=True, executor=ex), progress=False)
    full = hexagon_full
    assert sharded.best.label == full.best.label and sharded.best.objective == full.best.objective
    assert sharded.best.authors_ids == full.best.authors_ids
    assert rows(sharded) == rows(full)
    assert sharded.best.pag.code == full.best.pag.code and sharded.multipatch.n_patches == 6
    # the rows are compact: no PAG, no patches, except on the best
    assert sum(c.pag is not None for c in sharded.candidates) == 1
    assert sum(c.solution.multipatch is not None for c in sharded.candidates) == 1
    # the tasks carry (b, unit, problem, settings), never PAGs: a few kB each
    assert ex.sizes and max(ex.sizes) < 20_000 and ex.pags == 0


@pytest.mark.slow
def test_sharded_jet_equals_in_process_bitwise():
    """Jet, corner groups: the solving tasks cut the valid PAGs into the in-process search's groups of 16
    (solve_group's rounding depends on the make-up of a group), so every number is the same."""
    how = dict(settings=UNDAMPED, progress=False, options=SearchOptions(corners="groups", authors=False))
    full = search("jet", execution=Execution(workers=1), **how)
    sharded = search("jet", execution=Execution(shards=True, workers=1), **how)
    assert (sharded.best.label, sharded.valid_pags) == (full.best.label, 100)
    assert rows(sharded) == rows(full)


def test_slices_are_the_valid_pags_in_groups():
    n_valid = [0, 5, 40, 0, 3, 17, 1]
    tasks = slices(n_valid, 16)
    flat = [(i, skip + j) for t in tasks for i, skip, take in t for j in range(take)]
    assert flat == [(i, j) for i, n in enumerate(n_valid) for j in range(n)]
    assert [sum(take for _, _, take in t) for t in tasks] == [16, 16, 16, 16, 2]


def test_ctrl_c_cancels_the_units():
    """'Ctrl-C' at the second solving task: the pending one is cancelled, the KeyboardInterrupt goes on."""
    class Interrupting(Executor):
        def __init__(self):
            self.futures = []

        def submit(self, fn, *args):
            f = Future()
            if fn.__name__ == "count_units":
                f.set_result(fn(*args))
                return f
            if self.futures:
                raise KeyboardInterrupt
            self.futures.append(f)
            return f  # never finishes: it must be cancelled

    ex = Interrupting()
    with pytest.raises(KeyboardInterrupt):
        search("hexagon", settings=UNDAMPED, execution=Execution(shards=True, executor=ex, workers=1),
               options=SearchOptions(group=4), progress=False)
    assert len(ex.futures) == 1 and all(f.cancelled() for f in ex.futures)


def test_shards_refuse_screen_and_catalog():
    with pytest.raises(SearchError, match="screen"):
        search("hexagon", method="screen", budget=Budget(solves=3), execution=Execution(shards=True), progress=False)
    with pytest.raises(SearchError, match="not both"):
        search("hexagon", execution=Execution(scheduler="tcp://127.0.0.1:1", executor=Recording()), progress=False)


def closed_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def answering():
    """``answering(reply)``: the address of a TCP server that answers every connection with ``reply`` (bytes)
    and closes it, as a web server or another service on the scheduler's port would."""
    servers = []

    def serve(reply):
        srv = socket.socket()
        srv.bind(("127.0.0.1", 0))
        srv.listen(8)
        srv.settimeout(0.2)
        stop = threading.Event()

        def loop():
            while not stop.is_set():
                try:
                    conn = srv.accept()[0]
                except OSError:
                    continue
                with conn:
                    with contextlib.suppress(OSError):
                        conn.sendall(reply)

        t = threading.Thread(target=loop, daemon=True)
        t.start()
        servers.append((srv, stop, t))
        return f"tcp://127.0.0.1:{srv.getsockname()[1]}"

    yield serve
    for srv, stop, t in servers:
        stop.set()
        t.join()
        srv.close()


@pytest.mark.parametrize("address, message", [
    ("tcp://127.0.0.1:PORT", "no scheduler listens there (connection refused)"),  # nothing listens
    ("notanaddress", "not an address"),
    ("HTTP", "not a dask scheduler (its reply is not dask's protocol"),  # a web server on the port
    ("RANDOM", "not a dask scheduler"),  # any other service
    ("CLOSE", "not a dask scheduler (it closed the connection"),
])
def test_unreachable_scheduler_is_one_line_exit_2(address, message, tmp_path, capsys, monkeypatch, answering):
    monkeypatch.setattr(cluster, "CONNECT_TIMEOUT", 0.5)
    out = tmp_path / "out"
    replies = {"HTTP": b"HTTP/1.1 400 Bad Request\r\n\r\n", "RANDOM": random.Random(7).randbytes(4096), "CLOSE": b""}
    address = answering(replies[address]) if address in replies else address.replace("PORT", str(closed_port()))
    assert main(["-q", "solve", "hexagon", "--scheduler", address, "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message in err and address in err, err
    assert len(err) <= 200 and "allocate" not in err and "EiB" not in err, err  # no numpy detail of the junk
    assert "accepts the connection but does not answer" not in err or address == "SILENT"
    assert not out.exists()


def test_scheduler_messages_quote_little_detail():
    """Whatever a failure's detail, the message stays one line of at most 200 characters."""
    long = "tcp://" + "h" * 300 + ":8786"
    with pytest.raises(SearchError) as info:
        cluster.connect(long, timeout=0.5)
    assert len(str(info.value)) <= 200 and "\n" not in str(info.value)
    assert cluster._detail(MemoryError("Unable to allocate 3.07 EiB for an array with shape " + "9" * 40)).__len__() <= 60


def test_pattern_of_the_task_is_the_searchs():
    """valid_codes reads condition (2) with the search's corner pattern (flags in the task, not objects)."""
    flags = (False, True, False, True, False, False)
    assert valid_codes(6, Unit(5), flags) == filtered(6, 5, flags)
    assert valid_codes(6, Unit(5), flags, stop=2) == filtered(6, 5, flags)[:2]


@pytest.fixture(scope="module")
def dask_cluster():
    """Two worker processes (processes=True, as on a real cluster): about 3-10 s to start on 2 cores."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            distributed.Client(c) as client:
        yield c, client


@pytest.mark.slow
def test_dask_search_equals_in_process(dask_cluster, hexagon_full):
    c, client = dask_cluster
    by_client = search("hexagon", settings=UNDAMPED, execution=Execution(scheduler=client), progress=False)
    by_address = search("hexagon", settings=UNDAMPED, execution=Execution(scheduler=c.scheduler_address),
                        progress=False)
    for other in (by_client, by_address):
        assert rows(other) == rows(hexagon_full)
        assert other.best.label == hexagon_full.best.label and other.best.objective == hexagon_full.best.objective


@pytest.mark.slow
def test_result_json_byte_identical_for_workers_and_dask(dask_cluster, tmp_path):
    c, _ = dask_cluster
    runs = {"one": ["--shards"], "two": ["--shards", "--workers", "2"], "dask": ["--scheduler", c.scheduler_address]}
    for name, extra in runs.items():
        assert main(["-q", "solve", "hexagon", "--steps", "25", "--no-times", *extra, "-o", str(tmp_path / name)]) == 0
    data = {name: (tmp_path / name / "result.json").read_bytes() for name in runs}
    assert data["one"] == data["two"] == data["dask"]
    res = json.loads(data["one"])
    assert res["valid_pags"] == len(res["candidates"]) == res["solved"] > 0 and res["best"]["pag"]["code"]


@pytest.mark.slow
def test_pruned_search_on_dask_equals_the_exhaustive_search(dask_cluster, hexagon_full):
    """--prune --scheduler: the pruned search's bound and solve tasks on the dask workers give the
    exhaustive choice, bitwise, and the same result.json as the pruned search on the local pool."""
    c, client = dask_cluster
    pruned = search("hexagon", method="prune", settings=UNDAMPED, execution=Execution(scheduler=client), progress=False)
    assert pruned.best.label == hexagon_full.best.label and pruned.best.objective == hexagon_full.best.objective
    assert pruned.solved <= pruned.valid_pags == hexagon_full.valid_pags


@pytest.mark.slow
def test_sharded_pruned_search_is_the_in_process_one(dask_cluster, tmp_path):
    """--prune (G lists the valid PAGs unit by unit as tasks of the workers): the same result.json, bounds,
    solved set and pruning in this process, with --shards, on 2 workers and on dask."""
    c, _ = dask_cluster
    runs = {"parent": [], "one": ["--shards"], "two": ["--shards", "--workers", "2"],
            "dask": ["--scheduler", c.scheduler_address]}
    for name, extra in runs.items():
        assert main(["-q", "solve", "hexagon", "--steps", "25", "--no-times", "--prune", *extra,
                     "-o", str(tmp_path / name)]) == 0
    data = {name: (tmp_path / name / "result.json").read_bytes() for name in runs}
    assert data["parent"] == data["one"] == data["two"] == data["dask"]
    res = json.loads(data["one"])
    assert 0 < res["solved"] < res["valid_pags"] and res["best"]["pag"]["code"]
