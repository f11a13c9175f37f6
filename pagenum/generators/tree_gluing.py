"""Generator T: the paper's own enumeration by ternary trees (App. A.2).

Independent of generator G (shares only :mod:`pagenum.model.pag` and
:mod:`pagenum.model.canonical`).  Counter-clockwise convention of :mod:`pagenum.model.pag`:

* boundary vertices ``1..b``; vertices ``1..b-1`` get one *boundary leaf*
  each (their spoke); a complete ternary tree with ``p`` nodes hangs at
  vertex ``b``: its root is ``I(b)``, entered by its dart facing ``b``;
* a node's darts are ``(parent, c1, c2, c3)`` counter-clockwise, written to
  the sides S, E, N, W; nodes are patches ``b+1+u`` in preorder ``u``;
* the ``2p + 1`` tree leaves are numbered in planar order: depth first,
  slots ``c1, c2, c3`` (so leaf numbers run the same way round as ``1..b-1``);
* step 1: boundary leaf ``i`` is glued to tree leaf ``f_i``, ``f_1 < ... <
  f_{b-1}``, ``f_1`` and all differences odd; step 2: each gap is paired by
  a non-crossing perfect matching, a pair being an inner edge; step 3 (the
  contraction) is implicit because leaves are half-edges.

Steps 1 and 2 run fused as one left-to-right scan of the leaves with a stack
(:mod:`pagenum.generators.matchings`): a leaf is a spoke (stack empty), opens a chord or
closes the top chord.  A closing chord ``(x, y)`` is rejected at once if

* ``x``, ``y`` belong to the same node: a loop (G3), which always bounds a
  face of degree 1;
* ``y = x + 1`` and their nodes are parent and child: the chord and the tree
  edge bound a biangle (G3);
* the chord just closed is ``(x + 1, y - 1)`` and ``x, x + 1`` as well as
  ``y - 1, y`` belong to one node each: the two chords bound a biangle.

These are all faces of degree <= 2: the face inside chord ``(x, y)`` has
degree 1 + (chords directly inside) + (tree edges on the contour between
them), and every face touching a spoke has a boundary edge and two spokes
(the root's edge to ``b`` counts as one).
Every candidate left is a PAG with a marked spanning tree of its inner
multigraph, and every such pair arises once, so a PAG is produced as often
as its inner multigraph has spanning trees.

Modes of :func:`iter_pags_tree`: ``"raw"`` (every candidate), ``"dedup"``
(each PAG once, in order of first appearance; a set of canonical codes, as
in the paper) and ``"canonical-tree"`` (a candidate is kept only if its tree
is the breadth-first spanning tree from ``I(b)``, scanning each patch's
darts counter-clockwise from its entry dart, the root entered from ``b``;
on the tree's own breadth-first order this is a test on each chord: each
end's node must be discovered before the other end's dart is read, see
:func:`_tree_info`).
"""
from __future__ import annotations

from collections import Counter
from math import comb, factorial

from ..errors import PagError
from ..model.canonical import canonical_code
from ..model.cells import check_cell
from ..model.pag import PAG
from .matchings import count_gapped, count_matchings, count_scans, count_separators
from .ternary_trees import count_ternary_trees, iter_ternary_trees, parse

MODES = ("dedup", "raw", "canonical-tree")


class _Lite:
    """The attributes :func:`canonical_code` reads, without PAG's checks."""

    __slots__ = ("b", "p", "I", "nbr", "mate")

    def __init__(self, b, p, I, nbr, mate):
        self.b, self.p, self.I, self.nbr, self.mate = b, p, I, nbr, mate


def _tree_info(word):
    """Per-tree data: ``parent, pslot, child`` (:func:`pagenum.generators.ternary_trees.parse`),
    leaf ``owner`` and ``slot`` in planar order, ``adj[x]`` (the nodes of
    leaves ``x`` and ``x + 1`` are parent and child), and for the canonical
    test ``scan[x]`` (when breadth-first search reads leaf ``x``'s dart) and
    ``disc[u]`` (when it discovers node ``u``; ``-1`` for the root)."""
    parent, pslot, child = parse(word)
    owner, slot = [], []
    stack = [(0, 1)]
    while stack:
        u, s = stack.pop()
        if s > 3:
            continue
        stack.append((u, s + 1))
        c = child[u][s - 1]
        if c is None:
            owner.append(u)
            slot.append(s)
        else:
            stack.append((c, 1))
    adj = [parent[owner[x]] == owner[x + 1] or parent[owner[x + 1]] == owner[x] for x in range(len(owner) - 1)]
    order, rank = [0], {0: 0}
    for u in order:
        for c in child[u]:
            if c is not None:
                rank[c] = len(order)
                order.append(c)
    disc = [-1] + [4 * rank[parent[u]] + pslot[u] for u in range(1, len(parent))]
    scan = [4 * rank[owner[x]] + slot[x] for x in range(len(owner))]
    return parent, pslot, child, owner, slot, adj, disc, scan


