"""Generator G: every PAG of a cell ``(b, p)`` exactly once, in catalog order.

Orderly generation along the canonical code (:mod:`pagenum.model.canonical`).  The
map is built in exactly the order in which the canonical breadth-first search
reads it: patch ``t``'s darts ``r = 0..3`` for ``t = 0, 1, ...``.  At each open
dart ``x`` the choice is its partner, in increasing code value:

* an open boundary spoke or an open dart of a patch already placed, which must
  point into the same *region* (face of the partial map, :mod:`pagenum.generators.regions`)
  as ``x``; gluing them splits the region in two; or
* a new patch, which gets the next breadth-first number and enters by dart 0.

Every partial map is connected (patches are only created from patch darts,
patch 0 hangs at segment 1), so its faces are discs bounded by one closed walk
and planarity holds by construction; a region that closes is a face and must
have degree >= 3 and at most one boundary edge.  Because each decision writes
the next position of the code and the options are tried in increasing value,
the PAGs come out sorted by code, each once, with no table of codes seen
(canonical construction, as in plantri).  A branch is entered only if its
regions can still be filled with the patches left, as the filling oracle
tells (:mod:`pagenum.generators.feasibility`).  When no patch is left, the
regions are closed at once by their cached non-crossing matchings.  Proof:
``proofs/generator_g.md``.

:class:`CanonicalGrowth` is the search; what it may do in a region is asked of
its rules (:class:`~pagenum.generators.growth_rules.GrowthRules`): those of the
full cell (:class:`~pagenum.generators.growth_rules.FullRules`) or, with a
corner pattern, :class:`~pagenum.generators.pattern_rules.PatternRules`:
condition (2) of §3 cuts a gluing the moment it is made, the oracle knows the
pattern, and only valid PAGs come out, in the same order;
:func:`iter_ranked_codes` adds each one's position in the full cell.  Proof:
``proofs/valid_generation.md``.
"""
from __future__ import annotations

from ..model.cells import check_cell
from ..model.pag import PAG
from .collector import collector_paused, tables_frozen
from .feasibility import (BEYOND, EXACT, LARGE, MASK_BITS, MID, MID_DEPTH, PATTERN_EXACT, PATTERN_SMALL, SMALL,
                          BoundedOracle, PatternOracle, mask_bits)
from .filling import filling_polynomial, product_coefficient
from .growth_rules import FullRules, GrowthRules
from .pattern_rules import PatternRules
from .regions import initial_region, shape, sumset
from .search_stats import SearchStats

__all__ = ["CanonicalGrowth", "EXACT", "MASK_BITS", "PATTERN_EXACT", "STREAM_DEPTH", "count_filling", "iter_codes",
           "iter_pags", "iter_ranked_codes", "rules_for", "search_stats"]

STREAM_DEPTH = 4  # codes are produced shard by shard, prefixes this deep


def _closed(code, pairs, b) -> tuple:
    """``code`` with the dart ``pairs`` glued (a spoke, ``< b``, has no position of its own)."""
    c = code[:]
    for u, v in pairs:
        if u >= b:
            c[u - b] = v
        if v >= b:
            c[v - b] = u
    return tuple(c)


def count_filling(b: int, p: int) -> int:
    """Number of PAGs of ``(b, p)`` from G's region filling polynomial: the
    same memoised search as the listing, without emitting the PAGs (about as
    slow as listing on large cells).  Kept as G's own count, for rank/unrank
    and as an independent check of :func:`pagenum.count` (the substitution
    of :mod:`pagenum.theory.counting`)."""
    check_cell(b, p)
    items, gaps = initial_region(b)
    return filling_polynomial(*shape(items, gaps, b), p - 1)[p - 1]


def rules_for(b: int, p: int, pattern=None, exact=False) -> GrowthRules:
    """G's rules for the cell ``(b, p)``: the full cell's, or those of a corner
    ``pattern`` (a :class:`~pagenum.model.corner_pattern.CornerPattern` or its
    N/C string), with the default filling oracle (exact up to ``EXACT`` new patches,
    under a pattern up to ``PATTERN_EXACT`` with the pattern known; exact up to the
    cell's patches for regions with at most ``SMALL`` (under a pattern ``PATTERN_SMALL``)
    open darts, up to ``MID_DEPTH``
    for those with at most ``MID``; past ``LARGE`` open darts up to ``BEYOND`` in the full
    cell, none under a pattern; the Euler bound beyond).  ``exact``: every region decided
    exactly up to the cell's patches instead, so that G enters no dead branch at all
    (the same output; slower cold, ``bench/oracle_choice.py``: the layers pay)."""
    bits = mask_bits(p)
    layers = dict(large=LARGE, mid=MID, mid_depth=MID_DEPTH)
    small = b + 4 * p if exact else None  # more open darts than a region of the cell has: all are small
    if pattern is None:
        return FullRules(b, BoundedOracle(b, bits, EXACT, small=small or SMALL, depth=p - 1, beyond=BEYOND, **layers))
    from ..model.corner_pattern import CornerPattern

    pattern = CornerPattern.parse(pattern, b)
    oracle = PatternOracle(b, bits, pattern.flags, PATTERN_EXACT, PATTERN_EXACT, small=small or PATTERN_SMALL,
                           depth=p - 1, **layers)
    return PatternRules(b, pattern, oracle)


