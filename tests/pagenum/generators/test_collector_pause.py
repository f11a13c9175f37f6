"""Generator G pauses Python's cyclic garbage collector only while it searches a shard,
and keeps its tables out of the collector's walks only while a stream runs.

The caller's own code (the body of its loop over the codes, and all after it) runs
with the collector as the caller left it, whatever G does, and also when G fails;
after a stream nothing is frozen that was not frozen before, and the caller's
garbage cycles are collected (:mod:`pagenum.generators.collector`).
"""
import gc
import weakref

import pytest

from pagenum.generators import canonical_growth, collector, growth_rules
from pagenum.generators.growth_rules import ShapeRules


@pytest.fixture(autouse=True)
def collector_state(monkeypatch):
    """The collector as it was, and a process that has not seen a foreign freeze yet."""
    monkeypatch.setitem(collector._STATE, "foreign", False)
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


class Node:
    """A caller's object in a reference cycle (only the cyclic collector frees it)."""

    def __init__(self):
        self.me = self


def test_nothing_stays_frozen_after_a_stream_and_the_callers_cycles_are_collected(monkeypatch, collector_state):
    monkeypatch.setattr(growth_rules, "_TABLES", {})  # a cold listing: shards that learn freeze
    gc.enable()
    assert gc.get_freeze_count() == 0
    nodes = [Node()]
    gone = weakref.ref(nodes[0])
    frozen_with_it = False
    for k, _ in enumerate(canonical_growth.iter_codes(12, 8)):
        if nodes and k % 100 == 0 and gc.get_freeze_count() > 0:
            frozen_with_it = True  # the caller's cycle was frozen with G's tables; now it is dropped
            nodes.clear()
    assert frozen_with_it
    assert gc.get_freeze_count() == 0
    gc.collect()
    assert gone() is None


def test_a_stream_left_early_or_failing_unfreezes(monkeypatch, collector_state):
    gc.enable()
    froze = []
    freeze = gc.freeze

    def counted_freeze():
        froze.append(1)
        freeze()

    monkeypatch.setattr(gc, "freeze", counted_freeze)
    monkeypatch.setattr(growth_rules, "_TABLES", {})
    stream = canonical_growth.iter_codes(12, 8)
    while not froze:
        next(stream)
    stream.close()  # left while frozen
    assert gc.get_freeze_count() == 0
    entry = ShapeRules.entry

    def breaks_after_a_freeze(self, region, dart):
        if froze:
            raise RuntimeError("inside G")
        return entry(self, region, dart)

    monkeypatch.setattr(ShapeRules, "entry", breaks_after_a_freeze)
    monkeypatch.setattr(growth_rules, "_TABLES", {})
    froze.clear()
    with pytest.raises(RuntimeError, match="inside G"):
        list(canonical_growth.iter_codes(12, 8))
    assert froze and gc.get_freeze_count() == 0 and gc.isenabled()


def test_a_process_that_froze_objects_itself_is_left_alone(monkeypatch, collector_state):
    monkeypatch.setattr(growth_rules, "_TABLES", {})  # G learns its tables again: thousands of new objects
    gc.enable()
    gc.freeze()
    try:
        mine = gc.get_freeze_count()  # falls as frozen objects are freed; grows only by a freeze
        # (counting walks the frozen objects: asked every 500 codes)
        seen = [gc.get_freeze_count() for k, _ in enumerate(canonical_growth.iter_codes(12, 8)) if k % 500 == 0]
        assert max(seen) <= mine and gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()


def test_a_warm_stream_freezes_nothing(collector_state):
    gc.enable()
    # (12, 8): cold, its shards freeze (the tests above); learnt, the second listing has nothing to learn
    sum(1 for _ in canonical_growth.iter_codes(12, 8))
    seen = {gc.get_freeze_count() for k, _ in enumerate(canonical_growth.iter_codes(12, 8)) if k % 500 == 0}
    assert seen == {0}


def test_a_shard_freezes_only_when_it_learnt_enough(collector_state):
    size = [0]

    def learnt():
        return size[0]

    with collector.collector_paused(None):
        size[0] += 10 * collector.FREEZE_AFTER
    assert gc.get_freeze_count() == 0
    with collector.collector_paused(learnt):
        size[0] += collector.FREEZE_AFTER - 1
    assert gc.get_freeze_count() == 0
    with collector.collector_paused(learnt):
        size[0] += collector.FREEZE_AFTER
    assert gc.get_freeze_count() > 0 and gc.isenabled()
    gc.unfreeze()


def test_a_foreign_freeze_is_counted_once_and_the_process_never_freezes_again(monkeypatch, collector_state):
    """Counting the frozen objects walks them all: asked at the first stream only, not at every stream."""
    asked = []
    count = gc.get_freeze_count

    def counted():
        asked.append(1)
        return count()

    monkeypatch.setattr(gc, "get_freeze_count", counted)
    gc.freeze()
    try:
        for _ in range(5):
            sum(1 for _ in canonical_growth.iter_codes(8, 5))
        assert len(asked) == 1
    finally:
        gc.unfreeze()
    with collector.tables_frozen() as mine:
        assert not mine  # ever after, though nothing is frozen now


def test_a_stream_inside_another_leaves_freezing_to_it(collector_state):
    sum(1 for _ in canonical_growth.iter_codes(10, 6))  # warm: the outer stream freezes nothing
    inner = []
    for k, _ in enumerate(canonical_growth.iter_codes(10, 6)):
        if k == 0:
            with collector.tables_frozen() as mine:
                inner.append(mine)
    with collector.tables_frozen() as mine:
        inner.append(mine)
    assert inner == [False, True]
