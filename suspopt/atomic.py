"""Output transactions: every file a command writes is complete or absent, and a run's
outputs appear together or not at all.

A command lists its outputs in an :class:`OutputSet` *before* the work (every target is
checked then), writes them inside :meth:`OutputSet.transaction`, and the set moves them
into place only when all were written::

    outs = OutputSet(inputs=[study_file])
    csv = outs.add(args.csv, key="csv")           # checked now: InputError if unusable
    ...solve...
    with outs.transaction() as tx:
        tx.write_text(csv, table)
        with tx.open(plot, "wb") as f:            # or tx.temp_path(plot) for a file name
            fig.savefig(f, format="png")
    # here every output is in place; on any exception none appeared or changed

Rules, and why:

- A target must not be an input of the run (same path or same file), nor another output
  of the run (after resolving symlinks), nor a folder.
- Devices, FIFOs and sockets are refused rather than written into: writing into one
  cannot be staged and undone, so "all or nothing" would not hold (and a FIFO without a
  reader blocks); replacing one (as a rename would, run as root) destroys it.
- A symlinked target is written *through*: its target gets the new content and the link
  stays a link, as shell redirection does; the temporary goes beside the link's target
  so the final rename stays within one file system.
- The folder must exist (or be one this set creates, :meth:`OutputSet.add_folder`) and
  must really accept a new file: a probe file is created and removed at once, which also
  catches read-only mounts and root on /proc, where permission bits say nothing.
- Temporaries have short fixed-length names (``.suspopt-`` and 8 random letters), so any final name
  within the file system's limit works; a final name over the limit is refused.
- Commit: an existing target is hard-linked to a backup, then every temporary is renamed
  over its target; a rename failing part-way puts the backups back.
- A folder declared ``whole`` (a run's result folder) is committed in one step instead:
  its new content is written in a sibling folder (with the files this run does not write
  carried over as hard links) and swapped in by ``renameat2(RENAME_EXCHANGE)``, or, where
  that is missing, by two renames under a journal; :func:`recover` (run whenever the
  folder is declared again) completes a swap that was done and rolls back one that was
  not, so a killed run leaves the old folder or the new one, never a mix. SIGINT and SIGTERM
  wait until the renames are done; before that SIGTERM unwinds like an exception, so the
  temporaries (and folders this set created) are removed.

Errors: an unusable target is an :class:`~suspopt.errors.InputError` (exit 2, found before
any work); a write failing later (disk full, file system gone read-only) is an
:class:`OutputError`, also an ``InputError`` so the command prints one line and exits 2:
nothing was written and the remedy is the user's (free space, another place).
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import hashlib
import json
import os
import secrets
import shutil
import signal
import stat
import threading
from dataclasses import dataclass
from pathlib import Path

from .errors import InputError

TEMP_PREFIX = ".suspopt-"
#: called with the name of each step of a whole-folder commit (the tests crash there)
_crash_point = None


def _step(name: str) -> None:
    if _crash_point is not None:
        _crash_point(name)


class OutputError(InputError):
    """An output could not be written; none of the run's outputs appeared or changed."""


class Terminated(SystemExit):
    """SIGTERM during a transaction: unwinds like an exception so temporaries go away."""

    def __init__(self):
        super().__init__(128 + signal.SIGTERM)


@dataclass(frozen=True)
class _Target:
    given: str      # as the caller wrote it (for messages)
    final: Path     # symlinks resolved: where the bytes end up
    key: str | None


def _resolve(path) -> Path:
    return Path(os.path.realpath(os.fspath(path)))


def _temp_name() -> str:
    return TEMP_PREFIX + secrets.token_hex(4)


def _name_max(folder: Path) -> int:
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):
        return 255


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISCHR, "character device"), (stat.S_ISBLK, "block device"),
                       (stat.S_ISFIFO, "FIFO"), (stat.S_ISSOCK, "socket")):
        if test(mode):
            return name
    return "special file"


def _why(err: OSError) -> str:
    return err.strerror or str(err)


