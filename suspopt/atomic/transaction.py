"""The transaction of an output set: files staged as temporaries beside their targets,
committed together (whole folders by :mod:`.swap`), SIGINT and SIGTERM held while the
renames run (see :mod:`suspopt.atomic`)."""

from __future__ import annotations

import contextlib
import os
import signal
import stat
import threading
from pathlib import Path

from .base import OutputError, Target, Terminated, temp_name, why
from .swap import Swap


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


class Transaction:
    """Stages files as temporaries beside their targets; see :class:`OutputSet`."""

    def __init__(self, outputs):             # an OutputSet (.outputs)
        self._set = outputs
        self._staged: dict[Path, tuple[Target, Path]] = {}
        self._created: list[Path] = []
        self._swaps: dict[Path, Swap] = {}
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
            raise OutputError(f"could not write: {why(err)}; no output was changed",
                              file=t.given, key=t.key) from None

    def _stage(self, path) -> tuple[Target, Path]:
        t = self._set._target(path)
        if t.final in self._staged:           # written twice: the last write wins
            return self._staged[t.final]
        swap = self._swaps.get(t.final.parent)
        if swap is not None:                  # straight into the new folder
            tmp = swap.new / t.final.name
            try:
                os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
            except OSError as err:
                raise OutputError(f"could not write: {why(err)}; no output was changed",
                                  file=t.given, key=t.key) from None
            swap.names.add(t.final.name)
            self._staged[t.final] = (t, tmp)
            return t, tmp
        while True:
            tmp = t.final.parent / temp_name()
            try:
                os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
                break
            except FileExistsError:
                continue
            except OSError as err:
                raise OutputError(f"could not write: {why(err)}; no output was changed",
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
                swap = Swap(folder, key)
                self._swaps[folder] = swap
                try:
                    swap.begin()
                except OSError as err:
                    swap.abandon()
                    del self._swaps[folder]
                    raise OutputError(f"could not prepare the new folder: {why(err)}",
                                      file=str(folder), key=key) from None
                continue
            try:
                os.mkdir(folder)
                self._created.append(folder)
            except FileExistsError:
                if not folder.is_dir():
                    raise OutputError("is not a folder", file=str(folder), key=key) from None
            except OSError as err:
                raise OutputError(f"could not create the folder: {why(err)}",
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
                raise OutputError(f"could not move the new folder into place: {why(err)}; "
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
        done: list[Target] = []
        current: Target | None = None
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
                backup = t.final.parent / temp_name()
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
            raise OutputError(f"could not move the output into place: {why(err)}; "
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
