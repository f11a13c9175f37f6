"""Small helpers shared by several test files (not tests themselves)."""
from itertools import combinations

import numpy as np


def greville(space):
    """Greville abscissae of a spline space (linear precision)."""
    d, t = space.degree, space.t
    return np.array([t[i + 1:i + d + 1].mean() for i in range(space.n + 1)])


def bilinear_net(space, P00, P10, P01, P11):
    """Control net of the bilinear map through four corners (exact)."""
    xi = greville(space)
    U, V = np.meshgrid(xi, xi, indexing="ij")
    U, V = U[..., None], V[..., None]
    return (np.asarray(P00) * (1 - U) * (1 - V) + np.asarray(P10) * U * (1 - V)
            + np.asarray(P01) * (1 - U) * V + np.asarray(P11) * U * V)


def even_gap_sequences(n, k):
    """Step 1 of Appendix A.2 by brute force: f_1 < ... < f_k in 1..n leaving
    only even gaps (before f_1, between, after f_k)."""
    out = []
    for f in combinations(range(1, n + 1), k):
        cuts = (0,) + f + (n + 1,)
        if all((hi - lo - 1) % 2 == 0 for lo, hi in zip(cuts, cuts[1:])):
            out.append(f)
    return out
