"""What generator G learns about a region, learnt once per *shape* (``proofs/generator_g.md``).

A region of a partial map (:mod:`pagenum.generators.regions`) is a list of
open darts; what G may do there depends only on its *shape*: the darts' patch
classes by first appearance (0 = spoke), the capped gaps and, under a corner
pattern, the constraints of :mod:`pagenum.generators.pattern_regions`.  Many
regions share a shape (on (12, 9), 36,331 regions have 1,709 shapes), so a
:class:`ShapeBook` works out per shape, once,

* its feasibility mask (the filling oracle, :mod:`pagenum.generators.feasibility`),
* per walk position, its :class:`EntryShape`: the gluings of that dart as walk
  positions, the shapes of the sides each one leaves and their summed mask, and
  the shape after a new patch is hung there,
* its closings by gluing alone, as index pairs into the walk,

and the rules (:mod:`pagenum.generators.growth_rules`) only map walk positions to
the darts of a concrete region.  The shape algebra is that of the filling
recursion (:mod:`pagenum.generators.filling`): :func:`~pagenum.generators.regions.split`,
:func:`~pagenum.generators.regions.grow`, :func:`~pagenum.generators.regions.relabel`
and, under a pattern, :func:`~pagenum.generators.pattern_regions.glue_constraints`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

from .pattern_regions import admissible, glue_constraints, grow_constraints, pattern_closings, relabel_constraints
from .regions import closes, closings, grow, relabel, split, sumset


@dataclass(slots=True, eq=False)
class Shape:
    """One region shape: ``key = (labels, capped gaps, constraints or None)``."""

    key: tuple
    mask: int  # the oracle's: bit q where q new patches might fill it
    entries: dict = field(default_factory=dict)  # walk position -> its EntryShape
    closings: tuple | None = None  # (index pairs, keeps the pattern) per closing, once asked
    valid_closings: tuple | None = None  # only those that keep the pattern, once asked

    @property
    def plain(self) -> tuple:
        """The shape in the full cell (no constraints): ``(labels, capped gaps)``."""
        return self.key[:2]


class ShapeMove(NamedTuple):
    """A gluing of walk position 0 to position ``j``."""

    j: int
    sides: tuple  # (start, stop, Shape) per open side (its darts: the walk's start:stop); () where cut
    mask: int  # the sides' summed mask (0: the pattern or the oracle cuts it)
    plain: tuple  # the open sides' full-cell shapes, cut or not (for ranks)


@dataclass(slots=True, eq=False)
class EntryShape:
    """A shape entered at walk position 0: its gluings in walk order and the shape grown there."""

    moves: tuple  # ShapeMoves
    grown: Shape  # after a new patch is hung on position 0 (its darts 3, 2, 1 first)


class ShapeBook:
    """The shapes met under one filling ``oracle``; ``constrained``: under a corner
    pattern (moves cut by condition (2) are kept with mask 0, for ranks); else the
    gluings that leave an unfillable side are dropped."""

    def __init__(self, oracle, constrained: bool):
        self.oracle, self.constrained, self.bits = oracle, constrained, oracle.bits
        self.shapes: dict = {}
        self.entry_shapes: dict = {}

    def shape(self, key) -> Shape:
        """The one :class:`Shape` of ``key``."""
        sh = self.shapes.get(key)
        if sh is None:
            sh = self.shapes[key] = Shape(key, self.oracle.shape_mask(key))
        return sh

    def entry(self, sh: Shape, i: int) -> EntryShape:
        """``sh`` entered at walk position ``i``: the shape rotated to start there, its moves."""
        es = sh.entries.get(i)
        if es is None:
            labels, gaps, cons = sh.key
            rl, rg = labels[i:] + labels[:i], gaps[i:] + gaps[:i]
            key = relabel(rl, rg) + (None,) if cons is None else relabel_constraints(rl, rg, cons[i:] + cons[:i])
            es = self.entry_shapes.get(key)
            if es is None:
                es = self.entry_shapes[key] = EntryShape(self._moves(key), self._grown(key))
            sh.entries[i] = es
        return es

    def _moves(self, key) -> tuple:
        """The gluings of position 0 (no loop, no odd side, every closed side a face)."""
        labels, gaps, cons = key
        n = len(labels)
        bits = self.bits
        moves = []
        for j in range(1, n, 2):
            if labels[j] == labels[0]:
                continue  # a loop (position 0 is a patch dart)
            side_cons = (None, None)
            mask = 1
            if cons is not None:
                new = glue_constraints(labels, cons, j)
                if new is None:
                    mask = 0  # condition (2)
                else:
                    side_cons = (new[1:j], new[j + 1:])
            sides, plain = [], []
            for span, (it, g), cs in zip(((1, j), (j + 1, n)), split(labels, gaps, j), side_cons):
                if it is None:
                    if not closes(g):
                        break
                    continue
                pkey = relabel(it, g)
                plain.append(pkey)
                if mask:
                    sh = self.shape(pkey + (None,) if cs is None else relabel_constraints(it, g, cs))
                    mask = sumset(mask, sh.mask, bits) if sh.mask else 0
                    sides.append(span + (sh,))
            else:
                if mask or self.constrained:
                    moves.append(ShapeMove(j, tuple(sides) if mask else (), mask, tuple(plain)))
        return tuple(moves)

    def _grown(self, key) -> Shape:
        """The shape after a new patch is hung on position 0 (its class first, so class 1)."""
        labels, gaps, cons = key
        fresh = max(labels) + 1
        it, gp = grow(labels, gaps, (fresh, fresh, fresh))
        if cons is None:
            return self.shape(relabel(it, gp) + (None,))
        return self.shape(relabel_constraints(it, gp, grow_constraints(labels, cons, fresh)))

    @staticmethod
    def closings(sh: Shape, every: bool) -> tuple:
        """``sh``'s closings by gluing alone as ``(index pairs, keeps the pattern)``, in G's
        order; only those that keep it unless ``every``."""
        labels, gaps, cons = sh.key
        if every or cons is None:
            if sh.closings is None:
                sh.closings = tuple((m, cons is None or admissible(labels, cons, m)) for m in closings(labels, gaps))
            return sh.closings
        if sh.valid_closings is None:
            sh.valid_closings = tuple((m, True) for m in pattern_closings(labels, gaps, cons))
        return sh.valid_closings