class OutputSet:
    """The outputs of one run, checked up front and committed together."""

    def __init__(self, inputs=()):
        self._inputs: list[str] = []
        self._targets: dict[Path, _Target] = {}
        self._folders: dict[Path, str | None] = {}     # planned folders -> key
        self._probed: set[Path] = set()
        self._whole: dict[Path, str | None] = {}       # folders replaced as a whole
        self._dropped: set[Path] = set()               # their files not carried over
        for p in inputs:
            self.add_input(p)

    # -- declaring -----------------------------------------------------------------
    def add_input(self, path) -> None:
        """Declare an input of the run: no output may be (or become) this file."""
        self._inputs.append(os.fspath(path))
        for t in self._targets.values():
            self._not_an_input(t)

    def add(self, path, key: str | None = None) -> Path:
        """Check an output target now and reserve it; return where it will be written."""
        given = os.fspath(path)
        if not given:
            raise InputError("empty file name", key=key)
        if "\0" in given:
            raise InputError("file name contains a NUL character", file=repr(given), key=key)
        if given.endswith(("/", os.sep)) or os.path.basename(given) in (".", ".."):
            raise InputError("names a folder; give a file name", file=given, key=key)
        self._names_fit(given, key, last=False)     # the file's own name: _check
        parent = _resolve(os.path.dirname(given) or ".")
        # in a whole folder a name is an entry of the new folder: a link there is
        # replaced, not written through
        final = parent / os.path.basename(given) if parent in self._whole else _resolve(given)
        t = _Target(given, final, key)
        other = self._targets.get(t.final)
        if other is not None:
            raise InputError(f"is the same file as another output of this run "
                             f"({other.given})", file=given, key=key)
        self._check(t)
        for o in self._targets.values():
            if t.final.exists() and o.final.exists() and os.path.samefile(t.final, o.final):
                raise InputError(f"is the same file as another output of this run "
                                 f"({o.given})", file=given, key=key)
        self._targets[t.final] = t
        return t.final

    def add_folder(self, path, key: str | None = None, whole: bool = False) -> Path:
        """An output folder: created at the transaction if missing (and removed again if
        the run fails); files in it that this run does not write are left alone.

        With ``whole``, the folder is written as a whole: the transaction builds the new
        folder beside it and swaps it in with one rename (see :func:`_swap`), carrying
        over the files in it that this run does not write (and did not
        :meth:`discard`). Such a folder must hold files and symbolic links only, and
        must not be the current folder or hold it."""
        given = os.fspath(path)
        if not given:
            raise InputError("empty folder name", key=key)
        if "\0" in given:
            raise InputError("folder name contains a NUL character", file=repr(given), key=key)
        self._names_fit(given, key)
        # a dangling link is refused as such: resolved first, it would name its target
        for q in (Path(given), *Path(given).parents):
            if q.is_symlink() and not q.exists():
                raise InputError("is a broken symbolic link" if q == Path(given) else
                                 f"{str(q)!r} is a broken symbolic link", file=given, key=key)
        final = _resolve(given)
        missing = []
        probe = final
        while not probe.exists() and probe not in self._folders:
            missing.append(probe)
            probe = probe.parent
        if probe not in self._folders:
            if not probe.is_dir():
                what = "is not a folder" if probe == final else f"{str(probe)!r} is not a folder"
                raise InputError(what, file=given, key=key)
            self._writable(probe, given, key)
        limit = _name_max(probe)
        for m in missing:
            if len(os.fsencode(m.name)) > limit:
                raise InputError(f"folder name is {len(os.fsencode(m.name))} bytes, over the "
                                 f"limit of {limit} of this file system", file=given, key=key)
        if whole:
            self._check_whole(final, given, key)
            self._whole[final] = key
        for m in missing:
            self._folders.setdefault(m, key)
        self._folders.setdefault(final, key)
        return final

    def discard(self, path) -> None:
        """A file of a whole folder that the new folder does not carry over (an output of
        an earlier run that this one does not write)."""
        p = Path(os.fspath(path))
        self._dropped.add(_resolve(p.parent) / p.name)

    @staticmethod
    def _names_fit(given: str, key, last: bool = True) -> None:
        parts = Path(given).parts
        for part in parts if last else parts[:-1]:
            size = len(os.fsencode(part))
            limit = _name_max(Path(os.sep))
            if size > limit:
                raise InputError(f"a name in it is {size} bytes, over the limit of "
                                 f"{limit} of this file system",
                                 file=given[:80] + ("..." if len(given) > 80 else ""),
                                 key=key)

    def _check_whole(self, final: Path, given: str, key) -> None:
        parent = final.parent
        if parent == final:
            raise InputError("is the root folder: a run replaces its output folder as a "
                             "whole", file=given, key=key)
        cwd = _resolve(os.getcwd())
        if cwd == final or final in cwd.parents:
            raise InputError("is (or holds) the current folder: a run replaces its output "
                             "folder as a whole; give a folder of its own", file=given,
                             key=key)
        recover(final)
        if not final.exists():
            return
        if os.stat(final).st_dev != os.stat(parent).st_dev:
            raise InputError("is a mount point: a run replaces its output folder as a "
                             "whole by a rename in the folder above", file=given, key=key)
        for entry in os.scandir(final):
            if not (entry.is_symlink() or entry.is_file(follow_symlinks=False)):
                kind = "folder" if entry.is_dir(follow_symlinks=False) else "special file"
                raise InputError(f"holds a {kind} suspopt did not write ({entry.name!r}): a "
                                 f"run replaces its output folder as a whole and carries "
                                 f"over files only; move it out", file=given, key=key)
        if parent not in self._folders:
            self._writable(parent, given, key)

    def transaction(self) -> "_Transaction":
        """A context: write the outputs in it; they are committed when it ends cleanly."""
        return _Transaction(self)

    # -- checks --------------------------------------------------------------------
    def _check(self, t: _Target) -> None:
        folder, name = t.final.parent, t.final.name
        if folder not in self._folders:
            try:
                fst = os.stat(folder)
            except FileNotFoundError:
                raise InputError(f"output folder {str(folder)!r} does not exist",
                                 file=t.given, key=t.key) from None
            except NotADirectoryError:
                raise InputError(f"output folder {str(folder)!r} is not a folder",
                                 file=t.given, key=t.key) from None
            except OSError as err:
                raise InputError(f"output folder {str(folder)!r} cannot be used: {_why(err)}",
                                 file=t.given, key=t.key) from None
            if not stat.S_ISDIR(fst.st_mode):
                raise InputError(f"output folder {str(folder)!r} is not a folder",
                                 file=t.given, key=t.key)
        limit = _name_max(folder if folder.exists() else Path(os.sep))
        size = len(os.fsencode(name))
        if size > limit:
            raise InputError(f"file name is {size} bytes, over the limit of {limit} of this "
                             f"file system", file=t.given, key=t.key)
        self._check_type(t)
        self._not_an_input(t)
        if folder not in self._folders:
            self._writable(folder, t.given, t.key)

    def _check_type(self, t: _Target) -> None:
        try:
            st = os.lstat(t.final) if t.final.parent in self._whole else os.stat(t.final)
            if stat.S_ISLNK(st.st_mode):
                return
        except FileNotFoundError:
            return
        except OSError as err:                   # a symlink loop, a name too long, ...
            raise InputError(f"cannot be used as an output: {_why(err)}",
                             file=t.given, key=t.key) from None
        if stat.S_ISDIR(st.st_mode):
            raise InputError("is a folder; give a file name", file=t.given, key=t.key)
        if not stat.S_ISREG(st.st_mode):
            kind = _kind(st.st_mode)
            raise InputError(f"is a {kind}, not a regular file: outputs are written whole "
                             f"and moved into place, which would replace the {kind} "
                             f"(leave the option out to skip this output)",
                             file=t.given, key=t.key)

    def _not_an_input(self, t: _Target) -> None:
        for inp in self._inputs:
            same = _resolve(inp) == t.final
            if not same and t.final.exists() and os.path.exists(inp):
                same = os.path.samefile(inp, t.final)
            if same:
                raise InputError(f"is an input of this run ({inp}); refusing to overwrite it",
                                 file=t.given, key=t.key)

    def _writable(self, folder: Path, given: str, key: str | None) -> None:
        if folder in self._probed:
            return
        probe = folder / _temp_name()
        try:
            os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
            os.unlink(probe)
        except OSError as err:
            raise InputError(f"cannot write in folder {str(folder)!r}: {_why(err)}",
                             file=given, key=key) from None
        self._probed.add(folder)

    def _target(self, path) -> _Target:
        p = Path(os.fspath(path))
        parent = _resolve(p.parent)
        final = parent / p.name if parent in self._whole else _resolve(p)
        t = self._targets.get(final)
        if t is None:                 # not declared up front: check it now
            self.add(path)
            t = self._targets[final]
        return t


