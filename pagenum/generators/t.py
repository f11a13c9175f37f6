"""Deprecated old name of :mod:`pagenum.generators.tree_gluing` (generator T); goes in the next release."""
from ..deprecation import moved_module

__getattr__ = moved_module(__name__, "pagenum.generators.tree_gluing")
