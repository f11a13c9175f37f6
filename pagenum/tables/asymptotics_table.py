"""``tables/asymptotics.md``: growth of the rows and diagonals, the ratios ``R_i``, OEIS.

Everything is computed when the file is written: the diagonal ratios
``R_i(n)`` from the substitution and Brown's formula
(:mod:`pagenum.theory.diagonal_ratios`), compared with the counts of
:mod:`pagenum.theory.counting` for ``n = 2..40``; the row growth constant
from the algebraic fillers (:mod:`pagenum.theory.asymptotics`) beside the
ratios of computed rows; the first terms of rows and diagonals for an OEIS
look-up.  ``pagenum asymptotics``.
"""
from __future__ import annotations

import os

from ..io.files import atomic_output
from ..theory import asymptotics as A
from ..theory.counting import core_row, count_table
from ..theory.diagonal_ratios import diagonal_value, ratio_facts
from ..theory.diagonals import fuss_catalan

ROW_NS = (1, 2, 3, 6)
POINTS = (25, 50, 100)


def _diagonal_section(i_max, n_check):
    import sympy as sp

    table = count_table(2 * n_check, n_check - 1 + i_max)
    n = sp.Symbol("n")
    out = ["## Diagonals: Q_i(n) = R_i(n) · C(3n−3, n−2), b = 2n, p = n − 1 + i", "",
           "R_i is derived from the substitution (S) and Brown's formula for the general layouts "
           "(`pagenum.theory.diagonal_ratios`, `proofs/counting.md` §8); it shares nothing with the kernel "
           f"lists behind `proofs/diagonals.md`. `checked`: R_i(n) · C(3n−3, n−2) equals the substitution count "
           f"for n = 2..{n_check}. `b = 2`: (n − 1) R_i(n) at n = 1, beside the count of the cell (2, i) "
           "(C(3n−3, n−2)/(n−1) → 1 there).", "",
           "| i | R_i(n) | polynomial | degree | i! · leading coeff. | checked | b = 2 |", "|---|---|---|---|---|---|---|"]
    facts = []
    for i in range(i_max + 1):
        f = ratio_facts(i)
        facts.append(f)
        ok = all(diagonal_value(i, m) == table[(2 * m, m - 1 + i)] for m in range(2, n_check + 1))
        at1 = sp.cancel((n - 1) * f["ratio"]).subs(n, 1)
        b2 = f"{at1} / {table.get((2, i), 0)}" if i >= 1 else "–"
        out.append(f"| {i} | {sp.sstr(f['ratio'])} | {'yes' if f['polynomial'] else 'no'} | {f['degree']} | "
                   f"{f['lead_times_factorial']} | {'yes' if ok else 'NO'} | {b2} |")
    first_pole = next((f["I"] for f in facts if f["I"] >= 2 and not f["polynomial"]), None)
    out += ["", "* The conjecture \"R_i is a polynomial of degree i − 1 for i ≥ 2\" holds for i = 2..5 and "
            + (f"fails at i = {first_pole}: R_{first_pole} has the denominator {facts[first_pole]['denominator']}. "
               if first_pole is not None else "holds for every i computed. ")
            + "What holds for every i computed: deg R_i = i − 1 with leading coefficient 1/i! (i ≥ 1), and for "
            "i ≥ 6 (n − 1) · i! · R_i(n) is a monic integer polynomial P_i of degree i with P_i(1) = i! · #PAG(2, i), "
            "so Q_i(n) = P_i(n)/i! · C(3n−3, n−1)/(2n−1) also for b = 2.",
            "* Growth: every diagonal is (27/4)^n times a power of n, because R_i is rational for every i "
            "(proved). With C(3n−3, n−2) ~ κ (27/4)^n n^(−1/2), κ = √3/(27√π) = "
            f"{float(A.diagonal_constant()):.10f}: Q_0(n) ~ κ (27/4)^n n^(−3/2) and Q_i(n) ~ κ/i! · (27/4)^n · "
            f"n^(i−3/2) for i = 1..{i_max}.", ""]
    return out


