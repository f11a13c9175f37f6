"""Benchmark: writing a catalog, ``pagenum catalog B P``, this tree beside a baseline commit.

    python bench/catalog_write.py [--cells 12,9 14,11] [--workers 1 2] [--baseline REV] [--rounds 1]

Every figure is one **fresh process** (measured by a wrapper process of its own) running the whole command
``python -m pagenum -q catalog B P -o FILE --yes --workers W`` (interpreter start,
imports, listing with generator G, the records, the file): its wall time, its CPU
time (the command and its workers) and its peak resident memory.  With
``--baseline REV`` the code of commit ``REV`` runs the same commands in the same
run, interleaved, and the two catalogs are compared byte for byte (they must be
equal).  A column ``listing`` times ``pagenum count B P --method G`` (the listing
alone) with the same workers, so the records' share is visible.  Prints Markdown
and the load average.
"""
from __future__ import annotations

import argparse
import contextlib
import filecmp
import json
import os
import subprocess
import sys
import tempfile

from common import ROOT
from count_cold import exported


WRAP = r"""
import json, resource, subprocess, sys, time
t0 = time.perf_counter()
code = subprocess.run(sys.argv[1:]).returncode
use = resource.getrusage(resource.RUSAGE_CHILDREN)
print(json.dumps([code, time.perf_counter() - t0, use.ru_utime + use.ru_stime, use.ru_maxrss / 1024]))
"""


def run(tree, args, out_dir):
    """``(wall s, CPU s, peak MB)`` of ``python -m pagenum -q ARGS`` with ``tree``'s code, measured by a
    wrapper process of its own (so the CPU and the peak are of this command and its workers alone)."""
    env = dict(os.environ, PYTHONPATH=str(tree), OPENBLAS_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", WRAP, sys.executable, "-m", "pagenum", "-q", *args],
                         capture_output=True, text=True, env=env, cwd=out_dir)
    code, wall, cpu, peak = json.loads(out.stdout.strip().splitlines()[-1])
    if code:
        raise RuntimeError(f"pagenum {' '.join(args)} failed in {tree}:\n{out.stderr}")
    return wall, cpu, peak  # peak: the largest process of the run (ru_maxrss, KiB on Linux)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", nargs="+", default=["12,9", "14,11"])
    ap.add_argument("--workers", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--baseline", default=None, help="a commit to time beside this tree")
    ap.add_argument("--rounds", type=int, default=1, help="fresh processes per figure (the fastest is kept)")
    args = ap.parse_args(argv)
    cells = [tuple(map(int, c.split(","))) for c in args.cells]
    rows = []
    with tempfile.TemporaryDirectory(prefix="pag-catalog-") as out_dir, contextlib.ExitStack() as stack:
        trees = [("this tree", ROOT)]
        if args.baseline:
            trees.append((f"baseline {args.baseline}", stack.enter_context(exported(args.baseline))))
        for b, p in cells:
            for w in args.workers:
                listing = min(run(ROOT, ["count", str(b), str(p), "--method", "G", "--yes", "--workers", str(w)],
                                  out_dir)[0] for _ in range(args.rounds))
                files = []
                for name, tree in trees:
                    path = os.path.join(out_dir, f"{b}-{p}-{w}-{len(files)}.jsonl")
                    best = None
                    for _ in range(args.rounds):
                        if os.path.exists(path):
                            os.remove(path)
                        fig = run(tree, ["catalog", str(b), str(p), "-o", path, "--yes", "--workers", str(w)], out_dir)
                        best = fig if best is None or fig[0] < best[0] else best
                    files.append(path)
                    rows.append((b, p, w, name, listing, *best))
                if len(files) == 2 and not filecmp.cmp(*files, shallow=False):
                    raise RuntimeError(f"the catalogs of ({b}, {p}) differ between the trees")
                for path in files:
                    os.remove(path)
    print("| cell | workers | code | listing alone (this tree) | catalog wall | catalog CPU | peak memory |")
    print("|---|---|---|---|---|---|---|")
    for b, p, w, name, listing, wall, cpu, mem in rows:
        print(f"| ({b}, {p}) | {w} | {name} | {listing:.1f} s | {wall:.1f} s | {cpu:.1f} s | {mem:.0f} MB |")
    print(f"\nload average after the run: {os.getloadavg()[0]:.2f}")
    if args.baseline:
        print("the catalogs of both trees are byte-identical")


if __name__ == "__main__":
    main()
