"""Every file a sweep's study reads, and their SHA-256: a worker, and a resumed sweep,
refuse to go on if one changed since the sweep started."""

from __future__ import annotations

import hashlib

from ...errors import InputError
from ...input_files import read_text
from ...optimise.paths import paths
from ..loader import Study


def input_files(study: Study) -> dict[str, str]:
    """Every file the study reads, by what it is: the study, each axle's hardpoint file
    (and the table it imports), each target's curve."""
    files = {"study": study.file}
    for axle, hp in study.hardpoints.items():
        for k, f in enumerate(hp.sources):
            files[paths.axle(axle).hardpoints + (" import" if k else "")] = str(f)
    for k, t in enumerate(study.spec.targets):
        if t.curve:
            files[f"targets[{k}].curve"] = str(study.base / t.curve)
    return files


def input_digests(study: Study) -> dict[str, list[str]]:
    """what -> [file, SHA-256 of its text] for every file the study reads."""
    out = {}
    for what, f in input_files(study).items():
        try:
            text = read_text(f)
        except InputError:                   # gone or unreadable now: differs from any
            text = "\0unreadable"
        out[what] = [f, hashlib.sha256(text.encode("utf-8")).hexdigest()]
    return out


def changed_inputs(before: dict, now: dict) -> str | None:
    """The first input that differs between two :func:`input_digests`, said as a phrase,
    else None."""
    for what in dict.fromkeys(list(before) + list(now)):
        a, b = before.get(what), now.get(what)
        if a is None or b is None:
            return f"the study's inputs ({what} {'added' if a is None else 'removed'})"
        if a[1] != b[1]:
            return f"{b[0]!r} ({what})" if a[0] == b[0] else \
                f"{what} ({a[0]!r}, now {b[0]!r})"
    return None
