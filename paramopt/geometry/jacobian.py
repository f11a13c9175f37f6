"""det J and the scaled Jacobian of B-spline and NURBS patches on a parameter grid: the one sampler.

Used by :meth:`paramopt.geometry.multipatch.MultiPatch.sample` (and through it
the VTK writer and the picture) and by the certificate's sampled minima
(:mod:`paramopt.regularity`).
"""
from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np

from .rational import quotient_derivatives
from .spline import SplineSpace


class JacobianSamples(NamedTuple):
    """det J and the scaled Jacobian det J / (|g_u| |g_v|) of every patch on
    the grid ``t x t``: arrays ``(p, G, G)`` (``xy``: ``(p, G, G, 2)``), index
    ``[j, a, b]`` for patch ``j`` at ``(u, v) = (t[a], t[b])``; the scaled
    Jacobian is 0 where a tangent vanishes (``xy`` or ``scaled`` None where
    they were not asked for)."""

    t: np.ndarray
    xy: np.ndarray
    det: np.ndarray
    scaled: np.ndarray


@lru_cache(maxsize=64)
def _bases(space: SplineSpace, t: tuple):
    x = np.array(t)
    return space.basis(x), space.basis(x, 1)


def sample_jacobian(space: SplineSpace, nets, t, positions=True, scaled=True, weights=None) -> JacobianSamples:
    """:class:`JacobianSamples` of the patches ``nets`` ``(p, n+1, n+1, 2)`` on
    ``t x t`` (the basis on ``t`` is cached per space); ``positions`` and
    ``scaled`` False leave ``xy`` and ``scaled`` out (None); ``weights``
    ``(p, n+1, n+1)``: NURBS patches (the rational map, by the quotient rule)."""
    t = np.asarray(t, dtype=float)
    B0, B1 = _bases(space, tuple(t.tolist()))
    C = np.moveaxis(np.asarray(nets, dtype=float), -1, 1)        # (p, 2, n+1, n+1)
    if weights is None:
        xy = np.moveaxis(B0 @ C @ B0.T, 1, -1) if positions else None
        (xu, yu), (xv, yv) = np.moveaxis(B1 @ C @ B0.T, 1, 0), np.moveaxis(B0 @ C @ B1.T, 1, 0)
    else:
        w = np.asarray(weights, dtype=float)
        B = {(i, j): (Bi, Bj) for i, Bi in enumerate((B0, B1)) for j, Bj in enumerate((B0, B1)) if i + j < 2}
        A = {k: np.moveaxis(Bi @ (C * w[:, None]) @ Bj.T, 1, -1) for k, (Bi, Bj) in B.items()}
        g = quotient_derivatives(A, {k: Bi @ w @ Bj.T for k, (Bi, Bj) in B.items()}, [(0, 0), (1, 0), (0, 1)])
        xy = g[(0, 0)] if positions else None
        (xu, yu), (xv, yv) = np.moveaxis(g[(1, 0)], -1, 0), np.moveaxis(g[(0, 1)], -1, 0)
    det = xu * yv - yu * xv
    sj = None
    if scaled:
        nrm = np.sqrt((xu * xu + yu * yu) * (xv * xv + yv * yv))
        sj = np.divide(det, nrm, out=np.zeros_like(det), where=nrm > 0)
    return JacobianSamples(t, xy, det, sj)
