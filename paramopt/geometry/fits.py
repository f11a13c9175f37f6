"""How the approximated segments are fitted: the user's choice per segment, and the end tangents kept.

A segment that a reader cannot take exactly (CSV points, an SVG elliptical
arc) is fitted by least squares (:mod:`paramopt.geometry.fitting`).  How:

* points: degree 3 with 6 control points (the earlier versions' fit), or
  ``--degree D`` / ``--ctrl N`` (the patches' options: the fit then lies in
  the patches' space), or ``--fit K=N[:D]`` for segment K;
* an elliptical arc: a cubic B-spline, its knot spans halved until it is
  within :data:`~paramopt.io.svg.APPROX_REL_TOL` of the diagonal; with
  ``--ctrl N`` (or ``--fit K=N[:D]``) in the uniform space of N control points,
  whatever its error (printed).

``K`` is the segment's number as solved (as ``paramopt check`` prints it,
after a clockwise file is reversed) or, for a CSV file, its label.

End tangents (``--tangents``): an arc's are exact by construction.  Points
are fitted with free end tangents by default (the earlier versions' fit: a
tangent may turn by a few degrees); ``estimate`` keeps the directions
estimated from the points at both ends of every segment
(:func:`~paramopt.geometry.fitting.estimate_tangent`), and where the two
estimates at a corner agree within :data:`SMOOTH_DEG` degrees it uses their
mean for both, so the joint is exactly G1 (interior angle 180 degrees:
non-convex, §2.1); ``K=ANGLE`` gives the direction of travel at corner K
(degrees, counter-clockwise from +x, in the solved orientation), which makes
that corner G1.  Both combine: ``--tangents estimate,3=90``.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..errors import BoundaryError, UsageError, conflict
from .fitting import estimate_tangent

POINTS_DEGREE, POINTS_CTRL = 3, 6
SMOOTH_DEG = 3.0  # estimate: one-sided estimates closer than this make the joint exactly G1
_ITEM = re.compile(r"^\s*([^=\s][^=]*?)\s*=\s*(\d{1,4})\s*(?::\s*(\d{1,2}))?\s*$")


@dataclass(frozen=True)
class FitChoice:
    """``degree``/``n_ctrl``: ``--degree``/``--ctrl``; ``per_segment``: ``((key, n, d or None), ...)``;
    ``estimate``: ``--tangents estimate``; ``given``: ``((corner, degrees), ...)``."""

    degree: int | None = None
    n_ctrl: int | None = None
    per_segment: tuple = ()
    estimate: bool = False
    given: tuple = ()

    def choice(self, number, label=None):
        """``(degree, n_ctrl)`` for segment ``number`` (or the CSV ``label``); None where not chosen."""
        for key, n, d in self.per_segment:
            if key == str(number) or (label is not None and key == label):
                return (d if d is not None else self.degree), n
        return self.degree, self.n_ctrl

    def points_space(self, number, label=None):
        """``(degree, n_ctrl)`` of a points fit (see the module docstring)."""
        d, n = self.choice(number, label)
        d = POINTS_DEGREE if d is None else d
        return d, (max(POINTS_CTRL, d + 1) if n is None else n)

    def check_keys(self, where, numbers, labels=(), fitted=None):
        """Every ``--fit`` key names a segment (a number in ``numbers`` or a label) that is fitted."""
        for key, _, _ in self.per_segment:
            if key in labels:
                continue
            if not key.isdigit() or int(key) not in numbers:
                shown = f"1..{max(numbers)}" if numbers else "none"
                names = f" or a label ({', '.join(list(labels)[:6])})" if labels else ""
                raise BoundaryError(f"{where}: --fit {key}=...: no segment {key!r}; give a segment number as "
                                    f"'paramopt check' prints it ({shown}){names}")
            if fitted is not None and int(key) not in fitted:
                raise BoundaryError(f"{where}: --fit {key}=...: segment {key} is read exactly (a line or a "
                                    "Bezier piece); --fit applies to fitted segments (points, arcs): "
                                    f"{', '.join(map(str, sorted(fitted))) or 'none here'}")
        for corner, _ in self.given:
            if numbers and corner not in numbers:
                raise BoundaryError(f"{where}: --tangents {corner}=...: no corner {corner}; the corners are "
                                    f"1..{max(numbers)}")


def parse_fit(text):
    """``--fit 2=8,bottom=10:2`` -> ``(("2", 8, None), ("bottom", 10, 2))``."""
    out = []
    for part in filter(None, (t.strip() for t in text.split(","))):
        m = _ITEM.match(part)
        if not m:
            raise UsageError(f"--fit {part[:40]!r}: write K=N or K=N:D (segment K, as 'paramopt check' numbers "
                             "it or its CSV label: N control points, degree D), e.g. --fit 2=8,5=10:2")
        key, n, d = m.group(1), int(m.group(2)), None if m.group(3) is None else int(m.group(3))
        if d is not None and not 1 <= d <= 6:
            raise UsageError(f"--fit {part}: degree {d} is out of range 1..6")
        if not (d or POINTS_DEGREE) + 1 <= n <= 1000:
            raise UsageError(f"--fit {part}: {n} control points; need {(d or POINTS_DEGREE) + 1}..1000 for degree "
                             f"{d or POINTS_DEGREE}")
        out.append((key, n, d))
    if not out:
        raise UsageError("--fit is empty: write K=N or K=N:D, e.g. --fit 2=8")
    twice = conflict((key, (n, d)) for key, n, d in out)
    if twice:
        raise UsageError(f"--fit {text[:40]!r}: segment {twice[0]} is given twice ({_fit_text(*twice[1])} and "
                         f"{_fit_text(*twice[2])}); keep one")
    return tuple(out)


def _fit_text(n, d):
    return f"{n}" if d is None else f"{n}:{d}"


def parse_tangents(text):
    """``--tangents estimate,3=90`` -> ``(True, ((3, 90.0),))``; ``free`` -> ``(False, ())``."""
    estimate, given = False, []
    for part in filter(None, (t.strip() for t in text.split(","))):
        if part.lower() in ("estimate", "free"):
            estimate = estimate or part.lower() == "estimate"
            continue
        key, eq, value = part.partition("=")
        try:
            corner, angle = int(key), float(value)
        except ValueError:
            corner, angle = 0, float("nan")
        if not eq or corner < 1 or not math.isfinite(angle):
            raise UsageError(f"--tangents {part[:40]!r}: write free, estimate, or K=ANGLE (corner K, the direction "
                             "of travel in degrees), e.g. --tangents estimate,3=90")
        given.append((corner, angle))
    twice = conflict(given)
    if twice:
        raise UsageError(f"--tangents {text[:40]!r}: corner {twice[0]} is given twice ({twice[1]:g} and "
                         f"{twice[2]:g} degrees); keep one")
    return estimate, tuple(given)


def point_tangents(lists, choice: FitChoice):
    """``[(t_start, t_end) per segment]`` for the point lists (solved order,
    each ending at the next one's first point): None where the tangent is
    free, else a unit direction of travel (see the module docstring), and
    per segment how they were chosen (``"free"``, ``"estimated"``, ``"given"``, ``"estimated and given"``)."""
    b = len(lists)
    out = [[None, None] for _ in range(b)]
    how = [set() for _ in range(b)]
    if choice.estimate:
        for k, P in enumerate(lists):
            out[k] = [estimate_tangent(P, False), estimate_tangent(P, True)]
            how[k].add("estimated")
        for k in range(b):
            a, c = out[k][1], out[(k + 1) % b][0]
            turn = math.degrees(abs(math.atan2(a[0] * c[1] - a[1] * c[0], float(a @ c))))
            if turn <= SMOOTH_DEG:
                mean = (a + c) / np.hypot(*(a + c))
                out[k][1], out[(k + 1) % b][0] = mean, mean
    for corner, angle in choice.given:
        t = np.array([math.cos(math.radians(angle)), math.sin(math.radians(angle))])
        out[corner - 1][1], out[corner % b][0] = t, t
        how[corner - 1].add("given")
        how[corner % b].add("given")
    labels = ["free" if not h else " and ".join(sorted(h)) for h in how]  # estimated, given, estimated and given
    return [tuple(t) for t in out], labels
