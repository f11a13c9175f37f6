"""Deprecated old name of :mod:`pagenum.generators.parallel_listing`
(the parallel listing of generator G); goes in the next release."""
from ..deprecation import moved_module

__getattr__ = moved_module(__name__, "pagenum.generators.parallel_listing")