def _scan(b, info, canonical, tally):
    """The gluings of every candidate of one tree that survives the
    rejections, as tuples ``glue``: ``glue[x] = y >= 0`` pairs leaves ``x``
    and ``y``; ``glue[x] = -k`` glues leaf ``x`` to boundary vertex ``k``.
    ``tally`` (a Counter or None) gets the number of complete candidates
    cut off, per reason."""
    owner, adj, disc, scan = info[3], info[5], info[6], info[7]
    L = len(owner)
    k = b - 1
    half = (L - k) // 2
    glue = [0] * L
    stack = []
    out = []

    def cut(reason, i, s):
        if tally is not None:
            tally[reason] += count_scans(L - 1 - i, len(stack) - 1, k - s)

    def rec(i, s, opens):
        if not stack:
            if opens == half:  # only spokes are left
                for j in range(i, L):
                    glue[j] = -(s + 1 + j - i)
                out.append(tuple(glue))
                return
            if s < k:
                glue[i] = -(s + 1)
                rec(i + 1, s + 1, opens)
        else:
            x = stack[-1]
            ox, oi = owner[x], owner[i]
            if ox == oi:
                cut("loop", i, s)
            elif x == i - 1 and adj[x]:
                cut("biangle", i, s)
            elif x < i - 1 and glue[i - 1] == x + 1 and owner[x + 1] == ox and owner[i - 1] == oi:
                cut("biangle", i, s)
            elif canonical and (disc[oi] > scan[x] or disc[ox] > scan[i]):
                cut("not canonical", i, s)
            else:
                stack.pop()
                glue[x], glue[i] = i, x
                if i + 1 == L:
                    out.append(tuple(glue))
                else:
                    rec(i + 1, s, opens)
                stack.append(x)
        if opens < half:
            stack.append(i)
            rec(i + 1, s, opens + 1)
            stack.pop()

    rec(0, 0, 0)
    return out


def _assemble(b, info, glue):
    """``(I, nbr, mate)`` of a candidate (patch ``b+1+u`` is node ``u``)."""
    parent, pslot, child, owner, slot = info[:5]
    p = len(parent)
    I = [0] * b
    I[b - 1] = b + 1
    nbr = [[0, 0, 0, 0] for _ in range(p)]
    mate = [[-1, -1, -1, -1] for _ in range(p)]
    nbr[0][0] = b
    for u in range(1, p):
        nbr[u][0], mate[u][0] = b + 1 + parent[u], pslot[u]
        nbr[parent[u]][pslot[u]], mate[parent[u]][pslot[u]] = b + 1 + u, 0
    for x, g in enumerate(glue):
        u, s = owner[x], slot[x]
        if g < 0:
            nbr[u][s] = -g
            I[-g - 1] = b + 1 + u
        else:
            nbr[u][s], mate[u][s] = b + 1 + owner[g], slot[g]
    return tuple(I), tuple(map(tuple, nbr)), tuple(map(tuple, mate))


def iter_candidates(b: int, p: int, mode: str = "raw", tally=None):
    """Yield ``(tree index, I, nbr, mate)`` of every candidate that survives
    the rejections (and, in mode "canonical-tree", the canonical test); the
    tree index counts :func:`pagenum.generators.ternary_trees.iter_ternary_trees`.  ``tally``
    (a Counter) gets the complete candidates cut off, per first reason."""
    check_cell(b, p)
    if mode not in MODES:
        raise PagError(f"mode must be one of {MODES}, got {mode!r}")
    if b - 1 > 2 * p + 1:
        return
    canonical = mode == "canonical-tree"
    for t, word in enumerate(iter_ternary_trees(p)):
        info = _tree_info(word)
        for glue in _scan(b, info, canonical, tally):
            yield (t,) + _assemble(b, info, glue)


