"""Benchmark: where generator G's cold listing spends its time (learning vs searching).

    python bench/cold_profile.py [--rounds 5] [--cells 12,9 12,10] [--pattern CNNCCCCNNCCC]

Every figure is CPU seconds of ``pagenum.iter_codes`` (imports excluded), the fastest of
``--rounds`` fresh interpreters.  Per cell (and, for the cells of the pattern's b, the
valid-only listing under it) four listings:

* **cold**: the first listing in a fresh process (what a user waits for);
* **warm**: the same listing again in that process (everything G learnt is kept);
* **filling kept**: again, after G's region tables and shape book are emptied but the
  filling polynomials (``pagenum.generators.filling``) are kept: *cold - filling kept*
  is what the filling oracle costs, *filling kept - warm* what learning the shapes and
  the regions' darts costs;
* **GC paused**: cold in another fresh process with Python's cyclic garbage collector
  paused during the listing: *cold - GC paused* is the collector's share (it walks G's
  tables, which it can never free).

Prints a Markdown table and the load average.  The parts are differences of measured
times, so on a busy machine they are rough (take more rounds).
"""
from __future__ import annotations

import argparse
import os

from common import ROOT, run_fresh

PARTS = r"""
import gc, json, sys, time
from pagenum import iter_codes
from pagenum.generators import growth_rules
b, p, pattern, paused = int(sys.argv[1]), int(sys.argv[2]), (None if sys.argv[3] == "-" else sys.argv[3]), sys.argv[4]
def timed():
    t = time.process_time()
    n = sum(1 for _ in iter_codes(b, p, pattern=pattern))
    return n, time.process_time() - t
if paused == "1":
    gc.disable()
    print(json.dumps([timed()]))
else:
    cold, warm = timed(), timed()
    growth_rules._TABLES.clear()  # G's regions and shape books; the filling memo stays
    print(json.dumps([cold, warm, timed()]))
"""


def cell(text):
    try:
        b, p = map(int, text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: write a cell as B,P (e.g. 12,9)") from None
    if not (2 <= b <= 24 and b % 2 == 0 and 1 <= p <= 12):
        raise argparse.ArgumentTypeError(f"{text!r}: a cell here has an even 2 <= B <= 24 and 1 <= P <= 12")
    return b, p


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5, choices=range(1, 51), metavar="N")
    ap.add_argument("--cells", nargs="+", type=cell, default=[(12, 9), (12, 10)])
    ap.add_argument("--pattern", default="CNNCCCCNNCCC", help="a corner pattern (N/C per corner); '' for none")
    args = ap.parse_args()
    if args.pattern and set(args.pattern) - set("NC"):
        ap.error(f"--pattern {args.pattern!r}: write one letter per corner, N or C")
    runs = [(b, p, "-") for b, p in args.cells]
    runs += [(b, p, args.pattern) for b, p in args.cells if args.pattern and b == len(args.pattern)]
    best = {}
    for _ in range(args.rounds):
        for run in runs:
            (n, cold), (_, warm), (_, kept) = run_fresh(ROOT, PARTS, *run, 0)
            [(n_paused, paused)] = run_fresh(ROOT, PARTS, *run, 1)
            assert n == n_paused, (run, n, n_paused)
            old = best.get(run, (n, cold, warm, kept, paused))
            best[run] = (n, *(min(a, c) for a, c in zip(old[1:], (cold, warm, kept, paused))))
    print("| cell | listing | PAGs | cold | warm | filling kept | GC paused | filling oracle | "
          "shapes and regions | search | cyclic GC |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (b, p, pattern), (n, cold, warm, kept, paused) in best.items():
        what = "full cell" if pattern == "-" else f"valid for `{pattern}`"
        share = [cold - kept, kept - warm, warm, cold - paused]
        print(f"| ({b}, {p}) | {what} | {n:,} | {cold:.2f} | {warm:.2f} | {kept:.2f} | {paused:.2f} | "
              + " | ".join(f"{s:.2f} ({s / cold:.0%})" for s in share) + " |")
    print(f"\nCPU seconds, the fastest of {args.rounds} fresh processes; the last four columns are differences "
          f"(their share of cold).  Load average after the run: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
