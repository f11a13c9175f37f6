"""One run at a time per output: a lock beside the target, and the temporaries a killed run left.

A run that writes ``DIR/NAME`` (a file or a folder) first *claims* it: it
holds an exclusive ``fcntl.flock`` on ``DIR/.NAME.pagtoolkit-lock`` (its
content ``pagtoolkit-lock PID``) from the check before the work through the
commit, and removes the lock file at the end.  The file is made whole (written
under a temporary name and linked into place), so a file of that name with
other content, an empty one or a symlink is the user's: it is never taken
over or removed, and the run is refused with one line.  A second run into the same place fails at once with one
line naming the pid of the first.  The lock file is unlinked while it is still
locked; a run that locked an unlinked file notices (its inode is no longer the
one of the name) and tries again, so unlink races are safe.  A forked worker
process closes its copies of the lock descriptors (it never unlocks them).

Temporaries are named ``.NAME.pagtoolkit-tmp-PID-XXXXXXXX`` (and, for the old
folder set aside during a swap, ``.NAME.pagtoolkit-old-PID-...``): the name
says what they belong to, which tool made them and which process.  A run
that claims ``NAME`` owns every such temporary of a process that is gone (the
lock was free, so no live run writes there): :func:`claim` removes them (a
folder only where it holds pagtoolkit's marker or nothing), restores a set-aside
old folder whose target vanished, and says so in one line on stderr.
"""
from __future__ import annotations

import atexit
import contextlib
import errno
import os
import re
import shutil
import sys
from pathlib import Path

from ..errors import OutputError
from .markers import FOLDER_MARKER, read_marker

try:
    import fcntl
except ImportError:  # not POSIX: the lock file is written, but nothing holds it
    fcntl = None

TEMP = "pagtoolkit-{kind}-{pid}-"
LOCK_SUFFIX = "pagtoolkit-lock"
LOCK_TEXT = re.compile(rb"pagtoolkit-lock \d+\n")  # what the tools write in a lock file, from its creation on


def lock_path(target: Path) -> Path:
    """The lock file of ``target`` (module docstring)."""
    return target.parent / f".{target.name}.{LOCK_SUFFIX}"
_HELD = {}  # absolute target -> Claim held by this process
_TEMP_FOLDERS = {}  # absolute temporary folder -> the user's name of the folder it will become


def temp_prefix(target: Path, kind="tmp") -> str:
    """The name prefix of a temporary of ``target`` (see the module docstring)."""
    return f".{target.name}." + TEMP.format(kind=kind, pid=os.getpid())


def _temp_pattern(name):
    return re.compile(rf"^\.{re.escape(name)}\.pagtoolkit-(tmp|old)-(\d+)-[A-Za-z0-9_]+$")


def alive(pid: int) -> bool:
    """Whether a process ``pid`` exists (of any user)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class Claim:
    """The lock of one output target, held by this process."""

    def __init__(self, target: Path, user, fd: int, lock: Path, previous_pid, made):
        self.target, self.user, self.fd, self.lock = target, user, fd, lock
        self.previous_pid, self.made = previous_pid, made

    def release(self, remove_made=False):
        """Unlink the lock file (still locked), then close it; ``remove_made``:
        also remove the empty parent folders this claim created."""
        if _HELD.get(self.target) is self:
            del _HELD[self.target]
        with contextlib.suppress(OSError):
            if os.path.samestat(os.stat(self.lock), os.fstat(self.fd)):
                os.unlink(self.lock)
        with contextlib.suppress(OSError):
            os.close(self.fd)
        if remove_made:
            for folder in self.made:  # innermost first; only if empty
                with contextlib.suppress(OSError):
                    folder.rmdir()


def _read_pid(fd):
    with contextlib.suppress(OSError, ValueError):
        text = os.pread(fd, 64, 0).decode("ascii", "replace").split()
        return int(text[1]) if len(text) == 2 else None
    return None


def _ours(fd) -> bool:
    """Whether the lock file's content is what the tools write (module docstring)."""
    try:
        return LOCK_TEXT.fullmatch(os.pread(fd, 64, 0)) is not None
    except OSError:
        return False


