"""The runner of the command lines (pagenum.cli.run): a command gets its parsed values as keyword
arguments, and the global flags only where it names them; the old module paths still work."""
import argparse

import pytest

from pagenum.cli.options import POSITIVE, set_command
from pagenum.cli.run import command_parser, dispatch, run_cli
from tests.helpers import run_main


def parsed(function, argv):
    ap, sub = command_parser("tool", "a test command")
    c = sub.add_parser("go")
    c.add_argument("n", type=POSITIVE)
    c.add_argument("--json", dest="as_json", action="store_true")
    c.add_argument("--workers", type=POSITIVE, default=1)
    c.add_argument("--workers-unsafe", action="store_true")
    set_command(c, function)
    return ap, ap.parse_args(argv)


def test_a_command_gets_its_values_and_the_global_flags_it_names():
    seen = []
    _, args = parsed(lambda n, *, as_json, workers, quiet: seen.append((n, as_json, workers, quiet)), ["go", "3"])
    args.quiet, args.debug = True, False
    dispatch(args)
    _, args = parsed(lambda n, *, as_json, workers: seen.append((n, as_json, workers)), ["go", "4", "--json"])
    args.quiet, args.debug = False, False
    dispatch(args)
    assert seen == [(3, False, 1, True), (4, True, 1)]


def test_an_option_the_command_does_not_take_is_a_bug_not_dropped():
    _, args = parsed(lambda n: None, ["go", "3"])
    args.quiet, args.debug = False, False
    with pytest.raises(TypeError):
        dispatch(args)


def test_exit_codes_and_the_namespace_of_a_func_command():
    ap, _ = parsed(lambda n, *, as_json, workers: 3 if as_json else None, ["go", "1"])
    assert run_main(lambda argv: run_cli("tool", ap, argv), ["go", "1", "--json"])[0] == 3
    assert run_main(lambda argv: run_cli("tool", ap, argv), ["-q", "go", "1"])[0] == 0
    code, _, err = run_main(lambda argv: run_cli("tool", ap, argv), ["go", "0"])
    assert code == 2 and err.count("\n") == 1 and "tool go: error: argument n: 0 is out of range: need >= 1" in err
    ap, sub = command_parser("tool", "a test command")  # the older way: set_defaults(func=...) gets the Namespace
    sub.add_parser("old").set_defaults(func=lambda args: 5 if isinstance(args, argparse.Namespace) else 1)
    assert run_main(lambda argv: run_cli("tool", ap, argv), ["old"])[0] == 5


def test_the_old_module_paths_still_work():
    import pagenum.cli.run as run
    import pagenum.cli_support as old
    from pagenum.cli.options import bounded_int
    from pagenum.cli_warnings import printed_warnings

    assert old is run and old.bounded_int is bounded_int and old.printed_warnings is printed_warnings
    assert {"TABLE_FORCE", "add_workers", "command_parser", "run_cli", "check_workers", "cores"} <= set(dir(old))
