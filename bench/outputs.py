"""What the output guarantees cost: the marker check of --force and the lock, beside a baseline.

    python bench/outputs.py [--b 10 --p 9]

Writes the catalog of (b, p) and exports it as one GML file per PAG, then
times, in fresh processes (cold) and in this one (warm): the export into a new
folder, the same export with --force over its own output (the old folder's
files hashed against its .pagtoolkit marker), the marker check alone
(``check_folder(force=True)``) beside a plain walk of the folder (the
baseline), and a claim (lock + stale-temporary scan) beside opening a file.
Prints a Markdown table.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

from pagenum.io import claims
from pagenum.io.outputs import check_folder


def cold(args, cwd):
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pagenum", "-q", *args], cwd=cwd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t


def warm(fn, repeat=5):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--b", type=int, default=10)
    ap.add_argument("--p", type=int, default=9)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="pag-outputs-") as work:
        subprocess.run([sys.executable, "-m", "pagenum", "-q", "catalog", str(a.b), str(a.p), "-o", "c.jsonl"],
                       cwd=work, check=True, stdout=subprocess.DEVNULL)
        rows = [("export gml into a new folder (cold)", cold(["export", "c.jsonl", "gml", "-o", "g"], work))]
        rows.append(("export gml --force over its own output (cold)",
                     cold(["export", "c.jsonl", "gml", "-o", "g", "--force"], work)))
        folder = os.path.join(work, "g")
        n = len(os.listdir(folder)) - 1

        def check():
            with claims.scope():
                check_folder(folder, force=True)

        rows.append((f"baseline: walk the folder, {n} files (warm)", warm(lambda: list(os.walk(folder)))))
        rows.append((f"marker check of the folder, {n} files hashed (warm)", warm(check)))
        target = os.path.join(work, "x.json")

        def claim():
            with claims.scope():
                claims.claim(target)

        rows.append(("baseline: open and close a file beside it (warm)",
                     warm(lambda: os.close(os.open(target + ".probe", os.O_CREAT | os.O_WRONLY)), 50)))
        rows.append(("claim: lock + stale-temporary scan + release (warm)", warm(claim, 50)))
    print(f"| what ({a.b}, {a.p}) | seconds |\n|---|---:|")
    for what, s in rows:
        print(f"| {what} | {s:.4f} |")


if __name__ == "__main__":
    main()
