"""Helpers the benchmarks share: a checkout of a baseline commit, and a script
run in a fresh interpreter against a given code tree (cold caches, the code
of that tree first on the path)."""
from __future__ import annotations

import contextlib
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]

# SIGTERM (kill, a scheduler) ends a benchmark as Ctrl-C does: its worktrees are removed on the way out
signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))


@contextlib.contextmanager
def worktree(rev):
    """A detached checkout of ``rev`` in a temporary folder (removed afterwards)."""
    tmp = tempfile.mkdtemp(prefix="pag-baseline-")
    path = pathlib.Path(tmp) / "tree"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(path), rev], check=True)
    try:
        yield path
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(path)], check=False)
        os.rmdir(tmp)


def fresh_env(tree) -> dict:
    """The environment of a fresh interpreter on ``tree``: it first on ``PYTHONPATH``,
    ``$PAG_SHARED`` pointing at this checkout's shared folder."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    if "PAG_SHARED" not in env:  # a worktree elsewhere does not see ../shared: point it at ours
        from pagenum.shared import shared_dir

        if shared_dir() is not None:
            env["PAG_SHARED"] = str(shared_dir())
    return env


def run_fresh(tree, script, *args):
    """Run ``script`` (Python source that prints one JSON line last) in a new
    interpreter with ``tree`` first on ``PYTHONPATH`` (:func:`fresh_env`); its JSON."""
    out = subprocess.run([sys.executable, "-c", script, *map(str, args)], capture_output=True, text=True,
                         env=fresh_env(tree), cwd=tree)
    if out.returncode:
        raise RuntimeError(f"benchmark script failed in {tree}:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def callgrind_instructions(argv, env=None, cwd=None) -> int:
    """The instructions valgrind's callgrind counts for the process ``argv`` (about 50x its
    time; a machine's load does not move them).  Without valgrind: one line, exit 2."""
    if shutil.which("valgrind") is None:
        print(f"{pathlib.Path(sys.argv[0]).name}: counting instructions needs valgrind on the PATH "
              "(apt install valgrind)", file=sys.stderr)
        raise SystemExit(2)
    out = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *map(str, argv)],
                         capture_output=True, text=True, env=env, cwd=cwd)
    found = re.search(r"Collected : (\d+)", out.stderr)
    if out.returncode or not found:
        raise RuntimeError(out.stderr[-2000:])
    return int(found.group(1))