class _Signals:
    """SIGTERM raises :class:`Terminated` (so ``finally`` runs); while held, SIGINT and
    SIGTERM wait until the hold ends. Only default handlers are replaced."""

    def __init__(self):
        self.saved: dict[int, object] = {}
        self.holding = False
        self.pending: int | None = None

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            for sig, default in ((signal.SIGTERM, signal.SIG_DFL),
                                 (signal.SIGINT, signal.default_int_handler)):
                if signal.getsignal(sig) is default:
                    self.saved[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc):
        for sig, old in self.saved.items():
            signal.signal(sig, old)

    def _handle(self, signum, frame):
        if self.holding:
            self.pending = signum
        else:
            self._raise(signum)

    @staticmethod
    def _raise(signum):
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise Terminated()


class _Transaction:
    """Stages files as temporaries beside their targets; see :class:`OutputSet`."""

    def __init__(self, outputs: OutputSet):
        self._set = outputs
        self._staged: dict[Path, tuple[_Target, Path]] = {}
        self._created: list[Path] = []
        self._swaps: dict[Path, _Swap] = {}
        self._signals = _Signals()

    # -- writing -------------------------------------------------------------------
    def write_text(self, path, text: str, encoding: str = "utf-8") -> None:
        with self.open(path, "w", encoding=encoding) as f:
            f.write(text)

    def write_bytes(self, path, data: bytes) -> None:
        with self.open(path, "wb") as f:
            f.write(data)

    @contextlib.contextmanager
    def open(self, path, mode: str = "w", encoding: str | None = None):
        """A file object on the temporary of ``path``; an OSError in the block is this
        output failing (reported as :class:`OutputError`)."""
        if "b" not in mode:
            encoding = encoding or "utf-8"
        with self.temp_path(path) as tmp:
            with open(tmp, mode, encoding=encoding) as f:
                yield f

    @contextlib.contextmanager
    def temp_path(self, path):
        """The temporary's file name, for writers that take a name (``savefig``)."""
        t, tmp = self._stage(path)
        try:
            yield str(tmp)
            fd = os.open(tmp, os.O_RDONLY)
            try:
                os.fsync(fd)                   # on disk before the rename makes it visible
            finally:
                os.close(fd)
        except OSError as err:
            raise OutputError(f"could not write: {_why(err)}; no output was changed",
                              file=t.given, key=t.key) from None

    def _stage(self, path) -> tuple[_Target, Path]:
        t = self._set._target(path)
        if t.final in self._staged:           # written twice: the last write wins
            return self._staged[t.final]
        swap = self._swaps.get(t.final.parent)
        if swap is not None:                  # straight into the new folder
            tmp = swap.new / t.final.name
            try:
                os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
            except OSError as err:
                raise OutputError(f"could not write: {_why(err)}; no output was changed",
                                  file=t.given, key=t.key) from None
            swap.names.add(t.final.name)
            self._staged[t.final] = (t, tmp)
            return t, tmp
        while True:
            tmp = t.final.parent / _temp_name()
            try:
                os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
                break
            except FileExistsError:
                continue
            except OSError as err:
                raise OutputError(f"could not write: {_why(err)}; no output was changed",
                                  file=t.given, key=t.key) from None
        self._staged[t.final] = (t, tmp)
        return t, tmp

    # -- the context ---------------------------------------------------------------
    def __enter__(self):
        self._signals.__enter__()
        try:
            self._make_folders()
        except BaseException:
            self._discard()
            self._signals.__exit__(None, None, None)
            raise
        return self

    def __exit__(self, exc_type, exc, tb):
        sig = self._signals
        sig.holding = True                 # nothing interrupts the commit or the clean-up
        try:
            if exc_type is None:
                try:
                    self._commit()
                except BaseException:
                    self._discard()
                    raise
            else:
                self._discard()
        finally:
            sig.holding = False
            pending, sig.pending = sig.pending, None
            sig.__exit__(None, None, None)
        if pending is not None and exc_type is None:
            sig._raise(pending)            # a signal that waited for the commit
        return False

    def _make_folders(self) -> None:
        for folder, key in sorted(self._set._folders.items(), key=lambda kv: len(kv[0].parts)):
            if folder in self._set._whole:
                swap = _Swap(folder, key)
                self._swaps[folder] = swap
                try:
                    swap.begin()
                except OSError as err:
                    swap.abandon()
                    del self._swaps[folder]
                    raise OutputError(f"could not prepare the new folder: {_why(err)}",
                                      file=str(folder), key=key) from None
                continue
            try:
                os.mkdir(folder)
                self._created.append(folder)
            except FileExistsError:
                if not folder.is_dir():
                    raise OutputError("is not a folder", file=str(folder), key=key) from None
            except OSError as err:
                raise OutputError(f"could not create the folder: {_why(err)}",
                                  file=str(folder), key=key) from None

    def _discard(self) -> None:
        for _t, tmp in self._staged.values():
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
        self._staged.clear()
        for swap in self._swaps.values():
            swap.abandon()
        self._swaps.clear()
        for folder in reversed(self._created):
            with contextlib.suppress(OSError):   # not empty: someone else put files there
                os.rmdir(folder)
        self._created.clear()

    def _commit(self) -> None:
        whole = [(t, tmp) for t, tmp in self._staged.values() if t.final.parent in self._swaps]
        staged = [(t, tmp) for t, tmp in self._staged.values()
                  if t.final.parent not in self._swaps]
        for t, _tmp in staged + whole:           # the filesystem may have changed meanwhile
            self._set._check_type(t)
        umask = os.umask(0)
        os.umask(umask)
        for t, tmp in whole:                     # a replaced file's mode, else the usual
            try:
                st = os.lstat(t.final)
                mode = stat.S_IMODE(st.st_mode) if stat.S_ISREG(st.st_mode) else None
            except FileNotFoundError:
                mode = None
            os.chmod(tmp, 0o666 & ~umask if mode is None else mode)
        self._commit_files(staged, umask)
        for folder, swap in list(self._swaps.items()):
            try:
                swap.commit(self._set._dropped, umask)
            except OSError as err:
                raise OutputError(f"could not move the new folder into place: {_why(err)}; "
                                  f"no output was changed", file=str(folder),
                                  key=swap.key) from None
            finally:
                swap.end()
        self._swaps.clear()
        self._staged.clear()
        self._created.clear()

    def _commit_files(self, staged, umask) -> None:
        backups: dict[Path, Path] = {}
        existed: set[Path] = set()
        done: list[_Target] = []
        current: _Target | None = None
        try:
            for t, tmp in staged:
                current = t
                try:
                    st = os.stat(t.final)
                except FileNotFoundError:
                    os.chmod(tmp, 0o666 & ~umask)    # mkstemp-like 0600 -> the usual mode
                    continue
                existed.add(t.final)
                os.chmod(tmp, stat.S_IMODE(st.st_mode))
                if os.geteuid() == 0:                # root keeps the owner of what it replaces
                    with contextlib.suppress(OSError):
                        os.chown(tmp, st.st_uid, st.st_gid)
                backup = t.final.parent / _temp_name()
                with contextlib.suppress(OSError):   # no hard links here: no undo for this one
                    os.link(t.final, backup)
                    backups[t.final] = backup
            for t, tmp in staged:
                current = t
                os.replace(tmp, t.final)
                done.append(t)
        except OSError as err:
            for t in reversed(done):                 # put back what was there before
                with contextlib.suppress(OSError):
                    if t.final in backups:
                        os.replace(backups.pop(t.final), t.final)
                    elif t.final not in existed:     # new: remove; replaced: no undo
                        os.unlink(t.final)
            raise OutputError(f"could not move the output into place: {_why(err)}; "
                              f"no output was changed", file=current.given,
                              key=current.key) from None
        finally:
            for b in backups.values():
                with contextlib.suppress(OSError):
                    os.unlink(b)
        for folder in {t.final.parent for t, _ in staged}:
            with contextlib.suppress(OSError):       # durability of the renames, best effort
                fd = os.open(folder, os.O_RDONLY)
                try:
                    os.fsync(fd)
                finally:
                    os.close(fd)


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
    tmp = path.parent / _temp_name()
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
    folder = _resolve(folder)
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


