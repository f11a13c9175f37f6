"""Deprecated: this module is now :mod:`paramopt.io.result_json` (the alias goes in the next release)."""
from ..deprecation import moved_module

moved_module(__name__, "paramopt.io.result_json")
