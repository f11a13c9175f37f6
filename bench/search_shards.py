"""Wall time of the sharded search beside the current one, and how far their (6) values are apart.

    python bench/search_shards.py [NAME ...] [--workers 2] [--repeat 2]

Per example (the authors' corner groups and 25 steps, as in Table 2), interleaved in fresh interpreters:
``search(..., execution=Execution(workers=W))`` (the current search), ``Execution(workers=W, shards=True)`` (the prefix
split on a process pool) and ``Execution(scheduler=ADDRESS)`` on a dask ``LocalCluster`` with W worker
processes of one thread (started once, outside the timing).  Beside the times: whether the best PAG and
its (6) agree, and how many candidates' (6) differ from the current search's in the last bits (solve_group
solves PAGs in lockstep groups, whose make-up changes the rounding; the sharded groups end at unit
boundaries).  Prints Markdown.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUN = r"""
import json, sys, time
from paramopt import Execution, SearchOptions, search
name, mode, workers, address, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5]
where = {"current": {}, "sharded": {"shards": True}, "dask": {"scheduler": address}}[mode]
t0 = time.perf_counter()
r = search(name, settings={"scheme": "undamped", "steps": 25}, execution=Execution(workers=workers, **where),
           options=SearchOptions(corners="groups"))
wall = time.perf_counter() - t0
json.dump({"wall": wall, "best": r.best.label, "objective": r.best.objective,
           "rows": [[c.p, c.id, c.objective] for c in r.candidates]}, open(out, "w"))
"""


def fresh(name, mode, workers, address):
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as fh:
        out = fh.name
    try:
        subprocess.run([sys.executable, "-c", RUN, name, mode, str(workers), address or "-", out], check=True,
                       env={**os.environ, "PYTHONPATH": ROOT})
        with open(out) as fh:
            return json.load(fh)
    finally:
        os.unlink(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("names", nargs="*", default=["jet", "flow_passage"])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    from distributed import LocalCluster

    print(f"load average at the start: {os.getloadavg()[0]:.1f} ({os.cpu_count()} cores), {args.workers} workers\n")
    print("| example | valid PAGs | current s | sharded s | dask s | same best PAG | rows with another (6) "
          "| largest relative difference |")
    print("|---|---|---|---|---|---|---|---|")
    with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        for name in args.names:
            times = {m: [] for m in ("current", "sharded", "dask")}
            runs = {}
            for _ in range(args.repeat):
                for mode in times:
                    runs[mode] = fresh(name, mode, args.workers, c.scheduler_address)
                    times[mode].append(runs[mode]["wall"])
            cur = runs["current"]
            same = all(r["best"] == cur["best"] for r in runs.values())
            bits = "the same bits" if runs["sharded"]["objective"] == cur["objective"] else (
                f"relative difference {abs(runs['sharded']['objective'] - cur['objective']) / cur['objective']:.1e}")
            assert runs["sharded"]["rows"] == runs["dask"]["rows"], "sharded and dask differ"
            diff = [(a, b) for a, b in zip(cur["rows"], runs["sharded"]["rows"]) if a != b]
            assert all(a[:2] == b[:2] for a, b in diff), "the candidates differ"
            rel = max((abs(a[2] - b[2]) / abs(a[2]) for a, b in diff if a[2] and b[2]), default=0.0)
            fmt = lambda ts: " / ".join(f"{t:.1f}" for t in ts)
            print(f"| {name} | {len(cur['rows'])} | {fmt(times['current'])} | {fmt(times['sharded'])} | "
                  f"{fmt(times['dask'])} | {'yes' if same else 'NO'}: {cur['best']}, (6) {cur['objective']:.4f}, {bits} | "
                  f"{len(diff)} | {rel:.1e} |", flush=True)
    print(f"\nload average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
