"""Deprecated: this module is now :mod:`paramopt.pictures.redraw` (the alias goes in the next release)."""
from ..deprecation import moved_module

moved_module(__name__, "paramopt.pictures.redraw")
