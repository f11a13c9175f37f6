"""Old names kept for one release after a rename: they still work, with a :class:`DeprecationWarning`.

A module that moved leaves a shim of two lines at its old path::

    from ..deprecation import moved_module
    __getattr__ = moved_module(__name__, "pagenum.generators.canonical_growth")

and a renamed name in a module is served by :func:`renamed_names`.  The
warning names the new place, so a user's ``from pagenum.generators.g import
iter_codes`` keeps working and says what to write instead.
"""
from __future__ import annotations

import importlib
import sys
import warnings


class PagDeprecationWarning(DeprecationWarning):
    """An old name of :mod:`pagenum` or :mod:`paramopt`, kept for one release (the project's own test run
    makes it an error, so no test or example keeps using one)."""


def _warn(old: str, new: str):
    warnings.warn(f"{old} is deprecated and goes in the next release: use {new}", PagDeprecationWarning, stacklevel=3)


def moved_module(old: str, new: str):
    """A module ``__getattr__`` for the module ``old`` whose contents moved to the module ``new``:
    every public attribute of ``new``, with a warning."""

    def __getattr__(name):
        if name.startswith("_"):
            raise AttributeError(f"module {old!r} has no attribute {name!r}")
        target = importlib.import_module(new)
        if not hasattr(target, name):
            raise AttributeError(f"module {old!r} has no attribute {name!r} (it moved to {new})")
        _warn(f"{old}.{name}", f"{new}.{name}")
        return getattr(target, name)

    return __getattr__


def renamed_names(module: str, renames: dict):
    """A module ``__getattr__`` for ``module`` that serves each old name of ``renames``
    (``{old: new}``) as the object now called ``new`` there, with a warning."""

    def __getattr__(name):
        if name not in renames:
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        _warn(f"{module}.{name}", f"{module}.{renames[name]}")
        return getattr(sys.modules[module], renames[name])

    return __getattr__
