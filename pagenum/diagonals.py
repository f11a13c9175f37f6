"""Closed forms along the diagonals ``i = p - b/2 + 1`` (issue 3, statement 8).

Write ``b = 2n``, so a PAG of the diagonal ``i`` has ``p = n - 1 + i`` patches
and ``i`` interior layout vertices.  With ``X(n) = C(3n-3, n-2)``:

====  ==========================================  =========
 i    number of PAGs of ``(2n, n - 1 + i)``       status
====  ==========================================  =========
 0    ``C(3n-3, n-1) / (2n-1)`` (Fuss-Catalan)    proved
 1    ``(n-2)/n * X(n)``  (``= 2 C(3n-3, n-3)``)  proved
 2    ``(n-2)/2 * X(n)``  (``= n C(3n-3, n-3)``)  proved
 3    ``(n-2)(n+3)/6 * X(n)``                     proved (four kernels)
 4    ``(n+2)(n^2+5n-8)/24 * X(n)``               computer-assisted proof
 5    ``(n^4+16n^3+71n^2+116n-180)/120 * X(n)``   computer-assisted proof
====  ==========================================  =========

for every ``n >= 2`` (``n = 1``, ``b = 2``, gives 0 for ``i = 1..5``).  Proof:
``proofs/diagonals.md``.  The method, implemented here independently of
generator G:

1. **Bridge decomposition.**  The bridges of the inner graph cut a PAG into
   *cores* (2-edge-connected pieces, or single patches) carrying ``2k``
   *stubs* (spokes or bridge ends).  With ``c(k, j)`` the number of cores with
   ``2k`` stubs and ``j`` bounded faces, rooted at a stub, the generating
   function ``B(t, u) = 1 + B * C(t B^2)``, ``C(s) = sum c(k,j) u^j s^(k-1)``,
   has ``[t^(n-1) u^i] B`` = number of PAGs of ``(2n, n-1+i)``
   (:func:`independent_counts`), and by Lagrange inversion
   ``= [s^(n-1) u^i] (1 - C(s))^-(2n-1) / (2n-1)`` (:func:`derived_ratio`).
2. **Cores by kernels.**  ``j = 0``: one patch (``c(2,0) = 1``); ``j = 1``: a
   cycle (``c(k,1) = 2``, ``k >= 3``); ``j >= 2``: suppressing the degree-2
   patches leaves a plane *kernel* with degrees 3 and 4 and
   ``V3 + 2 V4 = 2j - 2``.  :func:`rooted_kernel_maps` lists every rooted plane
   map of that kind (canonical construction, all genera, then Euler's
   formula); :func:`kernel_series` counts the ways to subdivide its outer
   edges, which gives ``Omega_j(s) = sum_k c(k,j) s^k / k`` as an exact
   rational function (:func:`omega_terms`).

:func:`diagonal_rows` puts the closed forms beside the counts of generator G
(listing every PAG) and of the core decomposition; :func:`write_diagonal_table`
writes ``tables/diagonals.{md,csv}`` (``pagenum diagonals``).
"""
from __future__ import annotations

import os
from fractions import Fraction
from math import comb

from .catalog import atomic_output, csv_text
from .kernels import (  # re-exported: the independent count lives there
    I_PROVED, core_count, core_series_symbolic, derived_ratio, independent_counts, inner_bridges,
    kernel_census, kernel_series, map_faces, omega_terms, rooted_kernel_maps, stated_ratio,
)

DEFAULT_N_MAX = 8  # b = 16: listing i <= 3 with G takes about 20 s on one core
DEFAULT_N_EXT = 30  # core decomposition and closed forms only, beyond n_max
LIST_LIMIT = 300_000  # the table lists the cells of i = 4, 5 with G up to this size
SHARD_FROM = 100_000  # cells with fewer PAGs are listed in-process even when workers > 1

# R_i(n), the count divided by C(3n-3, n-2), as exact fractions
_RATIO = {
    0: lambda n: Fraction(1, n - 1),
    1: lambda n: Fraction(n - 2, n),
    2: lambda n: Fraction(n - 2, 2),
    3: lambda n: Fraction((n - 2) * (n + 3), 6),
    4: lambda n: Fraction((n + 2) * (n * n + 5 * n - 8), 24),
    5: lambda n: Fraction(n ** 4 + 16 * n ** 3 + 71 * n ** 2 + 116 * n - 180, 120),
}

FORMULAS = {
    0: "C(3n-3, n-1)/(2n-1)  (Fuss-Catalan, = C(3n-3, n-2)/(n-1))",
    1: "(n-2)/n * C(3n-3, n-2)  (= 2 C(3n-3, n-3))",
    2: "(n-2)/2 * C(3n-3, n-2)  (= n C(3n-3, n-3))",
    3: "(n-2)(n+3)/6 * C(3n-3, n-2)",
    4: "(n+2)(n^2+5n-8)/24 * C(3n-3, n-2)",
    5: "(n^4+16n^3+71n^2+116n-180)/120 * C(3n-3, n-2)",
}


