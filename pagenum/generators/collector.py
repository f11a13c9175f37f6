"""Generator G and Python's cyclic garbage collector (``bench/cold_profile.py``).

G's memo tables (:mod:`pagenum.generators.growth_rules`,
:mod:`pagenum.generators.region_shapes`) only grow and live as long as the
process; the collector can never free them, but without care it walks them again
and again: on a cold (12, 9) listing a fifth of the time went to walking the
objects a shard had just made, once the collector ran again.  So

* :func:`collector_paused`: while G runs one shard (a plain recursion: no code of
  the caller's runs inside) the collector is paused; at the shard's end it is
  restored as it was;
* :func:`tables_frozen`: while a stream of shards runs, a shard that learnt at least
  ``FREEZE_AFTER`` regions and shapes ends by moving the objects the process holds
  into the collector's permanent generation (:func:`gc.freeze`), so the collector
  never walks G's new tables (a shard that learnt little, as every shard of a warm
  listing, freezes nothing); when the stream ends (exhausted, closed or failed) they
  are handed back (:func:`gc.unfreeze`, into the oldest generation), so that the
  caller's objects frozen with them are collected as before.  Only a process that
  froze nothing itself takes part: where :func:`gc.get_freeze_count` is not 0 when
  the stream starts, nothing is frozen and nothing unfrozen, then and ever after in
  this process (the count walks every frozen object: a program that froze millions
  would pay a walk per stream, 23 ms per 2 million objects); a stream that starts
  while another takes part (nested, or in another thread) leaves it to that one.

Nothing the caller sees changes: reference counting frees what it always freed,
and a cycle of the caller's that became garbage during the stream is collected
once the stream has ended.  The switches are the process's: a ``gc.disable()``
another thread makes during a shard is undone at the shard's end, and a thread
that freezes objects while a stream runs has them unfrozen at its end.
"""
from __future__ import annotations

import contextlib
import gc
import threading

__all__ = ["FREEZE_AFTER", "collector_paused", "tables_frozen"]

FREEZE_AFTER = 256  # regions and shapes a shard must learn to freeze: a cold shard of (12, 9) learns 0-2,160, a warm one 0
_STATE = {"taking_part": 0, "foreign": False}  # streams taking part now; a freeze not ours was seen
_LOCK = threading.Lock()


@contextlib.contextmanager
def collector_paused(learnt=None):
    """The collector paused while G runs one shard, and restored as it was; ``learnt``:
    the rules' :meth:`~pagenum.generators.growth_rules.GrowthRules.learnt`, where the shard
    may freeze: at its end, if it learnt ``FREEZE_AFTER`` or more, what the process holds
    is frozen first (:func:`tables_frozen`)."""
    before = None if learnt is None else learnt()
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if before is not None and learnt() - before >= FREEZE_AFTER:
            gc.freeze()
        if enabled:
            gc.enable()


@contextlib.contextmanager
def tables_frozen():
    """While a stream of shards runs: yields whether its shards may freeze (the process
    has frozen nothing itself, and no other stream takes part now), and unfreezes at the end
    if they could."""
    with _LOCK:
        mine = not _STATE["foreign"] and not _STATE["taking_part"]
        if mine and gc.get_freeze_count() != 0:
            _STATE["foreign"], mine = True, False
        _STATE["taking_part"] += mine
    try:
        yield mine
    finally:
        if mine:
            with _LOCK:
                _STATE["taking_part"] -= 1
                gc.unfreeze()
