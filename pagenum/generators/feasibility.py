"""Generator G's filling oracle: with how many new patches a region might still be filled.

Generator G (:mod:`pagenum.generators.canonical_growth`) enters a branch only if
every region of the partial map can still be filled with the patches left
(``proofs/generator_g.md``).  It asks a :class:`FillingOracle` for each new
region's *feasibility mask*: bit ``q`` set where the region might be completed
with exactly ``q`` new patches.  A mask may over-estimate (a branch is then
entered and found dead) but never under-estimate (nothing that can be completed
is cut), so the output does not depend on the oracle, only the time does.

* :class:`BoundedOracle` (no corner pattern): exact up to ``EXACT`` new patches
  (whether the filling polynomial's coefficient is non-zero, decided by a witness
  search, :func:`~pagenum.generators.filling.fillable`), the Euler bound beyond;
* :class:`PatternOracle` (under a corner pattern): exact under condition (2) up
  to ``PATTERN_EXACT`` new patches (optionally without the pattern a few
  more), the Euler bound beyond;

both with the same layers by a region's number of open darts (:func:`exactness`):
up to ``SMALL`` darts (under a pattern ``PATTERN_SMALL``) exact to the cell's patches,
up to ``MID`` exact to ``MID_DEPTH``, past ``LARGE`` exact only to ``BEYOND`` (the full cell) or not at all (under a
pattern), and both by one function, :func:`region_mask`.  With the default layers G
enters no dead branch on most full cells measured (``bench/oracle_choice.py``).

An exact oracle replaces these by another class with the same members (:class:`FillingOracle`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from .filling import support
from .regions import lower_bound

EXACT = 2  # the oracle is exact for regions that get at most this many patches (bench/oracle_choice.py)
SMALL = 4  # ... and for regions with at most this many open darts, up to the cell's patches (bench/enumerate.py)
PATTERN_SMALL = 2  # ... under a pattern (4 costs 18-27 % more work, saves few dead branches: bench/oracle_choice.py)
PATTERN_EXACT = 1  # under a pattern: exact to this many, the pattern known, no plain beyond (bench/oracle_choice.py)
MID, MID_DEPTH = 6, 3  # ... and for regions with at most MID open darts, up to MID_DEPTH (bench/oracle_choice.py)
LARGE = 12  # regions with more open darts than this are exact only up to BEYOND (bench/oracle_choice.py)
BEYOND = 0  # ... in the full cell (whether they close by gluings alone); -1 (none) under a pattern
MASK_BITS = 15  # feasibility masks cover 0..MASK_BITS new patches


def mask_bits(p: int) -> int:
    """The masks' width for the cell ``(b, p)``: ``MASK_BITS`` whatever ``p`` is (only bits
    ``<= p - 1`` are read), so the regions met serve every cell of this ``b``."""
    return max(p - 1, MASK_BITS)


def _bound_bits(lb, lo, qmax) -> int:
    """Bits ``max(lb, lo)..qmax``: what the Euler bound ``lb`` leaves open above ``lo - 1``."""
    lb = max(lb, lo)
    return ((2 << qmax) - 1) & ~((1 << lb) - 1) if lb <= qmax else 0


def hopeless(labels, gaps) -> bool:
    """A region shape that no number of new patches completes (``proofs/generator_g.md``,
    *Pruning*): all its open darts are spokes (new patches hang on patch darts only,
    and two spokes never join), or one gap holds two boundary edges (they end up in
    the same face, which would separate the inner graph, §2.2)."""
    return max(labels) == 0 or max(gaps) >> 8 > 1


def exactness(oracle, n, exact, plain):
    """``(exact, plain)`` for a region of ``n`` open darts under the ``oracle``'s layers: to the
    cell's patches (``depth``) up to ``small`` darts, to ``mid_depth`` up to ``mid`` darts, to
    ``beyond`` past ``large`` darts (the plain layer too), as given between."""
    if n <= oracle.small:
        return max(exact, oracle.depth), plain
    if n <= oracle.mid:
        return max(exact, oracle.mid_depth), plain
    if n > oracle.large:
        return oracle.beyond, oracle.beyond
    return exact, plain


def region_mask(key, exact, qmax, plain=None):
    """Feasibility mask of a region shape ``key`` (labels, capped gaps, constraints under a
    corner pattern or None): bit ``q`` (``q <= qmax``) exact for ``q <= exact`` (whether the
    filling polynomial's coefficient is non-zero, :func:`~pagenum.generators.filling.support`,
    under the constraints), from the shape without its constraints for ``exact < q <= plain``
    (condition (2) ignored: an over-estimate), the Euler bound above (:func:`~pagenum.generators.regions.lower_bound`;
    an over-estimate), so nothing that can be completed is ever cut.  The oracles choose
    ``exact`` and ``plain`` by the region's size (:func:`exactness`)."""
    labels, gaps, cons = key
    if hopeless(labels, gaps):
        return 0
    plain = exact if plain is None else max(plain, exact)
    lb = lower_bound(len(labels), sum(gaps))
    mask = 0
    if lb <= exact:
        mask = support(labels, gaps, cons if cons and any(cons) else None, exact)
    if lb <= plain and plain > exact:
        mask |= support(labels, gaps, None, plain, exact)
    return mask | _bound_bits(lb, plain + 1, qmax) if qmax > plain else mask


