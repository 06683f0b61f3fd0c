"""Outputs never replace what they must not, and appear all together or not at all.

Each hostile case checks the one-line message, the exit code, that there is no
traceback, and that the folder is unchanged (names, bytes and link targets: no
temporaries, no partial set).
"""

import errno
import json
import os
import signal
import stat
import subprocess
import sys
import textwrap

import matplotlib.figure
import pytest

from conftest import HP, kinematics_argv, refused, run_kinematics, snapshot
from suspopt.atomic import TEMP_PREFIX, OutputError, OutputSet, Terminated
from suspopt.errors import InputError

GOOD = HP / "minicar_front.toml"


def one_line(err, pattern):
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert pattern in lines[0], err
    return lines[0]


@pytest.fixture
def work(tmp_path):
    """A folder holding a copy of the input and an earlier result."""
    (tmp_path / "in.toml").write_bytes(GOOD.read_bytes())
    (tmp_path / "old.csv").write_text("earlier results\n")
    return tmp_path


def kin(work, *argv, hardpoints=None):
    """The kinematics command on ``work/in.toml`` (or ``hardpoints``), only the outputs
    ``argv`` names."""
    return kinematics_argv(hardpoints or work / "in.toml", work, "--travel", "0:10:10", *argv,
                           outputs=())


# -- targets that must not be replaced -----------------------------------------------

def test_output_is_the_input(capsys, work):
    refused(capsys, work, kin(work, "--csv", work / "in.toml"),
            "in.toml: --csv: is an input of this run", literal=True)
    assert (work / "in.toml").read_bytes() == GOOD.read_bytes()


def test_output_is_a_link_to_the_input(capsys, work):
    os.symlink("in.toml", work / "alias.csv")
    refused(capsys, work, kin(work, "--json", work / "alias.csv"),
            "alias.csv: --json: is an input of this run", literal=True)


def test_output_is_the_imported_csv(capsys, work):
    (work / "points.csv").write_text("name,x,y,z\n")
    text = GOOD.read_text() + '\n[import]\ncsv = "points.csv"\n'
    (work / "in.toml").write_text(text)
    refused(capsys, work, kin(work, "--csv", work / "points.csv"),
            "points.csv: --csv: is an input of this run", literal=True)


def test_device_is_refused_and_stays_a_device(capsys, work):
    # as root a private node (same device as /dev/null): were this to regress, the test
    # must not swap the machine's /dev/null for a file; without root, /dev/null itself
    if os.geteuid() == 0:
        device = work / "null"
        os.mknod(device, stat.S_IFCHR | 0o666, os.makedev(1, 3))
    else:
        device = "/dev/null"
    before = os.stat(device)
    line = refused(capsys, work, kin(work, "--csv", device),
                   f"{device}: --csv: is a character device, not a regular file", literal=True)
    assert "leave the option out" in line
    after = os.stat(device)
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev
    assert after.st_ino == before.st_ino


def test_fifo_is_refused_without_blocking(capsys, work):
    os.mkfifo(work / "pipe")
    refused(capsys, work, kin(work, "--json", work / "pipe"),
            "pipe: --json: is a FIFO, not a regular file", literal=True)


def test_same_file_for_two_outputs(capsys, work):
    refused(capsys, work, kin(work, "--csv", work / "x.out", "--json", work / "x.out"),
            "x.out: --json: is the same file as another output of this run", literal=True)


def test_same_file_for_two_outputs_through_a_link(capsys, work):
    os.symlink("old.csv", work / "link.csv")
    refused(capsys, work, kin(work, "--csv", work / "link.csv", "--json", work / "old.csv"),
            "old.csv: --json: is the same file as another output of this run", literal=True)


def test_same_file_for_two_outputs_through_a_hard_link(capsys, work):
    os.link(work / "old.csv", work / "twin.csv")
    refused(capsys, work, kin(work, "--csv", work / "old.csv", "--json", work / "twin.csv"),
            "twin.csv: --json: is the same file as another output of this run", literal=True)


def test_folder_given_as_the_file(capsys, work):
    (work / "sub").mkdir()
    refused(capsys, work, kin(work, "--csv", work / "sub"),
            "sub: --csv: is a folder; give a file name", literal=True)


def test_trailing_slash_names_a_folder(capsys, work):
    # realpath would drop the slash and write a file called "new"
    refused(capsys, work, kin(work, "--csv", f"{work}/new/"),
            "new/: --csv: names a folder; give a file name", literal=True)


