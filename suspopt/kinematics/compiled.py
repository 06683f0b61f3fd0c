"""Compile hot CasADi functions to C once per machine and cache the shared library.

The generated C source is keyed by the SHA-256 of the function's serialisation, built
with the system C compiler (``$CC``, else ``cc``/``gcc``) and loaded with
``casadi.external``. Without a compiler, or with ``SUSPOPT_NO_COMPILE=1``, the CasADi
virtual machine runs the same function: same numbers, only slower.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import casadi as ca


def cache_dir() -> Path:
    base = os.environ.get("SUSPOPT_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "suspopt")
    return Path(base)


def _compiler() -> str | None:
    for cc in (os.environ.get("CC"), "cc", "gcc"):
        if cc and shutil.which(cc):
            return cc
    return None


def native_enabled() -> bool:
    """Whether hot functions are compiled to native code on this machine."""
    return os.environ.get("SUSPOPT_NO_COMPILE") != "1" and _compiler() is not None


def compiled(fn: ca.Function) -> ca.Function:
    """``fn`` compiled to native code (cached), or ``fn`` itself if that is not possible."""
    if not native_enabled():
        return fn
    cc = _compiler()
    key = hashlib.sha256(fn.serialize().encode()).hexdigest()[:24]
    name = fn.name()
    lib = cache_dir() / f"{name}_{key}.so"
    try:
        if not lib.exists():
            lib.parent.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryDirectory(dir=lib.parent) as tmp:
                src = Path(tmp) / f"{name}.c"
                gen = ca.CodeGenerator(src.name, {"with_header": False})
                gen.add(fn)
                gen.generate(tmp + os.sep)
                out = Path(tmp) / lib.name
                subprocess.run([cc, "-O1", "-fPIC", "-shared", str(src), "-o", str(out), "-lm"],
                               check=True, capture_output=True, timeout=300)
                os.replace(out, lib)          # atomic: concurrent builders are harmless
        return ca.external(name, str(lib))
    except (OSError, subprocess.SubprocessError, RuntimeError):
        return fn
