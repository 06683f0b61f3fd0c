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


#: the vehicle data of each shipped corner file's examples (the corner files carried it
#: in a [vehicle] table until it moved to the studies, issue 19)
VEHICLE = {
    "generic_double_wishbone_front.toml": dict(wheelbase_mm=2700.0, cg_height_mm=520.0,
                                               brake_front_fraction=0.68,
                                               drive_front_fraction=0.0,
                                               c_factor_mm_per_rev=48.0),
    "generic_macpherson_front.toml": dict(wheelbase_mm=2650.0, cg_height_mm=540.0,
                                          brake_front_fraction=0.70, drive_front_fraction=1.0,
                                          c_factor_mm_per_rev=50.0),
    "generic_multilink_rear.toml": dict(wheelbase_mm=2800.0, cg_height_mm=540.0,
                                        brake_front_fraction=0.68, drive_front_fraction=0.0),
    "generic_semi_trailing_rear.toml": dict(wheelbase_mm=2570.0, cg_height_mm=520.0,
                                            brake_front_fraction=0.70,
                                            drive_front_fraction=0.0),
    "generic_twist_beam_rear.toml": dict(wheelbase_mm=2600.0, cg_height_mm=530.0,
                                         brake_front_fraction=0.70, drive_front_fraction=1.0),
    "minicar_front.toml": dict(wheelbase_mm=2350.0, cg_height_mm=350.0,
                               brake_front_fraction=0.65, drive_front_fraction=0.0,
                               c_factor_mm_per_rev=53.0),
    "minicar_rear.toml": dict(wheelbase_mm=2350.0, cg_height_mm=350.0,
                              brake_front_fraction=0.65, drive_front_fraction=0.0,
                              c_factor_mm_per_rev=53.0),
    "sedan_macpherson_front.toml": dict(wheelbase_mm=2720.43, drive_front_fraction=1.0),
    "sedan_multilink_rear.toml": dict(wheelbase_mm=2720.43, cg_height_mm=550.0,
                                      brake_front_fraction=0.70, drive_front_fraction=1.0),
}


def corner(name: str):
    """A shipped corner file with its examples' vehicle data (what a study gives it)."""
    from suspopt.geometry import load_hardpoints
    from suspopt.geometry.hardpoints import VehicleInfo
    return load_hardpoints(HP / name).replace(vehicle=VehicleInfo(**VEHICLE[name]))


def old_corner_text(name: str) -> str:
    """A shipped corner file as an old one: its vehicle data in a [vehicle] table."""
    table = "\n".join(f"{k} = {v}" for k, v in VEHICLE[name].items())
    return (HP / name).read_text() + f"\n[vehicle]\n{table}\n"


@pytest.fixture(scope="session")
def minicar():
    return corner("minicar_front.toml")


@pytest.fixture(scope="session")
def sedan():
    return corner("sedan_macpherson_front.toml")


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