def test_parent_is_a_file(capsys, work):
    # no folder can be written here, whoever runs it (root included)
    refused(capsys, work, kin(work, "--plot", work / "old.csv" / "p.png"),
            "--plot: output folder", literal=True)


def test_missing_folder(capsys, work):
    refused(capsys, work, kin(work, "--csv", work / "no" / "such" / "k.csv"),
            "does not exist", literal=True)


def test_folder_the_kernel_refuses(capsys, work):
    # /proc accepts no new files even for root: a real refusal, not a permission bit
    refused(capsys, work, kin(work, "--csv", "/proc/k.csv"),
            "/proc/k.csv: --csv: cannot write in folder '/proc'", literal=True)
    assert not os.path.exists("/proc/k.csv")


def test_read_only_file_system(capsys, work, monkeypatch):
    # a read-only mount cannot be made here: the kernel's EROFS is simulated
    real_open = os.open

    def open_(path, flags, *a, **k):
        if str(path).startswith(str(work)) and flags & os.O_CREAT:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(path))
        return real_open(path, flags, *a, **k)

    monkeypatch.setattr(os, "open", open_)
    line = refused(capsys, work, kin(work, "--json", work / "k.json"),
                   "--json: cannot write in folder", literal=True)
    assert line.endswith("Read-only file system")


# -- names and links that must work ------------------------------------------------

def test_name_at_the_length_limit_works(capsys, tmp_path):
    limit = os.pathconf(tmp_path, "PC_NAME_MAX")
    names = {"csv": "c" * limit, "json": "j" * (limit - 5) + ".json"}
    code, err = run_kinematics(capsys, tmp_path, GOOD, "--travel", "0:10:10",
                               "--csv", tmp_path / names["csv"],
                               "--json", tmp_path / names["json"],
                               outputs=())[:2]
    assert code == 0, err
    assert sorted(os.listdir(tmp_path)) == sorted(names.values())
    assert json.loads((tmp_path / names["json"]).read_text())["metrics"]["kpi_deg"] > 0


def test_name_over_the_length_limit_is_refused(capsys, work):
    limit = os.pathconf(work, "PC_NAME_MAX")
    refused(capsys, work, kin(work, "--csv", work / ("c" * (limit + 1))),
            f"file name is {limit + 1} bytes, over the limit of {limit}", literal=True)


def test_symlinked_output_is_written_through(capsys, work):
    os.symlink("old.csv", work / "latest.csv")
    os.symlink("new.csv", work / "dangling.json")
    code, err = run_kinematics(capsys, work, GOOD, "--travel", "0:10:10",
                               "--csv", work / "latest.csv", "--json", work / "dangling.json",
                               outputs=())[:2]
    assert code == 0 and err == ""
    assert os.readlink(work / "latest.csv") == "old.csv"          # the link stays a link
    assert (work / "old.csv").read_text().startswith("travel_mm,")
    assert os.readlink(work / "dangling.json") == "new.csv"
    assert json.loads((work / "new.csv").read_text())["position"] == "design"
    assert sorted(os.listdir(work)) == ["dangling.json", "in.toml", "latest.csv", "new.csv",
                                        "old.csv"]


def test_modes_replaced_keeps_its_own_new_gets_the_umask(capsys, work):
    os.chmod(work / "old.csv", 0o640)
    umask = os.umask(0o027)
    try:
        assert run_kinematics(capsys, work, GOOD, "--travel", "0:10:10",
                              "--csv", work / "old.csv", "--json", work / "k.json",
                              outputs=())[0] == 0
    finally:
        os.umask(umask)
    assert stat.S_IMODE(os.stat(work / "old.csv").st_mode) == 0o640
    assert stat.S_IMODE(os.stat(work / "k.json").st_mode) == 0o640       # 0666 & ~027
    assert (work / "old.csv").read_text().startswith("travel_mm,")


# -- failures after the work: nothing appears, nothing changes ----------------------

def _enospc(*a, **k):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def test_plot_failing_after_csv_and_json_were_staged(capsys, work, monkeypatch):
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", _enospc)
    line = refused(capsys, work, kin(work, "--csv", work / "old.csv", "--json", work / "k.json",
                                     "--plot", work / "k.png"),
                   "k.png: --plot: could not write: No space left on device", literal=True)
    assert "no output was changed" in line


