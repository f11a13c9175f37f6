"""The MPP control point structure of a PAG (§3.1, eqs. (3), (4)).

Every patch ``j`` (PAG vertex ``b+1+j``) has a control net ``C[i, k, xy]``
(:mod:`paramopt.geometry.spline`).  The ``p (n+1)^2`` local control points are merged
into global points by two kinds of identification:

* eq. (3), the boundary: segment ``k`` (PAG vertex ``k+1``) lies on the patch
  side that meets it.  Segments and sides both run counter-clockwise, so
  ``side_s[i] = c_k[i]`` (no reversal; the paper's clockwise numbering writes
  the same as ``d_{n,n-i} = d_{i,0}`` etc.).  These points are *fixed*.
* eq. (4), the interfaces: side ``s`` of patch ``P`` meets side ``m`` of
  ``Q`` in the opposite direction, ``side_s^P[i] = side_m^Q[n - i]`` (one rule
  for all 16 side pairs).

The global points are the connected components of these identifications
(:func:`scipy.sparse.csgraph.connected_components`), so points at layout
vertices shared by several patches, pinched patches (two corners of one patch
at the same layout vertex) and multi-edges (two patches sharing two sides)
need no special case.  A component holding fixed points with different
positions (e.g. segments that do not meet at a domain corner) is an error.

Rational boundaries (NURBS segments): with ``weights`` (one array per segment) the
patches are NURBS with fixed weights, one weight per global point: a fixed
point carries its segment's weight, every other point weight 1 (the identity
(4) then glues the homogeneous control points, so the patches still meet
exactly).  A point shared by two segments (a domain corner) has weight 1 on
both, since the segments are in standard form; this is checked.  Why 1 off
the boundary: the weights must agree on every glued point, so an extension of
the boundary weights into the interior would have to be made consistent over
the whole layout; 1 is local and the same for every PAG, and it keeps every
patch without a NURBS side a B-spline patch (the shared kernel, an exact rule).

The reversal ``side_s[i] = side_m[n-i]`` is a geometric match only if the
knot vector is symmetric (``t = 1 - reversed(t)``); this is checked.  Any
knot vectors of the segments (non-symmetric, non-uniform, different per
segment) are handled before: :func:`paramopt.geometry.spaces.choose_space`
closes the patches' space under ``t -> 1 - t`` and the segments are brought
into it by knot insertion (exact).
"""
from __future__ import annotations

from functools import cached_property, lru_cache

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import connected_components

from pagenum.model.pag import SIDES

from ..errors import StructureError
from ..geometry.spline import side_indices


@lru_cache(maxsize=16)
def side_table(n):
    """``(4, n+1)`` local flat ids of the control points of sides S, E, N, W of patch 0, CCW."""
    table = np.array([i * (n + 1) + k for i, k in (side_indices(n, s) for s in range(4))])
    table.flags.writeable = False
    return table