class CanonicalGrowth:
    """Generator G's depth-first search on the cell ``(b, p)`` under ``rules``.

    The state is the partial map: its ``code`` (``-1`` where undecided), its
    ``regions`` (:class:`~pagenum.generators.growth_rules.Region`, one per face),
    the number of patches ``placed`` and the ``path`` of decisions taken.
    ``ranked``: codes come with their 0-based position in the FULL cell,
    ``rank`` being the number of full-cell codes before the next one (a branch
    not entered adds its full completions, the product of its regions' plain
    filling polynomials).  ``stats``: a :class:`~pagenum.generators.search_stats.SearchStats`
    that gets the branches entered and dead (no code below) and the codes emitted
    (None: the plain search, nothing counted).
    """

    def __init__(self, b: int, p: int, rules: GrowthRules, ranked=False, stats=None):
        self.b, self.p, self.rules, self.ranked, self.stats = b, p, rules, ranked, stats
        self.bits = rules.bits
        self._enter = self._step if stats is None else self._counted_step
        # the state of one run (set by _start, changed and restored by _step)
        self.code: list = []         # the partial code: code[i] = the dart glued to dart b + i, -1 undecided
        self.regions: list = []      # the open faces, one Region each
        self.placed = 0              # patches placed so far
        self.path: list = []         # the decisions taken, in order
        self.out: list = []          # what the run gives (codes, or split items)
        self.prefix: tuple = ()      # the decisions the run is confined to
        self.n_prefix = 0
        self.split_depth = None      # the depth at which the run stops and reports prefixes
        self.rank = 0                # full-cell codes before the next one (ranked runs)
        self.count_before = True     # count the branches before the prefix (no start rank given)

    def run(self, prefix=(), split_depth=None, start=None, freeze=False) -> list:
        """The codes below ``prefix`` (decisions, in order) in catalog order
        (``(rank, code)`` when ranked), or, with ``split_depth``, the items
        ``("prefix", decisions[, rank of its first code])`` at that depth and
        ``("code", code)`` for the codes complete before it.  ``start``: the rank
        at ``prefix`` (None: the branches before it are counted).  The collector
        is paused meanwhile; ``freeze``: what was learnt is frozen at the end
        (:mod:`pagenum.generators.collector`)."""
        if self._start(prefix, split_depth, start):
            with collector_paused(self.rules.learnt if freeze else None):
                self._step(1, 0)
        if self.stats is not None:
            self.stats.codes += len(self.out) if split_depth is None else sum(it[0] == "code" for it in self.out)
        return self.out

    def _start(self, prefix, split_depth, start) -> bool:
        """The state at the root (patch 1 placed, its first dart glued to the boundary); False if the
        cell has no PAG at all."""
        p = self.p
        self.out = []
        self.code = [-1] * (4 * p)
        self.code[0] = 0
        self.regions = [self.rules.initial()]
        self.placed = 1
        self.path = []
        self.prefix, self.split_depth = tuple(prefix), split_depth
        self.n_prefix = len(self.prefix)
        self.rank = start or 0
        self.count_before = start is None
        return bool(self.regions[0].mask >> (p - 1) & 1)

    def stream(self, prefix=(), split_depth=None, start=None):
        """:meth:`run`, produced shard by shard (prefixes ``STREAM_DEPTH`` deeper than
        ``prefix``) unless ``split_depth`` is given; G's tables frozen while it runs
        (:func:`~pagenum.generators.collector.tables_frozen`)."""
        if split_depth is not None:
            yield from self.run(prefix, split_depth, start)
            return
        live = []
        with tables_frozen() as freeze:
            for item in self.run(prefix, len(prefix) + STREAM_DEPTH, start, freeze):
                if item[0] == "code":
                    live.append(True)
                    yield item[1]
                else:
                    codes = self.run(item[1], None, item[2] if self.ranked else None, freeze)
                    live.append(bool(codes))
                    yield from codes
        if self.stats is not None:
            self.stats.settle(live)

    def _emit(self, code):
        if self.ranked:
            code = (self.rank, code)
            self.rank += 1
        self.out.append(code if self.split_depth is None else ("code", code))

    @staticmethod
    def _full_count(shapes, q):
        """The full-cell completions of regions of these plain ``shapes`` with ``q`` new patches."""
        return product_coefficient(tuple(sorted(shapes)), q)

    def _report_prefix(self):
        """At ``split_depth``: the decisions so far as a prefix item (with the rank of its first code)."""
        if self.ranked:
            self.out.append(("prefix", tuple(self.path), self.rank))
            self.rank += self._full_count([r.full_shape() for r in self.regions], self.p - self.placed)
        else:
            self.out.append(("prefix", tuple(self.path)))

    def _region_of(self, x):
        """``(index, region, others)``: the open region holding dart ``x``, and the summed filling masks of
        the other regions (1: none)."""
        regions, bits = self.regions, self.bits
        if len(regions) == 1:
            return 0, regions[0], 1
        for ri, reg in enumerate(regions):
            if x in reg.darts:
                break
        others = 1
        for rj, other in enumerate(regions):
            if rj != ri:
                others = other.mask if others == 1 else sumset(others, other.mask, bits)
        return ri, reg, others

    def _close_all(self):
        """No patch left: every region closes by gluing alone."""
        b, regions, closings, ranked = self.b, self.regions, self.rules.closings, self.ranked
        combos = closings(regions[0], ranked)
        if len(combos) == 1 and len(regions) == 1:  # most leaves
            (pairs, ok), = combos
            if ok:
                self._emit(_closed(self.code, pairs, b))
            else:
                self.rank += 1
            return
        for reg in regions[1:]:
            opts = closings(reg, ranked)
            combos = [(c + m, ok and w) for c, ok in combos for m, w in opts]
        found = sorted((_closed(self.code, pairs, b), ok) for pairs, ok in combos)
        for c, ok in found:
            if ok:
                self._emit(c)
            else:
                self.rank += 1

    def _counted_step(self, pos, depth):
        """:meth:`_step`, counting the branch (one at or above the prefix was counted
        by the plan that made the prefix; one whose items are all prefixes is
        settled once its shards have run, :meth:`SearchStats.settle`)."""
        if depth <= self.n_prefix:
            return self._step(pos, depth)
        out = self.out
        before = len(out)
        self._step(pos, depth)
        stats = self.stats
        stats.entered += 1
        if len(out) == before:
            stats.dead += 1
        elif self.split_depth is not None and all(item[0] == "prefix" for item in out[before:]):
            stats.pending.append((before, len(out)))

    def _step(self, pos, depth):
        """Decide the first open dart at or after code position ``pos``, ``depth``
        decisions deep, and go on below each option that the oracle lets pass."""
        b, p, rules, code, regions = self.b, self.p, self.rules, self.code, self.regions
        if depth == self.split_depth:
            return self._report_prefix()
        placed = self.placed
        n_prefix = self.n_prefix
        if placed == p and depth >= n_prefix:
            return self._close_all() if regions else self._emit(tuple(code))
        limit = 4 * placed
        while pos < limit and code[pos] >= 0:
            pos += 1
        if pos == limit:
            if placed == p and not regions:
                self._emit(tuple(code))
            return
        x = b + pos
        ri, reg, others = self._region_of(x)
        entry = reg.entries.get(x)
        if entry is None:
            entry = rules.entry(reg, x)
        spare = p - placed
        bits = self.bits
        want = self.prefix[depth] if depth < n_prefix else None
        counting = self.ranked and (want is None or self.count_before)
        if counting:
            rest = [other.full_shape() for rj, other in enumerate(regions) if rj != ri]
        path, enter = self.path, self._enter
        # glue dart x to an open dart y of its region (a move of the entry), where the oracle lets it pass
        moves = entry.moves
        if others == 1 and not counting:  # the moves whose own mask fits, worked out once per entry and spare
            ks = entry.fits.get(spare)
            if ks is None:
                ks = entry.fits[spare] = [k for k, move in enumerate(moves) if move[2] >> spare & 1]
        else:
            ks = range(len(moves))
        for k in ks:
            y, _, combined = moves[k]
            if want is not None and y != want or not (
                    combined if others == 1 else sumset(others, combined, bits)) >> spare & 1:
                if counting and (want is None or y < want):
                    self.rank += self._full_count(rest + rules.side_shapes(entry, k), spare)
                continue
            new = entry.regions[k]
            if new is None:
                new = rules.side_regions(entry, k)
            code[pos] = y
            if y >= b:
                code[y - b] = x
            regions[ri:ri + 1] = new
            path.append(y)
            enter(pos + 1, depth + 1)
            path.pop()
            regions[ri:ri + len(new)] = [reg]
            code[pos] = -1
            if y >= b:
                code[y - b] = -1
        # or glue it to the first dart v0 of a new patch
        v0 = b + 4 * placed
        if spare > 0 and (want is None or want == v0):
            succ = entry.grown.get(placed)
            if succ is None:
                succ = entry.grown[placed] = rules.grown(entry, v0)
            if (succ.mask if others == 1 else sumset(others, succ.mask, bits)) >> (spare - 1) & 1:
                code[pos] = v0
                code[limit] = x
                regions[ri] = succ
                if spare == 1 and depth + 1 >= n_prefix and self.stats is None and self.split_depth != depth + 1:
                    self._close_all()  # the last patch: what the step below would do first, without the step
                else:
                    self.placed = placed + 1
                    path.append(v0)
                    enter(pos + 1, depth + 1)
                    path.pop()
                    self.placed = placed
                regions[ri] = reg
                code[pos] = -1
                code[limit] = -1
            elif counting:
                self.rank += self._full_count(rest + [succ.full_shape()], spare - 1)


