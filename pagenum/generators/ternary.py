"""Deprecated old name of :mod:`pagenum.generators.ternary_trees`
(generator T's complete ternary trees); goes in the next release."""
from ..deprecation import moved_module

__getattr__ = moved_module(__name__, "pagenum.generators.ternary_trees")
