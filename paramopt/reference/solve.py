"""Deprecated: this module is now :mod:`paramopt.reference.sparse_solve` (the alias goes in the next release)."""
from ..deprecation import moved_module

moved_module(__name__, "paramopt.reference.sparse_solve")