def iter_codes(b: int, p: int, prefix=(), split_depth=None, pattern=None, stats=None):
    """Yield the canonical codes of all PAGs of ``(b, p)`` in increasing order.

    ``prefix``: only the codes whose first decisions (the partner values
    chosen, in order) are these.  ``split_depth``: instead of going deeper,
    yield ``("prefix", decisions)`` at that depth (and ``("code", code)`` for
    codes complete before it), in the same order; see :mod:`pagenum.generators.parallel_listing`.
    ``pattern``: a :class:`~pagenum.model.corner_pattern.CornerPattern` (or its N/C
    string): only the PAGs valid for it (condition (2)), never building another.
    ``stats``: a :class:`~pagenum.generators.search_stats.SearchStats` that gets
    the branches entered and dead (with ``split_depth``, call its ``settle`` once
    the prefixes' shards have run).

    The search itself is a plain recursion collecting into a list; streaming
    comes from running it shard by shard (prefixes ``STREAM_DEPTH`` deep).
    """
    check_cell(b, p)
    yield from CanonicalGrowth(b, p, rules_for(b, p, pattern), stats=stats).stream(tuple(prefix), split_depth)


def iter_ranked_codes(b: int, p: int, pattern, prefix=(), split_depth=None, start=None, stats=None):
    """Yield ``(rank, code)`` for the PAGs of ``(b, p)`` valid for ``pattern``,
    in catalog order; ``rank`` is the 0-based position of ``code`` in the FULL
    cell (its catalog id minus 1), kept by adding up the full completion
    counts of every branch the valid-only search leaves out.  ``prefix``,
    ``split_depth`` as :func:`iter_codes` (a "prefix" item carries the rank of
    its first code as a third entry, ``("code", (rank, code))`` the codes
    finished earlier); ``start``: that rank, if known (else the branches
    before ``prefix`` are counted); ``stats`` as :func:`iter_codes`.  ``pattern``
    None: every PAG of the cell."""
    check_cell(b, p)
    search = CanonicalGrowth(b, p, rules_for(b, p, pattern), True, stats)
    yield from search.stream(tuple(prefix), split_depth, start)


def search_stats(b, p, pattern=None, ranked=False, rules=None):
    """``{"codes", "entered", "dead"}``: the codes G emits on ``(b, p)`` (valid
    ones under ``pattern``) and how many branches it entered, and how many of
    them held no code (one unsplit search; ``rules``: other rules than
    :func:`rules_for`'s, e.g. with a weaker oracle)."""
    stats = SearchStats()
    CanonicalGrowth(b, p, rules or rules_for(b, p, pattern), ranked, stats).run()
    return {"codes": stats.codes, "entered": stats.entered, "dead": stats.dead}


def iter_pags(b: int, p: int, pattern=None):
    """Yield the PAGs of ``(b, p)`` (canonical labelling) in catalog order
    (only those valid for ``pattern``, if given)."""
    for code in iter_codes(b, p, pattern=pattern):
        yield PAG.from_code(b, code)
