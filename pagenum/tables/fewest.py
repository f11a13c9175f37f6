"""Deprecated old name of :mod:`pagenum.tables.fewest_table`; goes in the next release."""
from ..deprecation import moved_module

__getattr__ = moved_module(__name__, "pagenum.tables.fewest_table")
