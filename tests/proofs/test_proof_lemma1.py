"""Check of proofs/lemma1.md: a PAG with I(k) != I(k+1) for all k exists iff b
is even; the construction of Appendix A.1 and the two small cases."""
import pytest
import sympy as sp

from pagenum import PAG, canonical_code
from pagenum.oracles.check import check_pag
from pagenum.theory.lemma1 import lemma1
from pagenum.generators.tree_gluing import iter_pags_tree

EVEN_B = range(2, 201, 2)


def _faces(pag):
    """Faces as cyclic vertex sequences (tails of the darts), each rotated to
    start at its least vertex; sorted."""
    dm = pag.darts
    out = []
    for face in dm.faces:
        seq = [dm.vert[d] for d in face]
        j = seq.index(min(seq))
        out.append(tuple(seq[j:] + seq[:j]))
    return sorted(out)


def _rot(seq):
    seq = list(seq)
    j = seq.index(min(seq))
    return tuple(seq[j:] + seq[:j])


def _construction(b):
    """The gluing table of proofs/lemma1.md, written out from its formulas."""
    h = b // 2
    R = lambda k: b + (k - 1) % b + 1  # noqa: E731
    Q = lambda m: 2 * b + (m - 1) % h + 1  # noqa: E731
    S, E, N, W = "SENW"
    rows, mates = [], []
    for k in range(1, b + 1):
        rows.append((k, R(k + 1), Q((k + 1) // 2), R(k - 1)))
        mates.append(("B", W, S if k % 2 else E, E))
    for m in range(1, h + 1):
        rows.append((R(2 * m - 1), R(2 * m), Q(m + 1), Q(m - 1)))
        mates.append((N, N, W, N))
    I = [R(k) for k in range(1, b + 1)]
    Sx, Ex, Nx, Wx = ([r[i] for r in rows] for i in range(4))
    return PAG.from_functions(b, I, Ex, Nx, Wx, Sx, mates=mates)


def _expected_faces(b):
    h = b // 2
    R = lambda k: b + (k - 1) % b + 1  # noqa: E731
    Q = lambda m: 2 * b + (m - 1) % h + 1  # noqa: E731
    faces = [_rot((k, k % b + 1, R(k + 1), R(k))) for k in range(1, b + 1)]  # corner faces
    faces += [_rot((Q(m), R(2 * m - 1), R(2 * m))) for m in range(1, h + 1)]  # triangles
    faces += [_rot((Q(m), R(2 * m), R(2 * m + 1), Q(m + 1))) for m in range(1, h + 1)]  # quadrilaterals
    faces += [_rot(tuple(Q(m) for m in range(1, h + 1)))]  # the centre
    faces += [_rot(tuple(range(b, 0, -1)))]  # the outer face
    return sorted(faces)


@pytest.mark.parametrize("b", EVEN_B)
def test_lemma1_is_a_valid_pag(b):
    pag = lemma1(b)
    report = check_pag(pag)
    assert report.ok, str(report)
    assert all(pag.I[k] != pag.I[(k + 1) % b] for k in range(b))
    assert pag.is_valid_for([True] * b)
    assert pag.p == {2: 6, 4: 5}.get(b, b + b // 2)


@pytest.mark.parametrize("b", range(6, 201, 2))
def test_construction_table_and_faces(b):
    pag = lemma1(b)
    built = _construction(b)
    assert (built.I, built.nbr, built.mate) == (pag.I, pag.nbr, pag.mate)
    h = b // 2
    faces = _faces(pag)
    assert len(faces) == b + 2 * h + 2
    assert faces == _expected_faces(b)
    assert sum(len(f) for f in faces) == 18 * h == pag.darts.n_darts


def test_euler_and_degree_count_symbolically():
    h = sp.symbols("h", integer=True, positive=True)
    b = 2 * h
    p = b + h
    V, E = b + p, (3 * b + 4 * p) / 2
    F = b + h + h + 1 + 1  # corner faces, triangles, quadrilaterals, centre, outer face
    assert sp.simplify(V - E + F) == 2
    assert sp.simplify(4 * b + 3 * h + 4 * h + h + b - 2 * E) == 0
    assert sp.simplify(E - 9 * h) == 0 and sp.simplify(V - 5 * h) == 0


SMALL = {
    2: ((3, 7), [(1, 4, 5, 6), (3, 7, 8, 5), (3, 4, 8, 6), (3, 5, 8, 7), (4, 2, 6, 8), (4, 7, 6, 5)],
        [(1, 2), (1, 2, 7, 4, 3), (1, 3, 6, 7, 2), (3, 4, 5), (3, 5, 6), (4, 7, 8), (4, 8, 5), (5, 8, 6),
         (6, 8, 7)]),
    4: ((5, 6, 9, 8), [(1, 6, 7, 8), (5, 2, 9, 7), (5, 6, 9, 8), (5, 7, 9, 4), (6, 3, 8, 7)],
        [(1, 2, 6, 5), (1, 4, 3, 2), (1, 5, 8, 4), (2, 3, 9, 6), (3, 4, 8, 9), (5, 6, 7), (5, 7, 8),
         (6, 9, 7), (7, 9, 8)]),
}


@pytest.mark.parametrize("b", [2, 4])
def test_small_cases_as_in_the_proof(b):
    I, rows, faces = SMALL[b]
    pag = lemma1(b)
    assert pag.I == I and pag.nbr == tuple(rows)
    assert _faces(pag) == sorted(_rot(f) for f in faces)
    V, E, F = b + pag.p, (3 * b + 4 * pag.p) // 2, len(faces)
    assert V - E + F == 2 and (V, E, F) == {2: (8, 15, 9), 4: (9, 16, 9)}[b]
    assert all(len(f) >= 3 for f in faces if f != (1, 2))


@pytest.mark.parametrize("b,p_least", [(2, 6), (4, 5)])
def test_small_cases_are_least_by_the_other_generator(b, p_least):
    """Generator T (independent of G): below p_least no PAG of b segments has
    I(k) != I(k+1) everywhere; the cell p_least has one PAG, lemma1(b)."""
    for p in range(1, p_least):
        for pag in iter_pags_tree(b, p, "dedup"):
            assert b == 4 and p == 1 and pag.I == (5, 5, 5, 5)
    (only,) = list(iter_pags_tree(b, p_least, "dedup"))
    assert canonical_code(only) == canonical_code(lemma1(b))


@pytest.mark.parametrize("b", list(range(1, 200, 2)) + [0, -2])
def test_odd_or_small_b_is_refused(b):
    with pytest.raises(ValueError, match="even") as info:
        lemma1(b)
    assert str(b) in str(info.value)
