"""Whole folders: a run's result folder built in a sibling folder and swapped in.

The new content is written in a sibling folder (with the files this run does not write
carried over as hard links) and swapped in by ``renameat2(RENAME_EXCHANGE)``, or, where
that is missing, by two renames under a journal; :func:`recover` (run whenever the
folder is declared again) completes a swap that was done and rolls back one that was
not, so a killed run leaves the old folder or the new one, never a mix.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import hashlib
import json
import os
import shutil
import stat
from pathlib import Path

from .base import TEMP_PREFIX, OutputError, resolved, temp_name

#: called with the name of each step of a whole-folder commit (the tests crash there)
_crash_point = None


def _step(name: str) -> None:
    if _crash_point is not None:
        _crash_point(name)


# -- whole folders: built beside, swapped in with one rename ------------------------------
RENAME_EXCHANGE = 2
AT_FDCWD = -100


def _renameat2():
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2                   # glibc 2.28+
    except (OSError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                   ctypes.c_uint]
    fn.restype = ctypes.c_int
    return fn


_RENAMEAT2 = _renameat2()


def _exchange(a: Path, b: Path) -> bool:
    """Swap two existing paths in one step (Linux ``renameat2(RENAME_EXCHANGE)``);
    False where the system or the file system cannot (the caller falls back)."""
    if _RENAMEAT2 is None:
        return False
    if _RENAMEAT2(AT_FDCWD, os.fsencode(a), AT_FDCWD, os.fsencode(b), RENAME_EXCHANGE) == 0:
        return True
    e = ctypes.get_errno()
    if e in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP, errno.ENOTSUP):
        return False
    raise OSError(e, os.strerror(e), str(b))


def _journal(folder: Path) -> Path:
    """The journal of a swap of ``folder``: beside it, named after it."""
    tag = hashlib.sha256(os.fsencode(folder.name)).hexdigest()[:16]
    return folder.parent / f"{TEMP_PREFIX}swap-{tag}"


def _fsync_dir(folder: Path) -> None:
    with contextlib.suppress(OSError):         # durability, best effort
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _write_journal(path: Path, doc: dict) -> None:
    tmp = path.parent / temp_name()
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(doc, f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    _fsync_dir(path.parent)


_HELD: dict[Path, list[int]] = {}      # parent -> [fd, holders] in this process


@contextlib.contextmanager
def _locked(folder: Path):
    """One swap of a folder's parent at a time (an advisory lock on the parent itself:
    nothing is left behind, and a killed holder releases it)."""
    try:
        import fcntl
    except ImportError:                      # no advisory locks: one writer assumed
        yield
        return
    parent = folder.parent
    if parent in _HELD:                       # this process holds it (two folders, one
        _HELD[parent][1] += 1                 # parent): a second flock would deadlock
    else:
        fd = os.open(parent, os.O_RDONLY)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
        except BaseException:
            os.close(fd)
            raise
        _HELD[parent] = [fd, 1]
    try:
        yield
    finally:
        _HELD[parent][1] -= 1
        if _HELD[parent][1] == 0:
            os.close(_HELD.pop(parent)[0])   # releases the lock


def _rmtree(path: Path) -> None:
    if path.is_symlink() or not path.is_dir():
        with contextlib.suppress(FileNotFoundError):
            os.unlink(path)
        return
    shutil.rmtree(path, ignore_errors=True)


def recover(folder) -> str | None:
    """Finish what a killed run left of a swap of ``folder``: a swap that was done is
    cleaned up, anything short of it rolled back (the folder as it was). Returns what was
    done (``"completed"``, ``"rolled back"``) or None when there was nothing to do."""
    folder = resolved(folder)
    journal = _journal(folder)
    if not os.path.lexists(journal):
        return None
    with _locked(folder):
        return _recover(folder, journal)


def _recover(folder: Path, journal: Path) -> str | None:
    try:
        doc = json.loads(journal.read_text(encoding="utf-8"))
        new, old = folder.parent / doc["new"], folder.parent / doc["old"]
        ino = doc.get("ino")
        if doc.get("folder") != folder.name or not all(
                n.startswith(TEMP_PREFIX) and "/" not in n for n in (doc["new"], doc["old"])):
            raise ValueError
    except FileNotFoundError:
        return None                            # recovered meanwhile by another run
    except (OSError, ValueError, KeyError, TypeError):
        os.unlink(journal)                    # a journal that is not one: nothing to undo
        return None
    try:
        st = os.lstat(folder)
    except FileNotFoundError:
        st = None
    if ino is not None and st is not None and st.st_ino == ino:
        done = "completed"                     # the new folder is in: drop the old one
        _rmtree(new)
        _rmtree(old)
    else:
        done = "rolled back"                   # the old folder stays, or comes back
        if st is None and old.is_dir():
            os.rename(old, folder)
        _rmtree(new)
    os.unlink(journal)
    _fsync_dir(folder.parent)
    return done


class Swap:
    """The new content of one whole folder, staged in a sibling folder."""

    def __init__(self, folder: Path, key):
        self.folder, self.key = folder, key
        self.journal = _journal(folder)
        self.new = folder.parent / temp_name()
        self.old = folder.parent / temp_name()
        self.names: set[str] = set()
        self.lock = None

    def begin(self) -> None:
        self.lock = _locked(self.folder)
        self.lock.__enter__()
        if os.path.lexists(self.journal):
            _recover(self.folder, self.journal)
        _write_journal(self.journal, {"folder": self.folder.name, "new": self.new.name,
                                      "old": self.old.name, "ino": None})
        os.mkdir(self.new, 0o700)

    def end(self) -> None:
        if self.lock is not None:
            self.lock.__exit__(None, None, None)
            self.lock = None

    def abandon(self) -> None:
        _rmtree(self.new)
        with contextlib.suppress(OSError):
            os.unlink(self.journal)
        self.end()

    def commit(self, dropped: set[Path], umask: int) -> None:
        """Carry over, then swap: after this the folder is wholly the new one."""
        exists = self.folder.is_dir()
        if exists:
            for entry in os.scandir(self.folder):
                p = self.folder / entry.name
                if entry.name in self.names or p in dropped:
                    continue
                self._carry(entry, p)
            os.chmod(self.new, stat.S_IMODE(os.stat(self.folder).st_mode))
        else:
            os.chmod(self.new, 0o777 & ~umask)
        _fsync_dir(self.new)
        _write_journal(self.journal, {"folder": self.folder.name, "new": self.new.name,
                                      "old": self.old.name,
                                      "ino": os.lstat(self.new).st_ino})
        _step("journal")
        if not exists:
            os.rename(self.new, self.folder)   # fails if a folder appeared meanwhile
            _step("renamed")
            gone = None
        elif _exchange(self.new, self.folder):
            _step("exchanged")
            gone = self.new                    # now holds the old folder
        else:                                  # two renames; the journal covers the gap
            os.rename(self.folder, self.old)
            _step("aside")
            try:
                os.rename(self.new, self.folder)
            except OSError:
                os.rename(self.old, self.folder)
                raise
            _step("renamed")
            gone = self.old
        _fsync_dir(self.folder.parent)
        if gone is not None:
            _rmtree(gone)
        _step("removed")
        with contextlib.suppress(OSError):
            os.unlink(self.journal)
        _fsync_dir(self.folder.parent)

    def _carry(self, entry, p: Path) -> None:
        """A file this run does not write goes over as a hard link (no bytes copied);
        a link is recreated."""
        dest = self.new / entry.name
        if entry.is_symlink():
            os.symlink(os.readlink(p), dest)
        elif entry.is_file(follow_symlinks=False):
            try:
                os.link(p, dest, follow_symlinks=False)
            except OSError:
                shutil.copy2(p, dest, follow_symlinks=False)
        else:
            kind = "folder" if entry.is_dir(follow_symlinks=False) else "special file"
            raise OutputError(f"a {kind} appeared in it during the run ({entry.name!r}); "
                              f"no output was changed", file=str(self.folder), key=self.key)