def test_disk_full_at_fsync(capsys, work, monkeypatch):
    # delayed-allocation file systems report a full disk when the data is flushed
    monkeypatch.setattr(os, "fsync", _enospc)
    refused(capsys, work, kin(work, "--csv", work / "k.csv", "--json", work / "old.csv"),
            "k.csv: --csv: could not write: No space left on device", literal=True)


def test_rename_failing_part_way_puts_everything_back(capsys, work, monkeypatch):
    real_replace = os.replace
    calls = []

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        return real_replace(src, dst)

    monkeypatch.setattr(os, "replace", replace)
    line = refused(capsys, work, kin(work, "--csv", work / "old.csv", "--json", work / "k.json"),
                   "--json: could not move the output into place", literal=True)
    assert "Input/output error" in line and len(calls) >= 3      # the CSV was put back


def test_unexpected_error_while_writing_leaves_nothing(work):
    outs = OutputSet()
    outs.add(work / "a.csv")
    outs.add(work / "old.csv")
    before = snapshot(work)
    with pytest.raises(RuntimeError, match="plot bug"):
        with outs.transaction() as tx:
            tx.write_text(work / "a.csv", "a")
            tx.write_text(work / "old.csv", "replaced")
            raise RuntimeError("plot bug")
    assert snapshot(work) == before


def test_sigterm_during_the_renames_waits_for_them(work, monkeypatch):
    real_replace = os.replace

    def replace(src, dst):                 # the signal lands between two renames
        os.kill(os.getpid(), signal.SIGTERM)
        return real_replace(src, dst)

    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL     # else the kill is not ours
    outs = OutputSet()
    monkeypatch.setattr(os, "replace", replace)
    with pytest.raises(Terminated):
        with outs.transaction() as tx:
            tx.write_text(work / "a.csv", "a")
            tx.write_text(work / "old.csv", "b")
    assert (work / "a.csv").read_text() == "a" and (work / "old.csv").read_text() == "b"
    assert sorted(os.listdir(work)) == ["a.csv", "in.toml", "old.csv"]
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL      # handler given back


def test_target_turned_into_a_fifo_during_the_work(work):
    outs = OutputSet()
    outs.add(work / "k.csv", key="csv")
    with pytest.raises(InputError, match="k.csv: csv: is a FIFO"):
        with outs.transaction() as tx:
            tx.write_text(work / "k.csv", "x")
            os.mkfifo(work / "k.csv")            # appeared while the solve ran
    assert stat.S_ISFIFO(os.lstat(work / "k.csv").st_mode)
    assert sorted(os.listdir(work)) == ["in.toml", "k.csv", "old.csv"]


def test_keyboard_interrupt_while_writing_leaves_nothing(work):
    outs = OutputSet()
    before = snapshot(work)
    with pytest.raises(KeyboardInterrupt):
        with outs.transaction() as tx:
            with tx.open(work / "big.csv") as f:
                f.write("partial")
                raise KeyboardInterrupt
    assert snapshot(work) == before


SIGTERM_CHILD = textwrap.dedent("""
    import sys, time
    import matplotlib.figure
    from suspopt.cli.main import main

    def savefig(self, f, **kw):        # half a plot written, then stuck until SIGTERM
        f.write(b"\\x89PNG partial")
        f.flush()
        print("staged", flush=True)
        time.sleep(30)

    matplotlib.figure.Figure.savefig = savefig
    sys.exit(main(sys.argv[1:]))
""")


