"""The search over the valid layouts (§3), one entry point :func:`~paramopt.layout_search.search.search`
with ``method=`` ("exhaustive", "prune", "screen", "local") and one
:class:`~paramopt.layout_search.result.SearchResult`: the request checked
(plan.py) from its values (options.py), the candidates (candidates.py) solved
in groups over any executor (dispatch.py, cluster.py), pruned by proven bounds
(pruned.py), split by generator prefixes (shards.py) or walked by moves
(local_walk.py); ``local.py`` and ``legacy.py`` keep the calls before
``method=`` for one release (deprecated)."""
