"""Compile hot CasADi functions to C once per machine and cache the shared library.

The generated C source is keyed by the SHA-256 of the function's serialisation, built
with the system C compiler (``$CC``, else ``cc``/``gcc``) and loaded with
``casadi.external``. Without a compiler, or with ``SUSPOPT_NO_COMPILE=1``, the CasADi
virtual machine runs the same function: same numbers, only slower.

A damaged library must never be loaded (a truncated one dies of SIGBUS, flipped bytes of
SIGILL or SIGSEGV, inside ``dlopen``, with no message), so each ``NAME.so`` has a
``NAME.so.sha256`` written by its builder, and the library is loaded only when its bytes
match. A library is only ever installed by renaming a complete build over the name
(never written in place, so a process that has it mapped is not disturbed), and only
then is its checksum installed: a reader can pair a new library with an old checksum,
or an old library with a new one, and both fail validation; it never sees a valid
checksum for a partial library. A failed validation rebuilds under a lock (one builder
at a time; the others wait and then find the library valid). If a validated library
still cannot be loaded, it is rebuilt once more; if that fails too, the function runs on
the virtual machine with a one-line warning on stderr.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import shutil
import stat
import subprocess
import sys
import tempfile
from pathlib import Path

import casadi as ca

try:
    import fcntl
except ImportError:                 # Windows: no advisory locks; renames stay atomic
    fcntl = None

_LOG: list[tuple[str, str]] = []    # (library file, what happened) in this process


def cache_dir() -> Path:
    base = os.environ.get("SUSPOPT_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "suspopt")
    return Path(base)


def compile_log() -> list[tuple[str, str]]:
    """What :func:`compiled` did in this process: ``(library, outcome)`` with outcome
    ``loaded``, ``built``, ``rebuilt: <why>`` or ``vm: <why>``."""
    return list(_LOG)


def _compiler() -> str | None:
    for cc in (os.environ.get("CC"), "cc", "gcc"):
        if cc and shutil.which(cc):
            return cc
    return None


def native_enabled() -> bool:
    """Whether hot functions are compiled to native code on this machine."""
    return os.environ.get("SUSPOPT_NO_COMPILE") != "1" and _compiler() is not None


def _checksum_path(lib: Path) -> Path:
    return lib.with_name(lib.name + ".sha256")


MAX_LIBRARY_BYTES = 256 << 20      # a compiled function is KBs to a few MBs
MAX_CHECKSUM_BYTES = 4096


class _NotAFile(OSError):
    """A cache entry that is not a plain file (a link, FIFO, device, folder): never read,
    rebuilt over."""


def _open_regular(path: Path, limit: int):
    """A file object on ``path`` if it is a regular file (not a link) of at most
    ``limit`` bytes; opened without following links and without blocking, so a FIFO or
    a device planted in the cache neither hangs nor feeds endless bytes."""
    st = os.lstat(path)                              # FileNotFoundError when absent
    if not stat.S_ISREG(st.st_mode):
        raise _NotAFile(f"{path.name} is not a regular file")
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0)
                 | getattr(os, "O_NONBLOCK", 0))
    f = os.fdopen(fd, "rb")
    st = os.fstat(f.fileno())
    if not stat.S_ISREG(st.st_mode) or st.st_size > limit:
        f.close()
        raise _NotAFile(f"{path.name} is not a regular file of at most {limit} bytes")
    return f


def _sha256(path: Path, limit: int = MAX_LIBRARY_BYTES) -> str:
    h = hashlib.sha256()
    with _open_regular(path, limit) as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _invalid(lib: Path) -> str | None:
    """Why ``lib`` must not be loaded, or None if its bytes match its checksum."""
    try:
        with _open_regular(_checksum_path(lib), MAX_CHECKSUM_BYTES) as f:
            text = f.read(MAX_CHECKSUM_BYTES).decode("ascii", errors="replace")
    except FileNotFoundError:
        return "no checksum" if os.path.lexists(lib) else "not built"
    except _NotAFile as err:
        return f"checksum damaged ({err})"
    except OSError as err:
        return f"checksum unreadable ({err.strerror})"
    m = re.match(r"([0-9a-f]{64})\b", text)
    if not m:
        return "checksum file damaged"
    try:
        actual = _sha256(lib)
    except FileNotFoundError:
        return "not built"
    except _NotAFile as err:
        return f"library damaged ({err})"
    except OSError as err:
        return f"library unreadable ({err.strerror})"
    return None if actual == m.group(1) else "checksum mismatch"


@contextlib.contextmanager
def _build_lock(lib: Path):
    path = lib.with_name(lib.name + ".lock")
    flags = os.O_WRONLY | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0)
    for _ in range(2):                  # a lock file that is not a file is replaced once
        try:
            fd = os.open(path, flags, 0o644)
        except OSError:                 # a link (ELOOP), a FIFO with no reader (ENXIO)
            fd = -1
        if fd >= 0 and stat.S_ISREG(os.fstat(fd).st_mode):
            break
        if fd >= 0:
            os.close(fd)
        if os.path.isdir(path) and not os.path.islink(path):
            os.rmdir(path)              # OSError (not empty): the build is skipped
        else:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(path)
    else:
        raise OSError(f"{path.name} is not a regular file")
    with os.fdopen(fd, "a") as f:
        if fcntl is not None:
            fcntl.flock(f, fcntl.LOCK_EX)
        try:
            yield
        finally:
            if fcntl is not None:
                fcntl.flock(f, fcntl.LOCK_UN)


def _fsync(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _build(fn: ca.Function, lib: Path, cc: str) -> None:
    """Compile ``fn`` and install library then checksum, each by an atomic rename."""
    name = fn.name()
    with tempfile.TemporaryDirectory(dir=lib.parent, prefix=".build-") as tmp:
        src = Path(tmp) / f"{name}.c"
        gen = ca.CodeGenerator(src.name, {"with_header": False})
        gen.add(fn)
        gen.generate(tmp + os.sep)
        out = Path(tmp) / "lib.so"
        subprocess.run([cc, "-O1", "-fPIC", "-shared", str(src), "-o", str(out), "-lm"],
                       check=True, capture_output=True, timeout=300)
        digest = _sha256(out)
        sums = Path(tmp) / "lib.sha256"
        sums.write_text(f"{digest}  {lib.name}\n", encoding="ascii")
        _fsync(out)
        _fsync(sums)
        os.replace(out, lib)
        os.replace(sums, _checksum_path(lib))


def _load(fn: ca.Function, lib: Path) -> ca.Function:
    ext = ca.external(fn.name(), str(lib))
    same = (ext.n_in() == fn.n_in() and ext.n_out() == fn.n_out()
            and all(ext.sparsity_in(i) == fn.sparsity_in(i) for i in range(fn.n_in()))
            and all(ext.sparsity_out(i) == fn.sparsity_out(i) for i in range(fn.n_out())))
    if not same:
        raise RuntimeError("the library's inputs and outputs are not the function's")
    return ext


def _first_line(err: BaseException) -> str:
    text = str(err).strip().splitlines()
    return text[-1].strip() if text else type(err).__name__


def compiled(fn: ca.Function) -> ca.Function:
    """``fn`` compiled to native code (cached), or ``fn`` itself if that is not possible."""
    if not native_enabled():
        return fn
    cc = _compiler()
    key = hashlib.sha256(fn.serialize().encode()).hexdigest()[:24]
    lib = cache_dir() / f"{fn.name()}_{key}.so"
    why, built = None, None
    try:
        lib.parent.mkdir(parents=True, exist_ok=True)
        for attempt in range(3):          # load; else (re)build and load; once more
            why = _invalid(lib)
            if why is None:
                try:
                    ext = _load(fn, lib)
                except RuntimeError as err:
                    why = f"could not be loaded ({_first_line(err)[:120]})"
                else:
                    _LOG.append((lib.name, "loaded" if built is None else
                                 "built" if built == "not built" else f"rebuilt: {built}"))
                    return ext
            if attempt == 2:
                break
            with _build_lock(lib):
                # another process may have built it while this one waited for the lock
                if attempt > 0 or why.startswith("could not") or _invalid(lib) is not None:
                    _build(fn, lib, cc)
                    built = built or why
    except subprocess.CalledProcessError as err:
        why = f"the C compiler failed ({_first_line(err.stderr.decode(errors='replace') or err)})"
    except (OSError, subprocess.SubprocessError) as err:
        why = f"could not build ({_first_line(err)})"
    _LOG.append((lib.name, f"vm: {why}"))
    print(f"suspopt: warning: native {fn.name()} unavailable, {why}; "
          f"using the CasADi virtual machine (slower)", file=sys.stderr)
    return fn
