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
regions can still be filled with the patches left: exactly decided by the
region filling polynomials for up to ``EXACT`` patches a region, by an Euler
bound beyond.  When no patch is left, the regions are closed at once by their
cached non-crossing matchings.  Proof: ``proofs/generator_g.md``.

With a corner pattern the same search runs under the rules of
:mod:`pagenum.generators.valid`: condition (2) of §3 cuts a gluing the moment
it is made, the oracle knows the pattern, and only valid PAGs come out, in the
same order; :func:`iter_ranked_codes` adds each one's position in the full
cell.  Proof: ``proofs/valid_generation.md``.
"""
from __future__ import annotations

from ..model.cells import check_cell
from ..model.pag import PAG
from .regions import closes, closings, feasible_mask, filling_polynomial, grow, initial_region, shape, split, sumset
from .valid import PatternRules


EXACT = 2  # the oracle is exact for regions that get at most this many patches
PATTERN_EXACT = 1  # ... and knows the corner pattern up to this many (bench/valid_generation.py)
MASK_BITS = 15  # feasibility masks cover 0..MASK_BITS new patches
STREAM_DEPTH = 4  # codes are produced shard by shard, prefixes this deep


def count_filling(b: int, p: int) -> int:
    """Number of PAGs of ``(b, p)`` from G's region filling polynomial: the
    same memoised search as the listing, without emitting the PAGs (about as
    slow as listing on large cells).  Kept as G's own count, for rank/unrank
    and as an independent check of :func:`pagenum.count` (the substitution
    of :mod:`pagenum.theory.counting`)."""
    check_cell(b, p)
    items, gaps = initial_region(b)
    return filling_polynomial(*shape(items, gaps, b), p - 1)[p - 1]


def _rules(b, p, pattern):
    if pattern is None:
        return FullRules(b, p)
    from ..model.corners import CornerPattern

    return PatternRules(b, p, CornerPattern.parse(pattern, b), EXACT, max(p - 1, MASK_BITS), PATTERN_EXACT)


def iter_codes(b: int, p: int, prefix=(), split_depth=None, pattern=None):
    """Yield the canonical codes of all PAGs of ``(b, p)`` in increasing order.

    ``prefix``: only the codes whose first decisions (the partner values
    chosen, in order) are these.  ``split_depth``: instead of going deeper,
    yield ``("prefix", decisions)`` at that depth (and ``("code", code)`` for
    codes complete before it), in the same order; see :mod:`pagenum.generators.shards`.
    ``pattern``: a :class:`~pagenum.model.corners.CornerPattern` (or its N/C
    string): only the PAGs valid for it (condition (2)), never building another.

    The search itself is a plain recursion collecting into a list; streaming
    comes from running it shard by shard (prefixes ``STREAM_DEPTH`` deep).
    """
    check_cell(b, p)
    yield from _stream(b, p, tuple(prefix), split_depth, _rules(b, p, pattern), False)


def iter_ranked_codes(b: int, p: int, pattern, prefix=(), split_depth=None, start=None, stats=None):
    """Yield ``(rank, code)`` for the PAGs of ``(b, p)`` valid for ``pattern``,
    in catalog order; ``rank`` is the 0-based position of ``code`` in the FULL
    cell (its catalog id minus 1), kept by adding up the full completion
    counts of every branch the valid-only search leaves out.  ``prefix``,
    ``split_depth`` as :func:`iter_codes` (a "prefix" item carries the rank of
    its first code as a third entry, ``("code", (rank, code))`` the codes
    finished earlier); ``start``: that rank, if known (else the branches
    before ``prefix`` are counted); ``stats``: a dict that gets the numbers of
    branches ``entered`` and ``dead`` (no code below)."""
    check_cell(b, p)
    rules = _rules(b, p, pattern if pattern is not None else "C" * b)
    yield from _stream(b, p, tuple(prefix), split_depth, rules, True, stats, start)


def _stream(b, p, prefix, split_depth, rules, ranked, stats=None, start=None):
    if split_depth is not None:
        yield from _search(b, p, prefix, split_depth, rules, ranked, start, stats)
        return
    for item in _search(b, p, prefix, len(prefix) + STREAM_DEPTH, rules, ranked, start, stats):
        if item[0] == "code":
            yield item[1]
        else:
            yield from _search(b, p, item[1], None, rules, ranked, item[2] if ranked else None, stats)


def search_stats(b, p, pattern=None, ranked=False):
    """``{"codes", "entered", "dead"}``: the codes G emits on ``(b, p)`` (valid
    ones under ``pattern``) and how many branches it entered, and how many of
    them held no code."""
    stats = {"entered": 0, "dead": 0}
    codes = _search(b, p, (), None, _rules(b, p, pattern), ranked, stats=stats)
    return {"codes": len(codes), **stats}


_REGIONS = {}  # per (b, K, Q): the regions met so far, by their darts and gaps


def region_memo(b: int, p: int):
    """``(Q, region_of)`` for the cell ``(b, p)``: ``region_of(darts, gaps)``
    gives the one region object ``(darts, gaps, feasibility mask, memo)`` per
    distinct region, shared by every search of this ``b`` in this process.

    Masks run to ``MASK_BITS`` patches whatever ``p`` is (only bits ``<= p - 1``
    are ever read), so the regions met, their moves and masks serve every cell
    of this ``b``."""
    Q = max(p - 1, MASK_BITS)
    known = _REGIONS.setdefault((b, EXACT, Q), {})
    if len(known) > 2_000_000:
        known.clear()

    def region_of(items, gaps):
        key = (items, gaps)
        reg = known.get(key)
        if reg is None:
            reg = known[key] = (items, gaps, feasible_mask(items, gaps, b, EXACT, Q), {})
        return reg

    return Q, region_of


def gluing_moves(it, gp, b, Q, region_of):
    """The gluings of the walk's first dart ``it[0]`` that leave fillable
    regions: ``(partner, new regions, their summed feasibility mask)`` in
    increasing partner value (no loop, no odd side, closed sides are faces)."""
    t = (it[0] - b) >> 2
    moves = []
    for y, j in sorted((it[j], j) for j in range(1, len(it), 2)):
        if y >= b and (y - b) >> 2 == t:
            continue  # a loop
        new = []
        combined = 1
        for side_items, side_gaps in split(it, gp, j):
            if side_items is None:
                if not closes(side_gaps):
                    break
            else:
                region = region_of(side_items, side_gaps)
                if not region[2]:
                    break
                combined = sumset(combined, region[2], Q)
                new.append(region)
        else:
            moves.append((y, new, combined))
    return moves


class FullRules:
    """G's own rules (no pattern): plain regions, every gluing, every closing."""

    ranks = False

    def __init__(self, b, p):
        self.b = b
        self.Q, self.region_of = region_memo(b, p)

    def initial(self):
        return self.region_of(*initial_region(self.b))

    def entry(self, reg, x):
        items, gaps = reg[0], reg[1]
        i = items.index(x)
        it, gp = items[i:] + items[:i], gaps[i:] + gaps[:i]
        return it, gp, gluing_moves(it, gp, self.b, self.Q, self.region_of), {}, None, None

    def grown(self, entry, v0):
        return self.region_of(*grow(entry[0], entry[1], (v0 + 3, v0 + 2, v0 + 1)))

    def closing_options(self, reg, every):
        items, gaps, _, memo = reg[:4]
        opts = memo.get(-1)
        if opts is None:
            opts = memo[-1] = [(tuple((items[i], items[j]) for i, j in m), True)
                               for m in closings(*shape(items, gaps, self.b))]
        return opts


