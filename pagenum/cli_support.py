"""What the ``pagenum`` and ``paramopt`` commands share: running a parsed
command with the error policy, and the flags that may stand anywhere.

Policy: a domain error (:class:`pagenum.errors.PagError`, and for
``paramopt`` also :class:`paramopt.errors.ParamoptError`) or an ``OSError``
on a user's file is bad input: one line on stderr, exit code 2.  Ctrl-C,
SIGTERM and SIGHUP: one line, exit code 130, 143, 129 (128 + the signal); the
handler raises :class:`Stopped` (a ``KeyboardInterrupt``), so every cleanup
that Ctrl-C runs runs for them too, and further signals are ignored until the
cleanup is done.  Whatever happened, the outputs the command claimed are let
go (:func:`pagenum.io.claims.release_all`) and its worker processes ended
(:func:`pagenum.processes.stop_all`).  ``--workers`` is at most
:data:`WORKERS_PER_CORE` times the cores unless ``--workers-unsafe``.
Anything else is a bug: its traceback, exit code 1.
``--debug`` prints the traceback of a domain error too.  ``-q``/``--quiet``
and ``--debug`` are accepted before or after the subcommand.  A command may
return its own exit code (``paramopt solve``: 3 when no layout is certified
regular).  ``--version`` prints the installed version of the distribution.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import threading
import traceback

from .about import DISTRIBUTION, installed_version
from .cli_warnings import printed_warnings
from .errors import PagError, UsageError

GLOBAL_FLAGS = {"-q": "quiet", "--quiet": "quiet", "--debug": "debug"}
WORKERS_PER_CORE = 4
TABLE_FORCE = ("a table's own file is rewritten without it; a file of another origin is never replaced (accepted "
               "for old command lines)")
SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))


class Stopped(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where the main thread is (the cleanup paths of Ctrl-C see it)."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


def _stop(signum, frame):
    for s in SIGNALS:  # the cleanup that follows is not interrupted again
        signal.signal(s, signal.SIG_IGN)
    if signum == signal.SIGINT:
        raise KeyboardInterrupt
    raise Stopped(signum)


@contextlib.contextmanager
def signals_stop():
    """SIGINT, SIGTERM and SIGHUP raise in the main thread for the block (then the old handlers)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.getsignal(s) for s in SIGNALS}
    try:
        for s in SIGNALS:
            if old[s] in (signal.SIG_DFL, signal.default_int_handler):
                signal.signal(s, _stop)
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def cores() -> int:
    """The processor cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def add_workers(c, help):
    """``--workers N`` and ``--workers-unsafe`` on the sub-parser ``c``."""
    c.add_argument("--workers", type=bounded_int(1, what="a whole number >= 1"), default=1, help=help)
    c.add_argument("--workers-unsafe", action="store_true",
                   help=f"allow --workers above {WORKERS_PER_CORE} x the cores of this machine")


def check_workers(args):
    """``--workers`` within 1 .. :data:`WORKERS_PER_CORE` x the cores (or ``--workers-unsafe``), before any work."""
    workers = getattr(args, "workers", None)
    if workers is None:
        return
    if workers < 1:
        raise UsageError("--workers must be at least 1")
    n = cores()
    if workers > WORKERS_PER_CORE * n and not getattr(args, "workers_unsafe", False):
        raise UsageError(f"--workers {workers}: at most {WORKERS_PER_CORE * n} ({WORKERS_PER_CORE} x the {n} "
                         f"core{'s' if n != 1 else ''} here); add --workers-unsafe to start more")


def split_global_flags(argv):
    """``(argv without the global flags, {"quiet": bool, "debug": bool})``;
    everything after a ``--`` is left alone."""
    argv = list(sys.argv[1:] if argv is None else argv)
    flags = {"quiet": False, "debug": False}
    rest = []
    for i, arg in enumerate(argv):
        if arg == "--":
            rest += argv[i:]
            break
        if arg in GLOBAL_FLAGS:
            flags[GLOBAL_FLAGS[arg]] = True
        else:
            rest.append(arg)
    return rest, flags


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (``prog: error: ...``,
    with a pointer to ``--help``) and exit code 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def bounded_int(low=None, high=None, what="a whole number"):
    """An argparse type: a whole number in ``[low, high]``."""
    from .io.limits import MAX_INT_DIGITS, excerpt

    def parse(text):
        span = (f"at most {MAX_INT_DIGITS} digits" if low is None and high is None else f">= {low}"
                if high is None else f"<= {high}" if low is None else f"in {low}..{high}")
        digits = text.strip().lstrip("+-")
        if not digits.isdigit() or not digits.isascii():
            raise argparse.ArgumentTypeError(f"{excerpt(text)} is not {what}")
        if len(digits) > MAX_INT_DIGITS:
            raise argparse.ArgumentTypeError(f"{excerpt(text)} is out of range: need {span}")
        value = int(text)
        if (low is not None and value < low) or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"{value} is out of range: need {span}")
        return value
    parse.__name__ = "int"
    return parse


class _Version(argparse.Action):
    """``--version``: looked up only when asked (keeps ``--help`` fast)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        parser._print_message(f"{parser.prog} ({DISTRIBUTION}) {installed_version()}\n", sys.stdout)
        parser.exit(0)


def command_parser(prog, description):
    """``(parser, subparsers)`` of a command with the global flags documented
    in ``--help`` (they are taken out of argv before parsing, so they work
    anywhere on the line)."""
    parser = OneLineParser(prog=prog, description=description)
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress bars (anywhere on the line)")
    parser.add_argument("--debug", action="store_true",
                        help="show the traceback of an error too (anywhere on the line)")
    parser.add_argument("--version", action=_Version, help="print the installed version and exit")
    return parser, parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)


def run_cli(prog, parser, argv=None, domain_errors=(PagError,)):
    """Parse ``argv`` and run ``args.func`` under the policy of the module
    docstring; returns the exit code."""
    rest, flags = split_global_flags(argv)
    args = parser.parse_args(rest)
    args.quiet, args.debug = flags["quiet"], flags["debug"]
    from .io.claims import release_all  # after the parse: --help stays fast
    from .processes import stop_all

    try:
        with signals_stop():
            try:
                check_workers(args)
                with printed_warnings(prog):
                    code = args.func(args)
            finally:
                stop_all()
                release_all()
    except BrokenPipeError:  # the reader went away (``| head``): stop quietly, as Unix tools do
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except (*domain_errors, OSError) as exc:
        if args.debug:
            traceback.print_exc()
        if isinstance(exc, OSError):
            msg = f"{exc.filename}: {exc.strerror}" if exc.filename else (exc.strerror or str(exc))
        else:
            msg = str(exc)
        print(f"{prog}: error: {msg}", file=sys.stderr)
        return 2
    except Stopped as exc:
        name = signal.Signals(exc.signum).name
        print(f"{prog}: stopped by {name}; no partial output was left", file=sys.stderr)
        return 128 + exc.signum
    except KeyboardInterrupt:
        print(f"{prog}: interrupted; no partial output was left", file=sys.stderr)
        return 130
    return code or 0
