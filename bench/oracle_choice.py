"""Benchmark: how exact generator G's filling oracle should be, cold and warm, per cell.

    python bench/oracle_choice.py [--rounds 3] [--cells 12,9 12,10 14,10] [--pattern CNNCCCCNNCCC]
                                  [--configs [2,4 2,4,B=1 ...]] [--pattern-configs [1,1,4 1,1,4,M=0 ...]]
                                  [--instructions]

For every cell and oracle configuration G lists the cell in a **fresh process**
(cold: no region known), then once more in it (warm); CPU seconds, the fastest
of ``--rounds`` interleaved rounds.  A full-cell configuration ``E,S`` is the
oracle exact up to ``E`` new patches per region and up to the cell's patches for
regions of at most ``S`` open darts (``EXACT``, ``SMALL`` of
:mod:`pagenum.generators.feasibility`); a pattern configuration ``P,E,S`` adds
``PATTERN_EXACT`` = ``P`` (the corner pattern known up to ``P`` new patches) for the
valid-only search under ``--pattern`` on the cells of its b.  Named values after them set
the other layers (default: G's, :func:`~pagenum.generators.canonical_growth.rules_for`):
``L=`` ``LARGE``, ``B=`` ``BEYOND`` (regions of more than ``LARGE`` open darts exact up to
``B`` new patches; -1: the Euler bound only), ``M=`` ``MID`` and ``D=`` ``MID_DEPTH``
(regions of at most ``M`` open darts exact up to ``D``; ``M=0``: no such layer).  A bare
third (fourth) value is ``L``.  The branches entered and dead come from one more search
(not timed).  The listing is the same for every configuration (the oracle only cuts
branches with no PAG); the script checks the counts.  Prints a Markdown table and the load average.
``--instructions``: the cold listing's instructions under valgrind's callgrind instead (imports
subtracted; one run each, two at a time), which a shared machine's load does not move.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

from common import callgrind_instructions
from pagenum.generators.feasibility import BEYOND, LARGE, MID, MID_DEPTH

SCRIPT = r"""
import json, sys, time
from pagenum.generators.canonical_growth import CanonicalGrowth, search_stats
from pagenum.generators.feasibility import BoundedOracle, PatternOracle, mask_bits
from pagenum.generators.growth_rules import FullRules
from pagenum.generators.pattern_rules import PatternRules
from pagenum.model.corner_pattern import CornerPattern

b, p, pe, ex, sm, large, beyond, mid, depth = map(int, sys.argv[1:10])
pattern = None if sys.argv[10] == "-" else sys.argv[10]


def rules():
    layers = dict(large=large, mid=mid, mid_depth=depth, beyond=beyond)
    if pattern is None:
        return FullRules(b, BoundedOracle(b, mask_bits(p), ex, small=sm, depth=p - 1, **layers))
    flags = CornerPattern.parse(pattern, b)
    return PatternRules(b, flags, PatternOracle(b, mask_bits(p), flags.flags, pe, ex, small=sm, depth=p - 1, **layers))


if sys.argv[11] == "imports":
    sys.exit()
t = time.process_time()
n = len(CanonicalGrowth(b, p, rules()).run())
cold = time.process_time() - t
if sys.argv[11] == "cold":
    sys.exit()
