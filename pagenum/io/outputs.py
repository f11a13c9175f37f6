"""Where a command writes: checked before any work, replaced as a whole or not at all, and only if ours.

* :func:`check_file` / :func:`check_folder` run before the work starts: the
  target is not a symbolic link, not an existing file (folder) of the wrong
  kind, not the input, not above the current folder, and its folder is
  writable.  They *claim* the target (a lock beside it, held through the
  commit, :mod:`pagenum.io.claims`), so a second run into the same place fails
  at once.  An existing target (a non-empty folder) is replaced only with
  ``force``, and only if the tools wrote it (:mod:`pagenum.io.markers`);
  otherwise the message names what is there.  An empty folder may be used.
* :func:`output_folder` is a transaction: the files are written into a
  hidden temporary folder beside the target, which gets the folder marker
  and the umask's mode and replaces the target (with ``force``) or becomes it
  only when the block ends without an exception; nothing is ever merged into
  an existing folder, and nothing the tools did not write is deleted.
* :func:`check_regenerable` lets a table command rewrite its own generated
  files (they say so on their first lines) but refuses any other file of the
  same name, ``force`` or not.

Every error is an :class:`~pagenum.errors.OutputError` that names the user's
path, never a temporary one.
"""
from __future__ import annotations

import contextlib
import json
import os
import shutil
import sys
import tempfile
from pathlib import Path

from ..errors import OutputError
from . import claims
from .files import WRITE_ERRORS, describe, umask
from .markers import FOLDER_MARKER, TOOL, file_is_ours, folder_marker_text, foreign_entries

NOT_OURS = f"(--force replaces only what {TOOL} wrote)"


def _writable(folder: Path, user_path) -> None:
    try:
        fd, probe = tempfile.mkstemp(prefix=".pagtoolkit-probe-", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise OutputError(f"{user_path}: cannot write in {folder}: {exc.strerror or exc}") from None


def _existing_ancestor(path: Path) -> Path:
    for folder in [path, *path.parents]:
        if folder.exists():
            return folder
    return Path("/")


def _same(a, b) -> bool:
    try:
        return Path(a).resolve() == Path(b).resolve()
    except OSError:
        return False


def _no_link(p: Path, option, path):
    if p.is_symlink():
        try:
            where = os.readlink(p)
        except OSError:
            where = "?"
        raise OutputError(f"{option} {path}: is a symbolic link (to {where[:80]}); give a real path (a link is "
                          "never replaced or followed for writing)")


def _names(entries, limit=3):
    shown = ", ".join(e if len(e) <= 40 else e[:37] + "..." for e in entries[:limit])
    return shown + (", ..." if len(entries) > limit else "")


def _claimed(p: Path, path, check, make_parents=False):
    """Claim ``p``, then run ``check`` under the lock; the claim is let go if it fails."""
    c = claims.claim(p, path, make_parents)
    try:
        check()
    except BaseException:
        c.release(remove_made=True)
        raise
    return c


def check_file(path, force=False, inputs=(), option="-o") -> Path:
    """Check (and claim) an output file before the work (see the module docstring)."""
    p = Path(path)
    _no_link(p, option, path)
    if p.is_dir():
        raise OutputError(f"{option} {path}: is a folder; give the name of a file to write")
    for i in inputs:
        if _same(p, i):
            raise OutputError(f"{option} {path}: is the input file; write to another file")
    folder = p.absolute().parent
    if not folder.is_dir():
        raise OutputError(f"{option} {path}: the folder {folder} does not exist")
    _writable(folder, path)

    def existing():
        if not os.path.lexists(p):
            return
        if not p.is_file():
            raise OutputError(f"{option} {path}: exists and is not a regular file; choose another name")
        if not file_is_ours(p):
            raise OutputError(f"{option} {path}: exists and was not written by {TOOL}; choose another name "
                              f"{NOT_OURS}")
        if not force:
            raise OutputError(f"{option} {path}: exists; use --force to replace it")

    _claimed(p.absolute(), f"{option} {path}", existing)
    return p


def _foreign_message(option, path, foreign):
    n = len(foreign)
    return (f"{option} {path}: exists and is not empty: holds {n} entr{'y' if n == 1 else 'ies'} not written by "
            f"{TOOL} ({_names(foreign)}); choose another folder {NOT_OURS}")


def check_folder(path, force=False, inputs=(), option="-o") -> Path:
    """Check (and claim) an output folder before the work (see the module docstring)."""
    p = Path(path)
    _no_link(p, option, path)
    target = p.absolute().resolve()
    if p.exists() and not p.is_dir():
        raise OutputError(f"{option} {path}: is a file; give a folder")
    cwd = Path.cwd().resolve()
    if target == cwd or target in cwd.parents:
        raise OutputError(f"{option} {path}: the output folder would contain the current folder; "
                          "give a new folder")
    for i in inputs:
        inp = Path(i).absolute().resolve()
        if inp == target or target in inp.parents:
            raise OutputError(f"{option} {path}: the input {i} lies inside it; give another folder")
    _writable(_existing_ancestor(target.parent), path)

    def existing():
        if not p.is_dir() or not any(p.iterdir()):
            return
        foreign = foreign_entries(p)
        if foreign:
            raise OutputError(_foreign_message(option, path, foreign))
        if not force:
            raise OutputError(f"{option} {path}: exists and is not empty; use --force to replace it as a whole")

    _claimed(p.absolute(), f"{option} {path}", existing, make_parents=True)
    return p


@contextlib.contextmanager
def output_folder(path, force=False, inputs=(), option="-o", command=TOOL):
    """Yield a temporary folder; on success it gets the folder marker (naming
    ``command``) and becomes ``path`` (replacing it as a whole where ``force``
    allows and the folder is ours), on any exception it is removed."""
    from ..about import installed_version

    p = check_folder(path, force, inputs, option)
    target = p.absolute()
    c = claims.held(target)
    ok = False
    try:
        try:
            tmp = Path(tempfile.mkdtemp(prefix=claims.temp_prefix(target), dir=target.parent))
        except OSError as exc:
            raise OutputError(f"{option} {path}: cannot create it: {describe(exc)}") from None
        claims.register_temp_folder(tmp, path)
        try:
            with open(tmp / FOLDER_MARKER, "w", encoding="utf-8") as fh:
                json.dump({"tool": TOOL, "temporary": True, "pid": os.getpid()}, fh)
            yield tmp
            with open(tmp / FOLDER_MARKER, "w", encoding="utf-8") as fh:
                fh.write(folder_marker_text(tmp, command, installed_version()))
            os.chmod(tmp, 0o777 & ~umask())
            _commit(tmp, target, path, option)
            ok = True
        except OSError as exc:
            if exc.errno in WRITE_ERRORS:
                raise OutputError(f"{option} {path}: {WRITE_ERRORS[exc.errno]}") from None
            raise
        finally:
            claims.forget_temp_folder(tmp)
            if not ok:
                shutil.rmtree(tmp, ignore_errors=True)
    finally:
        if c is not None:
            c.release(remove_made=not ok)


@contextlib.contextmanager
def _signals_held():
    """SIGINT, SIGTERM and SIGHUP wait until the block is done (then their handlers run)."""
    import signal

    held = {getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n)}
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    before = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)


