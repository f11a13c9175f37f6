"""paramopt's command line as a package: the commands in --help order, each a function of the parsed values
in the module its docstring names, the input and space options as frozen values, and the problem they
describe built without changing them."""
import dataclasses

import pytest

import paramopt.cli
from paramopt.cli.inputs import InputOptions
from paramopt.cli.problem_options import problem_and_default_space
from paramopt.cli.space import SpaceOptions

PLAIN = {"units": None, "scale": None, "fit": None, "tangents": None, "corners": "geometry", "degree": None,
         "ctrl": None, "knots": None, "join_smooth": False}


def sub_parsers():
    ap = paramopt.cli.build_parser()
    return next(a.choices for a in ap._actions if a.choices and "solve" in a.choices)


def test_the_commands_in_help_order_each_in_the_module_the_docstring_names():
    subs = sub_parsers()
    assert tuple(subs) == paramopt.cli.COMMANDS
    for name, c in subs.items():
        function = c.get_default("command_function")
        assert function.__name__ == f"cmd_{name}", name
        assert f":mod:`{function.__module__}`" in paramopt.cli.__doc__, (name, function.__module__)


def test_the_options_are_frozen_values_and_an_unknown_option_is_a_bug():
    inputs = InputOptions.of("hexagon", **PLAIN)
    with pytest.raises(dataclasses.FrozenInstanceError):
        inputs.corners = "groups"
    with pytest.raises(dataclasses.FrozenInstanceError):
        inputs.space.ctrl = 7
    with pytest.raises(TypeError):
        InputOptions.of("hexagon", **PLAIN, colour="red")
    with pytest.raises(TypeError):  # every option of the group must be given: none is silently defaulted
        InputOptions.of("hexagon", **{k: v for k, v in PLAIN.items() if k != "knots"})


def test_the_problem_comes_with_the_default_space_and_leaves_the_options_alone():
    """--ctrl 7 on the hexagon (straight segments: degree 2 with 5 control points per side by default,
    as --degree's help says)."""
    inputs = InputOptions.of("hexagon", **{**PLAIN, "ctrl": 7})
    problem, default = problem_and_default_space(inputs)
    assert (problem.space.degree, problem.space.n + 1) == (2, 7)
    assert (default.degree, default.n + 1) == (2, 5)
    assert inputs == InputOptions("hexagon", space=SpaceOptions(ctrl=7))