t = time.process_time()
CanonicalGrowth(b, p, rules()).run()
warm = time.process_time() - t
stats = search_stats(b, p, rules=rules()) if sys.argv[11] == "stats" else None
print(json.dumps([n, cold, warm, stats]))
"""

NAMES = {"L": "large", "B": "beyond", "M": "mid", "D": "depth"}


def parse_config(text, pattern):
    """``(pe, ex, sm, layers)`` of a configuration (module docstring); the pattern's
    configurations have ``BEYOND = -1`` unless given, as G's.  A malformed one stops the
    script with one line naming it."""
    values, named = [], {}
    try:
        for item in text.split(","):
            if "=" in item:
                k, v = item.split("=", 1)
                if k not in NAMES:
                    raise ValueError(f"{k}= is not one of L=, B=, M=, D=")
                named[NAMES[k]] = int(v)
            else:
                values.append(int(item))
        want = 3 if pattern else 2
        if not want <= len(values) <= want + 1:
            raise ValueError(f"{want} or {want + 1} numbers before the named values")
    except ValueError as err:
        print(f"oracle_choice.py: configuration {text!r}: expected integers, {err}", file=sys.stderr)
        raise SystemExit(2) from None
    pe, ex, sm, *rest = values if pattern else [0, *values]
    layers = dict(large=rest[0] if rest else LARGE, beyond=-1 if pattern else BEYOND, mid=MID, depth=MID_DEPTH)
    layers.update(named)
    return pe, ex, sm, layers


def script_args(b, p, config, pattern, what):
    """The arguments of :data:`SCRIPT` for one job; ``what``: ``stats``, ``-``, ``cold`` or ``imports``."""
    pe, ex, sm, layers = parse_config(config, pattern)
    args = [b, p, pe, ex, sm, layers["large"], layers["beyond"], layers["mid"], layers["depth"], pattern or "-", what]
    return [sys.executable, "-c", SCRIPT, *map(str, args)]


def fresh(b, p, config, pattern, stats):
    """``[PAGs, cold CPU s, warm CPU s, search stats or None]`` of one fresh process."""
    out = subprocess.run(script_args(b, p, config, pattern, "stats" if stats else "-"), capture_output=True,
                         text=True, env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))
    if out.returncode:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout)


def instructions(b, p, config, pattern, what="cold"):
    """Instructions (callgrind) of one fresh process: its cold listing (``what="cold"``, imports
    included) or its imports alone (``what="imports"``)."""
    return callgrind_instructions(script_args(b, p, config, pattern, what),
                                  env=dict(os.environ, OPENBLAS_NUM_THREADS="1"))


def instruction_table(jobs, workers=2):
    """The ``--instructions`` table: one callgrind run per job, ``workers`` at a time, less the
    imports (counted once: they do not depend on the job)."""
    with ThreadPoolExecutor(workers) as pool:
        imports = pool.submit(instructions, *jobs[0], "imports")
        counts = list(pool.map(lambda job: instructions(*job), jobs))
    print("| cell | pattern | PATTERN_EXACT, EXACT, SMALL, layers | cold instructions (10⁹, callgrind) |")
    print("|---|---|---|---|")
    for (b, p, config, pattern), n in zip(jobs, counts):
        row = f"| ({b}, {p}) | {pattern or 'full cell'} | {config if pattern else '-,' + config} |"
        print(f"{row} {(n - imports.result()) / 1e9:.2f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--cells", nargs="+", default=["12,9", "12,10", "14,10"])
    ap.add_argument("--pattern", default="CNNCCCCNNCCC", help="a corner pattern (default: the Flow Passage's)")
    ap.add_argument("--configs", nargs="*", default=["2,4", "2,4,B=1", "2,4,B=-1", "2,4,B=-1,M=0", "2,4,L=14"])
    ap.add_argument("--pattern-configs", nargs="*", default=["1,1,4", "1,1,4,M=0", "1,1,4,B=0"])
    ap.add_argument("--instructions", action="store_true",
                    help="count the cold listing's instructions with valgrind instead of timing it (slow, ~50x)")
    args = ap.parse_args(argv)
    cells = [tuple(map(int, c.split(","))) for c in args.cells]
    jobs = []
    for b, p in cells:
        jobs += [(b, p, c, None) for c in args.configs]
        if len(args.pattern) == b:
            jobs += [(b, p, c, args.pattern) for c in args.pattern_configs]
    if args.instructions:
        return instruction_table(jobs)
    results = {job: [] for job in jobs}
    for r in range(args.rounds):
        for job in jobs:
            results[job].append(fresh(*job, stats=r == 0))
    print("| cell | pattern | PATTERN_EXACT, EXACT, SMALL, layers | PAGs | cold CPU s | warm CPU s | branches (dead) |")
    print("|---|---|---|---|---|---|---|")
    counts = {}
    for (b, p, config, pattern), runs in results.items():
        n = runs[0][0]
        if counts.setdefault((b, p, pattern), n) != n:
            raise RuntimeError(f"({b}, {p}) {pattern}: the configurations list different numbers of PAGs")
        st = runs[0][3]
        name = config if pattern else "-," + config
        print(f"| ({b}, {p}) | {pattern or 'full cell'} | {name} | {n} | {min(x[1] for x in runs):.2f} | "
              f"{min(x[2] for x in runs):.3f} | {st['entered']} ({st['dead']}) |")
    print(f"\nload average after the run: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