def _row_section(p_max):
    import sympy as sp

    qE, qF, *_ = A.filler_polynomials()
    disc, roots, clear = A.filler_discriminant()
    Estar, Fstar = A.fillers_at_twelfth()
    g = A.row_growth()
    mu = float(g["mu"])
    out = ["## Rows: b fixed, p → ∞", "",
           "Row n = b/2 is Q3_n(w) = E(z)^(−n) G_n(z) (− (E − 1)/E for b = 2) with w = F(z) E(z)², "
           "`proofs/counting.md` §9. G_n has radius 1/12 (Brown's formula). The fillers are algebraic:",
           "", f"* qE(E, z) = {sp.sstr(qE)} = 0,", f"* qF(F, z) = {sp.sstr(qF)} = 0;", "",
           f"their discriminants share the factor {sp.sstr(disc)}, whose only positive root is "
           f"{', '.join(f'{float(r):.12f}' for r in roots)} (> 1/12 = 0.083333333333: "
           f"{'certified by exact root counting' if clear else 'NOT certified'}), so E and F are analytic at 1/12, "
           f"with E(1/12) = {sp.N(Estar, 20)} and F(1/12) = {sp.N(Fstar, 20)}. Hence every row has radius "
           f"w* = F(1/12) E(1/12)² = {sp.N(g['w'], 20)}, a root of {sp.sstr(g['w_poly'])}, and the growth "
           f"constant of every row is **μ = 1/w* = {sp.N(g['mu'], 20)}**, a root of {sp.sstr(g['mu_poly'])} "
           "(proved). The polynomial correction is fitted, not proved: with Q3(n, p) ~ c_n μ^p p^α, "
           "α ≈ p (Q3(n, p)/Q3(n, p − 1)/μ − 1) tends to −5/2 (the exponent of the general layouts):", "",
           "| b | " + " | ".join(f"ratio at p = {p} | α at p = {p}" for p in POINTS) + " |",
           "|---|" + "---|---|" * len(POINTS)]
    for n in ROW_NS:
        est = A.row_ratio_estimates(core_row(n, p_max), mu, POINTS)
        out.append(f"| {2 * n} | " + " | ".join(f"{r:.5f} | {a:.3f}" for _, r, a in est) + " |")
    return out + [""]


def _oeis_section():
    t = count_table(24, 16)
    def row(b):
        first = next(p for p in range(1, 17) if t[(b, p)])
        return [t[(b, p)] for p in range(first, 17)][:12]

    def diag(i):
        return [t[(2 * n, n - 1 + i)] for n in range(2, 12) if n - 1 + i <= 16]

    labelled_i0 = diag(0) == [fuss_catalan(n - 1) for n in range(2, 12)]
    out = ["## OEIS", "",
           "oeis.org could not be reached from here; a sequence is cross-referenced only where its identity is "
           "justified (a proved formula, or terms compared with a stored copy of its OEIS page). Everything "
           "else is *not identified* (which is not a claim that it is new); its first terms are given for a "
           "look-up.", "",
           "| sequence | first terms | OEIS |", "|---|---|---|",
           f"| diagonal i = 0 (labelled), n = 2.. | {', '.join(map(str, diag(0)))} | A001764, ternary trees / "
           f"Fuss–Catalan C(3m, m)/(2m+1) with m = n − 1 (proved, `proofs/diagonals.md` §3.1; "
           f"{'equal' if labelled_i0 else 'NOT equal'} here) |",
           "| diagonal i = 0 up to rotation and reflection | see `tables/table_a3_symmetry.md` | A005036, dissections "
           "of a polygon into quadrilaterals up to rotation and reflection (terms compared there) |"]
    for i in range(1, 7):
        out.append(f"| diagonal i = {i}, n = 2.. | {', '.join(map(str, diag(i)))} | not identified |")
    for b in (2, 4, 6, 8, 10, 12):
        out.append(f"| row b = {b}, p from the first non-zero count | {', '.join(map(str, row(b)))} | not identified |")
    return out + [""]


def to_markdown(i_max, p_max, n_check, command):
    out = ["# Asymptotics, the diagonal ratios R_i, and OEIS", "", f"Generated by `{command}`; do not edit by hand.", ""]
    out += _diagonal_section(i_max, n_check)
    out += _row_section(p_max)
    out += _oeis_section()
    return "\n".join(out)


def write_asymptotics_table(out_dir, i_max: int = 12, p_max: int = 100, n_check: int = 40):
    """Write ``asymptotics.md`` into ``out_dir``; returns its path."""
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "asymptotics.md")
    command = f"pagenum asymptotics --i-max {i_max} --p-max {p_max}"
    text = to_markdown(i_max, p_max, n_check, command)
    with atomic_output(path) as fh:
        fh.write(text)
    return path
