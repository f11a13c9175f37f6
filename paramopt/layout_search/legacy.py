"""The search's calls before its one entry point, deprecated for one release (a DeprecationWarning each).

* ``search(boundary, settings, p_max=, corners=, catalog=, workers=,
  executor=, screen=, prune=, group=, authors=, tie_rtol=, shards=,
  scheduler=, **overrides)``: the keywords become ``method``,
  :class:`~paramopt.layout_search.options.Execution`,
  :class:`~paramopt.layout_search.options.Budget` and
  :class:`~paramopt.layout_search.options.SearchOptions` (:func:`old_keywords`);
* ``local_search(...)`` and ``LocalSearchResult``: :mod:`paramopt.layout_search.local`.
"""
from __future__ import annotations

import dataclasses
import difflib
import functools
import warnings
from collections.abc import Mapping

from ..deprecation import PagDeprecationWarning
from ..errors import SearchError
from ..solver.problem import Problem
from ..solver.settings import Settings
from .options import Budget, Execution, SearchOptions
from .plan import one_method

NEW = ("method", "settings", "execution", "budget", "progress", "options")
WHERE = ("workers", "executor", "scheduler", "shards")
HOW = ("corners", "catalog", "authors", "tie_rtol", "group")


OLD_BUDGET = {"screen": ("solves", "the number of candidates kept is a whole number >= 1"),
              "max_solves": ("solves", "the number of solves is a whole number >= 1"),
              "max_seconds": ("seconds", "a number of seconds > 0")}


def old_budget(**given):
    """The :class:`Budget` of an old call's ``screen=``, ``max_solves=``, ``max_seconds=`` (None if
    none is given), an error naming the old keyword."""
    fields = {}
    for name, value in given.items():
        if value is not None:
            field, expected = OLD_BUDGET[name]
            try:
                Budget(**{field: value})
            except SearchError:
                raise SearchError(f"{name} = {value!r}: {expected}") from None
            fields[field] = value
    return Budget(**fields) if fields else None


def deprecated(what):
    warnings.warn(f"{what} is deprecated (one release): give method=, execution=Execution(...), "
                  "budget=Budget(...), options=SearchOptions(...) and settings= (see paramopt.search)",
                  PagDeprecationWarning, stacklevel=3)


def _translated(boundary, p_max, new, old):
    """The new arguments of an old call: ``(boundary or its Problem, p_max, new keywords)``."""
    settings = None
    if isinstance(p_max, Settings):  # search(boundary, settings, p_max=...): the settings were second
        settings, p_max = p_max, old.pop("p_max", None)
    for group, kind, key in ((WHERE, Execution, "execution"), (HOW, SearchOptions, "options")):
        given = {k: old.pop(k) for k in group if k in old}
        if given and key in new:
            raise TypeError(f"search(): give {key}= or {', '.join(given)}=, not both")
        if given:
            new[key] = kind(**given)
    prune, screen = old.pop("prune", False), old.pop("screen", None)
    if (prune or screen is not None) and "method" in new:
        raise TypeError("search(): give method= or prune=/screen=, not both")
    if prune or screen is not None:
        new["method"] = one_method([m for m, given in (("prune", prune), ("screen", screen is not None)) if given],
                                   words={"prune": "prune", "screen": "screen"})
    if screen is not None:
        new["budget"] = old_budget(screen=screen)
    if settings is not None or old:  # old: Settings fields and the space (steps=25, n_ctrl=, ...)
        given = new.pop("settings", None)
        if isinstance(given, Mapping):
            old, given = {**given, **old}, None
        boundary = Problem.of(boundary, settings or given, **old)
    return boundary, p_max, new


def known_keywords() -> set:
    """Every keyword ``search()`` takes: the new ones, the old ones and the Settings fields and space of
    the old ``**overrides``."""
    return {*NEW, *WHERE, *HOW, "p_max", "prune", "screen", "space", "degree", "n_ctrl",
            *(f.name for f in dataclasses.fields(Settings))}


def unknown_keyword(name):
    """The TypeError of a keyword ``search()`` does not take, with the nearest one it does."""
    near = difflib.get_close_matches(name, sorted(known_keywords()), n=1)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    return TypeError(f"search() got an unexpected keyword argument {name!r}{hint}")


def old_keywords(search):
    """``search`` also taking the keywords it had before ``method=`` (deprecated)."""
    @functools.wraps(search)
    def accepting(boundary, p_max=None, **keywords):
        new = {k: keywords.pop(k) for k in NEW if k in keywords}
        if not keywords and not isinstance(p_max, Settings):
            return search(boundary, p_max, **new)
        for name in keywords:
            if name not in known_keywords():
                raise unknown_keyword(name)
        deprecated(f"search(..., {', '.join(f'{k}=' for k in keywords) or 'settings'})")
        boundary, p_max, new = _translated(boundary, p_max, new, keywords)
        return search(boundary, p_max, **new)

    return accepting
