"""The library's warnings on the command line: one line each, once, no source line (pagenum.cli.run.printed_warnings)."""
import contextlib
import io
import warnings

import pytest

from pagenum.cli.run import printed_warnings
from pagenum.errors import PagWarning


def test_each_warning_one_line_once_and_others_untouched():
    err = io.StringIO()
    with pytest.warns(UserWarning, match="not ours") as record:  # other warnings reach the handler outside
        with contextlib.redirect_stderr(err), printed_warnings("tool"):
            for _ in range(2):
                warnings.warn("f.json: $.x: unknown key,\n ignored", PagWarning)  # the same place twice
            warnings.warn("f.json: $.y: unknown key, ignored", PagWarning)
            warnings.warn("not ours", UserWarning)
    assert err.getvalue().splitlines() == ["tool: warning: f.json: $.x: unknown key, ignored",
                                           "tool: warning: f.json: $.y: unknown key, ignored"]
    assert [type(w.message) for w in record] == [UserWarning]
    assert warnings.showwarning.__name__ != "show"  # restored on exit
