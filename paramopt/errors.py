"""The errors of :mod:`paramopt`: one base class, one subclass per kind of bad input.

Every error a user can cause (a boundary that violates §2.1, a spline space
that does not fit, weights that make no sense, a search that cannot run) is
a :class:`ParamoptError`; the ``paramopt`` command turns exactly these (and
:class:`pagenum.errors.PagError`) into a one-line message and exit code 2,
anything else is a bug with a traceback (:mod:`pagenum.cli.run`).
``ParamoptError`` is a ``ValueError``.
"""
from __future__ import annotations

import pagenum.errors
from pagenum.errors import PagWarning


class ParamoptError(ValueError):
    """Base class of every user-facing error of :mod:`paramopt`."""


class BoundaryError(ParamoptError):
    """The boundary data violate an assumption of §2.1 or §3.1; the message
    names the segment or corner and says what to do."""


class SpaceError(ParamoptError):
    """A spline space (degree, knots, control points) that cannot be used."""


class StructureError(ParamoptError):
    """The PAG, the segments and the spline space do not fit together (§3.1)."""


class SettingsError(ParamoptError):
    """Weights or solver settings that make no sense (negative, not finite, all zero, ...)."""


class SearchError(ParamoptError):
    """No valid PAG, or a search that cannot be run as asked."""


class GismoXMLError(ParamoptError):
    """A G+Smo multipatch file that cannot be read."""


class UsageError(ParamoptError, pagenum.errors.UsageError):
    """A command-line option that makes no sense: :class:`pagenum.errors.UsageError` (the one concept, which
    catches both packages' usage errors) as a :class:`ParamoptError`."""


class ResultError(ParamoptError):
    """A result folder or ``result.json`` that cannot be read (``paramopt show``, ``plot``)."""


class ParamoptWarning(PagWarning):
    """A warning of :mod:`paramopt` (e.g. an unknown key in a geometry file, ignored)."""


def located(where, exc) -> str:
    """The message of ``exc`` prefixed with ``where`` (the file), unless it names it already."""
    msg = str(exc)
    return msg if msg.startswith(where) else f"{where}: {msg}"


def conflict(pairs):
    """The first ``(key, one value, another value)`` of ``(key, value)`` pairs in which a key comes twice with two
    different values (a typo in an option such as ``--fit 2=8,2=10``: the later one used to win silently), or None."""
    seen = {}
    for key, value in pairs:
        if key in seen and seen[key] != value:
            return key, seen[key], value
        seen.setdefault(key, value)
    return None
