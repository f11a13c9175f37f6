"""paramopt: multi-patch B-spline parameterization over PAGs (§3 of the paper).

Empty for now: the boundary, functionals, solver and search follow in later
issues.  It imports :mod:`pagenum`; :mod:`pagenum` never imports it.
"""
