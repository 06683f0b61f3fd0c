"""The outputs of a run, declared and checked before the work (:class:`OutputSet`), and
the one-file writers (see :mod:`suspopt.atomic`)."""

from __future__ import annotations

import contextlib
import os
import stat
from pathlib import Path

from ..errors import InputError
from .base import Target, kind_of, name_max, resolved, temp_name, why
from .swap import recover
from .transaction import Transaction


class OutputSet:
    """The outputs of one run, checked up front and committed together."""

    def __init__(self, inputs=()):
        self._inputs: list[str] = []
        self._targets: dict[Path, Target] = {}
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
        parent = resolved(os.path.dirname(given) or ".")
        # in a whole folder a name is an entry of the new folder: a link there is
        # replaced, not written through
        final = parent / os.path.basename(given) if parent in self._whole else resolved(given)
        t = Target(given, final, key)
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
        final = resolved(given)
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
        limit = name_max(probe)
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
        self._dropped.add(resolved(p.parent) / p.name)

    @staticmethod
    def _names_fit(given: str, key, last: bool = True) -> None:
        parts = Path(given).parts
        for part in parts if last else parts[:-1]:
            size = len(os.fsencode(part))
            limit = name_max(Path(os.sep))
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
        cwd = resolved(os.getcwd())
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

    def transaction(self) -> "Transaction":
        """A context: write the outputs in it; they are committed when it ends cleanly."""
        return Transaction(self)

    # -- checks --------------------------------------------------------------------
    def _check(self, t: Target) -> None:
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
                raise InputError(f"output folder {str(folder)!r} cannot be used: {why(err)}",
                                 file=t.given, key=t.key) from None
            if not stat.S_ISDIR(fst.st_mode):
                raise InputError(f"output folder {str(folder)!r} is not a folder",
                                 file=t.given, key=t.key)
        limit = name_max(folder if folder.exists() else Path(os.sep))
        size = len(os.fsencode(name))
        if size > limit:
            raise InputError(f"file name is {size} bytes, over the limit of {limit} of this "
                             f"file system", file=t.given, key=t.key)
        self._check_type(t)
        self._not_an_input(t)
        if folder not in self._folders:
            self._writable(folder, t.given, t.key)

    def _check_type(self, t: Target) -> None:
        try:
            st = os.lstat(t.final) if t.final.parent in self._whole else os.stat(t.final)
            if stat.S_ISLNK(st.st_mode):
                return
        except FileNotFoundError:
            return
        except OSError as err:                   # a symlink loop, a name too long, ...
            raise InputError(f"cannot be used as an output: {why(err)}",
                             file=t.given, key=t.key) from None
        if stat.S_ISDIR(st.st_mode):
            raise InputError("is a folder; give a file name", file=t.given, key=t.key)
        if not stat.S_ISREG(st.st_mode):
            kind = kind_of(st.st_mode)
            raise InputError(f"is a {kind}, not a regular file: outputs are written whole "
                             f"and moved into place, which would replace the {kind} "
                             f"(leave the option out to skip this output)",
                             file=t.given, key=t.key)

    def _not_an_input(self, t: Target) -> None:
        for inp in self._inputs:
            same = resolved(inp) == t.final
            if not same and t.final.exists() and os.path.exists(inp):
                same = os.path.samefile(inp, t.final)
            if same:
                raise InputError(f"is an input of this run ({inp}); refusing to overwrite it",
                                 file=t.given, key=t.key)

    def _writable(self, folder: Path, given: str, key: str | None) -> None:
        if folder in self._probed:
            return
        probe = folder / temp_name()
        try:
            os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
            os.unlink(probe)
        except OSError as err:
            raise InputError(f"cannot write in folder {str(folder)!r}: {why(err)}",
                             file=given, key=key) from None
        self._probed.add(folder)

    def _target(self, path) -> Target:
        p = Path(os.fspath(path))
        parent = resolved(p.parent)
        final = parent / p.name if parent in self._whole else resolved(p)
        t = self._targets.get(final)
        if t is None:                 # not declared up front: check it now
            self.add(path)
            t = self._targets[final]
        return t


def write_text(path, text: str, *, tx: Transaction | None = None, key: str | None = None,
               inputs=()) -> None:
    """Write text in the transaction ``tx``, or on its own: atomically, checked like
    any output of an :class:`OutputSet`."""
    with write_file(path, "w", tx=tx, key=key, inputs=inputs) as f:
        f.write(text)


@contextlib.contextmanager
def write_file(path, mode: str = "w", *, tx: Transaction | None = None,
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
