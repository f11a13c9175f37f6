"""The bridge/core/kernel decomposition: an independent count along the diagonals.

Cutting the inner graph of a PAG at its bridges leaves *cores*; a core with
``j >= 2`` bounded faces is a subdivided plane *kernel* with vertex degrees 3
and 4.  This module lists the rooted kernels (canonical construction over all
genera, then Euler's formula), counts the cores ``c(k, j)`` from them, and from
those the PAGs of every diagonal ``i`` (:func:`independent_counts`) and the
closed forms symbolically (:func:`derived_ratio`).  It shares nothing with
generator G; :mod:`pagenum.tables.diagonals_table` compares the two.  Proof:
``proofs/diagonals.md``.
"""
from __future__ import annotations

from collections import defaultdict
from fractions import Fraction
from functools import lru_cache
from math import comb

from ..errors import PagError
from ..model.darts import permutation_cycles

I_PROVED = 5  # the kernel lists, and so the closed forms, reach i = 0..I_PROVED

# ---------------------------------------------------------------------------
# Kernels: rooted plane maps with vertex degrees 3 and 4
# ---------------------------------------------------------------------------


def _all_rooted_maps(budget):
    """Every rooted map (any genus, connected) whose vertices have degree 3
    (cost 1) or 4 (cost 2), total cost ``budget``, as ``(vert, sigma, alpha)``.

    Canonical construction: the root vertex gets darts ``0..d-1`` in rotation
    order; darts are decided in increasing order, each either glued to a later
    open dart or to a new vertex, whose darts are numbered next, starting at
    the glued one, in rotation order.  The labelling a rooted map receives this
    way is determined by the map, so each rooted map appears exactly once.
    """
    vert, sigma, alpha = [], [], []
    out = []

    def new_vertex(deg):
        base = len(vert)
        v = vert[-1] + 1 if vert else 0
        for r in range(deg):
            vert.append(v)
            sigma.append(base + (r + 1) % deg)
            alpha.append(-1)
        return base

    def drop(deg):
        del vert[-deg:], sigma[-deg:], alpha[-deg:]

    def rec(d, used):
        n = len(alpha)
        while d < n and alpha[d] >= 0:
            d += 1
        if d == n:
            if used == budget:
                out.append((tuple(vert), tuple(sigma), tuple(alpha)))
            return
        for e in range(d + 1, n):
            if alpha[e] < 0:
                alpha[d], alpha[e] = e, d
                rec(d + 1, used)
                alpha[d] = alpha[e] = -1
        for deg, cost in ((3, 1), (4, 2)):
            if used + cost <= budget:
                base = new_vertex(deg)
                alpha[d], alpha[base] = base, d
                rec(d + 1, used + cost)
                alpha[d] = -1
                drop(deg)

    for deg, cost in ((3, 1), (4, 2)):
        if cost <= budget:
            new_vertex(deg)
            rec(0, cost)
            drop(deg)
    return out


def map_faces(sigma, alpha):
    """Faces of a map as orbits of ``d -> sigma(alpha(d))``: ``(face_of, faces)``."""
    faces = permutation_cycles([sigma[alpha[d]] for d in range(len(sigma))])
    face_of = [0] * len(sigma)
    for f, walk in enumerate(faces):
        for d in walk:
            face_of[d] = f
    return face_of, faces


@lru_cache(maxsize=None)
def rooted_kernel_maps(j: int):
    """The rooted *plane* maps with degrees 3 and 4 and ``V3 + 2 V4 = 2j - 2``
    (the candidate kernels of cores with ``j >= 2`` bounded faces); the outer
    face is the face of the root dart 0."""
    if j < 2:
        raise PagError("kernels exist for j >= 2 (j = 0: one patch, j = 1: a cycle)")
    out = []
    for vert, sigma, alpha in _all_rooted_maps(2 * j - 2):
        _, faces = map_faces(sigma, alpha)
        if (vert[-1] + 1) - len(alpha) // 2 + len(faces) == 2:
            out.append((vert, sigma, alpha))
    return tuple(out)


