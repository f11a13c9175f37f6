"""Both command lines behave alike: --version, help text for every argument, global flags anywhere,
a fast --help that imports no numerical library."""
import argparse
import subprocess
import sys
from importlib import metadata

import pytest

import pagenum.cli
import paramopt.cli
from tests.helpers import run_main

COMMANDS = {"pagenum": pagenum.cli, "paramopt": paramopt.cli}


def actions(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from ((f"{name} {a}", act) for a, act in actions(sub))
        elif not isinstance(action, argparse._HelpAction):
            yield ("/".join(action.option_strings) or action.dest), action


@pytest.mark.parametrize("prog", COMMANDS)
def test_every_argument_has_help(prog):
    missing = [name for name, a in actions(COMMANDS[prog].build_parser()) if not a.help]
    assert not missing, f"{prog}: no help text for {missing}"


@pytest.mark.parametrize("prog", COMMANDS)
def test_version(prog):
    code, out, _ = run_main(COMMANDS[prog].main, ["--version"])
    assert code == 0 and out.strip() == f"{prog} (pagtoolkit) {metadata.version('pagtoolkit')}"


@pytest.mark.parametrize("prog, args, said", [
    ("pagenum", ["fewest", "NNNN"], "pagenum fewest: error: unrecognized arguments: NNNN (see pagenum fewest --help)"),
    ("pagenum", ["count", "6", "4", "extra"], "pagenum count: error: unrecognized arguments: extra (see pagenum count"),
    ("paramopt", ["check", "hexagon", "--p-max", "3"], "paramopt check: error: unrecognized arguments: --p-max 3 (see "
                                                      "paramopt check --help)")])
def test_a_stray_argument_points_to_its_subcommands_help(prog, args, said):
    """The subcommand's --help lists what it takes; the top-level one does not."""
    code, out, err = run_main(COMMANDS[prog].main, args)
    assert code == 2 and out == "" and err.strip().startswith(said), err


@pytest.mark.parametrize("prog", COMMANDS)
def test_help_imports_no_numerical_library(prog):
    code = (f"import sys\nfrom {prog}.cli import main\n"
            "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
            "heavy = [m for m in ('numpy', 'scipy', 'matplotlib', 'networkx', 'sympy') if m in sys.modules]\n"
            "print('HEAVY', heavy, file=sys.stderr)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "HEAVY []" in out.stderr, out.stderr


def test_quiet_after_the_subcommand_and_p_max_checked(tmp_path):
    code, out, err = run_main(paramopt.cli.main, ["check", "hexagon", "-q"])
    assert code == 0, err
    for bad in ("0", "-1", "two"):
        code, _, err = run_main(paramopt.cli.main, ["solve", "hexagon", "--p-max", bad, "-o", str(tmp_path / "o")])
        assert code == 2 and "--p-max" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("opts,words", [
    (["--degree", "0"], "--degree"),
    (["--ctrl", "1"], "--ctrl"),
    (["--ctrl", "3", "--degree", "3"], "too few for degree 3"),
    (["--knots", "0,0,0,x,1,1,1"], "--knots"),
    (["--knots", "0,0,0,0.5,1,1,1", "--ctrl", "5"], "--knots and --ctrl"),
    (["--knots", "0,0.5,1"], "--knots"),
])
def test_space_options_refuse_nonsense(tmp_path, opts, words):
    code, _, err = run_main(paramopt.cli.main, ["solve", "hexagon", *opts, "-o", str(tmp_path / "o")])
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


def test_space_options_are_used(capsys):
    code, out, err = run_main(paramopt.cli.main, ["check", "hexagon", "--degree", "3"])
    # exact: the C1 quadratic segments are C1 cubics with double knots
    assert code == 0 and "degree 3, 8 control points per side" in out and "degree elevation" in out, out
    code, out, err = run_main(paramopt.cli.main, ["check", "hexagon", "--ctrl", "7"])
    assert code == 0 and "degree 2, 7 control points per side" in out and "least squares" in out, out
    code, out, err = run_main(paramopt.cli.main, ["check", "hexagon", "--knots", "0,0,0,0.2,0.5,1,1,1"])
    assert code == 0 and "closed under reversal" in out and "6 control points per side" in out, out


@pytest.mark.parametrize("prog", COMMANDS)
def test_the_module_docstring_lists_every_command(prog):
    names = next(a.choices for a in COMMANDS[prog].build_parser()._actions
                 if isinstance(a, argparse._SubParsersAction))
    doc = COMMANDS[prog].__doc__
    missing = [n for n in names if f"``{n}``" not in doc and f"``{prog} {n}" not in doc]
    assert len(names) >= 7 and not missing, f"{prog}'s docstring does not list {missing}"
