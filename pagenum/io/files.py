"""Writing files so that a reader never sees half of one.

:func:`atomic_output` writes into a temporary file beside the target
(``.NAME.pagtoolkit-tmp-PID-...``, :mod:`pagenum.io.claims`) and renames it
over the target only when the block ends without an exception (Ctrl-C,
SIGTERM and SIGHUP included), so an interrupted run leaves no partial file.
The target is claimed (locked) for the write unless the command claimed it
before its work (:func:`pagenum.io.outputs.check_file`) or it lies in a
temporary output folder.  A failure of writing (a full disk, a quota, a
read-only file system) names the user's file, never the temporary one:
``out/multipatch.vtu: no space left on the device``.  Used by every writer of
:mod:`pagenum` and :mod:`paramopt`.
"""
from __future__ import annotations

import contextlib
import csv
import errno
import io
import os
import tempfile
from pathlib import Path

from ..errors import OutputError
from . import claims
from .markers import sha256_of, sidecar, sidecar_text

WRITE_ERRORS = {errno.ENOSPC: "no space left on the device", errno.EDQUOT: "the disk quota is exceeded",
                errno.EFBIG: "the file is too large for the file system",
                errno.EROFS: "the file system is read-only", errno.EIO: "input/output error of the device"}


def describe(exc: OSError) -> str:
    """What went wrong, in the words of :data:`WRITE_ERRORS` where it is one of them."""
    return WRITE_ERRORS.get(exc.errno) or exc.strerror or str(exc)


@contextlib.contextmanager
def naming(user, temporary=None):
    """An ``OSError`` of writing (:data:`WRITE_ERRORS`) raised in the block, or
    any ``OSError`` about the file ``temporary``, becomes an
    :class:`~pagenum.errors.OutputError` naming ``user``."""
    try:
        yield
    except OSError as exc:
        if exc.errno in WRITE_ERRORS:
            raise OutputError(f"{user}: {WRITE_ERRORS[exc.errno]}") from None
        if temporary is not None and exc.filename is not None and os.fspath(exc.filename) == os.fspath(temporary):
            raise OutputError(f"{user}: cannot write: {describe(exc)}") from None
        raise


def umask() -> int:
    """The process's umask (read without changing it where /proc tells it)."""
    with contextlib.suppress(OSError, ValueError):
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _replace_small(path: Path, text: str, prefix: str):
    fd, tmp = tempfile.mkstemp(prefix=prefix, dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o666 & ~umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_output(path, mode="w", mark_beside=False):
    """Open a temporary file beside ``path``; rename it to ``path`` only when
    the block ends without an exception.  The file gets the usual permissions
    (``0666`` minus the umask).  ``mark_beside``: the format holds no marker of
    its own, so a sidecar records the SHA-256 of what was written
    (:mod:`pagenum.io.markers`).  A failure of these file operations is an
    :class:`~pagenum.errors.OutputError` naming ``path`` as the user knows it."""
    user = claims.user_name(path)
    path = os.fspath(path)
    target = Path(os.path.abspath(path))
    inside = claims.in_temp_folder(target)
    owner = None if inside else (claims.held(target) or claims.claim(target, user))
    ok = False
    try:
        try:
            fd, tmp = tempfile.mkstemp(prefix=claims.temp_prefix(target), dir=target.parent)
        except OSError as exc:
            raise OutputError(f"{user}: cannot write: {describe(exc)}") from None
        try:
            with naming(user, tmp):
                with os.fdopen(fd, mode, encoding=None if "b" in mode else "utf-8",
                               newline=None if "b" in mode else "\n") as fh:
                    yield fh
                    fh.flush()
                    os.fsync(fh.fileno())
            try:
                os.chmod(tmp, 0o666 & ~umask())
                if mark_beside:
                    _replace_small(sidecar(target), sidecar_text(target.name, sha256_of(tmp)),
                                   claims.temp_prefix(target))
                os.replace(tmp, target)
            except OSError as exc:
                raise OutputError(f"{user}: cannot write: {describe(exc)}") from None
        except BaseException:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            raise
        if not mark_beside and not inside:
            with contextlib.suppress(OSError):  # it described bytes that are no longer there
                os.unlink(sidecar(target))
        ok = True
    finally:
        if owner is not None:
            owner.release(remove_made=not ok)


def csv_text(rows, columns) -> str:
    """Rows (dicts) as CSV text with a header, ``\\n`` line ends (for the tables/ files)."""
    out = io.StringIO()
    writer = csv.DictWriter(out, columns, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return out.getvalue()
