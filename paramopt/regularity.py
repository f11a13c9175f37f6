"""Certified regularity of planar B-spline patches (beyond §2.1 of the paper).

The paper accepts a parameterization when det J > 0 on a 100 x 100 sample
grid (:func:`sampled_regular`), which proves nothing.  :func:`certify`
decides instead.  On each element (pair of knot spans) det J of a patch is a
polynomial of bi-degree (2d-1, 2d-1); :func:`det_bernstein` computes its
Bernstein coefficients from the Bezier nets of g_u (degree (d-1, d)) and g_v
(degree (d, d-1)) with the Bernstein product formula.  The Bezier extraction
(Boehm knot insertion) is done once per space in exact rationals.  On the
closed element det J = sum c_KL B_K(s) B_L(t), and the B_K B_L are >= 0 with
sum 1, so min c <= det J <= max c there; corner coefficients are the values
at the element corners.  If an interior knot has multiplicity d (C^0), both
one-sided polynomial pieces are certified.

Soundness of the float mode.  Each coefficient is a sum of products of the
rounded control-point differences C_{a+1} - C_a (so the bound is translation
invariant) and rational constants (extraction, derivative and product
weights, each rounded once).  Under the model fl(a op b) =
(a op b)(1 + delta), |delta| <= u = 2^-53, the computed value is the exact
one with every product term perturbed by a factor in [1 - g_N, 1 + g_N],
g_N = N u / (1 - N u), N an upper bound on the operations along any path of
the expression tree for *any* summation order (BLAS, FMA), so
|c_hat - c| <= g_N * sum|terms|.  The same pipeline on absolute values gives
M_hat >= (1 - g_N) sum|terms|, hence |c_hat - c| <= eta M_hat with
eta = g_N / (1 - g_N).  A de Casteljau halving pass ((a + b) / 2, L levels)
keeps the invariant with eta' = (eta + g_L) / (1 - g_L), M subdivided alongside
and raised to |c_hat|.  Bounds are c_hat -/+ (eta M_hat + ABS), rounded outward
by one ulp; ABS = 2^-960 absorbs underflow for coordinates of moderate size.
A coefficient counts as positive only if its lower bound is > 0; a corner
proves det <= 0 only if its upper bound is <= 0.  Corners the bound cannot
decide (typically det = 0 exactly) are re-evaluated in exact rational
arithmetic (floats are exact rationals), so a degenerate corner is certified
singular.  ``exact=True`` runs everything in :class:`fractions.Fraction`.

NURBS patches (``weights``): det J = N / W^3, W > 0; everything above applies to the
Bernstein coefficients of N (:mod:`paramopt.rational_certificate`, ``proofs/rational_certificate.md``).
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from fractions import Fraction
from functools import cached_property, lru_cache
from math import comb

import numpy as np

from .geometry.jacobian import sample_jacobian
from .rational_certificate import bezier_value, check_positive, det_lower_bound, numerator_at, numerator_coefficients

U = 2.0 ** -53
ABS = 2.0 ** -960


class Regularity(str, Enum):
    """The verdict of :func:`certify` (the value is what files show)."""

    REGULAR = "certified-regular"
    SINGULAR = "certified-singular"
    UNDECIDED = "undecided"

    def __str__(self):
        return self.value


REGULAR, SINGULAR, UNDECIDED = Regularity.REGULAR, Regularity.SINGULAR, Regularity.UNDECIDED


def _gamma(k):
    return k * U / (1 - k * U)


def _q(a):
    """Float array -> object array of exact Fractions."""
    a = np.asarray(a, dtype=float)
    return np.array([Fraction(x) for x in a.ravel()], dtype=object).reshape(a.shape)


@dataclass(frozen=True, eq=False)
class _Extraction:
    E: np.ndarray    # (ne, d+1, n+1) Bernstein coefficients per element, exact
    D: np.ndarray    # (ne, d, n+1) the same for the derivative
    D2: np.ndarray   # (ne, d, n) the derivative from control-point differences
    Pu: np.ndarray   # (2d, d(d+1)) product weights, u direction
    Pv: np.ndarray   # (2d, (d+1)d) product weights, v direction
    breaks: tuple    # element boundaries as Fractions
    N: int           # operation-depth bound of the float pipeline

    @cached_property
    def floats(self):
        return tuple(np.asarray(a, dtype=float) for a in (self.E, self.D2, self.Pu, self.Pv))


@lru_cache(maxsize=64)
def _extraction(space):
    """Exact Bezier extraction of ``space`` by Boehm knot insertion."""
    d, n = space.degree, space.n
    t = [Fraction(x) for x in space.knots]
    br = sorted(set(t))
    P = [np.array([Fraction(int(i == k)) for k in range(n + 1)], dtype=object)
         for i in range(n + 1)]
    for x in br[1:-1]:
        if t.count(x) > d:
            raise ValueError("interior knots of multiplicity > d are not supported")
        while t.count(x) < d:
            s = max(k for k in range(len(t) - 1) if t[k] <= x < t[k + 1])
            new = []
            for i in range(len(P) + 1):
                if i <= s - d:
                    new.append(P[i])
                elif i > s:
                    new.append(P[i - 1])
                else:
                    a = (x - t[i]) / (t[i + d] - t[i])
                    new.append(a * P[i] + (1 - a) * P[i - 1])
            P, t = new, t[:s + 1] + [x] + t[s + 1:]
    ne = len(br) - 1
    E = np.array([[P[e * d + k] for k in range(d + 1)] for e in range(ne)], dtype=object)
    h = np.array([br[e + 1] - br[e] for e in range(ne)], dtype=object)
    D = (E[:, 1:] - E[:, :-1]) * (d / h)[:, None, None]
    D2 = -np.cumsum(D, axis=2)[:, :, :-1]            # D = D2 @ (differences)
    m = d * (d + 1)
    Pu = np.full((2 * d, m), Fraction(0), dtype=object)
    Pv = np.full((2 * d, m), Fraction(0), dtype=object)
    for i in range(d):
        for k in range(d + 1):
            Pu[i + k, i * (d + 1) + k] = Fraction(comb(d - 1, i) * comb(d, k), comb(2 * d - 1, i + k))
            Pv[i + k, k * d + i] = Fraction(comb(d, k) * comb(d - 1, i), comb(2 * d - 1, i + k))
    # g nets: a difference, 2 rounded constants, 2 products, (n+1)^2 sums;
    # det: 2 ops; weights: per direction a rounded constant, a product, d(d+1) sums.
    N = 2 * ((n + 1) ** 2 + 5) + 2 + 2 * (2 + m) + 8
    return _Extraction(E, D, D2, Pu, Pv, tuple(br), N)


def _gnets(nets, A, B):
    """Bezier nets ``X[p, e, f, i, j, xy] = sum A[e, i, a] C[p, a, b] B[f, j, b]``."""
    X = np.tensordot(A, nets, axes=([2], [1]))      # (e, i, p, b, xy)
    X = np.tensordot(X, B, axes=([3], [2]))         # (e, i, p, xy, f, j)
    return X.transpose(2, 0, 4, 1, 5, 3)


def _product(gu, gv, Pu, Pv, absolute=False):
    """Bernstein coefficients of det(g_u, g_v) (or of the magnitude bound)."""
    a, b = gu[..., :, None, :, None, :], gv[..., None, :, None, :, :]
    T = a[..., 0] * b[..., 1] + (1 if absolute else -1) * (a[..., 1] * b[..., 0])
    T = T.reshape(T.shape[:-4] + (Pu.shape[1], Pv.shape[1]))
    return Pu @ T @ Pv.T


def _coefficients(nets, space, exact):
    """``(c, M, eta)``: coefficients (p, ne, ne, 2d, 2d) and the error data."""
    ex = _extraction(space)
    if exact:
        C = _q(nets)
        gu, gv = _gnets(C, ex.D, ex.E), _gnets(C, ex.E, ex.D)
        return _product(gu, gv, ex.Pu, ex.Pv), None, 0.0
    E, D2, Pu, Pv = ex.floats
    C = np.asarray(nets, dtype=float)
    if not np.all(np.isfinite(C)):
        raise ValueError("control points must be finite")
    # derivatives from differences: the bound scales with |g_u| |g_v|, not |C|^2
    dU, dV = C[:, 1:] - C[:, :-1], C[:, :, 1:] - C[:, :, :-1]
    c = _product(_gnets(dU, D2, E), _gnets(dV, E, D2), Pu, Pv)
    A2 = np.abs(D2)
    M = _product(_gnets(np.abs(dU), A2, E), _gnets(np.abs(dV), E, A2), Pu, Pv, absolute=True)
    g = _gamma(ex.N)
    return c, np.maximum(M, np.abs(c)), g / (1 - g)


def _bounds(c, M, eta):
    """Rigorous (lower, upper) bounds of the exact coefficients."""
    if M is None:
        return c, c
    r = (eta * (1 + 8 * U)) * M + ABS
    return np.nextafter(c - r, -np.inf), np.nextafter(c + r, np.inf)


def det_bernstein(C, space, exact=False, with_error=False, weights=None):
    """Bernstein coefficients of det J of one patch, array ``(ne, ne, 2d, 2d)``
    indexed ``[e, f, K, L]`` (element ``e`` along u, ``f`` along v); Fractions if
    ``exact``.  ``with_error`` also returns the rigorous error bound array.
    ``weights`` ``(n+1, n+1)``: a NURBS patch, the coefficients ``(ne, ne, 3d, 3d)``
    of the numerator of det J (:mod:`paramopt.rational_certificate`)."""
    if weights is None:
        c, M, eta = _coefficients(np.asarray(C)[None], space, exact)
    else:
        c, M, eta = numerator_coefficients(np.asarray(C)[None], np.asarray(weights)[None], _extraction(space), exact)
    if not with_error:
        return c[0]
    err = np.zeros(c.shape[1:]) if M is None else (eta * (1 + 8 * U)) * M[0] + ABS
    return c[0], err


def _down(x):
    """A float <= ``x`` (exact for floats, rounded down for Fractions)."""
    y = float(x)
    return float(np.nextafter(y, -np.inf)) if isinstance(x, Fraction) and Fraction(y) > x else y


def _split(X, axis):
    """de Casteljau halving of Bernstein nets along ``axis``: (left, right)."""
    X = np.moveaxis(X, axis, -1)
    left, right = [X[..., 0]], [X[..., -1]]
    for _ in range(X.shape[-1] - 1):
        X = (X[..., :-1] + X[..., 1:]) / 2
        left.append(X[..., 0])
        right.append(X[..., -1])
    return (np.moveaxis(np.stack(left, -1), -1, axis),
            np.moveaxis(np.stack(right[::-1], -1), -1, axis))


def _as_nets(nets):
    nets = np.asarray(nets)
    return nets[None] if nets.ndim == 3 else nets


def sampled_regular(nets, space, grid=100, weights=None):
    """The paper's test: det J > 0 at ``grid x grid`` uniform points of every patch."""
    w = None if weights is None else np.asarray(weights)
    samples = sample_jacobian(space, _as_nets(nets), np.linspace(0.0, 1.0, grid), positions=False, scaled=False,
                              weights=w[None] if w is not None and w.ndim == 2 else w)
    return bool(np.all(samples.det > 0))


