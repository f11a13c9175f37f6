"""Deprecated, kept for one release: :func:`printed_warnings` is in :mod:`pagenum.cli.run`."""
from .cli.run import printed_warnings  # noqa: F401