def kernel_series(vert, sigma, alpha):
    """Subdivisions of one rooted kernel into cores.

    Returns ``None`` if no core has this kernel, else ``(terms, v3, outer)``:
    ``terms[(m, r)]`` is the number of choices of edge classes (length 1, 2 or
    >= 3 for each outer edge) whose generating function is ``z^m (1-z)^-r``,
    ``z`` marking the added degree-2 patches; ``v3`` the number of degree-3
    kernel vertices (one stub each) and ``outer`` the degree of the outer face.
    Conditions (``proofs/diagonals.md``): no bridge; every degree-3 vertex on
    the outer face exactly once; only outer edges are subdivided; a loop has
    length >= 2; every bounded face has degree >= 3.
    """
    face_of, faces = map_faces(sigma, alpha)
    outer = face_of[0]
    if any(face_of[d] == face_of[alpha[d]] for d in range(len(alpha))):
        return None  # a bridge
    deg = defaultdict(int)
    for v in vert:
        deg[v] += 1
    on_outer = defaultdict(int)
    for d in faces[outer]:
        on_outer[vert[d]] += 1
    if any(deg[v] == 3 and on_outer[v] != 1 for v in deg):
        return None  # a degree-3 patch whose stub cannot reach the boundary
    bounded = {f: t for t, f in enumerate(f for f in range(len(faces)) if f != outer)}
    states = {((0,) * len(bounded), (0, 0)): 1}
    for d in range(len(alpha)):
        e = alpha[d]
        if e < d:
            continue
        is_outer = face_of[d] == outer or face_of[e] == outer
        loop = vert[d] == vert[e]
        if not is_outer:
            if loop:
                return None  # an inner loop stays a loop of the inner graph
            options = ((1, 0, 0),)
        else:
            options = ((2, 1, 0), (3, 2, 1)) if loop else ((1, 0, 0), (2, 1, 0), (3, 2, 1))
        new = defaultdict(int)
        for (caps, (m, r)), c in states.items():
            for length, dm, dr in options:
                cc = list(caps)
                for x in (d, e):
                    if face_of[x] != outer:
                        t = bounded[face_of[x]]
                        cc[t] = min(3, cc[t] + length)
                new[(tuple(cc), (m + dm, r + dr))] += c
        states = new
    terms = defaultdict(int)
    for (caps, mono), c in states.items():
        if all(x >= 3 for x in caps):
            terms[mono] += c
    if not terms:
        return None
    v3 = sum(1 for v in deg if deg[v] == 3)
    return dict(terms), v3, len(faces[outer])