def diagonal_cell(i: int, n: int):
    """The cell ``(b, p)`` of diagonal ``i`` with ``b = 2n``."""
    return 2 * n, n - 1 + i


def fuss_catalan(p: int) -> int:
    """Ternary trees with ``p`` nodes: ``C(3p, p) / (2p + 1)``."""
    return comb(3 * p, p) // (2 * p + 1)


def _binom(a, k):
    return comb(a, k) if 0 <= k <= a else 0


def closed_form(i: int, n: int) -> int:
    """The closed form of diagonal ``i`` at ``b = 2n`` (``0 <= i <= 5``, ``n >= 1``,
    and ``n >= 2`` for ``i = 0`` where ``p = n - 1`` must be positive)."""
    if i not in _RATIO:
        raise ValueError(f"i = {i}: closed forms are known for i = 0..{I_PROVED} only")
    if n < 1 or (i == 0 and n < 2):
        raise ValueError(f"n = {n}: the cell (2n, n-1+i) needs b >= 2 and p >= 1")
    if i == 0:
        return fuss_catalan(n - 1)
    x = _binom(3 * n - 3, n - 2)
    if x == 0:
        return 0
    value = _RATIO[i](n) * x
    if value.denominator != 1:
        raise ArithmeticError(f"closed form of diagonal {i} not an integer at n = {n}: {value}")
    return int(value)


# ---------------------------------------------------------------------------
# Table
# ---------------------------------------------------------------------------

COLUMNS = ["i", "n", "b", "p", "closed_form", "generator_G", "cores", "agree"]


def enumerated_count(b: int, p: int, workers: int = 1, progress=None) -> int:
    """Number of PAGs of ``(b, p)`` by listing them all with generator G."""
    from .shards import iter_codes_sharded

    return sum(1 for _ in iter_codes_sharded(b, p, workers, progress=progress))


def _cells(n_lo, n_hi, i_max, i_min=0):
    return [(i, n) for i in range(i_min, i_max + 1) for n in range(n_lo, n_hi + 1) if (i, n) != (0, 1)]


def diagonal_rows(n_max: int = DEFAULT_N_MAX, i_max: int = 3, *, i_min: int = 0, list_limit=None,
                  workers: int = 1, progress=None, independent=None):
    """One row per diagonal ``i_min <= i <= i_max`` and ``n = 1..n_max``
    (``n >= 2`` for ``i = 0``): the closed form, the count of generator G
    (every PAG listed; left empty where the closed form exceeds ``list_limit``),
    the count of the core decomposition, and whether they agree.
    ``progress(k)`` is called with the number of PAGs listed since its last call."""
    if n_max < 2:
        raise ValueError("n_max must be at least 2 (b = 4)")
    if not 0 <= i_min <= i_max <= I_PROVED:
        raise ValueError(f"need 0 <= i_min <= i_max <= {I_PROVED}")
    indep = independent if independent is not None else independent_counts(n_max, i_max)
    rows = []
    for i, n in _cells(1, n_max, i_max, i_min):
        b, p = diagonal_cell(i, n)
        closed = closed_form(i, n)
        listed = ""
        if list_limit is None or closed <= list_limit:
            # a process pool only pays off for big cells
            listed = enumerated_count(b, p, workers if closed >= SHARD_FROM else 1, progress)
        values = {closed, indep[(i, n)]} | ({listed} if listed != "" else set())
        rows.append({"i": i, "n": n, "b": b, "p": p, "closed_form": closed, "generator_G": listed,
                     "cores": indep[(i, n)], "agree": "yes" if len(values) == 1 else "NO"})
    return rows


def extension_rows(n_lo: int, n_hi: int, i_max: int = I_PROVED, independent=None):
    """Rows beyond the reach of listing: closed form beside the core count."""
    indep = independent if independent is not None else independent_counts(n_hi, i_max)
    rows = []
    for i, n in _cells(n_lo, n_hi, i_max):
        b, p = diagonal_cell(i, n)
        closed = closed_form(i, n)
        rows.append({"i": i, "n": n, "b": b, "p": p, "closed_form": closed, "generator_G": "",
                     "cores": indep[(i, n)], "agree": "yes" if closed == indep[(i, n)] else "NO"})
    return rows


def _csv(rows):
    return csv_text(rows, COLUMNS)


