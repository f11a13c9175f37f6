"""How the commands show the library's warnings: one line each, never a traceback.

The library warns with :func:`warnings.warn` and a :class:`~pagenum.errors.PagWarning`
(``paramopt``'s are a subclass), so a Python user sees them and can filter them like
any warning.  Inside :func:`printed_warnings` (both commands run in it,
:func:`pagenum.cli_support.run_cli`) every such warning is printed once as
``prog: warning: MESSAGE`` on stderr: no source file and line of our code, every
repetition shown (not only the first per place, Python's default), the same message
only once per command.  Other warnings keep Python's handling.
"""
from __future__ import annotations

import contextlib
import sys
import warnings

from .errors import PagWarning


@contextlib.contextmanager
def printed_warnings(prog):
    """Print every :class:`PagWarning` given inside as one line ``prog: warning: ...``."""
    seen = set()
    with warnings.catch_warnings():  # restores the filters and showwarning on exit
        warnings.simplefilter("always", PagWarning)
        default = warnings.showwarning

        def show(message, category, filename, lineno, file=None, line=None):
            if not issubclass(category, PagWarning):
                return default(message, category, filename, lineno, file, line)
            text = " ".join(str(message).split())
            if text not in seen:
                seen.add(text)
                print(f"{prog}: warning: {text}", file=sys.stderr)
            return None

        warnings.showwarning = show
        yield
