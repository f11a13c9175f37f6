"""Deprecated old name of :mod:`pagenum.generators.pattern_rules`
(generator G's rules under a corner pattern); goes in the next release."""
from ..deprecation import moved_module

__getattr__ = moved_module(__name__, "pagenum.generators.pattern_rules")