def _commit(tmp: Path, target: Path, user_path, option):
    try:
        if os.path.lexists(target):
            foreign = foreign_entries(target) if target.is_dir() and not target.is_symlink() else [target.name]
            if foreign:  # it changed since the check before the work
                raise OutputError(_foreign_message(option, user_path, foreign))
            old = Path(tempfile.mkdtemp(prefix=claims.temp_prefix(target, "old"), dir=target.parent))
            old.rmdir()
            with _signals_held():  # no Ctrl-C/SIGTERM between the two renames
                os.rename(target, old)
                try:
                    os.rename(tmp, target)
                except OSError:
                    os.rename(old, target)
                    raise
            late = foreign_entries(old)
            if late:
                print(f"{user_path}: {_names(late)} appeared in it during the run; the earlier output, with "
                      f"them, is kept in {old.name}", file=sys.stderr)
            else:
                shutil.rmtree(old, ignore_errors=True)
        else:
            os.rename(tmp, target)
    except OSError as exc:
        raise OutputError(f"{option} {user_path}: cannot replace it: {describe(exc)}") from None


def check_regenerable(path, looks_generated, force=False):
    """Before a table command rewrites ``path``: an existing file must be one it
    generated (``looks_generated(first lines)``), ``force`` or not; the path is
    claimed (:mod:`pagenum.io.claims`) through its write."""
    p = Path(path)
    _no_link(p, "table", path)
    if p.is_dir():
        raise OutputError(f"{path}: is a folder, where a table file would be written")

    def existing():
        if not p.exists():
            return
        try:
            with open(p, encoding="utf-8", errors="replace") as fh:
                head = [fh.readline() for _ in range(5)]
        except OSError as exc:
            raise OutputError(f"{path}: cannot read it: {exc.strerror or exc}") from None
        if not looks_generated(head):
            raise OutputError(f"{path}: exists and was not generated by this command; move it away or choose "
                              f"another --out-dir {NOT_OURS}")

    folder = p.absolute().parent
    if folder.exists():
        _writable(folder, path)
        _claimed(p.absolute(), path, existing)
    return p


GENERATED = "Generated by `"


def check_table_files(out_dir, markers, force=False):
    """The paths of table files in ``out_dir``, checked before the work:
    ``markers`` maps each file name to a text its first lines contain when a
    table command wrote it (:data:`GENERATED` for Markdown, the header row for
    CSV).  Other existing files of those names are refused (``force`` or not)."""
    paths = []
    for name, marker in markers.items():
        path = Path(out_dir) / name
        check_regenerable(path, lambda head, m=marker: any(m in line for line in head), force)
        paths.append(path)
    return paths
