"""Spanning trees of the inner multigraph of a PAG (Kirchhoff's matrix-tree theorem).

The *inner multigraph* of a PAG has the ``p`` patches as vertices and one edge
per pair of glued patch sides (parallel edges kept, Fig. 3; a PAG has no
loops, G3).  Generator T (App. A.2, :mod:`pagenum.generators.tree_gluing`) produces a PAG once
per spanning tree of this multigraph (``proofs/appendix_a_completeness.md``),
so :func:`spanning_tree_count` is the multiplicity of a PAG in T's raw output.

The count is the determinant of the Laplacian with one row and column removed,
computed exactly over the integers by fraction-free (Bareiss) elimination.
Reads only ``b, p, nbr, mate``; shares no code with the generators.
"""
from __future__ import annotations


def inner_edges(pag):
    """The edges of the inner multigraph as pairs ``(j, q)`` of 0-based patch
    indices, each edge once (listed from its smaller dart ``(patch, side)``)."""
    b = pag.b
    out = []
    for j, row in enumerate(pag.nbr):
        for s, v in enumerate(row):
            if v > b:
                q, m = v - b - 1, pag.mate[j][s]
                if (j, s) < (q, m):
                    out.append((j, q))
    return out


def laplacian(pag):
    """The ``p x p`` Laplacian (degree minus adjacency, parallel edges
    counted, loops ignored) of the inner multigraph, as lists of ints."""
    p = pag.p
    lap = [[0] * p for _ in range(p)]
    for j, q in inner_edges(pag):
        if j == q:
            continue  # a loop is in no spanning tree
        lap[j][j] += 1
        lap[q][q] += 1
        lap[j][q] -= 1
        lap[q][j] -= 1
    return lap


def integer_determinant(matrix):
    """Exact determinant of a square integer matrix (Bareiss elimination:
    every intermediate entry is an integer minor, every division is exact)."""
    a = [list(map(int, row)) for row in matrix]
    n = len(a)
    if any(len(row) != n for row in a):
        raise ValueError("the matrix is not square")
    sign, prev = 1, 1
    for c in range(n):
        if a[c][c] == 0:
            r = next((r for r in range(c + 1, n) if a[r][c] != 0), None)
            if r is None:
                return 0
            a[c], a[r] = a[r], a[c]
            sign = -sign
        for r in range(c + 1, n):
            for k in range(c + 1, n):
                a[r][k] = (a[r][k] * a[c][c] - a[r][c] * a[c][k]) // prev
            a[r][c] = 0
        prev = a[c][c]
    return sign * (a[n - 1][n - 1] if n else 1)


def spanning_tree_count(pag) -> int:
    """Number of spanning trees of the inner multigraph of ``pag`` (Kirchhoff:
    any cofactor of the Laplacian; here the one without patch ``b+1``)."""
    lap = laplacian(pag)
    return integer_determinant([row[1:] for row in lap[1:]])
