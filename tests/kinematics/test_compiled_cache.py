"""A damaged compile cache never crashes a run nor leaves it on the virtual machine.

Every run here is a subprocess: loading a damaged library dies of SIGBUS/SIGILL inside
``dlopen``, which must fail one test, not kill pytest. The kinematics libraries are
built once (the module fixture); each case corrupts a copy of the cache, and the runs
go in parallel (each rebuilds one library).
"""

import hashlib
import json
import os
import shutil
import subprocess
import sys
import textwrap
from concurrent.futures import ThreadPoolExecutor

import pytest

from conftest import HP, ROOT

RUN = textwrap.dedent("""
    import json, sys
    from suspopt.cli.main import main
    from suspopt.kinematics.compiled import compile_log
    code = main(["kinematics", sys.argv[1], "--travel", "-20:20:10", "--rack", "0:5:5",
                 "--csv", sys.argv[2], "--quiet"])
    print(json.dumps({"code": code, "log": compile_log()}))
""")


def solve(cache, csv, **env):
    env = {**os.environ, "SUSPOPT_CACHE": str(cache), **env}
    env.pop("SUSPOPT_NO_COMPILE", None)
    p = subprocess.run([sys.executable, "-c", RUN, str(HP / "minicar_front.toml"), str(csv)],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, f"exit {p.returncode}: {p.stderr[-2000:]}"
    return json.loads(p.stdout), p.stderr


def sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def checksum_ok(lib):
    return (lib.parent / (lib.name + ".sha256")).read_text().split()[0] == sha(lib)


def truncate(lib, other):
    lib.write_bytes(lib.read_bytes()[: lib.stat().st_size // 2])


def flip_middle(lib, other):
    data = bytearray(lib.read_bytes())
    mid = len(data) // 2
    data[mid - 1000: mid + 1000] = bytes(b ^ 0xFF for b in data[mid - 1000: mid + 1000])
    lib.write_bytes(bytes(data))


def garbage(lib, other):
    lib.write_bytes(os.urandom(4096))


def no_checksum(lib, other):
    (lib.parent / (lib.name + ".sha256")).unlink()


def checksum_of_another_file(lib, other):
    (lib.parent / (lib.name + ".sha256")).write_text(f"{sha(other)}  {lib.name}\n")


def garbage_with_its_checksum(lib, other):
    # passes validation, fails to load: rebuilt after the load fails
    garbage(lib, other)
    (lib.parent / (lib.name + ".sha256")).write_text(f"{sha(lib)}  {lib.name}\n")


def checksum_is_a_fifo(lib, other):
    # reading it would block forever (no writer): it must not be opened as a file
    (lib.parent / (lib.name + ".sha256")).unlink()
    os.mkfifo(lib.parent / (lib.name + ".sha256"))


def library_links_to_dev_zero(lib, other):
    # its checksum intact: hashing the link's target would read zeros forever
    lib.unlink()
    lib.symlink_to("/dev/zero")


def lock_is_a_fifo(lib, other):
    # the rebuild's lock file: opening a FIFO for writing blocks without a reader
    no_checksum(lib, other)
    os.mkfifo(lib.parent / (lib.name + ".lock"))


CASES = {f.__name__: f for f in (truncate, flip_middle, garbage, no_checksum,
                                 checksum_of_another_file, garbage_with_its_checksum,
                                 checksum_is_a_fifo, library_links_to_dev_zero,
                                 lock_is_a_fifo)}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """A clean cache (the libraries this solve uses, with checksums) and its CSV."""
    base = tmp_path_factory.mktemp("cache")
    shared = os.environ.get("SUSPOPT_CACHE", str(ROOT / ".pytest_cache" / "suspopt-compiled"))
    doc, err = solve(shared, base / "ref.csv")       # the session cache: built once per machine
    assert err == "" and all(what in ("loaded", "built") or what.startswith("rebuilt")
                             for _, what in doc["log"]), doc
    clean = base / "clean"
    clean.mkdir()
    for lib, _ in doc["log"]:
        for name in (lib, lib + ".sha256"):
            shutil.copy2(os.path.join(shared, name), clean / name)
    return clean, (base / "ref.csv").read_bytes(), [lib for lib, _ in doc["log"]]


@pytest.fixture(scope="module")
def corrupted_runs(reference, tmp_path_factory):
    clean, _, libs = reference
    target = next(n for n in libs if n.startswith("step_"))      # the quicker one to rebuild
    other = next(n for n in libs if n != target)

    def case(name):
        cache = tmp_path_factory.mktemp(name)
        shutil.copytree(clean, cache, dirs_exist_ok=True)
        lib = cache / target
        CASES[name](lib, cache / other)
        damaged = lib.lstat().st_ino
        try:
            return name, (cache, lib, damaged, *solve(cache, cache / "out.csv"))
        except AssertionError as err:
            return name, err

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        return dict(pool.map(case, CASES))


@pytest.mark.parametrize("name", list(CASES))
def test_damaged_library_is_rebuilt(name, reference, corrupted_runs):
    _, ref_csv, _ = reference
    result = corrupted_runs[name]
    assert not isinstance(result, AssertionError), str(result)      # the run itself failed
    cache, lib, damaged, doc, err = result
    assert err == ""                                    # no fall-back warning
    log = dict(doc["log"])
    assert log[lib.name].startswith("rebuilt"), log     # rebuilt, and loaded as native code
    assert not any(what.startswith("vm") for what in log.values())
    assert (cache / "out.csv").read_bytes() == ref_csv  # the same numbers, to the last digit
    assert lib.lstat().st_ino != damaged and checksum_ok(lib)  # a new file, renamed in
    assert not lib.is_symlink()
    assert sorted(p.name for p in cache.iterdir() if p.name.startswith(".")) == []


FAKE_CC = "#!/bin/sh\n# writes a 'library' that cannot load\nwhile [ $# -gt 0 ]; do\n" \
          "  if [ \"$1\" = -o ]; then head -c 2048 /dev/urandom > \"$2\"; fi; shift\ndone\n"


def test_unloadable_build_falls_back_with_one_warning(tmp_path, reference):
    _, ref_csv, _ = reference
    cc = tmp_path / "cc"
    cc.write_text(FAKE_CC)
    cc.chmod(0o755)
    doc, err = solve(tmp_path / "cache", tmp_path / "out.csv", CC=str(cc))
    lines = err.strip().splitlines()
    assert len(lines) == 2, err                         # one line per function (step, metrics)
    assert all(ln.startswith("suspopt: warning: native ") and "virtual machine" in ln
               for ln in lines)
    assert all(what.startswith("vm: could not be loaded") for _, what in doc["log"])
    ref = [r.split(",") for r in ref_csv.decode().splitlines()]
    got = [r.split(",") for r in (tmp_path / "out.csv").read_text().splitlines()]
    assert got[0] == ref[0] and len(got) == len(ref)
    for a, b in zip(got[1:], ref[1:]):                 # the VM: same numbers to rounding
        assert all(x == y or abs(float(x) - float(y)) <= 1e-9 * max(1, abs(float(y)))
                   for x, y in zip(a, b))


CONCURRENT = textwrap.dedent("""
    import casadi as ca
    from suspopt.kinematics.compiled import compiled, compile_log
    x = ca.SX.sym("x", 3)
    f = ca.Function("race", [x], [ca.sin(x) * ca.dot(x, x)])
    g = compiled(f)
    print(compile_log()[0][1], float(g([0.1, 0.2, 0.3])[0]))
""")


def test_concurrent_builders(tmp_path):
    env = {**os.environ, "SUSPOPT_CACHE": str(tmp_path)}
    env.pop("SUSPOPT_NO_COMPILE", None)
    procs = [subprocess.Popen([sys.executable, "-c", CONCURRENT], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=env) for _ in range(3)]
    outs = [p.communicate(timeout=60) for p in procs]
    assert [p.returncode for p in procs] == [0] * 3 and all(e == "" for _, e in outs)
    what = sorted(o.split()[0] for o, _ in outs)
    assert what == ["built", "loaded", "loaded"]        # one built, the others waited for it
    assert len({o.split()[1] for o, _ in outs}) == 1
    (lib,) = tmp_path.glob("race_*.so")
    assert checksum_ok(lib)
