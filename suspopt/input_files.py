"""Reading a user's input files: the one gate every command goes through.

Hardpoint TOML files, ``[import]`` CSV tables, study files and curve CSVs are all read
with :func:`read_text` (or :func:`load_toml`), so every command refuses the same hostile
inputs with the same one-line :class:`~suspopt.errors.InputError`: a name that is not
text (``csv = 0`` would read standard input as file descriptor 0), a folder, a device or
FIFO (``/dev/zero`` would exhaust memory), a symlink loop, an unreadable, empty, binary
or non-UTF-8 file, one larger than any plausible input, malformed or absurdly nested
TOML, and integers too large for a floating-point number.

``file``/``key`` say where a path was *given* (the TOML and its key, for a CSV it
imports); without them the path itself is the file the user named.
"""

from __future__ import annotations

import errno
import os
import stat
import tomllib

from .errors import InputError

MAX_BYTES = 20_000_000        # far above any hardpoint, study or curve file

_OPEN_ERRORS = {
    errno.ENOENT: "file not found",
    errno.EACCES: "cannot read: permission denied",
    errno.EPERM: "cannot read: permission denied",
    errno.ELOOP: "symlink loop (the link points back at itself)",
    errno.ENAMETOOLONG: "file name too long",
    errno.ENOTDIR: "a part of the path is a file, not a folder",
    errno.EISDIR: "is a folder, not a file",
}


def _error(reason: str, path, file: str | None, key: str | None) -> InputError:
    if file is None:                 # the path is the file the user named
        return InputError(reason, file=str(path), key=key)
    return InputError(f"{str(path)!r}: {reason}", file=file, key=key)


def read_text(path, *, file: str | None = None, key: str | None = None,
              max_bytes: int = MAX_BYTES) -> str:
    """The UTF-8 text of the regular file ``path``, or one :class:`InputError` why not."""
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)):
        raise InputError(f"must be a file name (text), got {path!r}", file=file, key=key)
    if str(path) == "":
        raise InputError("must be a file name (text), got an empty one", file=file, key=key)
    if "\x00" in str(path):
        raise InputError("must be a file name (text), got one with a NUL character",
                         file=file, key=key)
    try:
        # non-blocking: opening a FIFO with no writer must not hang before fstat refuses it
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as err:
        reason = _OPEN_ERRORS.get(err.errno, f"cannot read: {err.strerror}")
        raise _error(reason, path, file, key) from None
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise _error("is a folder, not a file", path, file, key)
        if not stat.S_ISREG(st.st_mode):
            raise _error("is not a regular file (a device, FIFO or socket)", path, file, key)
        too_big = _error(f"larger than {max_bytes / 1e6:g} MB: not an input file",
                         path, file, key)
        if st.st_size > max_bytes:
            raise too_big
        try:
            data = os.read(fd, max_bytes + 1)
            while len(data) <= max_bytes and (chunk := os.read(fd, max_bytes + 1 - len(data))):
                data += chunk
        except OSError as err:
            raise _error(f"cannot read: {err.strerror}", path, file, key) from None
        if len(data) > max_bytes:     # grew while being read
            raise too_big
    finally:
        os.close(fd)
    return _decode(data, path, file, key)


def _decode(data: bytes, path, file, key) -> str:
    if not data.strip():
        raise _error("is empty", path, file, key)
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        raise _error("not UTF-8 text (UTF-16?): save it as UTF-8", path, file, key)
    if b"\x00" in data:
        raise _error("is a binary file, not text", path, file, key)
    try:
        return data.decode("utf-8-sig")            # a BOM from a Windows editor is fine
    except UnicodeDecodeError as err:
        line = data[:err.start].count(b"\n") + 1
        raise _error(f"not UTF-8 text (Latin-1?): byte 0x{data[err.start]:02x} on line "
                     f"{line}; save it as UTF-8", path, file, key) from None


def load_toml(path, *, file: str | None = None, key: str | None = None) -> dict:
    """The parsed TOML document at ``path`` (see :func:`read_text`)."""
    text = read_text(path, file=file, key=key)
    where = str(path) if file is None else file
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise InputError(f"malformed TOML: {err}", file=where, key=key) from None
    except RecursionError:
        raise InputError("malformed TOML: arrays or tables nested too deeply",
                         file=where, key=key) from None
    except ValueError as err:         # an integer with more digits than Python converts
        raise InputError(f"malformed TOML: {err}".split(";")[0], file=where, key=key) from None
    _check_numbers(data, "", where)
    return data


def _check_numbers(node, loc: str, file: str) -> None:
    """Refuse integers no floating-point number can hold (they are typos, never data)."""
    items = node.items() if isinstance(node, dict) else enumerate(node) \
        if isinstance(node, list) else ()
    for k, v in items:
        where = f"{loc}[{k}]" if isinstance(node, list) else f"{loc}.{k}" if loc else str(k)
        if isinstance(v, (dict, list)):
            _check_numbers(v, where, file)
        elif isinstance(v, int) and not isinstance(v, bool) and abs(v) > 1e300:
            raise InputError(f"a {len(str(abs(v)))}-digit integer is not a plausible value",
                             file=file, key=where)
