"""The functionals of §3.2 and §3.3 for NURBS patches with fixed weights.

With the weights ``w_ij`` of a patch fixed, its map ``g = Σ R_ij C_ij`` with
the rational basis ``R_ij = w_ij N_i(u) N_j(v) / W``, ``W = Σ w_ij N_i N_j``,
is linear in the control points, as for a B-spline patch.  So (5) and (6),
the linear start and Gauss–Newton keep their form with ``R`` in place of
``N_i N_j``: :class:`RationalPatchKernel` is a
:class:`~paramopt.solver.kernel.PatchKernel` whose basis matrix ``K`` holds
the derivatives of ``R`` (:func:`~paramopt.geometry.rational.rational_basis`)
on the Gauss points; only the Gauss–Newton blocks ``Σ_a D_a^T Q_a D_a`` are
summed densely (``R`` is not a tensor product, so the sum factorisation of
the B-spline kernel does not apply).  Patches whose weights are all 1 keep the
shared B-spline kernel, so a B-spline problem computes exactly what it did.

Quadrature.  The integrands are rational (``W`` in the denominator), so no
Gauss rule is exact.  A rational patch uses :func:`rational_points` = ``2d +
4`` Gauss–Legendre points per knot span and direction (the B-spline patches:
``2d``, exact for Q_l, Q_u, Q_o, Q_a).  Measured on the quarter plate with a
hole (the packaged ``plate_with_hole``, its 20 certified-regular layouts with
p <= 6, ``bench/rational_quadrature.py``): Q_l, Q_u, Q_o, Q_a differ from a
24-point rule by at most 8e-14 relative (3e-5 with ``2d`` points, 2e-9 with
``2d + 2``; 1e-15 with 5 control points per side), so the rule errs about as
much as rounding; Q_s (not polynomial, exact on no patch) by 4e-5 on the best
layout.

:class:`MixedKernel` routes the patches of a rational problem to the shared
kernel or to the rational kernel of their weights (one per weight pattern,
built once per process), patch by patch, so a PAG's numbers do not depend on
its group.
"""
from __future__ import annotations

import numpy as np

from ..geometry import rational
from ..geometry.limits import KERNEL_BYTES, kernel_bytes
from ..geometry.rational import rational_basis
from .kernel import DERIVATIVES, PatchKernel

_CACHE = {}


def rational_points(space) -> int:
    """Gauss–Legendre points per knot span and direction on a NURBS patch of ``space``
    (:func:`paramopt.geometry.rational.rational_points`: ``2d + 4``)."""
    return rational.rational_points(space.degree)


class RationalPatchKernel(PatchKernel):
    """The :class:`~paramopt.solver.kernel.PatchKernel` of NURBS patches with the
    weights ``net_weights`` ``(N, N)`` (module docstring)."""

    def __init__(self, space, weights, start_weights, net_weights, per_element=None):
        x, w = space.gauss_points(per_element or rational_points(space))
        N, m = space.n + 1, x.size
        R = rational_basis(space, net_weights, x, DERIVATIVES)
        K = np.vstack([R[o].reshape(m * m, N * N) for o in DERIVATIVES])
        self.setup(space, x, w, K, weights, start_weights)
        self.net_weights = np.array(net_weights, dtype=float)
        Ku, Kv = np.split(K, 5)[:2]
        self.D = (Ku, Kv)

    def blocks(self, Q):
        """Patch blocks ``(P, 2N², 2N²)`` of ``Σ_a D_a^T Q_a D_a`` (as
        :meth:`PatchKernel.blocks <paramopt.solver.kernel.PatchKernel.blocks>`), summed densely."""
        n, N2 = Q.shape[3], self.N2
        Hb = np.zeros((3, n, N2, N2))
        for s in (0, 1):
            for t in (0, 1):
                for c in range(3):
                    Hb[c] += np.matmul(self.D[s].T[None] * Q[s, t, c][:, None, :], self.D[t])
        H = np.empty((n, 2 * N2, 2 * N2))
        H[:, :N2, :N2], H[:, :N2, N2:], H[:, N2:, N2:] = Hb[0], Hb[1], Hb[2]
        H[:, N2:, :N2] = Hb[1].transpose(0, 2, 1)
        return H


