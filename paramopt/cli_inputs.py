"""The input options of ``paramopt solve`` and ``check``: ``--units``, ``--scale``, ``--fit``, ``--tangents``,
``--corners``.

They say how the file is read (the unit, :mod:`paramopt.geometry.units`; the
fits of points and arcs, :mod:`paramopt.geometry.fits`) and which corners are
non-convex (:func:`paramopt.geometry.corners.corner_choice`).  Each is checked
before any work, in both commands alike; segment and corner numbers are the
solved ones, as ``paramopt check`` prints them.
"""
from __future__ import annotations

from .errors import UsageError

CORNERS_HELP = ("non-convex corners (condition (2)): geometry (default: from the end tangents, a tangent joint is "
                "non-convex), groups (the authors' corner_groups), a pattern of N/C letters (as pagenum --pattern, "
                "letter k = corner k), or overrides such as 3=nonconvex,5=C (on top of the geometry, or after "
                "'groups,'); corner k lies between segments k and k+1 as 'paramopt check' numbers them")


def add_input_options(c):
    """--units, --scale, --fit, --tangents, --corners."""
    from .geometry.units import check_scale, check_units_name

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


def fit_choice(args, per_segment=True):
    """The :class:`~paramopt.geometry.fits.FitChoice` of the options (without ``--fit``: ``per_segment=False``)."""
    from .geometry.fits import FitChoice, parse_fit, parse_tangents

    per = parse_fit(args.fit) if args.fit and per_segment else ()
    estimate, given = parse_tangents(args.tangents) if args.tangents else (False, ())
    knots = getattr(args, "knots", None)
    return FitChoice(degree=args.degree, n_ctrl=None if knots else args.ctrl, per_segment=per, estimate=estimate,
                     given=given)


def check_input_options(args):
    """Every check that needs no geometry (before any work)."""
    fit_choice(args)
    spec = args.corners.strip()
    if not spec:
        raise UsageError("--corners is empty: give geometry, groups, a pattern of N/C letters or K=nonconvex")


def load(args, per_segment=True):
    """The boundary the options describe (:func:`~paramopt.geometry.resolve.load_boundary`)."""
    from .geometry.resolve import load_boundary

    return load_boundary(args.geometry, join_smooth=args.join_smooth, units=args.units, scale=args.scale,
                         fit=fit_choice(args, per_segment))


def corners_of(args, boundary):
    """``(flags, sources)`` of ``--corners`` for ``boundary``."""
    from .geometry.corners import corner_choice

    return corner_choice(boundary, args.corners)
