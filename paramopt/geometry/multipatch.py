"""A multi-patch B-spline (or NURBS) parameterization that answers its own queries (§2.1, §3.1).

:class:`MultiPatch` holds the control nets of the patches in one spline space
(both directions), the interfaces and the boundary sides; it evaluates the
patches and their derivatives, samples det J and the scaled Jacobian on a
grid (:func:`~paramopt.geometry.jacobian.sample_jacobian`, the one sampler,
used by the VTK writer, the picture and the certificate's sampled minima) and
certifies itself.  The writers (:mod:`paramopt.io`) take a MultiPatch.

Patch ``j`` is PAG vertex ``b+1+j``; its net is ``nets[j][i, k, xy]``, ``i``
along ``u``.  Interfaces are ``(patch_a, side_a, patch_b, side_b, same)``
with sides S, E, N, W = 0..3 and ``same`` True where the two sides' own
parameters run the same way; boundary sides ``(patch, side, k)`` for segment
``k = 0..b-1``.  ``weights`` ``(p, n+1, n+1)``: NURBS patches with these
fixed weights (a boundary with NURBS segments), None for B-spline patches.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .jacobian import JacobianSamples, sample_jacobian
from .rational import patch_derivative
from .spline import SplineSpace


@dataclass
class MultiPatch:
    """Control nets of ``p`` patches in ``space``, with their interfaces and boundary sides
    (and their weights, for NURBS patches)."""

    space: SplineSpace
    nets: np.ndarray
    interfaces: list
    boundary_sides: list
    weights: np.ndarray | None = None

    rational = property(lambda self: self.weights is not None)

    @property
    def n_patches(self) -> int:
        return len(self.nets)

    def evaluate(self, j, u, v, du=0, dv=0):
        """``g_j`` (or ``∂^{du+dv} g_j / ∂u^du ∂v^dv``) on the grid ``u x v``:
        an array ``(len(u), len(v), 2)``."""
        if self.weights is not None:
            return patch_derivative(self.space, self.nets[j], self.weights[j], u, v, du, dv)
        return self.space.evaluate_patch(self.nets[j], u, v, du, dv)

    def sample(self, samples: int = 21, knots: bool = False) -> JacobianSamples:
        """:func:`sample_jacobian` on ``samples`` uniform parameters per
        direction (and the knots, if ``knots``)."""
        t = np.linspace(0.0, 1.0, int(samples))
        if knots:
            t = np.union1d(t, self.space.breaks)
        return sample_jacobian(self.space, self.nets, t, weights=self.weights)

    def certify(self, **options):
        """The regularity certificate (:func:`paramopt.regularity.certify`)."""
        from ..regularity import certify

        return certify(self.nets, self.space, weights=self.weights, **options)