def _locked(fd) -> bool:
    """Take the exclusive lock of ``fd`` without waiting: False if another process holds it."""
    if fcntl is None:
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as exc:
        if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            return False
        raise
    return True


def _create(lock: Path, target: Path):
    """A new lock file, locked, with its content from the start (written under a temporary name of
    ``target`` and linked into place): its fd, or None if ``lock`` exists already."""
    tmp = lock.parent / f"{temp_prefix(target)}lock"
    fd = os.open(tmp, os.O_RDWR | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC | os.O_NOFOLLOW, 0o666)
    try:
        os.pwrite(fd, f"{LOCK_SUFFIX} {os.getpid()}\n".encode("ascii"), 0)
        _locked(fd)
        try:
            os.link(tmp, lock)
        except OSError as exc:  # a file system without hard links: rename, which fails on nothing but races
            if exc.errno not in (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EMLINK) or lock.exists():
                raise
            os.rename(tmp, lock)
    except FileExistsError:
        os.close(fd)
        return None
    except BaseException:
        os.close(fd)
        raise
    finally:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
    return fd


def _lock(lock: Path, user, target: Path):
    """``(fd, pid of a dead earlier holder or None)`` of the locked ``lock`` file.  A lock file is made whole
    (:func:`_create`), so one without the tools' content (empty included), or a symlink, is the user's."""
    foreign = OutputError(f"{user}: a file {lock.name} is beside it that pagtoolkit did not write; remove it "
                          "or choose another output")
    while True:
        try:
            fd = _create(lock, target)
            if fd is not None:
                return fd, None
            fd = os.open(lock, os.O_RDWR | os.O_CLOEXEC | os.O_NOFOLLOW)
        except FileNotFoundError:
            continue  # the holder unlinked it meanwhile: make it anew
        except OSError as exc:
            if exc.errno == errno.ELOOP:
                raise foreign from None
            raise OutputError(f"{user}: cannot create the lock file {lock.name} beside it: "
                              f"{exc.strerror or exc}") from None
        try:
            got = _locked(fd)
        except OSError as exc:
            os.close(fd)
            raise OutputError(f"{user}: cannot lock {lock.name}: {exc.strerror or exc}") from None
        if not got:
            pid = _read_pid(fd)
            os.close(fd)
            who = f"pid {pid}" if pid else "another process"
            raise OutputError(f"{user}: another pagtoolkit run ({who}) is writing it; wait for that run to "
                              f"end or choose another output") from None
        try:
            same = os.path.samestat(os.stat(lock, follow_symlinks=False), os.fstat(fd))
        except FileNotFoundError:
            same = False
        if not same:
            os.close(fd)  # the holder unlinked it meanwhile: lock the new one
            continue
        if not _ours(fd):
            os.close(fd)  # unlocks it: the user's file, untouched
            raise foreign
        previous = _read_pid(fd)  # a lock left by a run that was killed: taken over
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{LOCK_SUFFIX} {os.getpid()}\n".encode("ascii"), 0)
        return fd, previous


def held(target) -> Claim | None:
    """The claim of this process on ``target``, if any."""
    return _HELD.get(Path(target).absolute())


def claim(target, user=None, make_parents=False) -> Claim:
    """Claim ``target`` for this process (re-entrant); ``make_parents``: create
    its missing parent folders (removed again if the run fails); cleans stale
    temporaries (module docstring)."""
    target = Path(target).absolute()
    user = target if user is None else user
    if target in _HELD:
        return _HELD[target]
    made = [f for f in [target.parent, *target.parent.parents] if not f.exists()]
    if made and not make_parents:
        raise OutputError(f"{user}: cannot write: No such file or directory ({target.parent})")
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{user}: cannot create its folder {target.parent}: {exc.strerror or exc}") from None
    try:
        fd, previous = _lock(lock_path(target), user, target)
    except BaseException:
        for folder in made:
            with contextlib.suppress(OSError):
                folder.rmdir()
        raise
    c = _HELD[target] = Claim(target, user, fd, lock_path(target), previous, made)
    try:
        clean_stale(target, user, previous)
    except BaseException:
        c.release(remove_made=True)
        raise
    return c


