"""A boundary ready for §3 and the settings of the solve: what every step needs."""
from __future__ import annotations

from dataclasses import dataclass

from ..geometry.boundary import Boundary
from ..geometry.resolve import load_boundary
from ..geometry.spaces import SpaceChoice, choose_space
from .settings import Settings


@dataclass(frozen=True)
class Problem:
    """``boundary`` in its common spline space (§3.1) and the ``settings``.

    Build it with :meth:`Problem.of`, which resolves a geometry name, file or
    :class:`~paramopt.geometry.boundary.Boundary`, brings the segments into one
    spline space (``space``, default :meth:`Boundary.default_space
    <paramopt.geometry.boundary.Boundary.default_space>`: the smallest one
    containing all of them, closed under reversal, at least quadratic) and
    takes the settings the geometry names (:meth:`Settings.for_boundary`).
    """

    boundary: Boundary
    settings: Settings
    space_report: object = None
    space_choice: SpaceChoice | None = None

    @classmethod
    def of(cls, boundary, settings: Settings | None = None, *, space=None, degree=None, n_ctrl=None,
           **overrides) -> "Problem":
        """The problem for ``boundary`` (a Problem, Boundary, path or example
        name); the patches' spline space from ``space`` or ``degree`` and
        ``n_ctrl`` (control points per side), see
        :func:`~paramopt.geometry.spaces.choose_space`; ``settings`` or the
        boundary's defaults, with ``overrides`` (Settings fields; None values ignored)."""
        if isinstance(boundary, Problem):
            base = boundary
            if space is None and degree is None and n_ctrl is None:
                if settings is None and not overrides:
                    return base
                settings = settings or base.settings
                if overrides:
                    settings = settings.but(**{k: v for k, v in overrides.items() if v is not None})
                return cls(base.boundary, settings, base.space_report, base.space_choice)
            boundary = base.boundary
            settings = settings or base.settings
        B = load_boundary(boundary)
        choice = choose_space(B.segments, space, degree, n_ctrl)
        report = None
        if not (B.in_common_space and B.space == choice.space):
            B, report = B.to_common_space(choice.space)
        if settings is None:
            settings = Settings.for_boundary(B, **overrides)
        elif overrides:
            settings = settings.but(**{k: v for k, v in overrides.items() if v is not None})
        return cls(B, settings, report, choice)

    @property
    def space(self):
        """The common :class:`~paramopt.geometry.spline.SplineSpace`."""
        return self.boundary.space

    @property
    def segments(self):
        """The b segments' control points in the common space."""
        return self.boundary.control_points

    @property
    def weights(self):
        """The b segments' weights in the common space, or None for a B-spline boundary."""
        return self.boundary.weights

    @property
    def b(self) -> int:
        return self.boundary.b
