"""What generator G's search did: the branches it entered and the dead ones.

A *branch* is a node of G's search tree below its root (``proofs/generator_g.md``):
a partial map reached by one more decision at the next open dart.  It is *dead*
when no code (no PAG of the cell, or no valid one under a corner pattern) lies
below it: the filling oracle (:mod:`pagenum.generators.feasibility`) let it
pass, but it cannot be completed.  ``entered - dead`` is the number of branches
on the path of some PAG, whatever the oracle; ``dead`` is what an exact oracle
would save.

A :class:`SearchStats` is made only when asked (``pagenum catalog/count --stats``,
``bench/enumerate.py``); without one G runs its plain search.  The numbers do not
depend on how the search is split: a shard counts the branches below its prefix,
the plan that made the prefixes counts those down to it and learns from the shards
which of them are live (:meth:`SearchStats.settle`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["SearchStats"]


@dataclass
class SearchStats:
    """Branches ``entered`` and ``dead``, ``codes`` emitted and the ``seconds`` it took (set by the caller)."""

    entered: int = 0
    dead: int = 0
    codes: int = 0
    seconds: float = 0.0
    pending: list = field(default_factory=list, repr=False)  # plan item ranges whose branch is live iff one is

    @property
    def dead_share(self) -> float:
        """The share of the branches entered that were dead (0 when none was entered)."""
        return self.dead / self.entered if self.entered else 0.0

    def add(self, other: "SearchStats | tuple") -> None:
        """Add the counts of another search (or its :meth:`counts`), e.g. a shard's."""
        entered, dead, codes = other.counts() if isinstance(other, SearchStats) else other
        self.entered += entered
        self.dead += dead
        self.codes += codes

    def counts(self) -> tuple:
        """``(entered, dead, codes)``: what a worker process sends back."""
        return self.entered, self.dead, self.codes

    def settle(self, live) -> None:
        """The plan's branches whose items are all prefixes: dead unless one of their
        prefixes held a code (``live[i]`` for plan item ``i``)."""
        self.dead += sum(1 for lo, hi in self.pending if not any(live[lo:hi]))
        self.pending.clear()

    def line(self, what="G") -> str:
        """The one-line summary that ``--stats`` prints (on stderr)."""
        return (f"{what}: {self.entered:,} branches entered, {self.dead:,} dead ({100 * self.dead_share:.1f} %), "
                f"{self.codes:,} PAGs, {self.seconds:.2f} s")
