"""PAG's own consistency checks and its code form: every broken side named in one
line, and the code's PAG the same map as the one it was read from."""
import pytest

from pagenum import iter_codes, iter_pags
from pagenum.errors import InvalidPAGError
from pagenum.model.canonical import canonical_code
from pagenum.model.pag import BOUNDARY, PAG


def _square():
    """(4, 1): one patch on all four segments."""
    return dict(b=4, p=1, I=(5, 5, 5, 5), nbr=((1, 2, 3, 4),), mate=((BOUNDARY,) * 4,))


def _two():
    """The first PAG of (6, 2): two patches, side by side."""
    pag = next(iter_pags(6, 2))
    return dict(b=6, p=2, I=pag.I, nbr=pag.nbr, mate=pag.mate)


def _edit(fields, j, s, v=None, m=None):
    nbr = [list(r) for r in fields["nbr"]]
    mate = [list(r) for r in fields["mate"]]
    if v is not None:
        nbr[j][s] = v
    if m is not None:
        mate[j][s] = m
    return {**fields, "nbr": tuple(map(tuple, nbr)), "mate": tuple(map(tuple, mate))}


@pytest.mark.parametrize("make, message", [
    (lambda: _edit(_square(), 0, 1, v=9), "side E of patch 5 names vertex 9, outside 1..5"),
    (lambda: _edit(_square(), 0, 1, m=0), "side E of patch 5 meets boundary segment 2: its mate must be B"),
    (lambda: _edit(_square(), 0, 1, v=1), "boundary segment 1 is met twice (side S of patch 5 and side E of patch 5)"),
    (lambda: {**_square(), "I": (5, 5, 5, 4)}, "side W of patch 5 meets segment 4 but I(4) = 4"),
    (lambda: _edit(_two(), 0, next(s for s in range(4) if _two()["nbr"][0][s] == 8), m=7),
     "meets patch 8: its mate must be a side S/E/N/W"),
    (lambda: _edit(_edit(_square(), 0, 1, v=5, m=1), 0, 1), "side E of patch 5 is glued to itself"),
])
def test_each_broken_side_named(make, message):
    with pytest.raises(InvalidPAGError) as err:
        PAG(**make())
    assert message in str(err.value)
    assert "\n" not in str(err.value)


def test_side_not_met_back_and_missing_segment():
    fields = _two()
    j, s = next((j, s) for j in range(2) for s in range(4) if fields["nbr"][j][s] > 6)
    other = (fields["mate"][j][s] + 1) % 4
    with pytest.raises(InvalidPAGError, match="which does not meet it back"):
        PAG(**_edit(fields, j, s, m=other))
    square = _square()
    with pytest.raises(InvalidPAGError, match=r"boundary segments \[2, 4\] are not met"):  # sides E and W glued
        PAG(**{**square, "nbr": ((1, 5, 3, 5),), "mate": ((BOUNDARY, 3, BOUNDARY, 1),)})


@pytest.mark.parametrize("b, p", [(2, 6), (6, 5), (8, 6)])
def test_code_round_trip(b, p):
    """``from_code`` reads the map its code was written from: the code of the PAG it builds (computed by
    the canonical breadth-first search, not by ``from_code``) is the code read, for every code of the cell,
    and the map is a planar PAG layout (Euler characteristic, faces; ``DartMap.layout_problem``)."""
    codes = list(iter_codes(b, p))
    assert codes
    for code in codes:
        pag = PAG.from_code(b, list(code))
        assert canonical_code(pag) == tuple(code)
        assert pag.layout_problem() is None
        assert sorted(pag.I) == sorted(b + 1 + (pos >> 2) for pos, c in enumerate(code) if c < b)


@pytest.mark.parametrize("code, message", [
    ((0, 1, 2, 9), "code entry 9 at position 3 is out of range"),
    ((0, 1, 2, -1), "code entry -1 at position 3 is out of range"),
    ((0, 1, 2), "a code has 4p entries, got 3"),
    ((0, 1, 2, 2), "leaves boundary segments [4] unmatched"),
])
def test_bad_codes(code, message):
    with pytest.raises(InvalidPAGError) as err:
        PAG.from_code(4, code)
    assert message in str(err.value)