def _markdown(rows, ext, command, n_max, i_max, n_top):
    bad = [r for r in rows + ext if r["agree"] != "yes"]
    out = ["# Closed forms along the diagonals i = p - b/2 + 1", "",
           f"Generated by `{command}`; do not edit by hand. Proofs: `proofs/diagonals.md`.", "",
           "b = 2n boundary segments, p = n - 1 + i patches, i interior layout vertices (each of valence >= 3).",
           "*G*: generator G, every PAG listed and counted. *cores*: the bridge decomposition of the inner "
           "graph into cores, counted through their kernels (`pagenum.diagonals`, shares nothing with G).", "",
           "| i | closed form, for n >= 2 |", "|---|---|"]
    for i in range(I_PROVED + 1):
        out.append(f"| {i} | {FORMULAS[i]} |")
    out += ["", f"## Listed with generator G (n <= {n_max})", "",
            f"Every cell with i <= {i_max} is listed; for larger i only the cells listed in reasonable time "
            "(G is `-` elsewhere).", ""]
    for i in sorted({r["i"] for r in rows}):
        out += [f"### i = {i}", "", "| n | b | p | closed form | G | cores | agree |", "|---|---|---|---|---|---|---|"]
        for r in rows:
            if r["i"] == i:
                listed = r["generator_G"] if r["generator_G"] != "" else "-"
                out.append(f"| {r['n']} | {r['b']} | {r['p']} | {r['closed_form']} | {listed} | "
                           f"{r['cores']} | {r['agree']} |")
        out.append("")
    if ext:
        out += [f"## Core decomposition against the closed forms (n = 1..{n_top}, i <= {I_PROVED})", "",
                "Each entry is the common value of both; a disagreement would read `cores != closed form`.", "",
                "| n | b | " + " | ".join(f"i = {i}" for i in range(I_PROVED + 1)) + " |",
                "|---|---|" + "---|" * (I_PROVED + 1)]
        by = {(r["i"], r["n"]): r for r in ext}
        for n in range(1, n_top + 1):
            cells = []
            for i in range(I_PROVED + 1):
                r = by.get((i, n))
                if r is None:
                    cells.append("-")
                elif r["agree"] == "yes":
                    cells.append(str(r["cores"]))
                else:
                    cells.append(f"{r['cores']} != {r['closed_form']}")
            out.append(f"| {n} | {2 * n} | " + " | ".join(cells) + " |")
        out.append("")
    n_listed = sum(1 for r in rows if r["generator_G"] != "")
    out.append(f"Cells compared: {n_listed} listed with G, {len(ext)} by the core decomposition; "
               f"disagreements: {len(bad)}.")
    out.append("")
    return "\n".join(out)


def write_diagonal_table(out_dir="tables", n_max: int = DEFAULT_N_MAX, *, i_max: int = 3,
                         n_ext: int = DEFAULT_N_EXT, workers: int = 1, quiet: bool = False, command=None,
                         list_limit: int = LIST_LIMIT):
    """Write ``diagonals.md`` and ``diagonals.csv`` into ``out_dir`` (atomically).

    Generator G lists the cells ``n <= n_max``, ``i <= i_max``, and those of
    ``i_max < i <= 5`` with at most ``list_limit`` PAGs; the core
    decomposition is compared with the closed forms for ``i <= 5`` and
    ``n <= max(n_max, n_ext)``.  A tqdm bar counts the PAGs listed (``quiet``
    turns it off).  Returns the paths written, ``(md_path, csv_path)``.
    """
    from tqdm import tqdm

    if command is None:
        command = f"pagenum diagonals --n-max {n_max}"
    n_top = max(n_max, n_ext)
    indep = independent_counts(n_top, I_PROVED)
    more = [(i, n) for i, n in _cells(1, n_max, I_PROVED, i_max + 1) if closed_form(i, n) <= list_limit]
    expected = sum(closed_form(i, n) for i, n in _cells(1, n_max, i_max) + more)
    with tqdm(total=expected, desc=f"diagonals (G, n <= {n_max})", unit=" PAG", disable=quiet, leave=False,
              mininterval=0.5) as bar:
        rows = diagonal_rows(n_max, i_max, workers=workers, progress=bar.update, independent=indep)
        if i_max < I_PROVED:
            rows += diagonal_rows(n_max, I_PROVED, i_min=i_max + 1, list_limit=list_limit, workers=workers,
                                  progress=bar.update, independent=indep)
    ext = extension_rows(1, n_top, I_PROVED, indep)
    os.makedirs(out_dir, exist_ok=True)
    md = _markdown(rows, ext, command, n_max, i_max, n_top)
    listed = {(r["i"], r["n"]) for r in rows}
    csv_rows = sorted(rows + [r for r in ext if (r["i"], r["n"]) not in listed], key=lambda r: (r["i"], r["n"]))
    md_path = os.path.join(out_dir, "diagonals.md")
    csv_path = os.path.join(out_dir, "diagonals.csv")
    with atomic_output(csv_path) as fh:
        fh.write(_csv(csv_rows))
    with atomic_output(md_path) as fh:
        fh.write(md)
    return md_path, csv_path


__all__ = [
    "COLUMNS",
    "DEFAULT_N_EXT",
    "DEFAULT_N_MAX",
    "FORMULAS",
    "I_PROVED",
    "LIST_LIMIT",
    "SHARD_FROM",
    "closed_form",
    "core_count",
    "core_series_symbolic",
    "derived_ratio",
    "diagonal_cell",
    "diagonal_rows",
    "enumerated_count",
    "extension_rows",
    "fuss_catalan",
    "independent_counts",
    "inner_bridges",
    "kernel_census",
    "kernel_series",
    "map_faces",
    "omega_terms",
    "rooted_kernel_maps",
    "stated_ratio",
    "write_diagonal_table",
]
