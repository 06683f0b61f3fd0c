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
  over its target; a rename failing part-way puts the backups back. SIGINT and SIGTERM
  wait until the renames are done; before that SIGTERM unwinds like an exception, so the
  temporaries (and folders this set created) are removed.

Errors: an unusable target is an :class:`~suspopt.errors.InputError` (exit 2, found before
any work); a write failing later (disk full, file system gone read-only) is an
:class:`OutputError`, also an ``InputError`` so the command prints one line and exits 2:
nothing was written and the remedy is the user's (free space, another place).
"""

from __future__ import annotations

import contextlib
import os
import secrets
import signal
import stat
import threading
from dataclasses import dataclass
from pathlib import Path

from .errors import InputError

TEMP_PREFIX = ".suspopt-"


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
        t = _Target(given, _resolve(given), key)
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

    def add_folder(self, path, key: str | None = None) -> Path:
        """An output folder: created at the transaction if missing (and removed again if
        the run fails); files in it that this run does not write are left alone."""
        given = os.fspath(path)
        if not given:
            raise InputError("empty folder name", key=key)
        if "\0" in given:
            raise InputError("folder name contains a NUL character", file=repr(given), key=key)
        final = _resolve(given)
        missing = []
        probe = final
        while not probe.exists() and probe not in self._folders:
            if probe.is_symlink():                 # a dangling or looping link
                raise InputError("is a broken symbolic link", file=given, key=key)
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
        for m in missing:
            self._folders.setdefault(m, key)
        self._folders.setdefault(final, key)
        return final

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
            st = os.stat(t.final)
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
        final = _resolve(path)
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
        for folder in reversed(self._created):
            with contextlib.suppress(OSError):   # not empty: someone else put files there
                os.rmdir(folder)
        self._created.clear()

    def _commit(self) -> None:
        staged = list(self._staged.values())
        for t, _tmp in staged:                   # the filesystem may have changed meanwhile
            self._set._check_type(t)
        umask = os.umask(0)
        os.umask(umask)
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
        self._staged.clear()
        self._created.clear()
        for folder in {t.final.parent for t, _ in staged}:
            with contextlib.suppress(OSError):       # durability of the renames, best effort
                fd = os.open(folder, os.O_RDONLY)
                try:
                    os.fsync(fd)
                finally:
                    os.close(fd)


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
