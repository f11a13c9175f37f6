"""Benchmark: every valid PAG with exactly p patches solved, resumable (the layer a pruned search cannot prune).

    OPENBLAS_NUM_THREADS=1 python bench/exact_layer.py NAME P --journal FILE [--workers 2] [--chunk 256]
                                                     [--reference P:ID ...] [--limit N] [--scheduler ADDR]
    python bench/exact_layer.py NAME P --journal FILE[.gz] --report     # the table of a journal, nothing solved

Where the best layout has p = p_max, no proven bound prunes the layer p_max (``proofs/lower_bounds.md`` §5;
``bench/bound_gap.py``), so the exact answer for p <= p_max is the better of the exact answer for p <= p_max - 1
(a ``paramopt solve --prune`` run) and the best certified-regular PAG of this layer, ties by (p, id) as in
``proofs/lower_bounds.md``, Theorem 4.  This script solves the layer as the search does (the example's Problem,
the geometry's corners, ``solve_group`` in groups of 16, the full-cell ids of generator G) on ``--workers``
processes, in chunks of ``--chunk`` consecutive valid PAGs.  Each finished chunk is one line of ``--journal``
(JSON, flushed and fsynced), so the run can be stopped (Ctrl-C, SIGTERM, a lost machine) and started again with
the same command: it skips the chunks the journal holds (a torn last line is ignored).  ``--reference P:ID``
solves that PAG first and prints its (6) (to check that the solver is the one of an earlier recorded run).
``--scheduler tcp://HOST:8786`` runs the chunks on a dask cluster instead (its workers need this package and
``OPENBLAS_NUM_THREADS=1``; the journal is the same, so a run may move between the two).
Prints a Markdown table: valid PAGs (counted without listing, and listed), solved, certified regular, the best
certified and the best overall, the CPU of the solves, wall time, and the CPU divided by 64 (a 64-core cluster).
``--report`` prints that table from a journal (whole or partial; gzipped too) without solving or changing it.
Bad input (an option, the journal's place or content, an unknown example, a cell too large for one run) is one
line and exit code 2, before any file is written; a stop by Ctrl-C or SIGTERM says how to resume and exits with
130 or 143, as the toolkit's commands do.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import contextlib
import gzip
import itertools
import json
import os
import signal
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


def solve_chunk(problem, b, items, group=16):
    """Rows ``[id, (6), regular, certificate status, iterations]`` of the PAGs ``items`` ((rank, code) pairs), and
    the CPU seconds they took in this thread (a dask worker runs several chunks at once in one process)."""
    from pagenum import PAG
    from paramopt.solver.solve import solve_group

    t = time.thread_time()
    pags = [PAG.from_code(b, code) for _, code in items]
    sols = []
    for k in range(0, len(pags), group):
        sols += solve_group(problem, pags[k:k + group])
    rows = [[rank + 1, s.objective, s.regular, s.regularity, s.iterations] for (rank, _), s in zip(items, sols)]
    return rows, time.thread_time() - t


def read_journal(path, header, repair=True):
    """``{chunk: line}`` of a journal written for ``header`` (a torn last line is dropped, and cut off the file
    if ``repair``; a ``.gz`` journal is only read)."""
    if not os.path.exists(path):
        return {}
    done = {}
    with (gzip.open if path.endswith(".gz") else open)(path, "rb") as f:
        data = f.read()
    whole = data[:data.rfind(b"\n") + 1]  # a killed run's torn last line is cut off before appending
    lines = whole.decode("utf-8", errors="replace").split("\n")[:-1]
    if not lines and header_line(header).startswith(data):
        first = header  # killed while its header was written: a new journal
    else:
        first = None
    try:
        first = first or json.loads(lines[0])
    except (ValueError, IndexError):
        raise Refused(f"{path}: line 1: not a journal header; give another --journal")
    if first != header:
        raise Refused(f"{path}: line 1: a journal of {first}, not of {header}; give another --journal")
    for n, line in enumerate(lines[1:], 2):
        try:
            rec = json.loads(line)
        except ValueError:
            raise Refused(f"{path}: line {n}: not a journal line; give another --journal")
        done[rec["chunk"]] = rec
    if repair and len(whole) < len(data) and not path.endswith(".gz"):  # only a journal of this run is cut
        with open(path, "r+b") as f:
            f.truncate(len(whole))
    return done


def header_line(rec) -> bytes:
    return (json.dumps(rec, separators=(",", ":")) + "\n").encode()


def append(f, rec):
    f.write(header_line(rec).decode())
    f.flush()
    os.fsync(f.fileno())


class Refused(SystemExit):
    """Bad input (an option, the journal): one line on stderr and exit code 2, as the toolkit's commands do."""

    def __init__(self, message):
        super().__init__(2)
        self.message = message

    def __str__(self):
        return self.message


