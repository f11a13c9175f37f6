"""Running a parsed command under one policy, shared by ``pagenum`` and ``paramopt``:
errors, exit codes, signals, worker processes, warnings, and the flags that may
stand anywhere on the line.

Policy: a domain error (:class:`pagenum.errors.PagError`, and for
``paramopt`` also :class:`paramopt.errors.ParamoptError`) or an ``OSError``
on a user's file is bad input: one line on stderr, exit code 2.  Ctrl-C,
SIGTERM and SIGHUP: one line, exit code 130, 143, 129 (128 + the signal); the
handler raises :class:`Stopped` (a ``KeyboardInterrupt``), so every cleanup
that Ctrl-C runs runs for them too, and further signals are ignored until the
cleanup is done.  Whatever happened, the outputs the command claimed are let
go (:func:`pagenum.io.claims.release_all`) and its worker processes ended
(:func:`pagenum.processes.stop_all`).  ``--workers`` is at most
:data:`~pagenum.cli.options.WORKERS_PER_CORE` times the cores unless
``--workers-unsafe``, and never above :data:`~pagenum.processes.MAX_WORKERS`; a
worker process that ends abruptly is one line, exit code 2.  Anything else is
a bug: its traceback, exit code 1.
``--debug`` prints the traceback of a domain error too.  ``-q``/``--quiet``
and ``--debug`` are accepted before or after the subcommand.  A command may
return its own exit code (``paramopt solve``: 3 when no layout is certified
regular).  ``--version`` prints the installed version of the distribution.

The library's warnings (:class:`~pagenum.errors.PagWarning`, ``paramopt``'s are
a subclass) are shown by :func:`printed_warnings`: one line
``prog: warning: MESSAGE`` each, once per command, never a source line.

This module is also the deprecated ``pagenum.cli_support`` (the same module
object, kept for one release); the option helpers that module held are
imported here for it.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import threading
import traceback
import warnings

from ..about import DISTRIBUTION, installed_version
from ..errors import PagError, PagWarning, UsageError
from ..processes import MAX_WORKERS, hold
from .options import TABLE_FORCE, WORKERS_PER_CORE, add_workers, bounded_int  # noqa: F401  (the old cli_support names)

GLOBAL_FLAGS = {"-q": "quiet", "--quiet": "quiet", "--debug": "debug"}
RUNNER_KEYS = {"command", "command_function", "func", "quiet", "debug", "workers_unsafe"}  # not a command's values
SIGNALS = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))


class Stopped(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where the main thread is (the cleanup paths of Ctrl-C see it)."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


def _stop(signum, frame):
    for s in SIGNALS:  # the cleanup that follows is not interrupted again
        signal.signal(s, signal.SIG_IGN)
    exc = KeyboardInterrupt() if signum == signal.SIGINT else Stopped(signum)
    if hold(exc):  # a worker is being forked: raised once it is started (os.fork's hooks would lose it)
        return
    raise exc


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


@contextlib.contextmanager
def printed_warnings(prog):
    """Print every :class:`PagWarning` given inside as one line ``prog: warning: ...``:
    no source file and line of our code, every repetition considered (not only the
    first per place, Python's default), the same message only once; other
    warnings keep Python's handling."""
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


def cores() -> int:
    """The processor cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def check_workers(args):
    """``--workers`` within 1 .. :data:`WORKERS_PER_CORE` x the cores (or ``--workers-unsafe``), and never
    above :data:`~pagenum.processes.MAX_WORKERS`, before any work."""
    workers = getattr(args, "workers", None)
    if workers is None:
        return
    if workers < 1:
        raise UsageError("--workers must be at least 1")
    if workers > MAX_WORKERS:
        raise UsageError(f"--workers {workers}: at most {MAX_WORKERS} worker processes, even with --workers-unsafe "
                         "(the hard limit; each worker is a Python process of its own)")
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

    def parse_args(self, args=None, namespace=None):
        """As argparse's, but arguments left over after a subcommand are that subcommand's error (its
        ``--help`` is the one that lists what it takes)."""
        parsed, extras = self.parse_known_args(args, namespace)
        if extras:
            command = getattr(parsed, "command", None)
            sub = next((a.choices[command] for a in self._actions
                        if isinstance(a, argparse._SubParsersAction) and command in a.choices), self)
            sub.error(f"unrecognized arguments: {' '.join(extras)}")
        return parsed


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


def dispatch(args):
    """Run the parsed command line ``args``: the one place where its Namespace is
    unpacked.  The function of :func:`pagenum.cli.options.set_command` gets the
    sub-parser's values as keyword arguments (without the runner's keys, and
    ``quiet`` / ``debug`` only where its signature names them).  A sub-parser that
    set ``func`` instead (the older way of tools built on the deprecated
    ``pagenum.cli_support``, kept for one release; none of ours) gets the Namespace."""
    function = getattr(args, "command_function", None)
    if function is None:
        return args.func(args)
    import inspect

    values = {k: v for k, v in vars(args).items() if k not in RUNNER_KEYS}
    wanted = inspect.signature(function).parameters
    values.update({k: getattr(args, k) for k in GLOBAL_FLAGS.values() if k in wanted})
    return function(**values)


def run_cli(prog, parser, argv=None, domain_errors=(PagError,)):
    """Parse ``argv`` and run the command (:func:`dispatch`) under the policy of
    the module docstring; returns the exit code.  From the command line (``argv``
    None), a thread left running ends the process at once
    (:func:`pagenum.processes.exit_if_stuck`): a command never hangs on its way out."""
    from ..processes import exit_if_stuck, stuck_threads

    try:
        code = _run_cli(prog, parser, argv, domain_errors)
    except SystemExit:  # argparse: --help, a usage error (before any thread starts)
        raise
    except BaseException:  # a bug: its traceback and exit code 1, and no hang after it either
        if argv is not None or not stuck_threads():
            raise
        traceback.print_exc()
        exit_if_stuck(1, grace=0)
        raise
    if argv is None:
        exit_if_stuck(code)
    return code


def _run_cli(prog, parser, argv, domain_errors):
    rest, flags = split_global_flags(argv)
    args = parser.parse_args(rest)
    args.quiet, args.debug = flags["quiet"], flags["debug"]
    from ..io.claims import release_all  # after the parse: --help stays fast
    from ..processes import WorkerLost, stop_all

    try:
        with signals_stop():
            try:
                check_workers(args)
                with printed_warnings(prog):
                    code = dispatch(args)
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
        if isinstance(exc, WorkerLost):
            msg += "; no partial output was left"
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