@dataclass(frozen=True)
class Certificate:
    """Outcome of :func:`certify`; points are ``(patch, u, v)``."""

    status: Regularity
    min_det_lower_bound: float   # rigorous lower bound of det J over all patches
    min_det_lower_bound_at: tuple  # Greville point of the minimal coefficient
    min_det: float               # attained (sampled / exactly evaluated) minimum
    min_det_at: tuple
    min_scaled_jacobian: float   # sampled det / (|g_u| |g_v|)
    min_scaled_jacobian_at: tuple
    depth: int                   # deepest subdivision level examined
    patch_status: tuple
    patch_depth: tuple
    patch_lower_bound: tuple
    witness: tuple | None        # (patch, u, v, det) with det <= 0 proven
    sampled_regular: bool        # the paper's 100 x 100 test
    exact: bool
    cells: int                   # Bezier cells examined
    exact_evaluations: int

    @property
    def regular(self):
        return self.status == REGULAR


def certify(nets, space, max_depth=8, exact=False, sample_grid=101,
            max_cells=200_000, max_exact=32, weights=None):
    """Certify det J > 0 on all patches ``nets`` (p, n+1, n+1, 2) or one patch
    (``weights`` (p, n+1, n+1): NURBS patches, see the module docstring).

    "certified-regular": every Bezier cell has all coefficient lower bounds
    > 0, so det J >= min_det_lower_bound > 0 on each closed patch.
    "certified-singular": some patch has a point with det J <= 0 proven
    (``witness``).  "undecided": cells remained at ``max_depth`` (or
    ``max_cells``).  Cells are halved in u and v by de Casteljau."""
    nets = _as_nets(nets)
    p, ex = len(nets), _extraction(space)
    br = ex.breaks
    if weights is None:
        c, M, eta = _coefficients(nets, space, exact)
    else:
        weights = check_positive(weights)
        weights = weights[None] if weights.ndim == 2 else weights
        c, M, eta = numerator_coefficients(nets, weights, ex, exact)
    m = c.shape[-1]
    ne = c.shape[1]
    c = c.reshape(-1, m, m)
    M = None if M is None else M.reshape(-1, m, m)
    pid, e, f = (a.ravel() for a in np.meshgrid(np.arange(p), np.arange(ne), np.arange(ne), indexing="ij"))
    iu, iv = np.zeros_like(pid), np.zeros_like(pid)
    status = [UNDECIDED] * p
    pdepth = [0] * p
    plow = np.full(p, np.inf)
    best = [np.inf, None]
    witness, done_exact, exact_nets, cells = None, {}, {}, 0

    def point(k, level, s, t):
        """Exact global (u, v) of local (s, t) in cell k, as Fractions."""
        h = Fraction(1, 2 ** level)
        su, sv = (iu[k] + s) * h, (iv[k] + t) * h
        return (br[e[k]] + (br[e[k] + 1] - br[e[k]]) * su, br[f[k]] + (br[f[k] + 1] - br[f[k]]) * sv,
                su, sv)

    def retire(ks, lo, level):
        if len(ks) == 0:
            return
        mins = np.array([_down(x) for x in lo[ks].reshape(len(ks), -1).min(axis=1)])
        if weights is not None:  # a bound of the numerator -> one of det J
            mins = np.array([det_lower_bound(x, weights[q]) for x, q in zip(mins, pid[ks])])
        np.minimum.at(plow, pid[ks], mins)
        j = int(np.argmin(mins))
        if mins[j] < best[0]:
            K, L = divmod(int(np.argmin(lo[ks[j]].astype(float))), m)
            u, v, _, _ = point(ks[j], level, Fraction(K, m - 1), Fraction(L, m - 1))
            best[:] = [mins[j], (int(pid[ks[j]]), float(u), float(v))]

    def exact_det(k, level, s, t):
        if weights is not None:  # the sign of det J is the numerator's; the value num / W^3
            u, v, su, sv = point(k, level, s, t)
            num, W = numerator_at(nets[pid[k]], weights[pid[k]], ex, int(e[k]), int(f[k]), su, sv)
            return u, v, num / W ** 3
        key = (int(pid[k]), int(e[k]), int(f[k]))
        if key not in exact_nets:
            C = _q(nets[key[0]])
            exact_nets[key] = (_gnets(C[None], ex.D[key[1]:key[1] + 1], ex.E[key[2]:key[2] + 1])[0, 0, 0],
                               _gnets(C[None], ex.E[key[1]:key[1] + 1], ex.D[key[2]:key[2] + 1])[0, 0, 0])
        a, b = exact_nets[key]
        u, v, su, sv = point(k, level, s, t)
        gu, gv = bezier_value(a, su, sv), bezier_value(b, su, sv)
        return u, v, gu[0] * gv[1] - gu[1] * gv[0]

    level = 0
    corners = [(0, 0), (m - 1, 0), (0, m - 1), (m - 1, m - 1)]
    while True:
        cells += len(c)
        lo, hi = _bounds(c, M, eta)
        for q in set(pid.tolist()):
            pdepth[q] = max(pdepth[q], level)
        pos = (lo > 0).reshape(len(c), -1).all(axis=1)
        # float-proven non-positive corners, then undecidable corners exactly
        for k in range(len(c)):
            q = int(pid[k])
            if pos[k] or status[q] == SINGULAR:
                continue
            for a, b in corners:
                s, t = Fraction(int(a > 0)), Fraction(int(b > 0))
                if hi[k, a, b] <= 0:
                    u, v, val = point(k, level, s, t)[:2] + (c[k, a, b],) if weights is None else \
                        exact_det(k, level, s, t)
                    status[q], wit = SINGULAR, (q, float(u), float(v), float(val))
                elif lo[k, a, b] <= 0 and len(done_exact) < max_exact:
                    key = (q, e[k], f[k]) + point(k, level, s, t)[:2]
                    if key in done_exact:
                        continue
                    u, v, val = exact_det(k, level, s, t)
                    done_exact[key] = val
                    if val <= 0:
                        status[q], wit = SINGULAR, (q, float(u), float(v), float(val))
                else:
                    continue
                if status[q] == SINGULAR:
                    if witness is None or wit[3] < witness[3]:
                        witness = wit
                    break
        drop = np.array([status[q] == SINGULAR for q in pid], dtype=bool)
        retire(np.flatnonzero(pos | drop), lo, level)
        keep = np.flatnonzero(~pos & ~drop)
        if len(keep) == 0 or level >= max_depth or 4 * len(keep) > max_cells:
            retire(keep, lo, level)
            break
        c, iu, iv, pid, e, f = c[keep], iu[keep], iv[keep], pid[keep], e[keep], f[keep]
        parts = [c] if M is None else [c, M[keep]]
        out = []
        for X in parts:
            left, right = _split(X, 1)
            quads = [_split(Y, 2) for Y in (left, right)]
            out.append(np.concatenate([quads[0][0], quads[0][1], quads[1][0], quads[1][1]]))
        if M is not None:
            g = _gamma(m - 1)
            for _ in range(2):
                eta = (eta + g) / (1 - g)
            out[1] = np.maximum(out[1], np.abs(out[0]))
            M = out[1]
        c = out[0]
        iu = np.concatenate([2 * iu, 2 * iu, 2 * iu + 1, 2 * iu + 1])
        iv = np.concatenate([2 * iv, 2 * iv + 1, 2 * iv, 2 * iv + 1])
        pid, e, f = (np.tile(a, 4) for a in (pid, e, f))
        level += 1
    pending = set(pid[keep].tolist())
    for q in range(p):
        if status[q] != SINGULAR and q not in pending:
            status[q] = REGULAR
    overall = (SINGULAR if SINGULAR in status else REGULAR if all(s == REGULAR for s in status)
               else UNDECIDED)
    samples = sample_jacobian(space, nets, np.union1d(np.linspace(0.0, 1.0, sample_grid), space.breaks),
                              positions=False, weights=weights)
    det, sj, x = samples.det, samples.scaled, samples.t
    i = np.unravel_index(np.argmin(det), det.shape)
    min_det, min_det_at = float(det[i]), (int(i[0]), float(x[i[1]]), float(x[i[2]]))
    if witness is not None and witness[3] < min_det:
        min_det, min_det_at = witness[3], witness[:3]
    j = np.unravel_index(np.argmin(sj), sj.shape)
    return Certificate(
        status=overall, min_det_lower_bound=float(best[0]), min_det_lower_bound_at=best[1],
        min_det=min_det, min_det_at=min_det_at, min_scaled_jacobian=float(sj[j]),
        min_scaled_jacobian_at=(int(j[0]), float(x[j[1]]), float(x[j[2]])),
        depth=max(pdepth), patch_status=tuple(status), patch_depth=tuple(pdepth),
        patch_lower_bound=tuple(float(v) for v in plow), witness=witness,
        sampled_regular=sampled_regular(nets, space, weights=weights), exact=exact, cells=cells,
        exact_evaluations=len(done_exact))
