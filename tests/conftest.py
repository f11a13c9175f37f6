"""Shared fixtures.  The shared material (paper, geometries, authors' catalogs)
is found exactly as the package finds it (:func:`pagenum.shared.shared_dir`:
``$PAG_SHARED``, else ``../shared``); tests that need it skip, naming where
they looked, when it is absent."""
import os

import pytest

from pagenum.shared import shared_dir as find_shared


def _where():
    env = os.environ.get("PAG_SHARED")
    return f"$PAG_SHARED={env}" if env else "$PAG_SHARED (unset) or ../shared beside the checkout"


@pytest.fixture(scope="session")
def shared_dir():
    """The shared folder; tests that need it skip without it."""
    root = find_shared()
    if root is None:
        pytest.skip(f"the shared material (paper, geometries, authors' catalogs) was not found at {_where()}")
    return root


@pytest.fixture(scope="session")
def reference_catalogs(shared_dir):
    path = shared_dir / "reference-catalogs"
    if not (path / "Top6.xml").is_file():
        pytest.skip(f"the authors' catalogs are not in {path}")
    return path


# ------------------------------------------------------------------ the fast/slow split
# `pytest -m "not slow"` is the loop a developer runs (README); CI runs it and then `-m slow`.  A test
# without the marker should take well under FAST_LIMIT seconds on a quiet machine: the summary lists
# those that took longer, and the run fails when one took longer than `--fast-limit` (default 20 s:
# generous, because the machine may be busy; `--fast-limit inf` turns it off).  In a `-m "not slow"` run a test file whose every
# test is marked slow fails the run too: every area keeps some fast coverage.
FAST_LIMIT = 2.0
SLOW_ONLY_FILES = {  # test file -> where its area has fast tests
    "tests/test_fuzz.py": "the readers and options: test_hostile_input.py and the test_bad_input.py files",
    "tests/test_install.py": "the editable install every test imports; the examples: paramopt/test_examples.py",
    "tests/pagenum/tables/test_table_a3.py": "`pagenum table` on small ranges: pagenum/tables/test_kept.py",
    "tests/pagenum/generators/test_properties_pags.py": "G1-G3 of every PAG of small cells: pagenum/oracles/test_check.py",
}
_split = {"times": {}, "slow_only": []}


def pytest_addoption(parser):
    parser.addoption("--fast-limit", type=float, default=20.0, metavar="SECONDS",
                     help="fail the run if a test not marked slow takes longer than SECONDS (default 20; "
                          "setup + call + teardown; inf: never); those over 2 s are listed in any case")


def pytest_configure(config):
    _split.update(times={}, slow_only=[])


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Before `-m` deselects, in a `-m "not slow"` run over whole files: the files with no fast test."""
    whole_files = not config.getoption("keyword") and not any("::" in arg for arg in config.args)
    if whole_files and "not slow" in (config.getoption("markexpr") or ""):
        fast = {}
        for item in items:
            fast[item.path] = fast.get(item.path, False) or item.get_closest_marker("slow") is None
        _split["slow_only"] = sorted(name for name in (str(path.relative_to(config.rootpath))
                                                       for path, has_fast in fast.items() if not has_fast)
                                     if name not in SLOW_ONLY_FILES)


def pytest_runtest_logreport(report):
    if "slow" not in report.keywords:
        _split["times"][report.nodeid] = _split["times"].get(report.nodeid, 0.0) + report.duration


def _over(limit):
    return sorted(((t, nodeid) for nodeid, t in _split["times"].items() if t > limit), reverse=True)


def pytest_terminal_summary(terminalreporter, config):
    over = _over(FAST_LIMIT)
    if over:
        terminalreporter.section(f"tests not marked slow that took over {FAST_LIMIT:g} s")
        for t, nodeid in over:
            terminalreporter.write_line(f"{t:7.2f} s  {nodeid}")
        terminalreporter.write_line("mark them @pytest.mark.slow (keeping a fast test of their area) or make them "
                                    "faster; a busy machine inflates these times")
    limit = config.getoption("--fast-limit")
    if limit is not None and _over(limit):
        terminalreporter.write_line(f"{len(_over(limit))} test(s) not marked slow took over --fast-limit {limit:g} s",
                                    red=True)
    for name in _split["slow_only"]:
        terminalreporter.write_line(f"{name}: every test is marked slow; keep a fast test of its area", red=True)


def pytest_sessionfinish(session, exitstatus):
    limit = session.config.getoption("--fast-limit")
    if exitstatus == 0 and (_split["slow_only"] or (limit is not None and _over(limit))):
        session.exitstatus = pytest.ExitCode.TESTS_FAILED
