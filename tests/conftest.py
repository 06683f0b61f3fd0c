import os
import re
import stat
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
HP = ROOT / "hardpoints"
DATA = Path(__file__).resolve().parent / "data"

os.environ.setdefault("SUSPOPT_CACHE", str(ROOT / ".pytest_cache" / "suspopt-compiled"))
# the suite's xdist workers already use the cores: reports draw in their own process
# (tests/report/test_render_workers.py sets the workers itself)
os.environ.setdefault("SUSPOPT_REPORT_WORKERS", "1")


def pytest_collection_modifyitems(config, items):
    """Under pytest-xdist (``--dist loadgroup``): each module's tests on one worker (its
    module fixtures built once), and every module that reads ``example_run`` on the same
    worker (the session fixture runs each example study once per worker)."""
    if not config.pluginmanager.hasplugin("xdist"):
        return
    shared = {item.path for item in items if "example_run" in item.fixturenames}
    for item in items:
        group = "example_run" if item.path in shared else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))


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
    """A shipped corner file as it is: its vehicle data in its [vehicle] table (which a
    study's values override)."""
    text = (HP / name).read_text()
    assert "[vehicle]" in text, name
    return text


def bare_corner_text(name: str) -> str:
    """A shipped corner file without its [vehicle] table: the corner alone."""
    return re.sub(r"\n\[vehicle\]\n(?:[^\[\n][^\n]*\n|\n)*", "\n",
                  (HP / name).read_text())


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


def refused(capsys, folder, argv, pattern, *, named=None, code=2, literal=False):
    """Run ``suspopt *argv``: exit ``code`` with one stderr line, no traceback, naming
    ``named`` (a path, or a tuple of texts one of which must appear) and matching
    ``pattern`` (a regex; ``literal``: a plain substring), and ``folder`` exactly as it
    was: inputs byte-identical, nothing written, no temporary left. Returns the line."""
    from suspopt.cli.main import main

    before = snapshot(folder)
    got = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert got == code, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    if named is not None:
        names = named if isinstance(named, tuple) else (named,)
        assert any(str(n) in lines[0] for n in names), lines[0]
    assert (pattern in lines[0]) if literal else re.search(pattern, lines[0]), lines[0]
    assert snapshot(folder) == before
    return lines[0]


def study_refused(capsys, tmp_path, text, pattern, command="run"):
    """``refused`` for a study with ``text`` (``suspopt check`` or ``run``), naming the
    study file (or its hardpoints). ``pattern`` None: the text is valid after all (exit 0
    or 1, no error)."""
    f = tmp_path / "study.toml"
    f.write_text(text)
    argv = [command, f] + (["--out", tmp_path / "out"] if command == "run" else []) + ["--quiet"]
    if pattern is None:
        from suspopt.cli.main import main

        code = main([str(a) for a in argv])
        err = capsys.readouterr().err
        assert code in (0, 1) and "error" not in err, err
        return None
    return refused(capsys, tmp_path, argv, pattern, named=(f, "hardpoints"))


def kinematics_argv(hardpoints, folder, *argv, outputs=("csv", "json", "png")):
    """``suspopt kinematics`` on ``hardpoints`` writing ``out.<ext>`` into ``folder``."""
    outs = {"csv": "--csv", "json": "--json", "png": "--plot"}
    return (["kinematics", hardpoints, *argv]
            + [a for ext in outputs for a in (outs[ext], folder / f"out.{ext}")] + ["--quiet"])


def run_kinematics(capsys, folder, hardpoints, *argv, outputs=("csv", "json", "png")):
    """Run ``kinematics_argv``: (exit code, stderr, the sorted entries of ``folder`` it
    created or changed, temporaries included)."""
    from suspopt.cli.main import main

    before = snapshot(folder)
    code = main([str(a) for a in kinematics_argv(hardpoints, folder, *argv, outputs=outputs)])
    err = capsys.readouterr().err
    after = snapshot(folder)
    return code, err, sorted(k for k, v in after.items() if before.get(k) != v)


def run_study(folder, text, *argv, name="study.toml"):
    """Run the study ``text`` (written to ``folder/name``) into ``folder/out``: (exit code,
    results.json or None, the output folder)."""
    import json

    from suspopt.cli.main import main

    f = folder / name
    f.write_text(text)
    out = folder / "out"
    code = main(["run", str(f), "--out", str(out), "--quiet", *map(str, argv)])
    doc = json.loads((out / "results.json").read_text()) if (out / "results.json").exists() \
        else None
    return code, doc, out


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
