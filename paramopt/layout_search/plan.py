"""Which method runs where, with what budget: every combination checked here, once, before any work.

The methods of :func:`paramopt.layout_search.search.search`:

* ``"exhaustive"`` (§3, exact): every valid PAG with p <= p_max solved;
* ``"prune"`` (exact, beyond the paper): solved in increasing order of a
  proven lower bound on (6), stopped when none left can be the choice
  (:mod:`paramopt.layout_search.pruned`);
* ``"screen"`` (a heuristic, beyond the paper): the linear start (5) of every
  valid PAG, Gauss–Newton on the K lowest only, ``budget=Budget(solves=K)``
  (K is a number of full solves, the unit of a solve budget);
* ``"local"`` (a heuristic, beyond the paper): the anytime walk over layouts
  of :mod:`paramopt.layout_search.local_walk`, within ``budget``.

:func:`plan` applies :data:`RULES` in order and raises one
:class:`~paramopt.errors.SearchError` for the first that a request breaks;
its messages name the options in the words of the caller (``words``: the
Python names by default, the command line's from ``paramopt solve``).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import SearchError
from .options import EXACT, METHODS, Budget, Execution, SearchOptions

API_WORDS = {
    "exhaustive": "method='exhaustive'", "prune": "method='prune'", "screen": "method='screen'",
    "local": "method='local'", "shards": "Execution(shards=True)", "scheduler": "Execution(scheduler=...)",
    "catalog": "SearchOptions(catalog=...)", "budget": "a budget", "solves": "budget=Budget(solves=K)",
    "seconds": "Budget(seconds=...)", "local_budget": "budget=Budget(solves=..., seconds=...)",
    "execution": "Execution",
}
"""How the messages name the options (:func:`plan`'s ``words`` replace some)."""

RULES = (
    (lambda m, e, b, o: e.executor is not None and e.scheduler is not None,
     "{execution}: give scheduler= or executor=, not both"),
    (lambda m, e, b, o: m in ("exhaustive", "prune") and b is not None,
     ("{method} is exact: it solves every valid PAG or rules it out by a proven bound, so it takes no {budget}; "
      "{local} stops at a budget")),
    (lambda m, e, b, o: m == "screen" and (b is None or b.solves is None),
     "{screen} needs K, the number of PAGs that run Gauss-Newton: {solves}"),
    (lambda m, e, b, o: m == "screen" and b.seconds is not None,
     "{screen} solves K PAGs ({solves}); a time budget ({seconds}) belongs to {local}"),
    (lambda m, e, b, o: m == "local" and b is None,
     "{local} needs a budget: {local_budget} (at least one)"),
    (lambda m, e, b, o: m == "screen" and e.split,
     "{screen} ranks all candidates at once: it does not combine with {shards} or {scheduler}"),
    (lambda m, e, b, o: m == "local" and e.split,
     "{shards} and {scheduler} split the full search; {local} runs on the local process pool"),
    (lambda m, e, b, o: m in ("exhaustive", "prune") and e.split and o.catalog is not None,
     "{shards} and {scheduler} split the work of generator G: they do not take {catalog}"),
    (lambda m, e, b, o: m == "local" and o.catalog is not None,
     "{local} walks by the moves of generator G's PAGs: it does not take {catalog}"),
    (lambda m, e, b, o: m != "local" and o.local_fields_set(),
     "SearchOptions({fields}) belong to {local}, not to {method}"),
)
"""``(breaks(method, execution, budget, options), message)``, checked in this order."""

EXCLUSIVE = {
    frozenset(("prune", "screen")): "{prune} and {screen} exclude each other: pruning is exact, screening a heuristic",
    frozenset(("prune", "local")): ("{prune} belongs to the full search; {local} solves the layouts it visits and "
                                    "skips those its proven bound rules out"),
    frozenset(("screen", "local")): ("{screen} belongs to the full search; {local} solves the layouts it visits "
                                     "and skips those its proven bound rules out"),
}
"""Why two methods asked for at once (by flags, :func:`one_method`) exclude each other."""


def one_method(asked, *, words=None) -> str:
    """The one method of a request that asks for methods by flags (``asked``: the methods whose flags are
    given, in any order): ``"exhaustive"`` when none is, one SearchError naming the first two otherwise."""
    asked = [m for m in METHODS if m in set(asked)]
    if len(asked) > 1:
        said = {**API_WORDS, **(words or {})}
        raise SearchError(EXCLUSIVE[frozenset(asked[:2])].format_map(said))
    return asked[0] if asked else "exhaustive"


@dataclass(frozen=True)
class Plan:
    """A checked request: the method and its execution, budget and options."""

    method: str
    execution: Execution
    budget: Budget | None
    options: SearchOptions

    @property
    def exact(self) -> bool:
        return EXACT[self.method]

    @property
    def runner(self) -> str:
        """What runs: the method, or ``"sharded"`` for the exhaustive search split by generator prefixes (the
        pruned search always lists by them, :func:`paramopt.layout_search.pruned.run_pruned`)."""
        return "sharded" if self.method == "exhaustive" and self.execution.split else self.method

    @property
    def group(self) -> int:
        """PAGs per solve task: the options', else 16 (the local search: 4)."""
        return self.options.group or (4 if self.method == "local" else 16)

    def check(self, problem, p_max, pattern):
        """The checks that need the problem: a proven bound exists (prune: B-spline patches; the local
        search's ``order="bound"``), p_max can be generated, a valid PAG with p <= p_max exists (counted
        without listing where that is quick, :func:`pagenum.theory.valid_counting.least_valid_p`: refused before
        any work)."""
        from pagenum.theory.valid_counting import least_valid_p, quick

        from .candidates import no_valid_pag

        if self.method == "prune":
            from ..solver.bounds import check_polynomial

            check_polynomial(problem)
        if quick(problem.b, p_max) and least_valid_p(pattern, p_max) is None:
            raise no_valid_pag(problem.b, p_max, pattern)
        if self.method == "local":
            from .local_walk import bounds_for

            if self.options.order == "bound" and bounds_for(problem, self.options)[1] is None:
                raise SearchError("SearchOptions(order='bound') needs a lower bound per layout (pag_bound, "
                                  "paramopt.solver.bounds), and there is none for this boundary")
        elif self.options.catalog is None:
            from .candidates import check_generate

            check_generate(p_max, pruned=self.method == "prune")


def plan(method="exhaustive", execution=None, budget=None, options=None, *, words=None) -> Plan:
    """The :class:`Plan` of a request, or one SearchError naming what does not combine (module docstring)."""
    if method not in METHODS:
        raise SearchError(f"method = {method!r}: one of {', '.join(map(repr, METHODS))}")
    for name, value, kind in (("execution", execution, Execution), ("budget", budget, Budget),
                              ("options", options, SearchOptions)):
        if value is not None and not isinstance(value, kind):
            raise SearchError(f"{name} = {value!r}: a {kind.__name__}(...) or None")
    execution = Execution() if execution is None else execution
    options = SearchOptions() if options is None else options
    said = {**API_WORDS, **(words or {})}
    for breaks, message in RULES:
        if breaks(method, execution, budget, options):
            raise SearchError(message.format_map({**said, "method": said[method],
                                                  "fields": ", ".join(options.local_fields_set())}))
    return Plan(method, execution, budget, options)
