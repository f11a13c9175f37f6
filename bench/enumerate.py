"""Benchmark: generator G against generator T (the paper's method), per cell.

    python bench/enumerate.py [--b-max 12] [--p-max 9] [--t-cap 20] [--big] [--cold] [--no-t]
                              [--pattern NC...] [--only-b B]

For every cell it times G (streaming the codes, counting them) and, in the
same run, T (the paper's ternary-tree method with de-duplication) unless a
smaller cell of the same b already took longer than ``--t-cap`` seconds.
Peak memory is measured in a second pass with tracemalloc (Python heap of
the generator while it streams).  ``--big`` adds the cell (12, 10).
``--cold`` adds G's CPU seconds in a fresh process per cell (cold: nothing
memoised) beside those of a second listing in this process (warm: the regions
met are known); CPU time, so that other load on the machine counts less.  G is
imported from :mod:`pagenum`'s public API, so the script also times an older
checkout (``PYTHONPATH=OLD python bench/enumerate.py --cold --no-t``: the baseline).
``branches (dead)``: the branches G's search enters on the full cell and how many
of them hold no PAG (``search_stats``, one more search, not timed).  ``--pattern``
(repeatable; default the Flow Passage's ``CNNCCCCNNCCC``, b = 12): on the cells of
its b also the valid-only search under it: its PAGs, branches (dead) and, with
``--cold``, its cold CPU seconds.  ``--only-b``: only the cells of this b.
Prints a Markdown table; the README quotes it.
"""
from __future__ import annotations

import argparse
import gc
import subprocess
import sys
import time
import tracemalloc

from pagenum import iter_codes

COLD = """import sys, time
from pagenum.generators.canonical_growth import iter_codes
b, p, pattern = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3] if len(sys.argv) > 3 else None
t0 = time.process_time()
n = sum(1 for _ in iter_codes(b, p, pattern=pattern))
print(n, time.process_time() - t0)
"""
FLOW_PASSAGE = "CNNCCCCNNCCC"  # paramopt's corner_flags of the Flow Passage (corners="geometry")


def timed(gen):
    gc.collect()
    t0 = time.perf_counter()
    n = sum(1 for _ in gen)
    return n, time.perf_counter() - t0


def peak_kib(gen):
    gc.collect()
    tracemalloc.start()
    for _ in gen:
        pass
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 1024


def cpu(gen):
    gc.collect()
    t0 = time.process_time()
    sum(1 for _ in gen)
    return time.process_time() - t0


def cold_cpu(b, p, pattern=None):
    """G's CPU seconds on ``(b, p)`` (valid-only under ``pattern``) in a fresh process."""
    args = [str(b), str(p)] + ([pattern] if pattern else [])
    out = subprocess.run([sys.executable, "-c", COLD, *args], capture_output=True, text=True, check=True)
    return float(out.stdout.split()[1])


def branches(b, p, pattern=None):
    """``(codes, "entered (dead)")`` of G's search on ``(b, p)``, under ``pattern`` if given."""
    from pagenum.generators.canonical_growth import search_stats

    st = search_stats(b, p, pattern)
    return st["codes"], f"{st['entered']} ({st['dead']})"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--b-max", type=int, default=12)
    ap.add_argument("--p-max", type=int, default=9)
    ap.add_argument("--t-cap", type=float, default=20.0, help="stop running T for a b once a cell took this long")
    ap.add_argument("--big", action="store_true", help="also time (12, 10)")
    ap.add_argument("--no-memory", action="store_true")
    ap.add_argument("--cold", action="store_true", help="add G's CPU s cold (fresh process) and warm")
    ap.add_argument("--no-t", action="store_true", help="do not run T")
    ap.add_argument("--pattern", action="append", default=None,
                    help=f"a corner pattern (N/C per corner): also G under it on the cells of its b "
                         f"(default {FLOW_PASSAGE}, the Flow Passage)")
    ap.add_argument("--only-b", type=int, default=None, help="only the cells of this b")
    args = ap.parse_args()
    patterns = {len(pat): pat.upper() for pat in (args.pattern or [FLOW_PASSAGE])}
    if not args.no_t:
        from pagenum.generators.tree_gluing import iter_codes_tree

    extra = " G cold CPU s | G warm CPU s |" if args.cold else ""
    extra += " G branches (dead) | pattern | valid PAGs | valid-only branches (dead) |"
    extra += " valid-only cold CPU s |" if args.cold else ""
    print("| b | p | PAGs | G s | G PAGs/s | G peak KiB | T s | T PAGs/s | T/G |" + extra)
    print("|---|---|---|---|---|---|---|---|---|" + "---|" * (extra.count("|")))
    tot_cold = tot_warm = 0.0
    tot_g = tot_t_common = tot_g_common = 0.0
    n_all = 0
    cells = [(b, p) for b in range(2, args.b_max + 1, 2) for p in range(1, args.p_max + 1)]
    if args.big:
        cells.append((12, 10))
    if args.only_b is not None:
        cells = [(b, p) for b, p in cells if b == args.only_b]
    t_blocked = set()
    for b, p in cells:
        n, tg = timed(iter_codes(b, p))
        tot_g += tg
        n_all += n
        mem = "" if args.no_memory else f"{peak_kib(iter_codes(b, p)):.0f}"
        t_text = tr_text = ratio = "skipped"
        if not args.no_t and b not in t_blocked and (b, p) != (12, 10):
            nt, tt = timed(iter_codes_tree(b, p))
            assert nt == n, f"T and G disagree on ({b}, {p}): {nt} != {n}"
            t_text, tr_text = f"{tt:.3f}", f"{nt / tt:.0f}" if tt else "-"
            ratio = f"{tt / tg:.1f}" if tg > 0 else "-"
            tot_t_common += tt
            tot_g_common += tg
            if tt > args.t_cap:
                t_blocked.add(b)
        rate = f"{n / tg:.0f}" if tg else "-"
        if args.cold:
            cold, warm = cold_cpu(b, p), cpu(iter_codes(b, p))
            tot_cold += cold
            tot_warm += warm
            extra = f" {cold:.3f} | {warm:.3f} |"
        else:
            extra = ""
        extra += f" {branches(b, p)[1]} |"
        pat = patterns.get(b)
        if pat:
            n_valid, br = branches(b, p, pat)
            extra += f" {pat} | {n_valid} | {br} |" + (f" {cold_cpu(b, p, pat):.3f} |" if args.cold else "")
        else:
            extra += " - | - | - |" + (" - |" if args.cold else "")
        print(f"| {b} | {p} | {n} | {tg:.3f} | {rate} | {mem} | {t_text} | {tr_text} | {ratio} |{extra}", flush=True)
    print()
    if args.cold:
        print(f"G CPU s, all cells above: cold (a fresh process each) {tot_cold:.2f}, warm {tot_warm:.2f}")
    print(f"G, all cells above: {n_all} PAGs in {tot_g:.2f} s ({n_all / tot_g:.0f} PAGs/s)")
    if tot_g_common:
        print(f"cells where both ran: G {tot_g_common:.2f} s, T {tot_t_common:.2f} s, "
              f"T/G = {tot_t_common / tot_g_common:.1f}")


if __name__ == "__main__":
    main()
