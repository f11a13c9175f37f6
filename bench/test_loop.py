"""How long the test loop takes: collection (without and with a bytecode cache), the fast set (the README's
command, ``-m "not slow"``) and the slow set (``-m slow``, the rest of ``.ci/run``).

Each run is a fresh ``python -m pytest`` process; the table gives its wall time, the CPU time of the whole
process tree (user + sys, children included: on a busy machine this is the figure to compare, the wall
time grows with the load) and the load average before and after.  The fast set should stay near 3 min on
a quiet 2-core machine (the README says so).

    python bench/test_loop.py                 # collection only
    python bench/test_loop.py --sets fast     # and the fast set (minutes)
    python bench/test_loop.py --sets fast slow

Measured 2026-12-24 on the shared 2-core development machine, fresh clones, PYTHONDONTWRITEBYTECODE=1;
CPU = user + sys of the pytest process tree (children included), wall = pytest's own figure:

    run                        before (main 64dcbc9)                 after (this branch, main 166cf14 merged)
    collect, no bytecode       8.8 s CPU, 37-43 s wall (load 5-7)    8.5-9 s CPU (the same)
    collect, bytecode cached   4.3-5.0 s CPU                         the same
    fast set, -m "not slow"    2494 tests, 275 s CPU,                2591 tests, 195 s CPU,
                               20:52 wall at load 10-12              3:58 wall at load 3.4 -> 1.7
    slow set, -m slow          233 tests, 541 s CPU,                 340 tests, about 670 s CPU (the 233
                               31:52 wall at load 5-10               plus the moved ones, not re-run)
"""
import argparse
import os
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = {"fast": ["-m", "not slow"], "slow": ["-m", "slow"]}


def clear_bytecode():
    for folder in ROOT.glob("**/__pycache__"):
        if ".venv" not in folder.parts:
            shutil.rmtree(folder, ignore_errors=True)


def timed(args, env):
    """(wall s, CPU s of the process tree, last line of pytest's output)"""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args], cwd=ROOT, env=env,
                         capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    lines = [line for line in out.stdout.splitlines() if line.strip()]
    return wall, cpu, (lines[-1] if lines else out.stderr.strip()[-120:])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sets", nargs="*", choices=sorted(RUNS), default=[], help="test sets to run as well")
    args = parser.parse_args(argv)
    env = dict(os.environ)
    rows = []
    clear_bytecode()
    cold = dict(env, PYTHONDONTWRITEBYTECODE="1")  # as a fresh clone, every time
    rows.append(("collect, no bytecode cache", os.getloadavg()[0], *timed(["--collect-only"], cold)))
    warm = {k: v for k, v in env.items() if k != "PYTHONDONTWRITEBYTECODE"}
    timed(["--collect-only"], warm)  # writes the cache
    rows.append(("collect, bytecode cached", os.getloadavg()[0], *timed(["--collect-only"], warm)))
    clear_bytecode()
    for name in args.sets:
        rows.append((f"{name} set ({' '.join(RUNS[name])})", os.getloadavg()[0], *timed(RUNS[name], cold)))
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} CPUs, {sys.version.split()[0]}")
    print(f"| {'run':36} | load | wall s | CPU s | pytest says")
    print(f"|{'-' * 38}|------|--------|-------|------------")
    for name, load, wall, cpu, said in rows:
        print(f"| {name:36} | {load:4.1f} | {wall:6.1f} | {cpu:5.1f} | {said}")
    print(f"load average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