def _search(b, p, prefix, split_depth, rules, ranked=False, start=None, stats=None):
    """Run G below ``prefix`` under ``rules``; a list of codes (``(rank, code)``
    when ``ranked``), or of ("prefix"|"code", ...) items when ``split_depth`` is
    given (a "prefix" item carries the rank of its first code when ``ranked``).

    A region is a tuple ``(darts, gaps, feasibility mask, memo, ...)``; one
    object per distinct region (per cell and process), whose memo keeps, per
    first dart, the rotated walk, its gluing moves and its grown successors.
    ``ranked``: ``rank[0]`` is the number of codes of the full cell before the
    next one; a branch not entered adds its full completions (the product of
    the plain filling polynomials of its regions), and ``start`` is the rank
    at ``prefix`` (None: count the branches before the prefix too).
    """
    Q = rules.Q
    out = []
    code = [-1] * (4 * p)
    code[0] = 0
    regions = [rules.initial()]
    if not regions[0][2] >> (p - 1) & 1:
        return out
    npatch = [1]
    path = []
    splitting = split_depth is not None
    n_prefix = len(prefix)
    rank = [start or 0]
    count_before = start is None

    def emit(c):
        if ranked:
            c = (rank[0], c)
            rank[0] += 1
        out.append(("code", c) if splitting else c)

    def close_all():
        """No patch left: every region closes by gluing alone."""
        combos = [((), True)]
        for reg in regions:
            opts = rules.closing_options(reg, ranked)
            combos = [(c + m, ok and w) for c, ok in combos for m, w in opts]
        found = []
        for combo, ok in combos:
            c = code[:]
            for u, v in combo:
                if u >= b:
                    c[u - b] = v
                if v >= b:
                    c[v - b] = u
            found.append((tuple(c), ok))
        found.sort()
        for c, ok in found:
            if ok:
                emit(c)
            else:
                rank[0] += 1

    def descend(pos, depth):
        if stats is None:
            rec(pos, depth)
            return
        before = len(out)
        rec(pos, depth)
        stats["entered"] += 1
        stats["dead"] += len(out) == before

    def rec(pos, depth):
        if depth == split_depth:
            out.append(("prefix", tuple(path), rank[0]) if ranked else ("prefix", tuple(path)))
            if ranked:
                rank[0] += rules.full_count([rules.shape_of(r) for r in regions], p - npatch[0])
            return
        np_ = npatch[0]
        if np_ == p and depth >= n_prefix:
            if regions:
                close_all()
            else:
                emit(tuple(code))
            return
        limit = 4 * np_
        while pos < limit and code[pos] >= 0:
            pos += 1
        if pos == limit:
            if np_ == p and not regions:
                emit(tuple(code))
            return
        x = b + pos
        for ri, reg in enumerate(regions):
            if x in reg[0]:
                break
        memo = reg[3]
        entry = memo.get(x)
        if entry is None:
            entry = memo[x] = rules.entry(reg, x)
        moves, grown, sides = entry[2], entry[3], entry[4]
        spare = p - np_
        others = 1
        for rj, other in enumerate(regions):
            if rj != ri:
                others = sumset(others, other[2], Q)
        want = prefix[depth] if depth < n_prefix else None
        counting = ranked and (want is None or count_before)
        if counting:
            rest = [rules.shape_of(other) for rj, other in enumerate(regions) if rj != ri]
        for k, (y, new, combined) in enumerate(moves):
            if want is not None and y != want or not sumset(others, combined, Q) >> spare & 1:
                if counting and (want is None or y < want):
                    rank[0] += rules.full_count(rest + sides[k], spare)
                continue
            code[pos] = y
            if y >= b:
                code[y - b] = x
            regions[ri:ri + 1] = new
            path.append(y)
            descend(pos + 1, depth + 1)
            path.pop()
            regions[ri:ri + len(new)] = [reg]
            code[pos] = -1
            if y >= b:
                code[y - b] = -1
        v0 = b + 4 * np_
        if spare > 0 and (want is None or want == v0):
            succ = grown.get(np_)
            if succ is None:
                succ = grown[np_] = rules.grown(entry, v0)
            if sumset(others, succ[2], Q) >> (spare - 1) & 1:
                code[pos] = v0
                code[4 * np_] = x
                regions[ri] = succ
                npatch[0] = np_ + 1
                path.append(v0)
                descend(pos + 1, depth + 1)
                path.pop()
                npatch[0] = np_
                regions[ri] = reg
                code[pos] = -1
                code[4 * np_] = -1
            elif counting:
                rank[0] += rules.full_count(rest + [rules.shape_of(succ)], spare - 1)

    rec(1, 0)
    return out


def iter_pags(b: int, p: int, pattern=None):
    """Yield the PAGs of ``(b, p)`` (canonical labelling) in catalog order
    (only those valid for ``pattern``, if given)."""
    for code in iter_codes(b, p, pattern=pattern):
        yield PAG.from_code(b, code)
