"""Deprecated old name of :mod:`pagenum.model.corner_pattern` (corner patterns and condition (2)); goes in the next release."""
from ..deprecation import moved_module

__getattr__ = moved_module(__name__, "pagenum.model.corner_pattern")
