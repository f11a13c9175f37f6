"""The errors of :mod:`pagenum`: one base class, one subclass per kind of bad input.

Every error a user can cause (a cell that does not exist, a damaged catalog,
an inconsistent PAG, a bad option) is a :class:`PagError`.  The command line
turns exactly these into a one-line message and exit code 2; anything else is
a bug and shows its traceback (:mod:`pagenum.cli.run`).  ``PagError`` is a
``ValueError``, so ``except ValueError`` keeps working.

What the user should know but is no error (a key a file has and the format does
not know, ignored) is a :class:`PagWarning`, given with :func:`warnings.warn`; the
commands print each one as one line ``prog: warning: ...`` on stderr
(:func:`pagenum.cli.run.printed_warnings`), and in Python the ``warnings`` filters apply as to
any warning.

``PAGError`` is the old name of :class:`InvalidPAGError`, kept (with a
:class:`DeprecationWarning`) for one release.
"""
from __future__ import annotations

from .deprecation import renamed_names


class PagError(ValueError):
    """Base class of every user-facing error of :mod:`pagenum`."""


class CellError(PagError):
    """A cell ``(b, p)`` that holds no PAG by definition (odd ``b``, ``b < 2``, ``p < 1``)."""


class InvalidPAGError(PagError):
    """A PAG description is inconsistent (the message names what and where)."""


class PatternError(PagError):
    """A corner pattern that does not fit (wrong letters or length)."""


class CatalogError(PagError):
    """A catalog file is missing, truncated, altered or not a catalog."""


class GismoFormatError(InvalidPAGError):
    """A G+Smo catalog file or row is malformed; names file, line, matrix, row."""

    def __init__(self, path, reason, matrix=None, row=None, line=None):
        self.path, self.reason, self.matrix, self.row, self.line = str(path), reason, matrix, row, line
        where = str(path) if line is None else f"{path}:{line}"
        if matrix is not None:
            where += f", Matrix id={matrix}"
        if row is not None:
            where += f", row {row}"
        super().__init__(f"{where}: {reason}")

    @classmethod
    def plain(cls, message):
        """An error whose message already names the file and the place."""
        err = cls.__new__(cls)
        err.path = err.reason = message
        err.matrix = err.row = err.line = None
        InvalidPAGError.__init__(err, message)
        return err


class OutputError(PagError):
    """An output path that cannot or must not be written (it exists, is not
    writable, is the input, ...); names the user's path, never a temporary one."""


class UsageError(PagError):
    """A command-line option that makes no sense."""


class PagWarning(UserWarning):
    """Base class of the warnings both packages give the user (not errors: the
    work goes on); the message names the file and the place like an error's."""


class MissingInputError(PagError):
    """A table needs material outside the project (``../shared``: the paper's text,
    the authors' catalogs) that is not there, and cannot keep what it gave
    (:mod:`pagenum.tables.kept`)."""


__getattr__ = renamed_names(__name__, {"PAGError": "InvalidPAGError"})
