"""The ranges in which the parameterization is sound and fits in memory, checked before any work.

Every reader and every constructor of the API checks against these, so a
value out of range ends in one line naming the file, the place and the limit
(:class:`~paramopt.errors.BoundaryError`, :class:`~paramopt.errors.SpaceError`):

* :data:`COORDINATE_LIMIT`, :data:`MIN_EXTENT`: every coordinate lies in
  ``[-1e50, 1e50]`` and the domain's bounding box has a diagonal of at least
  ``1e-50``.  The functionals of (6) are 4th powers of lengths (Q_o, Q_a:
  ``(g_u . g_v)^2``, ``det^2``) times derivative factors ``(d (n - d + 1))^4 <=
  1e16`` summed over at most ``1e8`` Gauss points: ``(1e50)^4 1e24 = 1e224`` is
  far below the largest double, 1.8e308, and ``(1e-50)^4 = 1e-200`` far above
  the smallest normal one, 2.2e-308 (the closure, degeneracy and intersection
  tolerances are relative to the extent, so the scale is free inside the range).
* :data:`MAX_DEGREE`: the patches have degree at most 6.  det J has degree
  ``2d - 1`` and the certificate (:mod:`paramopt.regularity`) subdivides its
  Bezier nets of ``(2d)^2`` coefficients: measured on the hexagon (34 PAGs,
  ``paramopt solve hexagon --degree d``) 0.2 GB at d = 3, 0.45 GB at 4,
  0.9 GB at 5, 1.8 GB and 83 s at 6, 3.4 GB and 190 s at 7, and at 10 more
  than 12 GB and 10 minutes (stopped).  A segment of a file may have a higher
  degree (it is fitted into the patches' space).
* :data:`KERNEL_BYTES`: the patch kernel of (6) (:class:`~paramopt.solver.kernel.PatchKernel`,
  the basis derivatives on the Gauss points) has arrays of about
  ``56 (2 d s)^2 N^2`` bytes for ``N`` control points per side and ``s`` knot
  spans (measured: 128 MB at d = 2, N = 20; 1.4 GB at d = 3, N = 30; 4.6 GB
  at d = 3, N = 40; ``python bench/limits.py``), and building it peaks at
  about 2.5 times that; at most 1 GiB per process (peak about 2.7 GB), so
  ``N <= 47`` at degree 1, 34 at degree 2, 28 at degree 3 and 22 at degree 6
  with uniform knots (:func:`max_control_points`; the paper uses 5 to 10).
* :data:`MAX_CONTROL_POINTS`: any spline space (a segment, a fit, a knot
  vector given) has at most 1000 control points, and a geometry at most
  :data:`MAX_SEGMENTS` = 1000 segments (the intersection test compares every
  pair of segments; a solvable domain has b <= 30 since p >= b/2 - 1 and the
  listings stop at p = 14).
* :data:`MAX_GEOMETRY_BYTES`: a geometry file (JSON, XML, SVG, CSV) has at most
  8 MiB (the SVG reader's time grows faster than the file: 10 s at 16 MB), and
  :data:`MAX_POINTS` = 100,000 points per fitted segment.
"""
from __future__ import annotations

from ..errors import BoundaryError, SpaceError

COORDINATE_LIMIT = 1e50
DERIVED_LIMIT = 10 * COORDINATE_LIMIT  # a fit or an elevation of segments in range may overshoot a little
MIN_EXTENT = 1e-50
MAX_DEGREE = 6
MAX_CONTROL_POINTS = 1000
MAX_SEGMENTS = 1000
KERNEL_BYTES = 1 << 30
MAX_GEOMETRY_BYTES = 8 << 20
MAX_POINTS = 100_000
DEGREE_WHY = "the det J certificate needs 1.8 GB at degree 6, doubling per degree"
KERNEL_BYTES_PER_ENTRY = 56  # the arrays of PatchKernel: 7 float64 entries per (Gauss point, basis pair)


def kernel_bytes(degree, n_ctrl, spans=None, per_span=None) -> float:
    """Estimated bytes of the patch kernel of a space (see the module docstring);
    ``spans`` defaults to the uniform knots' ``n_ctrl - degree``, ``per_span``
    (Gauss points per span) to the B-spline kernel's ``2 degree``."""
    s = n_ctrl - degree if spans is None else spans
    return float(KERNEL_BYTES_PER_ENTRY) * ((per_span or 2 * degree) * s) ** 2 * float(n_ctrl) ** 2