@lru_cache(maxsize=None)
def omega_terms(j: int):
    """``Omega_j(s) = sum_k c(k, j) s^k / k`` as ``{(m, r): a}`` meaning
    ``sum a s^m (1-s)^-r`` (exact fractions); ``j >= 2``.

    Each rooted kernel contributes ``2 / outer * s^(v3/2) * (its series)``:
    summed over the rootings of one kernel this is ``2 / |Aut|`` times the
    labelled count, and ``c(k, j) = 2k * sum over cores 1/|Aut|``.
    """
    total = defaultdict(Fraction)
    for m in rooted_kernel_maps(j):
        res = kernel_series(*m)
        if res is None:
            continue
        terms, v3, outer = res
        for (mm, r), c in terms.items():
            total[(mm + v3 // 2, r)] += Fraction(2 * c, outer)
    return dict(total)


def kernel_census(j: int):
    """How many rooted plane candidate kernels there are and how many carry cores."""
    maps = rooted_kernel_maps(j)
    return len(maps), sum(1 for m in maps if kernel_series(*m) is not None)


def core_count(k: int, j: int) -> int:
    """``c(k, j)``: cores with ``2k`` stubs and ``j`` bounded faces, rooted at a stub."""
    if j == 0:
        return 1 if k == 2 else 0
    if j == 1:
        return 2 if k >= 3 else 0
    total = Fraction(0)
    for (m, r), a in omega_terms(j).items():
        t = k - m
        if t < 0:
            continue
        total += a * (comb(t + r - 1, r - 1) if r > 0 else (t == 0))
    value = k * total
    if value.denominator != 1:
        raise ArithmeticError(f"c({k}, {j}) = {value} is not an integer")
    return int(value)


def independent_counts(n_max: int, i_max: int = I_PROVED):
    """PAG counts ``{(i, n): count}`` for ``0 <= i <= i_max``, ``1 <= n <= n_max``
    (``b = 2n``, ``p = n - 1 + i``; ``(0, 1)`` is left out), from the bridge
    decomposition ``B = 1 + sum_{k,j} c(k,j) u^j t^(k-1) B^(2k-1)`` with the
    core counts of :func:`core_count`.  Shares nothing with generator G."""
    if not 0 <= i_max <= I_PROVED:
        raise PagError(f"i_max = {i_max}: the kernel lists are built for i <= {I_PROVED}")
    w = i_max + 1  # u-polynomials truncated at degree i_max
    cores = {k: [core_count(k, j) for j in range(w)] for k in range(1, n_max + 1)}
    if any(cores[1]):
        raise AssertionError("a core with 2 stubs needs more interior vertices than i_max")

    def mul(x, y):
        z = [0] * w
        for a, xa in enumerate(x):
            if xa:
                for c in range(w - a):
                    z[a + c] += xa * y[c]
        return z

    one = [1] + [0] * i_max
    B = [one]
    powers = {}  # q -> coefficients of B^q known so far

    def power_coeff(q, r):
        # J.C.P. Miller: F = B^q, B_0 = 1:  r F_r = sum_{s=1}^r ((q+1) s - r) B_s F_{r-s}
        F = powers.setdefault(q, [one])
        while len(F) <= r:
            m = len(F)
            acc = [0] * w
            for s_ in range(1, m + 1):
                f = (q + 1) * s_ - m
                if f:
                    term = mul(B[s_], F[m - s_])
                    for a in range(w):
                        acc[a] += f * term[a]
            for a in range(w):
                if acc[a] % m:
                    raise ArithmeticError("power series coefficient not integral")
                acc[a] //= m
            F.append(acc)
        return F[r]

    for m in range(1, n_max):
        acc = [0] * w
        for k in range(2, m + 2):
            ck = cores[k]
            if not any(ck):
                continue
            term = mul(ck, power_coeff(2 * k - 1, m - k + 1))
            for a in range(w):
                acc[a] += term[a]
        B.append(acc)
    return {(i, n): B[n - 1][i] for n in range(1, n_max + 1) for i in range(w) if (i, n) != (0, 1)}


# ---------------------------------------------------------------------------
# Symbolic side: the closed forms from the kernels (sympy)
# ---------------------------------------------------------------------------


def core_series_symbolic(j: int):
    """``C_j(s) = sum_k c(k, j) s^(k-1)`` as a sympy rational function."""
    import sympy as sp

    s = sp.Symbol("s")
    if j == 0:
        return s
    if j == 1:
        return 2 * s ** 2 / (1 - s)
    omega = sum(sp.Rational(a.numerator, a.denominator) * s ** m / (1 - s) ** r
                for (m, r), a in omega_terms(j).items())
    return sp.factor(sp.diff(omega, s))


def _gamma_ratio(x, a):
    """``Gamma(x + a) / Gamma(x)`` for an integer ``a`` (sympy)."""
    import sympy as sp

    return sp.rf(x, a) if a >= 0 else 1 / sp.rf(x + a, -a)


def derived_ratio(i: int):
    """``(R, n0)``: the Lagrange-inversion count of diagonal ``i``,
    ``[s^(n-1) u^i] (1 - s - sum_j u^j C_j(s))^-(2n-1) / (2n-1)``, divided by
    ``C(3n-3, n-2)`` and simplified to a rational function ``R`` of the sympy
    symbol ``n``.  The coefficient extraction behind it is valid for
    ``n >= n0``; smaller ``n`` are compared exactly (tests, table)."""
    import sympy as sp

    s, n = sp.symbols("s n")
    N = 2 * n - 1
    series = {}  # j -> (numerator Poly in s, a) with C_j = numerator / (1-s)^a
    for j in range(1, i + 1):
        num, den = sp.fraction(sp.factor(core_series_symbolic(j)))
        a = sp.degree(den, s)
        const = sp.cancel(den / (1 - s) ** a)
        series[j] = (sp.Poly(num, s) * sp.Poly(1 / const, s, domain="QQ"), a)
    # powers[m][q] = [u^q] X^m as {a: Poly}, X = sum_j u^j C_j
    one = sp.Poly(1, s, domain="QQ")
    powers = [{0: {0: one}}]
    for m in range(1, i + 1):
        level = {}
        for q_prev, parts in powers[m - 1].items():
            for j, (pj, aj) in series.items():
                q = q_prev + j
                if q > i:
                    continue
                slot = level.setdefault(q, {})
                for a, poly in parts.items():
                    slot[a + aj] = slot.get(a + aj, sp.Poly(0, s, domain="QQ")) + poly * pj
        powers.append(level)
    total = 0
    n0 = 2
    for m in range(0, i + 1):
        parts = powers[m].get(i)
        if not parts:
            continue
        weight = sp.expand_func(sp.binomial(N + m - 1, m)) / N
        for a, poly in parts.items():
            for (bb,), coeff in poly.terms():
                n0 = max(n0, bb + 1)
                # [s^(n-1)] s^bb (1-s)^-(N+m+a) = C(3n-3+e, n-1-bb), e = m+a-bb, over C(3n-3, n-2)
                e = m + a - bb
                ratio = (_gamma_ratio(3 * n - 2, e) * _gamma_ratio(n - bb, bb - 1)
                         / _gamma_ratio(2 * n, e + bb - 1))
                total += coeff * weight * ratio
    return sp.factor(sp.cancel(sp.together(total))), n0


# ---------------------------------------------------------------------------
# Inner-graph bridges of a PAG (to check the core counts against G)
# ---------------------------------------------------------------------------


def inner_bridges(pag) -> int:
    """Number of bridges of the inner graph (patches, patch-patch sides)."""
    b, p = pag.b, pag.p
    edges = []
    for t, row in enumerate(pag.nbr):
        for side, v in enumerate(row):
            if v > b:
                u = v - b - 1
                if (t, side) < (u, pag.mate[t][side]):
                    edges.append((t, u))
    bridges = 0
    for skip in range(len(edges)):
        adj = defaultdict(list)
        for e, (x, y) in enumerate(edges):
            if e != skip:
                adj[x].append(y)
                adj[y].append(x)
        seen = {0}
        stack = [0]
        while stack:
            x = stack.pop()
            for y in adj[x]:
                if y not in seen:
                    seen.add(y)
                    stack.append(y)
        bridges += len(seen) < p
    return bridges


