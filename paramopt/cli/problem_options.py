"""The :class:`~paramopt.solver.problem.Problem` that the options of ``paramopt solve`` and ``check``
describe (:class:`~paramopt.cli.inputs.InputOptions`), and the lines both print about its spline
space (§3.1): which space the patches use, what it costs against the default one, how the segments
got there.
"""
from __future__ import annotations


def problem_and_default_space(inputs, **settings):
    """``(problem, default_space)``: the :class:`Problem` of the options (``settings`` go to
    :meth:`Problem.of`) and the space it would have without ``--degree``/``--ctrl``/``--knots``
    (and ``--fit``)."""
    from ..errors import SpaceError
    from ..solver.problem import Problem

    options = inputs.space
    space = options.given()
    B = inputs.load()
    default_space = B.default_space()
    if inputs.fit:
        default_space = inputs.load(per_segment=False).default_space()
    degree = None if space is not None else options.degree
    try:
        return Problem.of(B, space=space, degree=degree, n_ctrl=options.ctrl, **settings), default_space
    except SpaceError as exc:  # the space the segments need (or --ctrl with their degree) is out of range
        if options.ctrl is not None:
            raise SpaceError(f"--ctrl {options.ctrl}: {exc}") from None
        hint = ""
        if options.join_smooth:
            n = inputs.load(per_segment=False, join_smooth=False).default_space().n + 1
            hint = (f" (or leave out --join-smooth: it put its joints' knots into the space; without it {n} control "
                    "points per side)")
        raise SpaceError(f"{B.meta.get('source') or inputs.geometry}: {exc}; give --degree and --ctrl{hint}") from None


def describe_space(problem, default=None):
    """Lines saying which spline space the patches use, what it costs against
    the ``default`` space, and how the segments got there (errors in the unit)."""
    from ..geometry.units import length_text

    space, choice = problem.space, problem.space_choice
    unit = problem.boundary.meta.get("units")
    lines = [f"spline space: degree {space.degree}, {space.n + 1} control points per side, knots "
             f"{[round(x, 6) for x in space.knots]} ({choice.how if choice else 'given'})"]
    if default is not None and default.n != space.n:
        n, m = space.n + 1, default.n + 1
        lines.append(f"  cost: {n * n} control points per patch against {m * m} in the default space "
                     f"({(n / m) ** 2:.2g}x the unknowns; the solve's time grows faster)")
    rep = problem.space_report
    if rep is not None and any(e["method"] != "unchanged" for e in rep.entries):
        worst = max(rep.entries, key=lambda e: e["max_error"])
        methods = sorted({e["method"] for e in rep.entries})
        rel = worst["max_error"] / problem.boundary.size
        lines.append(f"  segments brought into it by {', '.join(methods)}; largest error "
                     f"{length_text(worst['max_error'], unit, 3)} ({rel:.2g} of the diagonal, segment "
                     f"{worst['segment']})")
    lines += [f"  {note}" for note in problem.boundary.meta.get("notes", [])]
    if problem.boundary.rational:
        from ..solver.rational_kernel import describe_rational

        lines.append(f"  {describe_rational(problem)}")
    if problem.boundary.meta.get("orientation") and not any("reversed" in n for n in lines):
        lines.append(f"  orientation: {problem.boundary.meta['orientation']}")
    return lines
