"""Checks of proofs/counting.md: the root-face recursion (R), the core theorem, the
substitution theorem and the filler equations (F), exhaustively on small cells, against
generator G's catalogs and Brown's closed form."""
import random
from collections import Counter, defaultdict

import pytest
import sympy as sp

from pagenum import iter_codes
from pagenum.theory.asymptotics import filler_polynomials, vanishes_on
from pagenum.theory.core import interior_degrees, layout_to_pag, reduce_layout
from pagenum.theory.counting import substitution_kernels
from pagenum.theory.fillers import filler_series
from pagenum.theory.general_layouts import general_count, general_count_closed
from pagenum.theory.layouts import all_layouts
from pagenum.theory.series import power


def rooted_code(layout):
    """Generator G's canonical code of the map (a rooted-map invariant; it needs no degree >= 3)."""
    return layout_to_pag(layout).code


@pytest.mark.parametrize("n,p", [(1, 3), (1, 4), (2, 3), (2, 4), (3, 3), (3, 4), (4, 4), (5, 4)])
def test_R_constructs_every_general_layout_once(n, p):
    layouts = all_layouts(n, p)
    assert len(layouts) == general_count(n, p) == general_count_closed(n, p)
    assert len({rooted_code(x) for x in layouts}) == len(layouts)
    assert all(x.flat.p == p and len(x.flat.boundary) == 2 * n for x in layouts)


def check_core_theorem(n, P):
    kern = {pp: k for pp, k in substitution_kernels(n, P)}
    cores = defaultdict(Counter)
    empty = 0
    for x in all_layouts(n, P):
        core = reduce_layout(x)
        if core is None:
            empty += 1
            continue
        assert min(interior_degrees(core).values(), default=3) >= 3
        cores[core.p][layout_to_pag(core).code] += 1
    for pp, found in cores.items():
        assert set(found) == set(iter_codes(2 * n, pp)), (n, P, pp)        # Fact 0 and Theorem 3.3
        assert set(found.values()) == {kern[pp][P - pp]}, (n, P, pp)       # Theorem 4.1: K preimages each
    for pp in range(1, P + 1):
        assert (pp in cores) == (next(iter_codes(2 * n, pp), None) is not None)
    assert empty == (filler_series(P).E[P] if n == 1 else 0)              # no core: the edge fillers


@pytest.mark.parametrize("n,P", [(1, 5), (3, 4), (4, 4), (5, 5)])
def test_core_theorem_exhaustively(n, P):
    check_core_theorem(n, P)


@pytest.mark.slow
@pytest.mark.parametrize("n,P", [(2, 5), (3, 5), (4, 5), (2, 6)])
def test_core_theorem_exhaustively_larger(n, P):
    check_core_theorem(n, P)


def test_core_does_not_depend_on_the_order_of_the_moves():
    rng = random.Random(12)
    for n, P in [(2, 4), (3, 4), (1, 5)]:
        for x in all_layouts(n, P)[::7]:
            first = reduce_layout(x)
            want = None if first is None else layout_to_pag(first).code
            for _ in range(3):
                again = reduce_layout(x, rng=rng)
                assert (None if again is None else layout_to_pag(again).code) == want


def _edges(flat):
    """Edge id -> its two end vertices, read off the face corners."""
    ends = {}
    for f in flat.faces:
        for k, (v, e) in enumerate(f):
            ends[e] = frozenset((v, f[(k + 1) % 4][0]))
    for k, (v, e) in enumerate(flat.boundary):
        ends[e] = frozenset((v, flat.boundary[(k + 1) % len(flat.boundary)][0]))
    return ends


def _inner_edges_between_boundary_vertices(flat):
    bv = {v for v, _ in flat.boundary}
    be = {e for _, e in flat.boundary}
    return [e for e, uv in _edges(flat).items() if e not in be and uv <= bv]


@pytest.mark.slow
def test_fillers_by_exhaustion():
    # section 5 by definition: edge fillers = 2-gon layouts without core; prime ones have no inner
    # pole-to-pole edge; face fillers = 4-gon layouts whose core is the single face, with no inner
    # edge between two corners
    f = filler_series(5)
    for P in range(1, 6):
        two = [x.flat for x in all_layouts(1, P)]
        no_core = [x for x in two if reduce_layout(x) is None]
        assert len(no_core) == f.E[P]
        assert sum(1 for x in no_core if not _inner_edges_between_boundary_vertices(x)) == f.Pr[P]
        four = [x.flat for x in all_layouts(2, P)]
        face = [x for x in four if (c := reduce_layout(x)) is not None and c.p == 1
                and not _inner_edges_between_boundary_vertices(x)]
        assert len(face) == f.F[P]


def test_fillers_satisfy_their_algebraic_equations():
    # q(E(z), z) = 0 to order z^40, in exact integer series arithmetic
    qE, qF, E, F, z = filler_polynomials()
    N = 40
    f = filler_series(N)
    for q, v, series in ((qE, E, f.E), (qF, F, f.F)):
        total = [0] * (N + 1)
        for (a, c), coeff in sp.Poly(q, v, z).terms():
            term = power(list(series), a, N)
            for k in range(N + 1 - c):
                total[k + c] += int(coeff) * term[k]
        assert total == [0] * (N + 1)
        assert sp.Poly(q, v, z).is_irreducible
        perturbed = list(series)
        perturbed[N // 2] += 1
        assert not vanishes_on(q, v, z, perturbed)  # the check can fail
