"""Deprecated, kept for one release: the old name of :mod:`pagenum.cli.run` (this
name is that very module, so what is set on it is set on the runner); the option
types and groups are in :mod:`pagenum.cli.options` (``bounded_int``,
``add_workers`` and ``TABLE_FORCE`` are still found here)."""
import sys

from .cli import run

sys.modules[__name__] = run