def test_sigterm_while_writing(work):
    before = snapshot(work)
    argv = ["kinematics", str(work / "in.toml"), "--travel", "0", "--quiet",
            "--csv", str(work / "old.csv"), "--json", str(work / "k.json"),
            "--plot", str(work / "k.png")]
    p = subprocess.Popen([sys.executable, "-c", SIGTERM_CHILD, *argv], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline() == "staged\n"
        staged = snapshot(work)
        assert len(staged) == len(before) + 3          # the three temporaries exist now
        assert all(n.startswith(TEMP_PREFIX) for n in set(staged) - set(before))
        p.send_signal(signal.SIGTERM)
        out, err = p.communicate(timeout=20)
    finally:
        p.kill()
    assert p.returncode == 143
    one_line(err, "suspopt: terminated")
    assert snapshot(work) == before


# -- the output folder of a run ------------------------------------------------------

def test_output_folder_created_and_removed_on_failure(tmp_path):
    outs = OutputSet()
    folder = outs.add_folder(tmp_path / "reports" / "study", key="out")
    outs.add(folder / "results.json", key="out")
    with pytest.raises(OutputError, match="results.json: out: could not write"):
        with outs.transaction() as tx:
            assert folder.is_dir()
            with tx.open(folder / "results.json") as f:
                f.write("{")
                _enospc()
    assert os.listdir(tmp_path) == []


def test_output_folder_keeps_what_was_there(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")
    (folder / "results.json").write_text("old")
    outs = OutputSet()
    outs.add_folder(folder, key="out")
    with outs.transaction() as tx:
        tx.write_text(folder / "results.json", "new")
        tx.write_bytes(folder / "front.toml", b"x = 1\n")
    assert snapshot(tmp_path) == {"out": ("dir",), "out/notes.txt": ("file", b"mine"),
                                  "out/results.json": ("file", b"new"),
                                  "out/front.toml": ("file", b"x = 1\n")}
    with pytest.raises(RuntimeError):
        with outs.transaction() as tx:
            tx.write_text(folder / "results.json", "newer")
            raise RuntimeError
    assert (folder / "results.json").read_text() == "new" and folder.is_dir()


def test_output_folder_that_is_a_file(tmp_path):
    (tmp_path / "out").write_text("")
    with pytest.raises(InputError, match="out: out: is not a folder"):
        OutputSet().add_folder(tmp_path / "out", key="out")
    with pytest.raises(InputError, match="is not a folder"):
        OutputSet().add_folder(tmp_path / "out" / "sub", key="out")


def test_output_folder_holding_the_input(tmp_path):
    (tmp_path / "front.toml").write_text("x")
    outs = OutputSet(inputs=[tmp_path / "front.toml"])
    outs.add_folder(tmp_path, key="out")
    with pytest.raises(InputError, match="front.toml: out: is an input of this run"):
        outs.add(tmp_path / "front.toml", key="out")


# -- a run's folder as a whole: built beside, swapped in with one rename ----------------

CRASH = textwrap.dedent("""
    import os, sys
    import suspopt.atomic.swap as swap
    from suspopt.atomic import OutputSet
    folder, step, exchange = sys.argv[1], sys.argv[2], sys.argv[3] == "1"
    if not exchange:
        swap._exchange = lambda a, b: False            # the two-rename fall-back
    def crash(name):
        if name == step:
            os._exit(9)                                # as SIGKILL: no clean-up runs
    swap._crash_point = crash
    outs = OutputSet()
    f = outs.add_folder(folder, key="out", whole=True)
    outs.discard(os.path.join(f, "stale.toml"))
    with outs.transaction() as tx:
        for name in ("results.json", "report_data.json", "report.html", "report.pdf",
                     "front_optimised.toml"):
            tx.write_text(os.path.join(f, name), "new " + name)
""")
OLD = {"results.json": "old results.json", "report_data.json": "old report_data.json",
       "report.html": "old report.html", "report.pdf": "old report.pdf",
       "front_optimised.toml": "old front_optimised.toml", "stale.toml": "old stale"}


def _folder_state(folder):
    """'old', 'new' or a description of a mixed folder."""
    if not folder.exists():
        return "missing"
    got = {p.name: p.read_text() for p in folder.iterdir()}
    if got == OLD | {"notes.txt": "mine"}:
        return "old"
    new = {k: "new " + k for k in OLD if k != "stale.toml"} | {"notes.txt": "mine"}
    return "new" if got == new else f"mixed: {got}"


@pytest.mark.parametrize("exchange, step", [
    (True, "journal"), (True, "exchanged"), (True, "removed"),
    (False, "journal"), (False, "aside"), (False, "renamed"), (False, "removed")],
    ids=lambda v: ("renameat2" if v else "two-renames") if isinstance(v, bool) else v)
def test_a_run_killed_during_the_swap_leaves_old_or_new(tmp_path, step, exchange):
    """Killed (os._exit, no clean-up) at each step of the commit: the folder is wholly
    the old one or wholly the new one (never the five files mixed); the next run's
    recovery completes or rolls back and leaves nothing beside it; that run then
    commits. Before the swap a killed run is rolled back, after it completed."""
    from suspopt.atomic import recover
    from suspopt.atomic.swap import _RENAMEAT2
    assert not exchange or _RENAMEAT2 is not None, "glibc's renameat2 (Linux) expected"
    folder = tmp_path / "out"
    folder.mkdir()
    for k, v in OLD.items():
        (folder / k).write_text(v)
    (folder / "notes.txt").write_text("mine")          # not suspopt's: carried over
    p = subprocess.run([sys.executable, "-c", CRASH, str(folder), step,
                        "1" if exchange else "0"], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 9, p.stderr
    state = _folder_state(folder)
    swapped = step in ("exchanged", "renamed", "removed")
    # the two-rename way has one moment with no folder at all (the journal covers it)
    assert state == ("new" if swapped else "missing" if step == "aside" else "old")
    assert recover(folder) == ("completed" if swapped else "rolled back")
    assert _folder_state(folder) == ("new" if swapped else "old")
    assert sorted(os.listdir(tmp_path)) == ["out"]     # no staging, journal or old copy
    p = subprocess.run([sys.executable, "-c", CRASH, str(folder), "none",
                        "1" if exchange else "0"], capture_output=True, text=True,
                       timeout=60)
    assert p.returncode == 0, p.stderr
    assert _folder_state(folder) == "new" and sorted(os.listdir(tmp_path)) == ["out"]


def test_the_next_transaction_recovers_by_itself(tmp_path):
    """No explicit recover(): declaring the folder again rolls a killed run back."""
    folder = tmp_path / "out"
    folder.mkdir()
    for k, v in OLD.items():
        (folder / k).write_text(v)
    (folder / "notes.txt").write_text("mine")
    p = subprocess.run([sys.executable, "-c", CRASH, str(folder), "journal", "1"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 9 and len(os.listdir(tmp_path)) == 3    # + staging, journal
    outs = OutputSet()
    f = outs.add_folder(folder, key="out", whole=True)
    assert sorted(os.listdir(tmp_path)) == ["out"] and _folder_state(folder) == "old"
    with outs.transaction() as tx:
        tx.write_text(f / "results.json", "newer")
    assert (folder / "results.json").read_text() == "newer"
    assert (folder / "report.html").read_text() == "old report.html"   # carried over


def test_whole_folder_carries_over_links_and_keeps_them_links(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    (tmp_path / "elsewhere.json").write_text("not to be written through")
    (folder / "results.json").symlink_to(tmp_path / "elsewhere.json")
    (folder / "keep").symlink_to("nowhere")
    outs = OutputSet()
    f = outs.add_folder(folder, key="out", whole=True)
    with outs.transaction() as tx:
        tx.write_text(f / "results.json", "new")
    assert (tmp_path / "elsewhere.json").read_text() == "not to be written through"
    assert not (folder / "results.json").is_symlink()
    assert os.readlink(folder / "keep") == "nowhere"


@pytest.mark.parametrize("case", ["subfolder", "fifo", "cwd", "holds_cwd"])
def test_whole_folder_refused(tmp_path, monkeypatch, case):
    folder = tmp_path / "out"
    folder.mkdir()
    if case == "subfolder":
        (folder / "mine").mkdir()
        pattern = "holds a folder suspopt did not write ('mine')"
    elif case == "fifo":
        os.mkfifo(folder / "pipe")
        pattern = "holds a special file"
    else:
        monkeypatch.chdir(folder if case == "cwd" else tmp_path)
        folder = folder if case == "cwd" else tmp_path
        pattern = "current folder"
    before = snapshot(tmp_path)
    with pytest.raises(InputError, match=pattern.replace("(", r"\(").replace(")", r"\)")):
        OutputSet().add_folder(folder, key="out", whole=True)
    assert snapshot(tmp_path) == before


def test_whole_folder_transaction_failing_leaves_nothing_beside(tmp_path):
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / "results.json").write_text("old")
    outs = OutputSet()
    f = outs.add_folder(folder, key="out", whole=True)
    with pytest.raises(RuntimeError):
        with outs.transaction() as tx:
            tx.write_text(f / "results.json", "new")
            raise RuntimeError
    assert snapshot(tmp_path) == {"out": ("dir",), "out/results.json": ("file", b"old")}


def test_two_whole_folders_in_one_parent(tmp_path):
    outs = OutputSet()
    a = outs.add_folder(tmp_path / "a", key="out", whole=True)
    b = outs.add_folder(tmp_path / "b", key="out", whole=True)
    with outs.transaction() as tx:
        tx.write_text(a / "results.json", "a")
        tx.write_text(b / "results.json", "b")
    assert snapshot(tmp_path) == {"a": ("dir",), "b": ("dir",),
                                  "a/results.json": ("file", b"a"),
                                  "b/results.json": ("file", b"b")}
