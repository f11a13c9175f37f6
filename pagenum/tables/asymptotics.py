"""Deprecated old name of :mod:`pagenum.tables.asymptotics_table`; goes in the next release."""
from ..deprecation import moved_module

__getattr__ = moved_module(__name__, "pagenum.tables.asymptotics_table")
