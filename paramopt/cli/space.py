"""The spline-space options of ``paramopt solve`` and ``check``: ``--degree``, ``--ctrl``, ``--knots``
(and ``--join-smooth``), as one :class:`SpaceOptions` value (the patches' space, §3.1).

Each is checked before any work and in both commands alike, against the
limits of :mod:`paramopt.geometry.limits` (degree <= 6, the patch kernel's
memory, at most :data:`MAX_KNOTS` finite knots), with the limit in the one-line
message; the checks that need the geometry (its default space) follow when
the problem is built (:func:`paramopt.cli.problem_options.problem_and_default_space`).
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass

from pagenum.io.limits import excerpt

from ..errors import UsageError
from ..geometry.limits import DEGREE_WHY, KERNEL_BYTES, MAX_CONTROL_POINTS, MAX_DEGREE, gigabytes, max_control_points

MAX_KNOTS = MAX_CONTROL_POINTS + MAX_DEGREE + 1


def _space_int(low, high, why):
    """An argparse type: a whole number in ``low..high``, ``why`` the reason for ``high``."""
    def parse(text):
        t = text.strip()
        if not (t.lstrip("+-").isdigit() and t.isascii()):
            raise argparse.ArgumentTypeError(f"{excerpt(t, 30)} is not a whole number")
        value = int(t) if len(t) <= 20 else (high + 1 if t[0] != "-" else low - 1)  # no int() of 5000 digits
        if not low <= value <= high:
            shown = value if len(t) <= 20 else f"a number of {len(t.lstrip('+-'))} digits"
            raise argparse.ArgumentTypeError(f"{shown} is out of range: need {low}..{high} ({why})")
        return value
    parse.__name__ = "int"
    return parse


degree_arg = _space_int(1, MAX_DEGREE, DEGREE_WHY)
ctrl_arg = _space_int(2, max_control_points(1), f"the patch kernel's {gigabytes(KERNEL_BYTES)}: at most "
                                                f"{max_control_points(2)} at degree 2, {max_control_points(3)} at 3")


def parse_knots(text):
    """``0,0,0,0.5,1,1,1`` (numbers or fractions such as 1/3) -> floats, each
    finite, at most :data:`MAX_KNOTS` of them (the order and the rest:
    :class:`~paramopt.geometry.spline.SplineSpace`)."""
    from ..geometry.segments import parse_knot

    parts = [t.strip() for t in text.split(",") if t.strip()]
    if len(parts) > MAX_KNOTS:
        raise UsageError(f"--knots: {len(parts)} knots; at most {MAX_KNOTS} are accepted ({MAX_CONTROL_POINTS} "
                         f"control points of degree {MAX_DEGREE})")
    out = []
    for k, t in enumerate(parts, 1):
        try:
            out.append(parse_knot(t))
        except ValueError as exc:
            raise UsageError(f"--knots: knot {k}: {exc}; write the clamped knot vector as numbers separated by "
                             "commas, e.g. 0,0,0,1/3,2/3,1,1,1") from None
    return tuple(out)


@dataclass(frozen=True)
class SpaceOptions:
    """``--degree``, ``--ctrl``, ``--knots`` (the text given) and ``--join-smooth`` as parsed."""

    degree: int | None = None
    ctrl: int | None = None
    knots: str | None = None
    join_smooth: bool = False

    def given(self):
        """The :class:`SplineSpace` of ``--knots`` (with ``--degree``, default 2),
        or None: every check that needs no geometry, so ``check`` and ``solve``
        refuse the same values, before any work."""
        from ..errors import SpaceError
        from ..geometry.limits import check_patch_space
        from ..geometry.spaces import choose_space
        from ..geometry.spline import SplineSpace

        degree, ctrl, knots = self.degree, self.ctrl, self.knots
        if knots is None:
            if degree is not None and ctrl is not None:
                try:
                    check_patch_space(degree, ctrl)
                except SpaceError as exc:
                    raise UsageError(f"--ctrl {ctrl} --degree {degree}: {exc}") from None
            return None
        if ctrl is not None:
            raise UsageError("--knots and --ctrl both fix the number of control points; give one of them")
        shown = repr(knots) if len(knots) <= 30 else f"({knots.count(',') + 1} knots)"
        what = f"--knots {shown} with degree {degree or 2}"
        try:
            space = SplineSpace(degree or 2, parse_knots(knots))
            choose_space(None, space)  # the closure under reversal, within the limits
        except SpaceError as exc:
            raise UsageError(f"{what}: {exc}") from None
        return space


def add_space_options(c):
    """--degree, --ctrl, --knots, --join-smooth (the patches' spline space, §3.1)."""
    c.add_argument("--degree", type=degree_arg, default=None,
                   help=f"degree of the patches, 1..{MAX_DEGREE} (default: the segments' largest, at least 2; "
                        "straight segments get degree 2 with 5 control points per side, never bilinear)")
    c.add_argument("--ctrl", type=ctrl_arg, default=None, metavar="N",
                   help="control points per patch side, uniform knots (default: the smallest space containing "
                        "every segment, closed under reversal t -> 1-t); segments outside it are fitted by least "
                        f"squares, the error is printed; at most {max_control_points(2)} at degree 2, "
                        f"{max_control_points(3)} at degree 3 (memory)")
    c.add_argument("--knots", default=None,
                   help="the patches' clamped knot vector on [0, 1], comma-separated (with --degree, default 2); "
                        "closed under reversal if not symmetric")
    c.add_argument("--join-smooth", action="store_true",
                   help="SVG input: pieces of the path that meet with a common tangent become one segment. Costly: "
                        "each joint's knot (of full multiplicity) enters every patch in both directions (e.g. 17 "
                        "control points per side instead of 7, several times the solve time); 'check' prints the "
                        "space with and without. Not needed: a tangent joint is a non-convex corner (§2.1)")
