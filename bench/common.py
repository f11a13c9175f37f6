"""Helpers the benchmarks share: a checkout of a baseline commit, and a script
run in a fresh interpreter against a given code tree (cold caches, the code
of that tree first on the path)."""
from __future__ import annotations

import contextlib
import json
import os
import pathlib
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


def run_fresh(tree, script, *args):
    """Run ``script`` (Python source that prints one JSON line last) in a new
    interpreter with ``tree`` first on ``PYTHONPATH`` (and ``$PAG_SHARED`` set
    to this checkout's shared folder); its JSON."""
    env = dict(os.environ, PYTHONPATH=str(tree))
    if "PAG_SHARED" not in env:  # a worktree elsewhere does not see ../shared: point it at ours
        from pagenum.shared import shared_dir

        if shared_dir() is not None:
            env["PAG_SHARED"] = str(shared_dir())
    out = subprocess.run([sys.executable, "-c", script, *map(str, args)], capture_output=True, text=True,
                         env=env, cwd=tree)
    if out.returncode:
        raise RuntimeError(f"benchmark script failed in {tree}:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])
