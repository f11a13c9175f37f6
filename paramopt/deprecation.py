"""Names and modules of earlier versions, kept for one release with a :class:`DeprecationWarning`.

:func:`warn_renamed` warns about one old name; :func:`moved_module` makes an
old module path (``paramopt.export.gismo``) the module that replaced it, so
that ``import`` and ``from ... import`` of the old path give the very same
objects; :func:`moved_names` serves the names of a module that was split.
"""
from __future__ import annotations

import importlib
import sys
import warnings

from pagenum.deprecation import PagDeprecationWarning


def warn_renamed(old, new, stacklevel=3):
    """Warn that ``old`` is deprecated in favour of ``new``."""
    warnings.warn(f"{old} is deprecated and will be removed in the next release; use {new}", PagDeprecationWarning,
                  stacklevel=stacklevel)


def moved_module(old, new):
    """Called by the module ``old`` while it is imported: warn, and put the module
    ``new`` in its place (the import of ``old`` then returns ``new``)."""
    warn_renamed(f"the module {old}", new, stacklevel=4)
    sys.modules[old] = importlib.import_module(new)


def moved_names(old, places):
    """The module ``__getattr__`` of the module ``old`` whose names moved:
    ``places`` maps each name to the module that holds it now."""
    def __getattr__(name):
        if name not in places:
            raise AttributeError(f"module {old!r} has no attribute {name!r}")
        warn_renamed(f"{old}.{name}", f"{places[name]}.{name}")
        return getattr(importlib.import_module(places[name]), name)

    return __getattr__
