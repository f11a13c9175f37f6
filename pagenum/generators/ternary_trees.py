"""Complete ternary trees, the skeletons of the paper's enumeration (App. A.2).

A complete ternary tree with ``p`` internal nodes has three ordered child
slots per node, each holding a node or a leaf, hence ``2p + 1`` leaves.

Representation: the *slot word*, a tuple of ``3p`` bits read depth-first from
the root: for each node its three slots in order, ``1`` for a node (whose own
three slots follow at once) and ``0`` for a leaf.  The root itself is implied.
:func:`parse` turns a word into parent/child arrays.

Counting (App. A.2): the closed form ``C(3p, p) / (2p + 1)`` and the recursion
``t_p = sum_{i+j+k=p-1} t_i t_j t_k`` with ``t_0 = 1`` (:func:`count_by_recursion`).
:func:`paper_recursion` is the recursion exactly as printed in the paper, with
the ``t_0`` terms absent, kept to check that it gives the
paper's own numbers ``1, 3, 12, 55, 273`` (it does).
"""
from __future__ import annotations

from functools import lru_cache
from math import comb


def count_ternary_trees(p: int) -> int:
    """Number of complete ternary trees with ``p`` nodes: ``C(3p, p)/(2p+1)``."""
    if p < 0:
        raise ValueError(f"p = {p} < 0")
    return comb(3 * p, p) // (2 * p + 1)


@lru_cache(maxsize=None)
def count_by_recursion(p: int) -> int:
    """``t_0 = 1``, ``t_p = sum_{i+j+k=p-1, i,j,k>=0} t_i t_j t_k``: the three
    subtrees of the root hold ``p - 1`` nodes in all."""
    if p == 0:
        return 1
    return sum(
        count_by_recursion(i) * count_by_recursion(j) * count_by_recursion(p - 1 - i - j)
        for i in range(p)
        for j in range(p - i)
    )


@lru_cache(maxsize=None)
def paper_recursion(p: int) -> int:
    """The recursion of App. A.2 as printed:
    ``t_1 = 1``, ``t_p = sum_{i+j+k=p-1} t_i t_j t_k + 3 sum_{i+j=p-1} t_i t_j
    + 3 t_{p-1}`` with all indices ``>= 1`` (no ``t_0`` terms).

    It is right: for ``p >= 2`` the ``t_0 = 1`` recursion splits by the
    number of empty subtrees into none (the triple sum), one (3 positions,
    the double sum) and two (3 positions, ``t_{p-1}``); three empty subtrees
    need ``p = 1``, the printed start value.  So it gives the printed
    1, 3, 12, 55, 273 and then 1428, 7752, 43263 (tests: equal to the
    closed form up to p = 10).
    """
    if p < 1:
        raise ValueError(f"the printed recursion starts at t_1, got p = {p}")
    if p == 1:
        return 1
    n = p - 1
    t = paper_recursion
    triple = sum(t(i) * t(j) * t(n - i - j) for i in range(1, n) for j in range(1, n - i) if n - i - j >= 1)
    double = sum(t(i) * t(n - i) for i in range(1, n))
    return triple + 3 * double + 3 * t(n)


@lru_cache(maxsize=None)
def _words(p: int) -> tuple:
    """Slot words of all subtrees with ``p`` nodes *in a slot*: ``(0,)`` is
    the leaf, a node is ``(1,)`` followed by its three slots."""
    if p == 0:
        return ((0,),)
    return tuple((1,) + word for word in _root_words(p))


@lru_cache(maxsize=None)
def _root_words(p: int) -> tuple:
    """Slot words (without the root's own bit) of all trees with ``p`` nodes,
    in the order: sizes ``(i, j, k)`` of the three subtrees lexicographic,
    then the subtrees' own orders."""
    n = p - 1
    out = []
    for i in range(n + 1):
        for j in range(n - i + 1):
            k = n - i - j
            for a in _words(i):
                for bb in _words(j):
                    for c in _words(k):
                        out.append(a + bb + c)
    return tuple(out)


def iter_ternary_trees(p: int):
    """Yield the slot words (tuples of ``3p`` bits) of all complete ternary
    trees with ``p >= 1`` nodes, each once."""
    if p < 1:
        raise ValueError(f"a tree hung at boundary vertex b needs p >= 1 nodes, got {p}")
    yield from _root_words(p)


def parse(word):
    """Arrays of a slot word: ``parent[u]`` (``-1`` at the root, node 0),
    ``pslot[u]`` (slot ``1..3`` of ``parent[u]`` holding ``u``) and
    ``child[u]`` = three entries, a node index or ``None`` for a leaf.
    Nodes are numbered in depth-first (preorder) order."""
    parent, pslot, child = [-1], [0], [[None, None, None]]
    stack = [[0, 0]]  # node, next slot
    for bit in word:
        while stack and stack[-1][1] == 3:
            stack.pop()
        if not stack:
            raise ValueError(f"slot word {word} is too long")
        top = stack[-1]
        u, s = top
        top[1] += 1
        if bit:
            v = len(parent)
            parent.append(u)
            pslot.append(s + 1)
            child.append([None, None, None])
            child[u][s] = v
            stack.append([v, 0])
    if any(top[1] < 3 for top in stack):
        raise ValueError(f"slot word {word} is too short")
    return parent, pslot, child
