"""The exact filling oracle (pagenum.generators.filling.fillable: whether a region shape has a
completion with exactly q new patches, decided by a witness search) against the filling
polynomial's coefficients, which count the completions (the independent computation: all of the
recursion, no early stop), on every shape generator G met, with and without a corner pattern."""
from __future__ import annotations

import pytest

from pagenum.generators.canonical_growth import CanonicalGrowth, rules_for
from pagenum.generators.filling import _filling, fillable, support


def _shapes(b, p, pattern=None):
    rules = rules_for(b, p, pattern)
    CanonicalGrowth(b, p, rules).run()
    return list(rules.book.shapes)


@pytest.mark.parametrize("b,p,pattern", [(8, 7, None), (12, 8, None), (8, 7, "NCCNCNCC"),
                                         (12, 8, "CNNCCCCNNCCC")])
def test_fillable_is_a_non_zero_coefficient(b, p, pattern):
    """For every shape met with at most 10 open darts and every q <= p - 1 (far past the layers
    the oracle asks), ``fillable`` is ``[z^q] != 0`` of the polynomial; ``support`` is the same
    as a bit mask.  Both answers occur, and so do holes (a q without a completion between
    two with one: the support is not an interval, so no minimum alone could decide it)."""
    answers, holes = set(), 0
    for labels, gaps, cons in _shapes(b, p, pattern):
        if len(labels) > 10:
            continue
        poly = _filling(labels, gaps, cons, p - 1)
        for q, c in enumerate(poly):
            assert fillable(labels, gaps, cons, q) == bool(c), (labels, gaps, cons, q)
            answers.add(bool(c))
        nonzero = [q for q, c in enumerate(poly) if c]
        holes += bool(nonzero) and len(nonzero) < nonzero[-1] - nonzero[0] + 1
        assert support(labels, gaps, cons, p - 1) == sum(1 << q for q in nonzero)
        assert support(labels, gaps, cons, p - 1, 1) == sum(1 << q for q in nonzero if q > 1)
    assert answers == {True, False} and holes > 0


def test_fillable_decides_the_whole_cell():
    """The initial region with p - 1 new patches is fillable exactly where the cell has a PAG
    (pagenum.count, the substitution formula: independent of the recursion)."""
    from pagenum import count
    from pagenum.generators.regions import initial_region, shape

    for b in range(2, 11, 2):
        labels, gaps = shape(*initial_region(b), b)
        for p in range(1, 9):
            assert fillable(labels, gaps, None, p - 1) == (count(b, p) > 0), (b, p)


@pytest.mark.parametrize("b,p,pattern", [(4, 8, None), (8, 9, None), (10, 9, None), (4, 8, "NCCC"),
                                         (8, 7, "NCCNCNCC"), (10, 8, "CNNCCCNNCC")])
def test_the_exact_oracle_enters_only_live_branches(b, p, pattern):
    """With every region decided exactly (``rules_for(..., exact=True)``), G lists the same
    codes and enters exactly the branches of the default search that are not dead: none dead,
    on cells where the default oracle does enter dead ones.  A dead branch here would be a
    ``fillable`` that says yes without a completion; a live one missing, one that says no."""
    from pagenum.generators.canonical_growth import search_stats

    default = CanonicalGrowth(b, p, rules_for(b, p, pattern)).run()
    assert CanonicalGrowth(b, p, rules_for(b, p, pattern, exact=True)).run() == default
    plain = search_stats(b, p, rules=rules_for(b, p, pattern))
    exact = search_stats(b, p, rules=rules_for(b, p, pattern, exact=True))
    assert plain["dead"] > 0 and exact["dead"] == 0
    assert exact["entered"] == plain["entered"] - plain["dead"] and exact["codes"] == plain["codes"] == len(default)
