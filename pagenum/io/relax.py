"""Relaxing a crossing-free drawing of a triangulated disc without ever folding it.

Tutte's embedding (:func:`pagenum.io.plane_embedding.tutte`) is one-to-one but
shrinks the nested parts of a map to almost nothing (areas of 1e-20 where a
region hangs on a few vertices).  :func:`relax` moves the free vertices to lower
the symmetric Dirichlet energy of each triangle against an equilateral
triangle of area ``T_t``,

    E = sum_t (|e_1|^2 + |e_2|^2 + |e_3|^2) / (2 sqrt 3) * (1 + T_t^2 / a_t^2),

which is finite only while every triangle keeps a positive area ``a_t`` and
grows without bound as one shrinks.  The targets go up in stages, each at most
:data:`GROWTH` times a triangle's area at the start of the stage and at most
the fair share ``A0`` (the boundary polygon's area over the number of
triangles), until all are ``A0``; within a stage, projected Newton steps (each
triangle's 6x6 Hessian with its negative eigenvalues raised to a small
positive floor, assembled and solved sparsely).  No step goes further than
0.9 times the first step at which a triangle's area would reach zero (a
quadratic in the step, :func:`max_step`), and a step must lower the energy
(Armijo): so every iterate, the result included, has all triangles
positively oriented, and with its boundary fixed it stays a drawing without
crossings (the degree argument of :mod:`pagenum.io.plane_embedding`).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

GROWTH = 1000.0
"""A target grows at most this many times a triangle's area per stage."""
TOLERANCE = 1e-4
"""The last stage stops when a step lowers the energy by less than this fraction."""
STEPS = (10, 60)
"""Newton steps at most per intermediate stage and in the last stage."""
STAGES = 40

_C = 1 / (2 * np.sqrt(3))
_LAPLACE = np.kron(np.array([[4.0, -2], [-2, 4]]), np.eye(2))
"""``S = E^T L E / 2`` for the edge vectors ``E = (p1 - p0, p2 - p0)``: the sum of squared edges."""
_AREA = 0.5 * np.array([[0, 0, 0, 1], [0, 0, -1, 0], [0, -1, 0, 0], [1, 0, 0, 0.0]])
"""``a = E^T A E / 2``: the signed area."""
_EDGES = np.kron(np.array([[-1.0, 1, 0], [-1, 0, 1]]), np.eye(2))
"""``E = B P`` for ``P = (x0, y0, x1, y1, x2, y2)``."""


def _cross(a, b):
    return a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]


def areas(pts, tri):
    """Signed areas of the triangles ``tri`` (rows of three vertex indices)."""
    p0, p1, p2 = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    return 0.5 * _cross(p1 - p0, p2 - p0)


def energy(pts, tri, target):
    """The energy of the module docstring; inf where a triangle has no positive area."""
    a = areas(pts, tri)
    if not np.all(a > 0):
        return np.inf
    p0, p1, p2 = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    squares = ((p1 - p0) ** 2 + (p2 - p1) ** 2 + (p0 - p2) ** 2).sum(axis=1)
    return float(_C * (squares * (1 + (target / a) ** 2)).sum())


def gradients_and_hessians(pts, tri, target):
    """Per triangle the gradient (t, 6) and the projected Hessian (t, 6, 6) of its
    energy, computed in the edge vectors (the energy does not see translations)."""
    E = pts[tri].reshape(len(tri), 6) @ _EDGES.T
    g_sq, g_area = E @ _LAPLACE, E @ _AREA
    a, squares = 0.5 * (g_area * E).sum(axis=1), 0.5 * (g_sq * E).sum(axis=1)
    t2 = target ** 2
    f = 1 + t2 / a ** 2
    g_f = (-2 * t2 / a ** 3)[:, None] * g_area
    grad = _C * (f[:, None] * g_sq + squares[:, None] * g_f)
    h_f = ((6 * t2 / a ** 4)[:, None, None] * g_area[:, :, None] * g_area[:, None, :]
           - (2 * t2 / a ** 3)[:, None, None] * _AREA)
    outer = g_sq[:, :, None] * g_f[:, None, :]
    hess = _C * (f[:, None, None] * _LAPLACE + outer + outer.transpose(0, 2, 1) + squares[:, None, None] * h_f)
    w, V = np.linalg.eigh(hess)
    w = np.maximum(w, 1e-9 * w[:, -1:])
    hess = (V * w[:, None, :]) @ V.transpose(0, 2, 1)
    return grad @ _EDGES, _EDGES.T @ hess @ _EDGES