class FillingOracle(Protocol):
    """What generator G asks about a region shape it has not met before."""

    bits: int  # masks cover 0..bits new patches

    @property
    def key(self) -> tuple:
        """What the masks depend on: regions are shared between searches with the same key."""

    def shape_mask(self, key: tuple) -> int:
        """Bit ``q`` set where a region of shape ``key`` (labels, capped gaps,
        constraints under a pattern or None, :mod:`pagenum.generators.region_shapes`)
        might be filled with ``q`` new patches."""


@dataclass(frozen=True, kw_only=True)
class Layers:
    """The layers of :func:`exactness`, shared by both oracles (keywords only): up to ``depth``
    for the regions with at most ``small`` open darts, up to ``mid_depth`` for those with at
    most ``mid``, only up to ``beyond`` past ``large``.  The defaults are the bare oracle;
    :func:`~pagenum.generators.canonical_growth.rules_for` gives G the measured layers."""

    small: int = 0
    depth: int = 0
    large: int = LARGE
    mid: int = 0
    mid_depth: int = 0
    beyond: int = -1

    @property
    def layers_key(self) -> tuple:
        return (self.large, self.beyond, self.mid, self.mid_depth) + ((self.small, self.depth) if self.small else ())


@dataclass(frozen=True)
class BoundedOracle(Layers):
    """Exact (:func:`~pagenum.generators.filling.support`) up to ``exact`` new patches, and by the
    :class:`Layers`, the Euler bound beyond."""

    b: int
    bits: int
    exact: int = EXACT

    @property
    def key(self) -> tuple:
        return ("bounded", self.b, self.exact, self.bits) + self.layers_key

    def shape_mask(self, key) -> int:
        exact, plain = exactness(self, len(key[0]), self.exact, None)
        return region_mask(key, exact, self.bits, plain)


@dataclass(frozen=True)
class PatternOracle(Layers):
    """Exact under condition (2) up to ``pattern_exact`` new patches (``flags``: the
    corner pattern's), without the pattern up to ``exact``, the :class:`Layers`
    (pattern-exact), the Euler bound beyond."""

    b: int
    bits: int
    flags: tuple
    pattern_exact: int = PATTERN_EXACT
    exact: int = PATTERN_EXACT

    @property
    def key(self) -> tuple:
        mask = sum(1 << k for k, f in enumerate(self.flags) if f)
        return ("pattern", self.b, self.exact, self.bits, mask, min(self.pattern_exact, self.exact)) + self.layers_key

    def shape_mask(self, key) -> int:
        exact, plain = exactness(self, len(key[0]), min(self.pattern_exact, self.exact), self.exact)
        return region_mask(key, exact, self.bits, plain)
