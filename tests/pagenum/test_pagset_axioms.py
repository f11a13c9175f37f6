"""One axiom suite (tests/pagenum/pagset_axioms.py) on every kind of PAG set: full cells
and cells under a corner pattern, empty ones included; and the suite can fail."""
import dataclasses

import pytest

from pagenum import Cell, PAGSet, ValidCell
from pagenum.cell import PAGSet as PAGSetInCell

from .pagset_axioms import AXIOMS, run_axioms

SETS = [
    Cell(2, 1), Cell(4, 3), Cell(6, 4), Cell(8, 5), Cell(8, 2), Cell(10, 5),
    Cell(6, 4).valid_for("NCNCNC"), Cell(6, 5).valid_for("CCCCCC"), Cell(8, 6).valid_for("NCCNCCNC"),
    Cell(8, 3).valid_for("NNNNNNNN"), Cell(10, 5).valid_for("NNCCNCCCCC"),
]


@pytest.mark.parametrize("s", SETS, ids=repr)
def test_axioms(s):
    assert isinstance(s, PAGSet)
    run_axioms(s)


def test_both_kinds_share_the_base_and_are_tested():
    assert PAGSet is PAGSetInCell
    assert {type(s) for s in SETS} == {Cell, ValidCell}
    assert all(issubclass(k, PAGSet) for k in (Cell, ValidCell))
    assert {s.cardinality() == 0 for s in SETS} == {True, False}  # empty and non-empty sets


@dataclasses.dataclass(frozen=True)
class _Shifted(PAGSet):
    """A broken set: it lists the cell's PAGs but unranks one position off and miscounts."""

    b: int
    p: int

    def codes(self):
        return Cell(self.b, self.p).codes()

    def cardinality(self):
        return Cell(self.b, self.p).cardinality() + 1

    def __contains__(self, pag):
        return pag in Cell(self.b, self.p)

    def rank(self, pag):
        return Cell(self.b, self.p).rank(pag)

    def unrank(self, k):
        return Cell(self.b, self.p).unrank((k + 1) % Cell(self.b, self.p).cardinality())

    def random_element(self, rng=None):
        return Cell(self.b, self.p).random_element(rng)


def test_the_suite_finds_a_broken_set():
    with pytest.raises(AssertionError) as err:
        run_axioms(_Shifted(6, 4))
    text = str(err.value)
    for name in ("axiom_iteration_is_cardinality", "axiom_rank_inverts_unrank", "axiom_unrank_outside_is_an_error"):
        assert name in text and name in AXIOMS
    assert "axiom_random_element_is_in" not in text  # what holds is not reported


def test_a_set_without_its_protocol_cannot_be_made():
    class Partial(PAGSet):
        def codes(self):
            return iter(())

    with pytest.raises(TypeError):
        Partial()
