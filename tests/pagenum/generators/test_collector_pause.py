"""Generator G pauses Python's cyclic garbage collector only while it searches a shard.

The caller's own code (the body of its loop over the codes, and all after it) runs
with the collector as the caller left it, whatever G does, and also when G fails.
"""
import gc

import pytest

from pagenum.generators import canonical_growth, growth_rules
from pagenum.generators.growth_rules import ShapeRules


@pytest.fixture
def collector_state():
    enabled = gc.isenabled()
    yield
    (gc.enable if enabled else gc.disable)()


@pytest.mark.parametrize("enabled", [True, False])
def test_the_callers_code_runs_with_the_collector_as_it_was(enabled, collector_state):
    (gc.enable if enabled else gc.disable)()
    seen = {gc.isenabled() for _ in canonical_growth.iter_codes(10, 7)}
    assert seen == {enabled}
    assert gc.isenabled() is enabled


def test_the_collector_is_paused_while_g_searches(monkeypatch, collector_state):
    gc.enable()
    inside = []
    entry = ShapeRules.entry

    def watched(self, region, dart):
        inside.append(gc.isenabled())
        return entry(self, region, dart)

    monkeypatch.setattr(ShapeRules, "entry", watched)
    monkeypatch.setattr(growth_rules, "_TABLES", {})  # nothing learnt yet: G asks for every entry
    n = sum(1 for _ in canonical_growth.iter_codes(8, 7))
    assert n > 0 and inside and not any(inside)
    assert gc.isenabled()


def test_an_error_inside_the_search_restores_the_collector(monkeypatch, collector_state):
    gc.enable()

    def broken(self, region, dart):
        raise RuntimeError("inside G")

    monkeypatch.setattr(ShapeRules, "entry", broken)
    monkeypatch.setattr(growth_rules, "_TABLES", {})
    with pytest.raises(RuntimeError, match="inside G"):
        list(canonical_growth.CanonicalGrowth(10, 8, canonical_growth.rules_for(10, 8)).run())
    assert gc.isenabled()