def rational_kernel(space, weights, start_weights, net_weights) -> RationalPatchKernel:
    """The :class:`RationalPatchKernel` of these weights, built once per process; the cache holds at
    most :data:`~paramopt.geometry.limits.KERNEL_BYTES` of kernels (the oldest go first)."""
    w = np.ascontiguousarray(net_weights, dtype=float)
    key = (space, weights, start_weights, w.shape, w.tobytes())
    if key not in _CACHE:
        size = kernel_bytes(space.degree, space.n + 1, len(space.breaks) - 1, rational_points(space))
        while _CACHE and size * (len(_CACHE) + 1) > KERNEL_BYTES:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = RationalPatchKernel(space, weights, start_weights, w)
    return _CACHE[key]


class MixedKernel:
    """The kernels of the patches of a rational problem: the shared B-spline
    kernel ``poly`` for patches with all weights 1, else the rational kernel of
    the patch's weights.  ``system``, ``terms`` and ``start_blocks`` take the
    patches' kernels (:meth:`of`) beside their nets."""

    def __init__(self, poly, space, weights, start_weights):
        self.poly, self.space, self.weights, self.start_weights = poly, space, weights, start_weights
        self.N, self.N2 = poly.N, poly.N2

    def of(self, patch_weights):
        """The kernel of every patch, from the weights ``(p, N, N)``."""
        return [self.poly if np.all(w == 1) else rational_kernel(self.space, self.weights, self.start_weights, w)
                for w in patch_weights]

    @staticmethod
    def _routes(kernels):
        """``[(kernel, patch indices)]`` in the order of first appearance."""
        routes = {}
        for i, k in enumerate(kernels):
            routes.setdefault(id(k), (k, []))[1].append(i)
        return [(k, np.array(idx)) for k, idx in routes.values()]

    def system(self, nets, kernels, jac=True):
        """:meth:`PatchKernel.system <paramopt.solver.kernel.PatchKernel.system>` of
        patches with different kernels, patch by patch."""
        n, L = len(nets), 2 * self.N2
        F = np.empty(n)
        H, g = (np.empty((n, L, L)), np.empty((n, L))) if jac else (None, None)
        for k, idx in self._routes(kernels):
            out = k.system(nets[idx], jac)
            if not jac:
                F[idx] = out
                continue
            F[idx], H[idx], g[idx] = out
        return (F, H, g) if jac else F

    def terms(self, nets, kernels):
        """The five functionals of one multi-patch whose patches have the kernels ``kernels``."""
        total = {}
        for k, idx in self._routes(kernels):
            for name, value in k.terms(nets[idx]).items():
                total[name] = total.get(name, 0.0) + value
        return total

    def start_blocks(self, kernels):
        """The patch blocks ``(p, 2N², 2N²)`` of the linear start (5)."""
        return np.stack([k.H_start for k in kernels])


def describe_rational(problem) -> str:
    """One line on the NURBS patches of a rational problem: weights, quadrature, exactness, pruning."""
    from ..geometry.units import length_text

    segs = [k + 1 for k, s in enumerate(problem.boundary.segments) if s.rational]
    rep, space = problem.space_report, problem.space
    lossy = [] if rep is None else [e for e in rep.entries if e["method"] == "least squares"]
    err, B = max((e["max_error"] for e in lossy), default=0.0), problem.boundary
    exact = ("the boundary is exact in this space" if not lossy else
             f"the boundary is NOT exact in this space (the segments read exactly above are not kept): least "
             f"squares on segment(s) {', '.join(str(e['segment']) for e in lossy)}, largest error "
             f"{length_text(err, B.meta.get('units'), 3)} ({err / B.size:.2g} of the diagonal)")
    return (f"patches: NURBS with fixed weights (segment(s) {', '.join(map(str, segs))} rational: their weights on "
            f"the boundary sides, 1 elsewhere); {exact}; {rational_points(space)} Gauss points per knot span on "
            f"NURBS patches (not exact), {2 * space.degree} on B-spline patches (exact); no --prune")