class ControlStructure:
    """Global numbering of all patch control points for ``pag`` (§3.1).

    Parameters
    ----------
    pag : pagenum.PAG
    segments : sequence of b arrays ``(n+1, 2)``
        ``segments[k]`` is boundary segment ``k+1`` (CCW), in ``space``.
    space : paramopt.geometry.spline.SplineSpace
    tol : float
        Relative tolerance (times the boundary's bounding box size) for
        fixed points that are identified with each other.
    weights : None or sequence of b arrays ``(n+1,)``
        The segments' weights (rational boundary), None for B-splines.

    Attributes (patches ``j = 0..p-1`` are PAG vertices ``b+1+j``)
    ----------
    n_points : int, number of global control points.
    index : int array ``(p, n+1, n+1)``, global id of local point ``C[j][i, k]``.
    fixed : bool array ``(n_points,)``, fixed by eq. (3).
    fixed_xy : float array ``(n_points, 2)``, positions of fixed points (NaN
        rows for free points).
    free : int array ``(n_free,)``, global ids of the free points; free point
        ``f`` has coordinates ``x[2f], x[2f+1]``.
    free_of : int array ``(n_points,)``, free index of a global point or -1.
    A, c : sparse ``(p (n+1)^2 2, 2 n_free)`` and ``(p (n+1)^2 2,)`` with
        ``nets(x).ravel() == A @ x + c``.
    interfaces : list of ``(patch_a, side_a, patch_b, side_b, same)``, each
        interface once, ``(patch_a, side_a) < (patch_b, side_b)``; ``same`` is
        True where the two sides' own parameters (u or v increasing) run the
        same way along the interface (G+Smo's orientation flag).
    boundary_sides : list of ``(patch, side, k)`` for segments ``k = 0..b-1``.
    point_weights, patch_weights : ``(n_points,)`` and ``(p, n+1, n+1)``
        weights of the global points and of the patch nets (None without ``weights``).
    """

    def __init__(self, pag, segments, space, tol=1e-9, weights=None):
        self.pag, self.space = pag, space
        n = self.n = space.n
        b, p = pag.b, pag.p
        self.b, self.p = b, p
        if n < 1:
            raise StructureError(f"the spline space has n + 1 = {n + 1} control points; need at least 2")
        t = space.t
        if not np.allclose(t, 1.0 - t[::-1], rtol=0, atol=1e-12):
            raise StructureError(
                "the knot vector is not symmetric (t != 1 - reversed(t)): reversing a side's control "
                "points (eq. (4), side_s[i] = side_m[n-i]) would not reverse the curve; use the space's "
                "closure paramopt.geometry.spaces.symmetric_closure(space) (Problem.of does this)"
            )
        if len(segments) != b:
            raise StructureError(f"the PAG has b = {b} boundary vertices but {len(segments)} segments were given")
        segs = []
        for k, c in enumerate(segments):
            c = np.asarray(c, dtype=float)
            if c.shape != (n + 1, 2):
                raise StructureError(
                    f"segment {k + 1} (index {k}) has control points of shape {c.shape}; the space needs ({n + 1}, 2)"
                )
            if not np.all(np.isfinite(c)):
                raise StructureError(f"segment {k + 1} (index {k}) has non-finite control points")
            segs.append(c)
        self.segments = segs
        self._build_topology()
        self._number(tol)
        self._build_linear_map()
        self.point_weights = self.patch_weights = None
        if weights is not None:
            self._weigh(weights)

    def _weigh(self, weights):
        """The weights of the global points from the segments' (see the module docstring)."""
        n = self.n
        ws = [np.asarray(w, dtype=float) for w in weights]
        if len(ws) != self.b or any(w.shape != (n + 1,) for w in ws):
            raise StructureError(f"give {self.b} weight arrays of {n + 1} weights, one per segment")
        if any(w[0] != 1 or w[-1] != 1 or not np.all(w > 0) for w in ws):
            raise StructureError("the segments' weights must be positive with end weights 1 (standard form, "
                                 "paramopt.geometry.rational.standard_form)")
        pw = np.ones(self.n_points)
        for j, s, k in self.boundary_sides:
            pw[self.side_ids(j, s)] = ws[k]
        self.point_weights, self.patch_weights = pw, pw[self.index]

    # ------------------------------------------------------------ topology
    def _build_topology(self):
        """Boundary sides and interfaces from the PAG functions and mates."""
        pag, b = self.pag, self.b
        self.boundary_sides, self.interfaces = [], []
        seg_side = {}
        for j in range(self.p):
            for s in range(4):
                v, m = pag.nbr[j][s], pag.mate[j][s]
                if v <= b:
                    seg_side[v - 1] = (j, s)
                else:
                    q = v - b - 1
                    if (j, s) < (q, m):
                        same = (s in (0, 1)) != (m in (0, 1))
                        self.interfaces.append((j, s, q, m, same))
        if sorted(seg_side) != list(range(b)):
            raise StructureError(f"the PAG's patch sides meet segments {sorted(seg_side)}, not 0..{b - 1}")
        self.boundary_sides = [(*seg_side[k], k) for k in range(b)]

    def local_side(self, patch, side):
        """Local (flat) ids of the control points of ``side`` of ``patch``, CCW."""
        return patch * (self.n + 1) ** 2 + side_table(self.n)[side]

    def _number(self, tol):
        """Union of identifications (4) -> global ids; eq. (3) -> fixed points."""
        n, p = self.n, self.p
        n_local = p * (n + 1) ** 2
        rows, cols = [np.arange(n_local)], [np.arange(n_local)]
        for a, s, q, m, _ in self.interfaces:
            rows.append(self.local_side(a, s))
            cols.append(self.local_side(q, m)[::-1])
        r, c = np.concatenate(rows), np.concatenate(cols)
        graph = coo_matrix((np.ones(r.size), (r, c)), shape=(n_local, n_local))
        _, labels = connected_components(graph, directed=False)
        # number global points by their first local occurrence
        _, first, inverse = np.unique(labels, return_index=True, return_inverse=True)
        order = np.argsort(first)
        rank = np.empty_like(order)
        rank[order] = np.arange(order.size)
        gid = rank[inverse]
        self.n_points = int(order.size)
        self.index = gid.reshape(p, n + 1, n + 1)

        allpts = np.concatenate(self.segments)
        scale = max(float(np.ptp(allpts, axis=0).max()), 1.0)
        # boundary sides in the order (3) visits them; the first occurrence of a point fixes it
        ids = gid[np.array([self.local_side(j, s) for j, s, _ in self.boundary_sides])].reshape(-1)
        pos = np.stack([self.segments[k] for _, _, k in self.boundary_sides]).reshape(-1, 2)
        _, first = np.unique(ids, return_index=True)
        fixed = np.zeros(self.n_points, dtype=bool)
        fixed_xy = np.full((self.n_points, 2), np.nan)
        fixed[ids[first]], fixed_xy[ids[first]] = True, pos[first]
        far = np.flatnonzero(np.abs(fixed_xy[ids] - pos).max(axis=1) > tol * scale)
        if far.size:
            at, n1 = far[0], n + 1
            src = int(np.flatnonzero(ids == ids[at])[0])
            k, i = self.boundary_sides[at // n1][2], at % n1
            k0, i0 = self.boundary_sides[src // n1][2], src % n1
            raise StructureError(
                f"control point {i} of segment {k + 1} (index {k}) at {tuple(pos[at])} is identified "
                f"with control point {i0} of segment {k0 + 1} at "
                f"{tuple(fixed_xy[ids[at]])}: segments must meet exactly at the domain corners"
            )
        self.fixed, self.fixed_xy = fixed, fixed_xy
        self.free = np.flatnonzero(~fixed)
        self.n_free = int(self.free.size)
        self.free_of = np.full(self.n_points, -1)
        self.free_of[self.free] = np.arange(self.n_free)
        self._check_boundary_distinct()

    def _check_boundary_distinct(self):
        """Each segment's own control points must be distinct global points
        (else a side was glued to a boundary side, which a PAG cannot do)."""
        ids = np.sort(self.index.reshape(-1)[[self.local_side(j, s) for j, s, _ in self.boundary_sides]], axis=1)
        bad = np.flatnonzero((ids[:, 1:] == ids[:, :-1]).any(axis=1))
        if bad.size:
            j, s, k = self.boundary_sides[bad[0]]
            raise StructureError(f"side {SIDES[s]} of patch {j} (segment index {k}) has identified points")

    def _build_linear_map(self):
        """``c``; ``A`` is built when first read."""
        c = np.where(self.fixed[:, None], self.fixed_xy, 0.0)[self.index.reshape(-1)]
        self.c = c.reshape(-1)

    @cached_property
    def A(self):
        """0/1 entries, one per free local coordinate: ``nets(x).ravel() == A @ x + c``."""
        flat = self.index.reshape(-1)
        f = self.free_of[flat]
        loc = np.flatnonzero(f >= 0)
        rows = np.concatenate([2 * loc, 2 * loc + 1])
        cols = np.concatenate([2 * f[loc], 2 * f[loc] + 1])
        return csr_matrix((np.ones(rows.size), (rows, cols)), shape=(flat.size * 2, 2 * self.n_free))

    # -------------------------------------------------------------- maps
    def points(self, x):
        """All global control points ``(n_points, 2)`` from free coordinates ``x``."""
        x = np.asarray(x, dtype=float)
        if x.shape != (2 * self.n_free,):
            raise ValueError(f"x must have shape ({2 * self.n_free},), got {x.shape}")
        P = np.where(self.fixed[:, None], self.fixed_xy, 0.0)
        P[self.free] = x.reshape(-1, 2)
        return P

    def nets(self, x):
        """Patch control nets ``(p, n+1, n+1, 2)`` from free coordinates ``x``."""
        return self.points(x)[self.index]

    def x_from_nets(self, nets):
        """Free coordinates (length ``2 n_free``) best fitting ``nets`` in the
        least squares sense: the mean over all local copies of each free point."""
        nets = np.asarray(nets, dtype=float)
        n = self.n
        if nets.shape != (self.p, n + 1, n + 1, 2):
            raise ValueError(f"nets must have shape ({self.p}, {n + 1}, {n + 1}, 2), got {nets.shape}")
        f = self.free_of[self.index.reshape(-1)]
        mask = f >= 0
        vals = nets.reshape(-1, 2)[mask]
        cnt = np.bincount(f[mask], minlength=self.n_free).astype(float)
        x = np.stack([np.bincount(f[mask], weights=vals[:, a], minlength=self.n_free) for a in (0, 1)], axis=1)
        return (x / cnt[:, None]).reshape(-1)

    def side_ids(self, patch, side):
        """Global ids of the control points of ``side`` of ``patch``, CCW."""
        return self.index.reshape(-1)[self.local_side(patch, side)]

    def corner_ids(self):
        """Global ids ``(p, 4)`` of each patch's corners at the end of its sides
        S, E, N, W (``(u, v) = (1,0), (1,1), (0,1), (0,0)``), as in
        :class:`pagenum.model.darts.QuadLayout`."""
        n = self.n
        return self.index[:, [n, n, 0, 0], [0, n, n, 0]]

    def __repr__(self):
        return (f"ControlStructure(b={self.b}, p={self.p}, n={self.n}, points={self.n_points}, "
                f"free={self.n_free}, interfaces={len(self.interfaces)})")