def max_step(pts, tri, direction):
    """The smallest step ``alpha > 0`` at which some triangle's area reaches zero
    along ``pts + alpha * direction`` (inf if none does)."""
    p0, p1, p2 = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
    d0, d1, d2 = direction[tri[:, 0]], direction[tri[:, 1]], direction[tri[:, 2]]
    e1, e2, f1, f2 = p1 - p0, p2 - p0, d1 - d0, d2 - d0
    a, b, c = _cross(f1, f2), _cross(e1, f2) + _cross(f1, e2), _cross(e1, e2)  # 2 area = c + b t + a t^2
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = b * b - 4 * a * c
        q = -0.5 * (b + np.copysign(np.sqrt(np.maximum(disc, 0)), b))  # the stable pair of roots
        roots = [np.where((disc >= 0) & (r > 0), r, np.inf) for r in (q / a, c / q)]
        linear = np.where((a == 0) & (b < 0), -c / b, np.inf)
    return float(np.min(np.minimum(np.minimum(*roots), linear), initial=np.inf))


def relax(pts, tri, free):
    """Positions ``pts`` (every triangle of ``tri`` positively oriented) with the
    vertices ``free`` moved to lower the energy; the others stay.  Deterministic."""
    x = np.array(pts, dtype=float)
    tri, free = np.asarray(tri), np.asarray(free, dtype=int)
    if not len(free) or not np.all(areas(x, tri) > 0):
        return x
    index = -np.ones(len(x), dtype=int)
    index[free] = np.arange(len(free))
    dof = np.stack([2 * index[tri], 2 * index[tri] + 1], axis=2).reshape(len(tri), 6)
    dof[np.repeat(index[tri] < 0, 2, axis=1)] = -1
    rows, cols = np.repeat(dof[:, :, None], 6, axis=2), np.repeat(dof[:, None, :], 6, axis=1)
    inner, own = (rows >= 0) & (cols >= 0), dof >= 0
    n = 2 * len(free)
    keys, slot = np.unique(rows[inner] * n + cols[inner], return_inverse=True)  # the pattern, row by row
    r_of, c_of = keys // n, keys % n
    indptr = np.searchsorted(r_of, np.arange(n + 1))
    diagonal = np.flatnonzero(r_of == c_of)
    share = areas(x, tri).sum() / len(tri)
    target = np.zeros(len(tri))
    for _ in range(STAGES):
        target = np.maximum(target, np.minimum(share, GROWTH * areas(x, tri)))
        last = bool(np.all(target >= share))
        e = energy(x, tri, target)
        for _ in range(STEPS[last]):
            g6, h6 = gradients_and_hessians(x, tri, target)
            g = np.bincount(dof[own], weights=g6[own], minlength=n)
            data = np.bincount(slot, weights=h6[inner], minlength=len(keys))
            scale = 1 / np.sqrt(data[diagonal])
            H = sp.csc_matrix((data * scale[r_of] * scale[c_of], c_of, indptr), shape=(n, n))  # symmetric
            d = -scale * spla.spsolve(H, scale * g)
            step = np.zeros_like(x)
            step[free] = d.reshape(-1, 2)
            alpha = min(1.0, 0.9 * max_step(x, tri, step))
            for _ in range(40):
                e_new = energy(x + alpha * step, tri, target)
                if e_new <= e + 1e-4 * alpha * float(d @ g):
                    break
                alpha *= 0.5
            else:
                break
            x = x + alpha * step
            done = e - e_new < (TOLERANCE if last else 1e-2) * e_new
            e = e_new
            if done:
                break
        if last:
            break
    return x
