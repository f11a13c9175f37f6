"""Reference implementation (the tests' independent oracle): the initial
solution of §3.2, eq. (5), by one sparse linear solve.  The solver uses
:meth:`paramopt.solver.assembly.Group.start` instead.

λ_l Q_l + λ_u Q_u is a quadratic form ``v^T H v`` in ``v = nets.ravel()``
(no linear or constant part).  ``H`` is block diagonal over the patches and
over the two coordinates; per patch and coordinate it is assembled from the
one-dimensional Gram matrices ``G^{ab}_{ik} = ∫_0^1 N_i^{(a)} N_k^{(b)}``:

* Q_l: ``G^{11} ⊗ G^{00} + G^{00} ⊗ G^{11}``
* Q_u: ``G^{22} ⊗ G^{00} + 2 G^{11} ⊗ G^{11} + G^{00} ⊗ G^{22}``

(first factor along ``u``/index ``i``).  With the control structure
``v = A x + c`` (conditions (3), (4) by identification of control points) the
minimizer over the free coordinates ``x`` solves the symmetric positive
definite system ``(A^T H A) x = -A^T H c``.  NURBS patches (``functionals``
with weights): ``H = λ_l J_l^T J_l + λ_u J_u^T J_u`` from the linear residuals'
Jacobians of :class:`~paramopt.reference.functionals.Functionals` instead.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import factorized

from ..errors import SettingsError


def gram_1d(space):
    """``{(a, b): G^{ab}}`` for a, b in 0..2, exact Gauss quadrature per span."""
    x, w = space.gauss_points()
    B = [space.basis(x, nu) for nu in range(3)]
    return {(a, b): (B[a] * w[:, None]).T @ B[b] for a in range(3) for b in range(3)}


def patch_gram(space, lam_l=1.0, lam_u=1.0):
    """Sparse ``H`` of one patch, coordinates ``(i, j, xy)``:
    ``v^T H v = λ_l Q_l + λ_u Q_u`` for ``v = C.ravel()``."""
    G = {k: sp.csr_matrix(np.where(np.abs(v) > 1e-15 * np.abs(v).max(), v, 0.0))
         for k, v in gram_1d(space).items()}
    K = lambda a, b, c, e: sp.kron(G[a, b], G[c, e])  # noqa: E731
    H = (lam_l * (K(1, 1, 0, 0) + K(0, 0, 1, 1))
         + lam_u * (K(2, 2, 0, 0) + 2 * K(1, 1, 1, 1) + K(0, 0, 2, 2)))
    return sp.kron(H, sp.identity(2), format="csr")


def gram_matrix(space, n_patches, lam_l=1.0, lam_u=1.0):
    """Block-diagonal ``H`` for all patches, columns in ``nets.ravel()`` order."""
    return sp.kron(sp.identity(n_patches), patch_gram(space, lam_l, lam_u), format="csr")


def affine_map(structure):
    """``(A, c)`` of a control structure, ``nets(x).ravel() == A @ x + c``."""
    return sp.csr_matrix(structure.A), np.asarray(structure.c, dtype=float).ravel()


def linear_start(space, structure, lam_l=1.0, lam_u=1.0, return_system=False, functionals=None):
    """Free coordinates ``x`` minimizing eq. (5) subject to (3), (4).

    ``structure`` needs ``A`` and ``c`` only.  With ``return_system`` also
    returns ``(K, rhs)`` of the normal equations ``K x = rhs``; ``functionals``
    (NURBS patches): the Gram matrix from their linear residuals (module docstring)."""
    if lam_l < 0 or lam_u < 0 or lam_l + lam_u == 0:
        raise SettingsError(f"need non-negative weights, not both zero (got {lam_l}, {lam_u})")
    A, c = affine_map(structure)
    block = 2 * (space.n + 1) ** 2
    if A.shape[0] % block:
        raise ValueError(f"A has {A.shape[0]} rows, not a multiple of {block} (2 (n+1)^2)")
    if functionals is None:
        H = gram_matrix(space, A.shape[0] // block, lam_l, lam_u)
    else:
        Jl, Ju = functionals.jacobian(None, "length"), functionals.jacobian(None, "uniformity")
        H = (lam_l * (Jl.T @ Jl) + lam_u * (Ju.T @ Ju)).tocsr()
    HA = H @ A
    K = (A.T @ HA).tocsc()
    rhs = -(HA.T @ c)
    x = factorized(K)(rhs) if A.shape[1] else np.zeros(0)
    return (x, K, rhs) if return_system else x
