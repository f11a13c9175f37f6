"""Lemma 1 (Appendix A.1): a valid PAG exists iff b is even.

*Valid* for every corner pattern means condition (2) with all corners
non-convex: ``I(k) != I(k+1)`` for every ``k``.  :func:`lemma1` builds one:

* ``b = 2`` and ``b = 4`` (the paper's Fig. A.11, not available to us): the
  smallest such PAGs, found by enumeration with
  :func:`pagenum.generators.canonical_growth.iter_pags` and checked in the tests.  ``b = 2``
  needs ``p = 6`` (the cells ``(2, p)``, ``p <= 5``, hold no PAG at all, so
  the ``b + b/2 = 3`` patches of the general count cannot be reached);
  ``b = 4`` needs ``p = 5``: four patches on the sides around a centre patch.
* ``b > 4``, the construction of Fig. A.12 with ``b + b/2`` patches: a ring of
  *outer* patches ``R_k = b + k``, one on each segment ``k``, each glued to
  ``R_{k-1}`` and ``R_{k+1}``; inside it a ring of ``b/2`` *inner* patches
  ``Q_m = 2b + m``, where ``Q_m`` is glued to ``R_{2m-1}``, ``R_{2m}``,
  ``Q_{m-1}`` and ``Q_{m+1}``.  Counter-clockwise around ``R_k``: segment
  ``k`` (S), ``R_{k+1}`` (E), ``Q_{ceil(k/2)}`` (N), ``R_{k-1}`` (W); around
  ``Q_m``: ``R_{2m-1}`` (S), ``R_{2m}`` (E), ``Q_{m+1}`` (N), ``Q_{m-1}`` (W).
  The faces are the ``b`` corner quadrilaterals ``k, k+1, R_{k+1}, R_k``,
  the triangles ``R_{2m-1} R_{2m} Q_m``, the quadrilaterals ``R_{2m}
  R_{2m+1} Q_{m+1} Q_m`` and the central ``b/2``-gon of the ``Q`` ring, which
  is why ``b = 4`` (a biangle) is excluded.

Odd ``b`` is impossible: every patch has four sides and the relation ``~``
pairs all sides and segments (§2.1, (R1)), so ``4p + b`` is even.
"""
from __future__ import annotations

from ..errors import CellError
from ..model.pag import PAG

# the smallest p with a PAG satisfying I(k) != I(k+1) for all k, by enumeration
# (pagenum.generators.canonical_growth.iter_pags); re-derived in tests/test_lemma1.py.
MIN_P_ALL_NONCONVEX = {2: 6, 4: 5, 6: 8, 8: 10}

# b = 2, p = 6: the only PAG of the cell (2, 6).  Rows: patch, S, E, N, W.
_B2 = ((3, 7), [(3, 1, 4, 5, 6), (4, 3, 7, 8, 5), (5, 3, 4, 8, 6),
                 (6, 3, 5, 8, 7), (7, 4, 2, 6, 8), (8, 4, 7, 6, 5)])
# b = 4, p = 5: patches 5, 6, 9, 8 on segments 1..4 around the centre patch 7.
_B4 = ((5, 6, 9, 8), [(5, 1, 6, 7, 8), (6, 5, 2, 9, 7), (7, 5, 6, 9, 8),
                       (8, 5, 7, 9, 4), (9, 6, 3, 8, 7)])


def _check_b(b):
    if not isinstance(b, int) or isinstance(b, bool):
        raise CellError(f"b = {b!r}: the number of segments must be a whole number")
    if b < 2 or b % 2:
        raise CellError(
            f"no valid PAG for b = {b}: every patch has 4 sides and (R1) pairs all patch sides and "
            f"segments, so 4p + b is even and the number of segments b must be even and >= 2 (§2.1)"
        )


def _from_rows(b, I, rows):
    S, E, N, W = ([r[i] for r in rows] for i in (1, 2, 3, 4))
    return PAG.from_functions(b, I, E, N, W, S)


def lemma1(b: int) -> PAG:
    """A PAG with ``b`` segments and ``I(k) != I(k+1)`` for all ``k`` (valid
    for every corner pattern, Lemma 1); ``p = b + b/2`` for ``b > 4``."""
    _check_b(b)
    if b == 2:
        return _from_rows(2, *_B2)
    if b == 4:
        return _from_rows(4, *_B4)
    h = b // 2
    R = lambda k: b + (k - 1) % b + 1  # noqa: E731  outer patch on segment k
    Q = lambda m: 2 * b + (m - 1) % h + 1  # noqa: E731  inner patch m
    nbr, mate = [], []
    for k in range(1, b + 1):
        nbr.append((k, R(k + 1), Q((k + 1) // 2), R(k - 1)))
        mate.append((-1, 3, 0 if k % 2 else 1, 1))
    for m in range(1, h + 1):
        nbr.append((R(2 * m - 1), R(2 * m), Q(m + 1), Q(m - 1)))
        mate.append((2, 2, 3, 2))
    I = tuple(R(k) for k in range(1, b + 1))
    return PAG(b, b + h, I, tuple(nbr), tuple(mate))


def smallest_valid(b: int, nonconvex=None, p_max: int = 12):
    """``(p, pag)`` for the least ``p <= p_max`` with a PAG valid for the
    corner flags ``nonconvex`` (default: all non-convex), by enumeration; the
    first such PAG in catalog order.  ``None`` if there is none."""
    from ..generators.canonical_growth import iter_pags

    _check_b(b)
    flags = [True] * b if nonconvex is None else list(nonconvex)
    for p in range(1, p_max + 1):
        for pag in iter_pags(b, p):
            if pag.is_valid_for(flags):
                return p, pag
    return None
