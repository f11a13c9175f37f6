"""The one result of a search, whatever the method (in the manner of scipy's ``OptimizeResult``).

:class:`SearchResult` says which ``method`` ran, whether it is ``exact``
(the exhaustive search's choice, bit for bit: ``exhaustive`` and ``prune``),
how it ended (``status``, a :class:`SearchStatus`, and its ``message``), the
``best`` certified-regular candidate (§3's choice; the local search's: the
best it met), the ``best_uncertified`` (one definition:
:func:`~paramopt.layout_search.candidates.best_uncertified`), the
``candidates``, the proven ``lower_bound`` of (6) over every layout with
p <= p_max and the ``gap`` to it where it is known (prune, local), the times,
and what the pruned search (``pruning``) or the local search (``walk``) did.
``result.json`` is written from it by :func:`paramopt.io.result_json.result_json`.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property

from pagenum.model.corner_pattern import CornerPattern

from ..deprecation import PagDeprecationWarning
from ..solver.problem import Problem
from ..solver.settings import Status
from .candidates import Candidate, best_uncertified
from .options import EXACT


class SearchStatus(str, Enum):
    """How a search ended (the value is what files show)."""

    COMPLETE = "complete"            # every valid PAG solved, ruled out by its bound or screened out
    OPTIMAL = "optimal"              # local: the best (6) meets the proven lower bound
    EXHAUSTED = "exhausted"          # local: every layout the moves reach is solved
    SOLVE_BUDGET = "solve-budget"    # local: Budget(solves=) spent
    TIME_BUDGET = "time-budget"      # local: Budget(seconds=) spent

    def __str__(self):
        return self.value


MESSAGES = {
    SearchStatus.COMPLETE: "every valid PAG with p <= p_max was solved, ruled out by a proven lower bound or "
                           "screened out by its linear start",
    SearchStatus.OPTIMAL: "the best (6) meets the proven lower bound: no layout with p <= p_max is better",
    SearchStatus.SOLVE_BUDGET: "the solve budget is spent",
    SearchStatus.TIME_BUDGET: "the time budget is spent",
    SearchStatus.EXHAUSTED: "every valid layout reachable by the moves within p <= p_max is solved",
}


@dataclass(frozen=True)
class Walk:
    """What the local search did: its ``order``, the fewest patches ``p_min``
    of a valid PAG, the solves of its start, the valid PAGs it met and those
    its bound ruled out (``pruned``), the solves and seconds to the first
    certified-regular layout and to the best, and ``trace``: ``(solves,
    seconds, (6))`` each time the best improved."""

    order: str
    p_min: int
    start_solves: int
    met: int
    pruned: int
    solves_to_first: int | None
    solves_to_best: int | None
    time_to_first_s: float | None
    time_to_best_s: float | None
    trace: list = field(default_factory=list)


@dataclass
class Found:
    """What a method's run gives :func:`paramopt.layout_search.search.finished`: the solved candidates
    and what the method knows besides (``full``: the complete Solution of compact rows, by index)."""

    candidates: list
    best: Candidate | None = None  # the local search's; the other methods' is chosen by best_of
    status: SearchStatus = SearchStatus.COMPLETE
    lower_bound: float | None = None
    bound_source: str | None = None
    pruning: object = None
    walk: Walk | None = None
    full: dict = field(default_factory=dict)


_RENAMED = {"bound": "lower_bound", "solves": "solved"}  # the local search's result before SearchResult
_WALKED = ("order", "p_min", "start_solves", "met", "pruned", "solves_to_first", "solves_to_best",
           "time_to_first_s", "time_to_best_s", "trace")


@dataclass
class SearchResult:
    """``best``: the chosen :class:`Candidate` (None if none is certified
    regular); ``candidates``: every valid PAG in (p, id) order, each with its
    Solution (prune: the solved ones; local: the solved ones, in (p, code)
    order); ``problem``: the boundary and settings searched; ``pattern``: the
    corner pattern of condition (2); ``time_s``: wall seconds; ``method``,
    ``status``, ``budget``; ``lower_bound`` (with its ``bound_source``):
    proven, of (6) over every layout with p <= p_max (prune: the least bound
    of a valid PAG; local: the least layout-free bound over p); ``pruning``:
    a :class:`~paramopt.layout_search.pruned.Pruned`; ``walk``: a :class:`Walk`."""

    best: Candidate | None
    candidates: list
    problem: Problem
    pattern: CornerPattern
    p_max: int
    time_s: float
    method: str = "exhaustive"
    status: SearchStatus = SearchStatus.COMPLETE
    budget: object = None
    lower_bound: float | None = None
    bound_source: str | None = None
    pruning: object = None
    walk: Walk | None = None

    exact = property(lambda self: EXACT[self.method], doc="The exhaustive search's choice, bit for bit.")
    message = property(lambda self: MESSAGES[self.status])
    nonconvex = property(lambda self: self.pattern.flags)
    multipatch = property(lambda self: None if self.best is None else self.best.solution.multipatch)

    @property
    def valid_pags(self) -> int:
        """The valid PAGs with p <= p_max (prune: also those left unsolved; local: the solved ones)."""
        return len(self.candidates) if self.pruning is None else self.pruning.valid

    @cached_property
    def valid_total(self) -> int | None:
        """The valid PAGs with p <= p_max, counted without listing (the ear recursion,
        ``proofs/valid_counting.md``): what every method but the local search lists, and what the
        local search walks in; None where that count would not be quick (huge b and p_max)."""
        from pagenum.theory.valid_counting import count_valid_up_to, quick

        return count_valid_up_to(self.pattern, self.p_max) if quick(self.problem.b, self.p_max) else None

    @property
    def solved(self) -> int:
        """How many candidates ran Gauss–Newton (all of them unless screened)."""
        return sum(1 for c in self.candidates if c.solution is not None and c.solution.status != Status.SCREENED_OUT)

    @property
    def screened(self) -> int | None:
        """Screening's K (the PAGs that ran Gauss–Newton at most), else None."""
        return self.budget.solves if self.method == "screen" else None

    @cached_property
    def layout_bound(self):
        """The best's proven lower bound of (6) over every map with its layout
        (:func:`paramopt.solver.bounds.layout_bound`, ``proofs/lower_bounds.md`` §5): how far its
        Gauss–Newton result can be from that layout's optimum; None without a best or for NURBS patches."""
        sol = None if self.best is None else self.best.solution
        if sol is None or sol.multipatch is None or sol.pag is None:
            return None  # a compact row (shards keep the patches of the best only)
        from ..solver.bounds import layout_bound

        return layout_bound(self.problem, self.best.solution)

    @cached_property
    def best_uncertified(self):
        """The solved candidate with the smallest (6) that is not certified regular: what a user may
        look at when ``best`` is None (:func:`~paramopt.layout_search.candidates.best_uncertified`)."""
        return best_uncertified(self.candidates)

    @property
    def gap(self):
        """``best`` (6) - ``lower_bound``, where both are known."""
        return None if self.best is None or self.lower_bound is None else self.best.objective - self.lower_bound

    @property
    def gap_relative(self):
        return None if self.gap is None else self.gap / abs(self.best.objective)

    @property
    def deterministic(self) -> bool:
        """The same result on every run (a time budget may stop anywhere)."""
        return self.status != SearchStatus.TIME_BUDGET

    def __getattr__(self, name):  # the names of the local search's result before SearchResult: one release
        if name in _RENAMED or (name in _WALKED and self.__dict__.get("walk") is not None):
            new = _RENAMED.get(name, f"walk.{name}")
            warnings.warn(f"SearchResult.{name} is deprecated: use .{new}", PagDeprecationWarning, stacklevel=2)
            return getattr(self, _RENAMED[name]) if name in _RENAMED else getattr(self.walk, name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __str__(self):
        return self.summary()

    def summary(self, times=True) -> str:
        """One line: what was searched, the best and (``times``) the seconds."""
        c = self.best
        seconds = f", {self.time_s:.2f} s" if times else ""
        if self.method == "local":
            best = "none certified regular" if c is None else (
                f"best {c.label}, (6) = {c.objective:.6g}, bound {self.lower_bound:.6g}, gap "
                f"{100 * self.gap_relative:.1f} %")
            among = "" if self.valid_total is None else f" of the {self.valid_total:,} valid PAGs"
            return f"local search ({self.status}): {self.solved} solves{among} (p <= {self.p_max}), {best}{seconds}"
        best = "none certified regular" if c is None else (
            f"best {c.label}" + (f" = authors' {c.authors_id}" if c.authors_id else "") + f", (6) = {c.objective:.6g}")
        return f"{self.valid_pags} valid PAGs (p <= {self.p_max}), {best}{seconds}"
