"""The input options of ``paramopt solve`` and ``check``: the geometry, ``--units``, ``--scale``, ``--fit``,
``--tangents`` and ``--corners``, with the space options (:mod:`paramopt.cli.space`) as one
:class:`InputOptions` value, made once by the command and passed down.

What the options say without the geometry is checked before any work
(:meth:`InputOptions.check`); the boundary they describe is
:meth:`InputOptions.load`'s, its corners (condition (2), §2.1)
:meth:`InputOptions.corners_of`'s.
"""
from __future__ import annotations

import argparse
import math
import os
from dataclasses import dataclass
from fractions import Fraction

from ..errors import UsageError
from .space import SpaceOptions

GEOMETRY_HELP = ("the domain: a file (.json: our geometry schema; .xml: G+Smo BSpline/Nurbs curves or a "
                 "PlanarDomain; .svg: one closed path; .csv: x,y polygon corners or segment,x,y points) or the "
                 "name of a shipped example ('paramopt examples' lists them)")
CORNERS_HELP = ("non-convex corners (condition (2)): geometry (default: from the end tangents, a tangent joint is "
                "non-convex), groups (the authors' corner_groups), a pattern of N/C letters (as pagenum --pattern, "
                "letter k = corner k), or overrides such as 3=nonconvex,5=C (on top of the geometry, or after "
                "'groups,'); corner k lies between segments k and k+1 as 'paramopt check' numbers them")


def check_units_name(text):
    """An argparse type for ``--units``: a short name without control characters."""
    name = text.strip()
    if not name or len(name) > 30 or not name.isprintable():
        raise argparse.ArgumentTypeError(f"{text[:30]!r}: give a unit name such as mm, m, in (at most 30 "
                                         "printable characters)")
    return name


def check_scale(text):
    """An argparse type for ``--scale``: a positive finite factor (decimal or a fraction such as 1/1000)."""
    try:
        value = float(Fraction(text.strip())) if len(text) <= 40 else float("nan")
    except (ValueError, ZeroDivisionError, OverflowError):
        value = float("nan")
    if not (math.isfinite(value) and 1e-30 <= value <= 1e30):
        raise argparse.ArgumentTypeError(f"{text[:40]!r} is not a factor in [1e-30, 1e30] (e.g. 0.001 or 1/1000)")
    return value


def add_geometry(c):
    """The positional geometry (a file or a shipped example's name)."""
    c.add_argument("geometry", help=GEOMETRY_HELP)


def add_input_options(c):
    """--units, --scale, --fit, --tangents, --corners."""
    c.add_argument("--units", type=check_units_name, default=None, metavar="NAME",
                   help="the unit to solve in: converts the coordinates where the file's unit is known (an SVG in "
                        "mm read in m: --units m), else names the file's numbers; every length printed says its "
                        "unit")
    c.add_argument("--scale", type=check_scale, default=None, metavar="FACTOR",
                   help="multiply the coordinates by FACTOR (e.g. 0.001 or 1/1000) before solving; with --units "
                        "NAME the scaled numbers are in NAME")
    c.add_argument("--fit", default=None, metavar="K=N[:D],...",
                   help="per fitted segment K (CSV points, SVG arcs; K as 'paramopt check' numbers it, or a CSV "
                        "label): N control points (and degree D); the others follow --degree/--ctrl (points "
                        "default: degree 3, 6 control points; arcs: a cubic within 1e-5 of the diagonal)")
    c.add_argument("--tangents", default=None, metavar="free|estimate[,K=ANGLE]",
                   help="CSV points: free (default) leaves the fit's end tangents free; estimate keeps the "
                        "directions of the points at every end, and makes a joint whose two estimates agree "
                        "within 3 degrees exactly G1; K=ANGLE gives the direction of travel at corner K "
                        "(degrees from +x), a G1 joint")
    c.add_argument("--corners", default="geometry", metavar="SPEC", help=CORNERS_HELP)


@dataclass(frozen=True)
class InputOptions:
    """The geometry and how to read it, as parsed (``fit``, ``tangents``: the texts given)."""

    geometry: str
    units: str | None = None
    scale: float | None = None
    fit: str | None = None
    tangents: str | None = None
    corners: str = "geometry"
    space: SpaceOptions = SpaceOptions()

    @classmethod
    def of(cls, geometry, *, units, scale, fit, tangents, corners, degree, ctrl, knots, join_smooth):
        """The value of the parsed options of :func:`add_geometry`, :func:`add_input_options` and
        :func:`~paramopt.cli.space.add_space_options`."""
        return cls(geometry, units, scale, fit, tangents, corners, SpaceOptions(degree, ctrl, knots, join_smooth))

    def files(self):
        """The input files (an output folder must not hold them): the geometry where it is a file."""
        return [self.geometry] if os.path.exists(self.geometry) else []

    def fit_choice(self, per_segment=True):
        """The :class:`~paramopt.geometry.fits.FitChoice` of the options (without ``--fit``: ``per_segment=False``)."""
        from ..geometry.fits import FitChoice, parse_fit, parse_tangents

        per = parse_fit(self.fit) if self.fit and per_segment else ()
        estimate, given = parse_tangents(self.tangents) if self.tangents else (False, ())
        return FitChoice(degree=self.space.degree, n_ctrl=None if self.space.knots else self.space.ctrl,
                         per_segment=per, estimate=estimate, given=given)

    def check(self):
        """Every check that needs no geometry (before any work)."""
        self.fit_choice()
        if not self.corners.strip():
            raise UsageError("--corners is empty: give geometry, groups, a pattern of N/C letters or K=nonconvex")

    def load(self, per_segment=True, join_smooth=None):
        """The boundary the options describe (:func:`~paramopt.geometry.resolve.load_boundary`); ``join_smooth``
        (default: ``--join-smooth``'s) to see the boundary without the joining."""
        from ..geometry.resolve import load_boundary

        join = self.space.join_smooth if join_smooth is None else join_smooth
        return load_boundary(self.geometry, join_smooth=join, units=self.units, scale=self.scale,
                             fit=self.fit_choice(per_segment))

    def corners_of(self, boundary):
        """``(flags, sources)`` of ``--corners`` for ``boundary``."""
        from ..geometry.corners import corner_choice

        return corner_choice(boundary, self.corners)
