"""The two independent generators of a cell's PAGs.

* :mod:`~pagenum.generators.canonical_growth`: generator G, canonical construction along the
  canonical code (production); :mod:`~pagenum.generators.regions` is its
  filling oracle, :mod:`~pagenum.generators.parallel_listing` splits it over processes
  and :mod:`~pagenum.generators.ranking` ranks, unranks and samples in its order;
  under a corner pattern G runs with the rules of :mod:`~pagenum.generators.pattern_rules`
  (oracle: :mod:`~pagenum.generators.pattern_regions`) and lists only the valid PAGs.
* :mod:`~pagenum.generators.tree_gluing`: generator T, the paper's ternary-tree method
  (Appendix A.2), with :mod:`~pagenum.generators.ternary_trees` and
  :mod:`~pagenum.generators.matchings`; kept as the independent check.
"""