class _Terminated(KeyboardInterrupt):
    signum = signal.SIGTERM


def _interrupt(signum, frame):
    raise _Terminated


def _reference(text):
    """``P:ID``: a cell's patches and a 1-based full-cell id (each checked as the toolkit's options are)."""
    from pagenum.cli.options import POSITIVE

    q, colon, i = text.partition(":")
    if not colon:
        raise argparse.ArgumentTypeError(f"{text[:40]!r} is not P:ID (two whole numbers >= 1, e.g. 12:34787360)")
    return POSITIVE(q), POSITIVE(i)


def _writable(path):
    """The journal's place: not a folder, in a folder that exists (checked before any work)."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path) or not os.path.isdir(folder):
        raise Refused(f"{path}: --journal must be a file in an existing folder")


MAX_LAYER = 10 ** 9  # valid PAGs one run may take on (at ~0.1 s a solve, some 3 CPU years); more needs --limit


def main():
    try:
        run()
    except Refused as exc:
        print(f"exact_layer.py: error: {exc}", file=sys.stderr)
        raise
    except KeyboardInterrupt as stop:  # before the solving started (its own stop says how to resume)
        print("exact_layer.py: stopped before any chunk was solved; the journal holds only whole lines",
              file=sys.stderr)
        raise SystemExit(128 + getattr(stop, "signum", signal.SIGINT)) from None


def run():
    from pagenum.cli.options import POSITIVE  # the toolkit's option types: the same checks, the same messages

    signal.signal(signal.SIGTERM, _interrupt)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("name")
    ap.add_argument("p", type=POSITIVE)
    ap.add_argument("--journal", required=True)
    ap.add_argument("--workers", type=POSITIVE, default=2)
    ap.add_argument("--chunk", type=POSITIVE, default=256)
    ap.add_argument("--reference", type=_reference, action="append", default=[], help="P:ID of a PAG to solve first and print")
    ap.add_argument("--limit", type=POSITIVE, help="only the first N valid PAGs (a trial run)")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="a dask scheduler to run the chunks on")
    ap.add_argument("--report", action="store_true", help="print the table of --journal; solve nothing")
    args = ap.parse_args()
    if args.report:
        return report_journal(args)
    if args.journal.endswith(".gz"):
        raise Refused(f"{args.journal}: a gzipped journal is only read (--report); gunzip it to resume the run")

    import pagenum
    from pagenum import Cell
    from pagenum.cli.run import check_workers
    from pagenum.generators.canonical_growth import iter_ranked_codes
    from paramopt.layout_search.search import corner_pattern
    from paramopt.solver.problem import Problem
    from paramopt.solver.solve import solve_group
    from tqdm import tqdm

    _writable(args.journal)
    try:
        check_workers(args)  # at most 4 x the cores here, and the toolkit's hard limit
        problem = Problem.of(args.name)
        b, letters = problem.b, str(corner_pattern(problem.boundary, "geometry"))
        counted = pagenum.count(b, args.p, pattern=letters)
        references = [((q, i), Cell(b, q).unrank(i - 1)) for q, i in args.reference]
    except ValueError as exc:  # pagenum's and paramopt's errors: an unknown example, an impossible cell
        raise Refused(str(exc)) from None
    total = counted if args.limit is None else min(counted, args.limit)
    if total > MAX_LAYER:
        raise Refused(f"p = {args.p}: about 10^{len(str(counted)) - 1} valid PAGs, more than one run takes on "
                      f"(10^9); give --limit N or a smaller p")
    for (q, i), pag in references:
        s = solve_group(problem, [pag])[0]
        print(f"reference ({b}|{q}|{i}): (6) = {s.objective!r}, {s.regularity}")
    header = {"name": args.name, "p": args.p, "pattern": letters, "chunk": args.chunk, "limit": args.limit}
    done = read_journal(args.journal, header)
    t0 = time.time()
    codes = itertools.islice(iter_ranked_codes(b, args.p, letters), total)
    chunks = iter(lambda: list(itertools.islice(codes, args.chunk)), [])
    with executor(args) as (pool, window), open(args.journal, "a", encoding="utf-8") as journal, \
            tqdm(total=total, unit="PAG", desc=f"{args.name} p = {args.p}",
                 initial=sum(len(r["rows"]) for r in done.values())) as bar:
        if os.path.getsize(args.journal) == 0:
            append(journal, header)
        running = {}
        try:
            for k, items in enumerate(chunks):
                if k in done:
                    continue
                running[pool.submit(solve_chunk, problem, b, items)] = k
                while len(running) >= window:
                    finished, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
                    for fut in finished:
                        _record(journal, done, running.pop(fut), fut.result(), bar)
            for fut in cf.as_completed(list(running)):
                _record(journal, done, running.pop(fut), fut.result(), bar)
        except KeyboardInterrupt as stop:  # Ctrl-C, or SIGTERM (below): the chunks not journaled are dropped
            bar.close()
            print(f"stopped: {len(done)} chunks ({sum(len(r['rows']) for r in done.values())} PAGs) are in "
                  f"{args.journal}; the same command resumes", file=sys.stderr)
            raise SystemExit(128 + getattr(stop, "signum", signal.SIGINT)) from None
    report(args, counted, done, time.time() - t0)


@contextlib.contextmanager
def executor(args):
    """``(executor, chunks to keep out at once)`` of ``paramopt``'s one maker of executors
    (:func:`paramopt.layout_search.cluster.executor_for`): ``--workers`` processes, or the dask cluster of
    ``--scheduler``; ended on the way out (Ctrl-C, SIGTERM, a lost worker: one line)."""
    from pagenum.processes import WorkerLost
    from paramopt.errors import SearchError
    from paramopt.layout_search.cluster import executor_for
    from paramopt.layout_search.options import Execution

    try:
        with executor_for(Execution(workers=args.workers, scheduler=args.scheduler)) as (pool, window):
            yield pool or _InProcess(), max(2, window // 2)
    except (SearchError, WorkerLost) as exc:
        raise Refused(str(exc)) from None


class _InProcess(cf.Executor):
    """``--workers 1``: each chunk solved at once, in this process."""

    def submit(self, fn, /, *args, **kwargs):
        fut = cf.Future()
        fut.set_result(fn(*args, **kwargs))
        return fut


def _record(journal, done, k, result, bar):
    rows, cpu = result
    rec = {"chunk": k, "cpu": cpu, "rows": rows}
    append(journal, rec)
    done[k] = rec
    bar.update(len(rows))


def report_journal(args):
    """The table of a journal without solving (``--report``); the header must be the one this command writes."""
    import pagenum
    from paramopt.layout_search.search import corner_pattern
    from paramopt.solver.problem import Problem

    if not os.path.exists(args.journal):
        raise Refused(f"{args.journal}: no such journal")
    try:
        problem = Problem.of(args.name)
        letters = str(corner_pattern(problem.boundary, "geometry"))
        counted = pagenum.count(problem.b, args.p, pattern=letters)
    except ValueError as exc:  # an unknown example, an impossible cell
        raise Refused(str(exc)) from None
    header = {"name": args.name, "p": args.p, "pattern": letters, "chunk": args.chunk, "limit": args.limit}
    report(args, counted, read_journal(args.journal, header, repair=False), None)


def report(args, counted, done, wall):
    rows = [r for rec in done.values() for r in rec["rows"]]
    cpu = sum(rec["cpu"] for rec in done.values())
    regular = sorted((f, i) for i, f, ok, _, _ in rows if ok)
    best_any = min(((f, i) for i, f, *_ in rows), default=None)
    best = f"({args.p}, {regular[0][1]}): {regular[0][0]:.6f}" if regular else "none"
    print(f"\n| {args.name} p = {args.p} | valid (counted) | solved | certified regular | best certified | "
          f"best overall | solve CPU s | wall s (this run) | CPU / 64 s |")
    print("|---|---|---|---|---|---|---|---|---|")
    print(f"| | {counted} | {len(rows)} | {len(regular)} | {best} | "
          f"{'-' if best_any is None else f'({args.p}, {best_any[1]}): {best_any[0]:.6f}'} | {cpu:.0f} | "
          f"{'-' if wall is None else f'{wall:.0f}'} | {cpu / 64:.0f} |")
    if len(rows) < min(counted, args.limit or counted):
        print(f"partial: {len(rows)} of {counted} solved; the run's command resumes it")
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