def _ours_or_empty(folder: Path) -> bool:
    try:
        names = os.listdir(folder)
    except OSError:
        return False
    return not names or read_marker(folder / FOLDER_MARKER) is not None


def clean_stale(target: Path, user, previous_pid=None):
    """Remove (or restore) the temporaries of ``target`` whose process is gone
    or was the earlier holder of the now free lock; one line on stderr."""
    pattern = _temp_pattern(target.name)
    try:
        names = sorted(os.listdir(target.parent))
    except OSError:
        return
    removed, restored, kept = [], None, []
    for name in names:
        m = pattern.match(name)
        if not m:
            continue
        pid = int(m.group(2))
        if pid == os.getpid() or (alive(pid) and pid != previous_pid):
            continue
        path = target.parent / name
        if path.is_dir() and not path.is_symlink():
            if not _ours_or_empty(path):
                kept.append(name)
                continue
            if m.group(1) == "old" and not os.path.lexists(target) and restored is None:
                with contextlib.suppress(OSError):
                    os.rename(path, target)
                    restored = name
                    continue
            shutil.rmtree(path, ignore_errors=True)
        else:
            with contextlib.suppress(OSError):
                os.unlink(path)
        removed.append(name)
    parts = []
    if removed:
        parts.append(f"removed {len(removed)} temporar{'y' if len(removed) == 1 else 'ies'} of an interrupted "
                     f"earlier run ({', '.join(removed[:3])}{', ...' if len(removed) > 3 else ''})")
    if restored:
        parts.append(f"restored it from {restored}, which an interrupted --force run had set aside")
    if kept:
        parts.append(f"left {', '.join(kept[:3])} alone (it holds files without pagtoolkit's marker)")
    if parts:
        print(f"{user}: {'; '.join(parts)}", file=sys.stderr)


@contextlib.contextmanager
def scope():
    """The claims made in the block and still held at its end are let go
    (a library call that checked its output and then failed)."""
    before = set(_HELD)
    try:
        yield
    finally:
        for target in set(_HELD) - before:
            _HELD[target].release(remove_made=True)


def release_all():
    """Release every claim of this process (the end of a command, whatever happened)."""
    for c in list(_HELD.values()):
        c.release(remove_made=True)


def register_temp_folder(tmp: Path, user):
    """``tmp`` will become the user's folder ``user``: files written in it need no lock of their own."""
    _TEMP_FOLDERS[Path(tmp).absolute()] = user


def forget_temp_folder(tmp: Path):
    _TEMP_FOLDERS.pop(Path(tmp).absolute(), None)


def user_name(path):
    """The name the user knows ``path`` by: a file in a temporary output folder is
    named inside the output folder it becomes; any other path is itself."""
    p = Path(os.path.abspath(os.fspath(path)))
    for folder in [p.parent, *p.parent.parents]:
        if folder in _TEMP_FOLDERS:
            return Path(_TEMP_FOLDERS[folder]) / p.relative_to(folder)
    return path


def in_temp_folder(path) -> bool:
    """Whether ``path`` lies in a temporary output folder of this process."""
    p = Path(os.path.abspath(os.fspath(path)))
    return any(folder in _TEMP_FOLDERS for folder in p.parents)


def _close_in_child():
    for c in list(_HELD.values()):  # the parent's lock stays: only close, never unlock
        with contextlib.suppress(OSError):
            os.close(c.fd)
    _HELD.clear()
    _TEMP_FOLDERS.clear()


os.register_at_fork(after_in_child=_close_in_child)
atexit.register(release_all)
