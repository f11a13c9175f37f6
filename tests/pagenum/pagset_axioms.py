"""The axioms of a set of PAGs (:class:`pagenum.cell.PAGSet`), as one suite in the
spirit of SageMath's ``TestSuite``: :func:`run_axioms` runs every ``axiom_*``
check below on one set and fails with the names of those that do not hold.

The checks compare the set's methods with each other and with plain facts
(sortedness, membership, canonical codes); none of them trusts a stored count.
"""
import random

from pagenum import PAG, CellError

STRIDE_FROM = 200  # above this many members, rank/unrank are checked on a spread of positions


def _listing(s):
    return list(s.codes())


def axiom_iteration_is_cardinality(s):
    """Iterating gives ``cardinality()`` members, each once."""
    listed = _listing(s)
    assert len(listed) == s.cardinality(), (len(listed), s.cardinality())
    assert len(set(listed)) == len(listed), "a member listed twice"


def axiom_iteration_order_is_stable(s):
    """Two iterations agree, in catalog order (increasing canonical code); the PAGs
    built are those of the codes, which are canonical."""
    listed = _listing(s)
    assert _listing(s) == listed, "a second iteration differs"
    assert listed == sorted(listed), "not in catalog order"
    pags = list(s)
    assert [g.code for g in pags] == listed
    assert all(isinstance(g, PAG) and (g.b, g.p) == (s.b, s.p) for g in pags)


def axiom_members_are_in(s):
    """Every listed PAG is a member."""
    assert all(g in s for g in s)


def axiom_rank_inverts_unrank(s):
    """``rank(unrank(k)) == k`` and ``unrank(k)`` is the ``k``-th listed, for ``k`` in
    ``0..cardinality-1`` (a spread of them on large sets); ``rank`` takes a PAG or its code."""
    listed = _listing(s)
    n = len(listed)
    stride = 1 if n <= STRIDE_FROM else n // STRIDE_FROM + 1
    for k in sorted(set(range(0, n, stride)) | ({n - 1} if n else set())):
        pag = s.unrank(k)
        assert pag.code == listed[k], k
        assert s.rank(pag) == k and s.rank(listed[k]) == k, k


def axiom_unrank_outside_is_an_error(s):
    """``unrank`` refuses ``-1`` and ``cardinality()`` with a :class:`~pagenum.CellError`."""
    for k in (-1, s.cardinality()):
        try:
            s.unrank(k)
        except CellError:
            continue
        raise AssertionError(f"unrank({k}) gave a PAG")


def axiom_random_element_is_in(s, seeds=range(5)):
    """``random_element`` gives a member, the same one for the same seed (an empty set:
    a :class:`~pagenum.CellError`)."""
    if not s.cardinality():
        try:
            s.random_element(random.Random(0))
        except CellError:
            return
        raise AssertionError("an empty set gave a random element")
    for seed in seeds:
        pag = s.random_element(random.Random(seed))
        assert pag in s and pag.code in set(_listing(s)), seed
        assert s.random_element(random.Random(seed)).code == pag.code, seed


AXIOMS = {name: f for name, f in sorted(globals().items()) if name.startswith("axiom_")}


def run_axioms(s):
    """Run every axiom on ``s``; an :class:`AssertionError` naming each that fails."""
    failed = []
    for name, axiom in AXIOMS.items():
        try:
            axiom(s)
        except AssertionError as exc:
            failed.append(f"{name}: {exc}")
    if failed:
        raise AssertionError(f"{s!r} breaks " + "; ".join(failed))
