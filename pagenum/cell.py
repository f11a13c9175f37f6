"""A cell ``(b, p)`` as a combinatorial class: iterate, count, rank, sample.

In the style of SageMath's combinatorial classes and networkx's
generator/counter pairs: :class:`Cell` lists its PAGs in catalog order
(generator G), counts them without listing (:meth:`Cell.cardinality`, the
substitution of :mod:`pagenum.theory.counting`), maps a PAG to its 0-based
position and back (:meth:`Cell.rank`, :meth:`Cell.unrank`, G's region walk),
draws a uniform one without listing (:meth:`Cell.random_element`, the
rejection sampler of :mod:`pagenum.theory.sampling`) and
restricts to the PAGs valid for a corner pattern (:meth:`Cell.valid_for`,
condition (2) of §3).  The count is the length of the iteration:

>>> cell = Cell(8, 6)
>>> cell.cardinality() == sum(1 for _ in cell) == 84
True
>>> cell.rank(cell.unrank(41))
41
>>> Cell(6, 4).valid_for("NCNCNC").cardinality() == sum(1 for _ in Cell(6, 4).valid_for("NCNCNC"))
True

Both are a :class:`PAGSet`, the one protocol of a finite set of PAGs listed in
catalog order (SageMath's enumerated sets); the tests run one axiom suite on
every kind of it (``tests/pagenum/pagset_axioms.py``).
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

from .errors import CellError, InvalidPAGError
from .generators.canonical_growth import iter_codes, iter_ranked_codes
from .generators.ranking import random_code, rank_code, unrank_code
from .model.cells import check_cell, interior_vertices
from .model.corner_pattern import CornerPattern
from .model.pag import PAG
from .theory.counting import count_cell
from .theory.sampling import random_pag
from .theory.valid_counting import count_valid_cell

SAMPLERS = ("counting", "unrank")
VALID_SAMPLERS = ("rejection", "unrank")
DRAW_CODES = 150
"""A uniform draw from a cell (:func:`pagenum.theory.sampling.random_pag`, about 13 ms for b = 20) costs
about as much as listing this many codes with G (about 90 us each): ``ValidCell.random_element``'s choice
(the b = 20 ship's (20, 14): 624 draws, about 8 s, against half a million codes up to a uniform rank)."""


class PAGSet(ABC):
    """A finite set of PAGs of one cell ``(b, p)``, listed in catalog order.

    The axioms (checked on every kind by the tests): iterating gives
    :meth:`cardinality` PAGs, each once, in the same order every time, sorted by
    canonical code; :meth:`rank` inverts :meth:`unrank` on ``0..cardinality-1``;
    :meth:`random_element` is a member.  A subclass has the attributes ``b``
    and ``p`` and gives :meth:`codes`; the PAGs are built from the codes."""

    b: int
    p: int

    @abstractmethod
    def codes(self):
        """The canonical codes of the members, in catalog order."""

    @abstractmethod
    def cardinality(self) -> int:
        """The number of members."""

    @abstractmethod
    def __contains__(self, pag) -> bool:
        """Whether ``pag`` (a :class:`~pagenum.model.pag.PAG`) is a member."""

    @abstractmethod
    def rank(self, pag) -> int:
        """0-based position of a member (a PAG or its canonical code) in the listing."""

    @abstractmethod
    def unrank(self, k: int) -> PAG:
        """The member at 0-based position ``k`` of the listing."""

    @abstractmethod
    def random_element(self, rng=None) -> PAG:
        """A uniformly random member (``rng``: a :class:`random.Random`, a seed or None)."""

    def __iter__(self):
        for code in self.codes():
            yield PAG.from_code(self.b, code)


@dataclass(frozen=True)
class Cell(PAGSet):
    """The PAGs with ``b`` boundary segments and ``p`` patches (§2.2), in
    catalog order (by canonical code, :mod:`pagenum.model.canonical`)."""

    b: int
    p: int

    def __post_init__(self):
        check_cell(self.b, self.p)

    @property
    def interior_vertices(self) -> int:
        """``i = p - b/2 + 1`` interior layout vertices per PAG (``proofs/euler.md``)."""
        return interior_vertices(self.b, self.p)

    def codes(self):
        """The canonical codes, in catalog order (generator G)."""
        return iter_codes(self.b, self.p)

    def cardinality(self) -> int:
        """The number of PAGs, exact and without listing (``proofs/counting.md``)."""
        return count_cell(self.b, self.p)

    def __contains__(self, pag) -> bool:
        return isinstance(pag, PAG) and (pag.b, pag.p) == (self.b, self.p)

    def rank(self, pag) -> int:
        """0-based catalog position of ``pag`` (a PAG of this cell, or its code)."""
        if isinstance(pag, PAG):
            if pag not in self:
                raise InvalidPAGError(f"the PAG has (b, p) = ({pag.b}, {pag.p}), not ({self.b}, {self.p})")
            pag = pag.code
        return rank_code(self.b, self.p, pag)

    def unrank(self, k: int) -> PAG:
        """The PAG at 0-based catalog position ``k`` (its id is ``k + 1``)."""
        return PAG.from_code(self.b, unrank_code(self.b, self.p, k))

    def random_element(self, rng=None, method: str = "counting") -> PAG:
        """A uniformly random PAG of the cell, in canonical labelling (``rng``: a
        :class:`random.Random`, a seed or None).  ``method="counting"``: a
        general layout drawn by the root-face recursion and reduced to its core,
        by rejection (polynomial in b and p; :mod:`pagenum.theory.sampling`);
        ``"unrank"``: G's catalog position of a uniform rank (the whole region
        walk; only for small cells).  Both are exactly uniform."""
        if method == "counting":
            return random_pag(self.b, self.p, rng)
        if method == "unrank":
            return PAG.from_code(self.b, random_code(self.b, self.p, rng))
        raise CellError(f"unknown sampler {method!r}: use one of {', '.join(SAMPLERS)}")

    def valid_for(self, pattern) -> ValidCell:
        """The PAGs of the cell valid for a corner pattern (condition (2))."""
        return ValidCell(self, CornerPattern.parse(pattern, self.b))

    def __repr__(self):
        return f"Cell(b={self.b}, p={self.p})"


@dataclass(frozen=True)
class ValidCell(PAGSet):
    """The PAGs of ``cell`` valid for ``pattern``, in catalog order, generated
    by G under the pattern (condition (2) during the construction,
    ``proofs/valid_generation.md``): no invalid PAG is ever built.

    >>> valid = Cell(8, 6).valid_for("NCCNCCNC")
    >>> valid.cardinality() == sum(1 for _ in valid) == 17
    True
    >>> [k for k, _ in valid.ranked_codes()][:4]  # positions in the full cell
    [39, 41, 42, 43]
    """

    cell: Cell
    pattern: CornerPattern

    @property
    def b(self) -> int:
        return self.cell.b

    @property
    def p(self) -> int:
        return self.cell.p

    def codes(self):
        """The valid canonical codes, in catalog order."""
        return iter_codes(self.cell.b, self.cell.p, pattern=self.pattern)

    def ranked_codes(self):
        """``(rank, code)`` pairs: ``rank`` is the 0-based position in the FULL
        cell (the catalog id is ``rank + 1``), kept without listing the invalid PAGs."""
        return iter_ranked_codes(self.cell.b, self.cell.p, self.pattern)

    def cardinality(self) -> int:
        """The number of valid PAGs, exact and without listing: the ear recursion
        (:mod:`pagenum.theory.valid_counting`, ``proofs/valid_counting.md``)."""
        return count_valid_cell(self.cell.b, self.cell.p, self.pattern)

    def __contains__(self, pag) -> bool:
        return pag in self.cell and self.pattern.admits_code(pag.code)

    def full_rank(self, pag) -> int:
        """0-based position of a valid PAG (or its code) in the full cell."""
        code = pag.code if isinstance(pag, PAG) else tuple(pag)
        if not self.pattern.admits_code(code):
            raise InvalidPAGError(f"the PAG breaks condition (2) for the corner pattern {self.pattern}")
        return self.cell.rank(pag)

    def rank(self, pag) -> int:
        """0-based position of a valid PAG among the valid ones (lists the valid codes up to it)."""
        code = pag.code if isinstance(pag, PAG) else tuple(pag)
        self.full_rank(code)
        return next(k for k, c in enumerate(self.codes()) if c == code)

    def unrank(self, k: int) -> PAG:
        """The ``k``-th valid PAG (0-based; lists the valid codes up to it)."""
        if not isinstance(k, int) or isinstance(k, bool) or k < 0:
            raise CellError(f"rank {k!r} is not a whole number >= 0")
        for j, code in enumerate(self.codes()):
            if j == k:
                return PAG.from_code(self.cell.b, code)
        raise CellError(f"rank {k} is outside the {self.cardinality()} valid PAGs of {self!r}")

    def random_element(self, rng=None, method: str | None = None) -> PAG:
        """A uniformly random valid PAG (``rng``: a :class:`random.Random`, a seed or None).
        ``method="rejection"``: uniform PAGs of the full cell (:meth:`Cell.random_element`, polynomial)
        until one is valid, about ``full / valid`` draws; ``"unrank"``: the valid PAG of a uniform rank
        (lists the valid codes up to it).  Both are exactly uniform; None chooses rejection when its
        ``full / valid`` draws are expected to cost less than listing ``valid / 2`` codes (a draw costs
        about :data:`DRAW_CODES` listed codes; both counts come without listing), so the choice, and the
        PAG for a seed, depend on the cell and the pattern only."""
        import random

        if method is not None and method not in VALID_SAMPLERS:
            raise CellError(f"unknown sampler {method!r}: use one of {', '.join(VALID_SAMPLERS)}")
        rng = rng if isinstance(rng, random.Random) else random.Random(rng)
        n = self.cardinality()
        if not n:
            raise CellError(f"{self!r} holds no PAG")
        if method is None:
            method = "rejection" if 2 * DRAW_CODES * self.cell.cardinality() <= n * n else "unrank"
        if method == "unrank":
            return self.unrank(rng.randrange(n))
        while True:
            pag = random_pag(self.cell.b, self.cell.p, rng)
            if self.pattern.admits_code(pag.code):
                return pag

    def __repr__(self):
        return f"Cell(b={self.cell.b}, p={self.cell.p}).valid_for({str(self.pattern)!r})"