def max_control_points(degree, per_span=None) -> int:
    """The most control points per side with uniform knots whose kernel fits :data:`KERNEL_BYTES`."""
    n = degree + 1
    while n < MAX_CONTROL_POINTS and kernel_bytes(degree, n + 1, per_span=per_span) <= KERNEL_BYTES:
        n += 1
    return n


def gigabytes(n_bytes) -> str:
    """``1.2 GiB``: bytes in words."""
    g = n_bytes / (1 << 30)
    return f"{g:.2g} GiB" if g < 1000 else f"{g:.1e} GiB"


def check_patch_space(degree, n_ctrl, spans=None, per_span=None):
    """Raise :class:`~paramopt.errors.SpaceError` unless the patches' space of
    ``degree`` and ``n_ctrl`` control points per side (``spans`` knot spans,
    default uniform) is within :data:`MAX_DEGREE` and :data:`KERNEL_BYTES`
    (``per_span``: the Gauss points per span of NURBS patches, which have more)."""
    if degree > MAX_DEGREE:
        raise SpaceError(f"degree {degree}: the patches' degree is at most {MAX_DEGREE} ({DEGREE_WHY})")
    need = kernel_bytes(degree, n_ctrl, spans, per_span)
    if need > KERNEL_BYTES:
        what = "patch kernel" if per_span is None else f"NURBS patch kernel ({per_span} Gauss points per span)"
        raise SpaceError(f"{n_ctrl} control points per side at degree {degree}: the {what} of (6) needs about "
                         f"{gigabytes(need)} (limit {gigabytes(KERNEL_BYTES)}), at most "
                         f"{max_control_points(degree, per_span)} fit at degree {degree}")


def check_file_size(path):
    """A regular file of at most :data:`MAX_GEOMETRY_BYTES` (:class:`~paramopt.errors.BoundaryError`)."""
    import os

    try:
        size = os.stat(path).st_size if os.path.isfile(path) else 0
    except OSError:
        return  # the reader says why it cannot open it
    if size > MAX_GEOMETRY_BYTES:
        from pagenum.io.limits import size_text

        raise BoundaryError(f"{path}: {size / (1 << 20):.1f} MiB; geometry files are read up to "
                            f"{size_text(MAX_GEOMETRY_BYTES)} (a boundary of b <= 30 segments needs far less)")


def check_segment_count(b, where):
    """At most :data:`MAX_SEGMENTS` segments (:class:`~paramopt.errors.BoundaryError` naming ``where``)."""
    if b > MAX_SEGMENTS:
        raise BoundaryError(f"{where}: {b} segments; at most {MAX_SEGMENTS} are accepted (a domain that can be "
                            "solved has at most 30)")


def coordinate_problem(P, limit=COORDINATE_LIMIT):
    """``(index, value)`` of the first coordinate of the array ``P`` that is not
    finite or lies outside ``±limit``, else None (no warnings)."""
    import numpy as np

    P = np.asarray(P, dtype=float)
    bad = ~(np.abs(P) <= limit)  # NaN compares False: bad too
    if not bad.any():
        return None
    index = tuple(int(i) for i in np.argwhere(bad)[0])
    return index, float(P[index])


def extent_problem(points):
    """What is wrong with the extent (bounding-box diagonal) of ``points`` (k, 2), or None."""
    import numpy as np

    diam = float(np.hypot(*np.ptp(np.asarray(points, dtype=float).reshape(-1, 2), axis=0)))  # no underflow
    if not diam > 0:
        return "all control points coincide: the domain is empty"
    if diam < MIN_EXTENT:
        return (f"the domain's extent (bounding-box diagonal) is {diam:.3g}, below {MIN_EXTENT:g}: the 4th powers "
                "of lengths in (6) would underflow; scale the domain")
    return None


def coordinate_message(value, limit=COORDINATE_LIMIT) -> str:
    """What is wrong with one coordinate ``value`` (see :func:`coordinate_problem`),
    to follow its name: ``"is not finite (nan)"``, ``"= 1e+300 is outside ..."``."""
    if not abs(value) < float("inf"):
        return f"is not finite ({value})"
    return (f"= {value:.6g} is outside ±{limit:g}, the range in which the 4th powers of lengths in (6) "
            "are sound; scale the domain")