class _Swap:
    """The new content of one whole folder, staged in a sibling folder."""

    def __init__(self, folder: Path, key):
        self.folder, self.key = folder, key
        self.journal = _journal(folder)
        self.new = folder.parent / _temp_name()
        self.old = folder.parent / _temp_name()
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


def write_text(path, text: str, *, tx: _Transaction | None = None, key: str | None = None,
               inputs=()) -> None:
    """Write text in the transaction ``tx``, or on its own: atomically, checked like
    any output of an :class:`OutputSet`."""
    with write_file(path, "w", tx=tx, key=key, inputs=inputs) as f:
        f.write(text)


@contextlib.contextmanager
def write_file(path, mode: str = "w", *, tx: _Transaction | None = None,
               key: str | None = None, inputs=()):
    """A file object for ``path`` staged in ``tx``, or in a one-file transaction."""
    if tx is not None:
        with tx.open(path, mode) as f:
            yield f
        return
    outs = OutputSet(inputs)
    outs.add(path, key=key)
    with outs.transaction() as own, own.open(path, mode) as f:
        yield f


@contextlib.contextmanager
def atomic_path(path, *, key: str | None = None, inputs=()):
    """A temporary file name for ``path``, moved into place if the block succeeds."""
    outs = OutputSet(inputs)
    outs.add(path, key=key)
    with outs.transaction() as tx, tx.temp_path(path) as tmp:
        yield tmp
