import os
import stat
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
HP = ROOT / "hardpoints"
DATA = Path(__file__).resolve().parent / "data"

os.environ.setdefault("SUSPOPT_CACHE", str(ROOT / ".pytest_cache" / "suspopt-compiled"))


def cayley_np(g):
    """Independent numpy Cayley rotation (reference for conservation checks)."""
    g = np.asarray(g, float)
    S = np.array([[0, -g[2], g[1]], [g[2], 0, -g[0]], [-g[1], g[0], 0]])
    return np.eye(3) + 2.0 / (1.0 + g @ g) * (S + S @ S)


def knuckle_np(hp, q, X):
    c = hp.points["wheel_center"]
    return c + q[:3] + cayley_np(q[3:]) @ (np.asarray(X) - c)


@pytest.fixture(scope="session")
def minicar():
    from suspopt.geometry import load_hardpoints
    return load_hardpoints(HP / "minicar_front.toml")


@pytest.fixture(scope="session")
def sedan():
    from suspopt.geometry import load_hardpoints
    return load_hardpoints(HP / "sedan_macpherson_front.toml")


def all_hardpoint_files():
    return sorted(HP.glob("*.toml"))


# -- bad study input: one line, exit 2, nothing written ---------------------------------
def sub(old, new, count=1):
    """An edit of a study's text that must find ``old``."""
    def edit(s):
        assert old in s, old
        return s.replace(old, new, count)
    return edit


def append(text):
    return lambda s: s + "\n" + text + "\n"


def refused(capsys, tmp_path, text, pattern, command="run"):
    """Run ``suspopt <command>`` on a study with ``text``: exit 2 with one stderr line
    naming the file and matching ``pattern``, no traceback, nothing written, the input
    untouched. ``pattern`` None: the text is valid after all (exit 0 or 1, no error)."""
    import re

    from suspopt.cli.main import main

    f = tmp_path / "study.toml"
    f.write_text(text)
    before = sorted(p.name for p in tmp_path.iterdir())
    argv = [command, str(f)] + (["--out", str(tmp_path / "out"), "--quiet"]
                                if command == "run" else ["--quiet"])
    code = main(argv)
    err = capsys.readouterr().err
    if pattern is None:
        assert code in (0, 1) and "error" not in err, err
        return None
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert str(f) in lines[0] or "hardpoints" in lines[0], lines[0]
    assert re.search(pattern, lines[0]), lines[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert f.read_text() == text
    return lines[0]


@pytest.fixture(scope="session")
def example_run(tmp_path_factory):
    """``example_run(name)``: the example study ``studies/<name>`` run once per session
    through the command (shared by the modules that read its results and reports):
    (exit code, results.json, the output folder)."""
    import json

    from suspopt.cli.main import main

    cache = {}

    def run(name):
        if name not in cache:
            out = tmp_path_factory.mktemp(name.split(".")[0]) / "out"
            code = main(["run", str(ROOT / "studies" / name), "--out", str(out), "--quiet"])
            cache[name] = (code, json.loads((out / "results.json").read_text()), out)
        return cache[name]
    return run


def snapshot(folder):
    """Every entry below ``folder``: file bytes, link targets, folders."""
    out = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(root, name)
            rel = os.path.relpath(p, folder)
            if os.path.islink(p):
                out[rel] = ("link", os.readlink(p))
            elif os.path.isdir(p):
                out[rel] = ("dir",)
            elif not os.path.isfile(p):                    # a FIFO: opening it would block
                out[rel] = ("special", stat.S_IFMT(os.lstat(p).st_mode))
            else:
                with open(p, "rb") as f:
                    out[rel] = ("file", f.read())
    return out