def iter_codes_tree(b: int, p: int, mode: str = "dedup"):
    """Canonical codes of the candidates of :func:`iter_pags_tree` (same
    order and multiplicity), without building :class:`PAG` objects."""
    seen = set()
    for _, I, nbr, mate in iter_candidates(b, p, mode):
        code = canonical_code(_Lite(b, p, I, nbr, mate))
        if mode == "dedup":
            if code in seen:
                continue
            seen.add(code)
        yield code


def iter_pags_tree(b: int, p: int, mode: str = "dedup"):
    """PAGs of ``(b, p)`` by App. A.2 (see the module docstring for
    ``mode``: ``"dedup"``, ``"raw"``, ``"canonical-tree"``)."""
    seen = set()
    for _, I, nbr, mate in iter_candidates(b, p, mode):
        if mode == "dedup":
            code = canonical_code(_Lite(b, p, I, nbr, mate))
            if code in seen:
                continue
            seen.add(code)
        yield PAG(b, p, I, nbr, mate)


def count_tree(b: int, p: int, mode: str = "dedup") -> int:
    """Number of distinct PAGs of ``(b, p)`` found by T (``mode`` "dedup",
    a table of codes, or "canonical-tree", no table)."""
    if mode == "raw":
        raise PagError("count_tree counts distinct PAGs: use mode 'dedup' or 'canonical-tree'")
    if mode == "canonical-tree":
        return sum(1 for _ in iter_candidates(b, p, mode))
    return sum(1 for _ in iter_codes_tree(b, p, mode))


def _connected(b, p, nbr):
    seen, todo = {0}, [0]
    while todo:
        u = todo.pop()
        for v in nbr[u]:
            if v > b and v - b - 1 not in seen:
                seen.add(v - b - 1)
                todo.append(v - b - 1)
    return len(seen) == p


def paper_bounds(b: int, p: int) -> dict:
    """App. A.2 bounds: step-1 sequences ``C(2p+1, b-1)``, step-2 pairings
    ``M!/(2^{M/2}(M/2)!)`` with ``M = 2p - b + 2``, duplicates
    ``C(p-1+M/2, M/2)``; ``None`` where ``M < 0``."""
    M = 2 * p - b + 2
    if M < 0:
        return {"M": M, "sequences": comb(2 * p + 1, b - 1), "pairings": None, "duplicates": None}
    h = M // 2
    return {
        "M": M,
        "sequences": comb(2 * p + 1, b - 1),
        "pairings": factorial(M) // (2 ** h * factorial(h)),
        "duplicates": comb(p - 1 + h, h),
    }


def tree_stats(b: int, p: int) -> dict:
    """Statistics of T on ``(b, p)`` (raw mode): trees, step-1 sequences
    (per tree and total), candidates (tree, sequence, matchings), rejected
    candidates by first reason in left-to-right order (loop, biangle,
    disconnected), raw outputs, distinct PAGs, ``multiplicity`` (code ->
    raw count), the most repeats within one tree, and the paper's bounds
    with the observed maxima beside them."""
    check_cell(b, p)
    L, k = 2 * p + 1, b - 1
    trees = count_ternary_trees(p)
    per_tree = count_separators(L, k)
    tally = Counter()
    mult = Counter()
    disconnected = 0
    within = 0
    last_tree, codes_of_tree = None, Counter()
    for t, I, nbr, mate in iter_candidates(b, p, "raw", tally):
        if not _connected(b, p, nbr):
            disconnected += 1
            continue
        code = canonical_code(_Lite(b, p, I, nbr, mate))
        mult[code] += 1
        if t != last_tree:
            last_tree, codes_of_tree = t, Counter()
        codes_of_tree[code] += 1
        within = max(within, codes_of_tree[code])
    raw = sum(mult.values())
    bounds = paper_bounds(b, p)
    M = bounds["M"]
    max_pairings = 0
    if M >= 0:
        # most step-2 pairings of one sequence: all pairs in one gap

        max_pairings = count_matchings(M)
    return {
        "b": b, "p": p, "trees": trees,
        "sequences_per_tree": per_tree, "sequences": trees * per_tree,
        "candidates": trees * count_gapped(L, k),
        "rejected_loop": tally["loop"], "rejected_biangle": tally["biangle"],
        "rejected_disconnected": disconnected,
        "raw": raw, "distinct": len(mult), "multiplicity": dict(mult),
        "max_multiplicity": max(mult.values(), default=0),
        "max_repeats_within_tree": within,
        "max_pairings_per_sequence": max_pairings,
        "bounds": bounds,
    }
