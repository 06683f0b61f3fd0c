"""Sweeps of every study, and sweeps under faults (issue 18, items 5, 12 and 13): quantities
of several values, impossible designs, changed inputs on resume, a hostile or full store,
a lost Dask cluster or worker, a killed parent's workers, resumes with gaps."""

from __future__ import annotations

import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import HP, ROOT
from suspopt.cli.main import main
from suspopt.errors import InputError
from suspopt.geometry import load_hardpoints
from suspopt.study.sweep import executors, store as sweep_store, workers
from suspopt.study.loader import load_study
from suspopt.study.schema.sweep import Sweep, SweepParameter
from suspopt.study.sweep.evaluate import single_point
from suspopt.study.sweep.points import make_plan
from suspopt.study.sweep.run import SweepStopped, run_sweep
from suspopt.study.sweep.store import Store

STUDIES = sorted((ROOT / "studies").glob("*.toml"))


def _plan(study, path, values, **kw):
    return make_plan(study, Sweep(mode="analyse", method="list", parameters=[
        SweepParameter(path=path, values=list(values))], **kw))


def _swept_input(study):
    """One input of the study to sweep: its first decision variable (its baseline and a
    quarter of the way to its upper bound), else the front (or rear) spring rate."""
    problem = study.problem()
    if problem.variables:
        v = problem.variables[0]
        return v.path, [v.baseline, v.baseline + 0.25 * (v.upper - v.baseline)]
    i = next(i for i in study.inputs if i.path.endswith("spring_rate_N_per_mm"))
    return i.path, [i.value, 1.1 * i.value]


# -- item 5: every study, every default column ---------------------------------------------
@pytest.mark.parametrize("file", STUDIES, ids=[f.stem for f in STUDIES])
def test_every_example_study_sweeps_with_the_default_columns(file, tmp_path):
    """Two points of each example study, analysed with the default columns (every
    quantity results.json has): each point ok, and the batched values equal the
    single-design numeric evaluation of that point (the quantity functions evaluated
    with numbers on the continuation solver's poses, no compiled batch)."""
    study = load_study(file)
    path, values = _swept_input(study)
    plan = _plan(study, path, values)
    df = run_sweep(study, plan, tmp_path / "o", workers=1, plots=False).frame
    assert df["status"].tolist() == ["ok", "ok"], df["error"].tolist()
    assert set(plan.quantities) <= set(df.columns)
    ref, _ = single_point(study, plan, plan.points[1])
    got = df.loc[1, list(ref)].to_numpy(float)
    want = np.array(list(ref.values()), float)
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-9, equal_nan=True)
    # the values that are not numbers are the quantities the layout never defines
    # (anti-squat of an undriven axle, ...): the same at both points
    nan = np.isnan(df[list(plan.quantities)].to_numpy(float))
    assert (nan[0] == nan[1]).all()


def test_lock_margin_is_the_smallest_over_the_load_states(tmp_path):
    """`braking.front_lock_margin` has one value per load state; the sweep reports the
    smallest (DESIGN.md: >= 0 exactly when the front locks first in every state), here
    against the closed form β − (b + h·μ_max)/L = β − f_front − h·μ_max/L per state."""
    text = (ROOT / "studies" / "minicar_brakes.toml").read_text()
    text = text.replace('"../hardpoints/', f'"{HP}/')
    head, _, tail = text.partition("[load_states.unladen]")
    tail = tail.replace("front_fraction = 0.50", "front_fraction = 0.56", 1)
    f = tmp_path / "brakes.toml"
    f.write_text(head + "[load_states.unladen]" + tail)
    study = load_study(f)
    plan = _plan(study, "brakes.front_share", [0.60, 0.70])
    df = run_sweep(study, plan, tmp_path / "o", workers=1, plots=False).frame
    L, h, mu_max = 2350.0, 350.0, 1.0
    for share, got in zip((0.60, 0.70), df["braking.front_lock_margin"]):
        per_state = [share - ff - h * mu_max / L for ff in (0.50, 0.56)]
        assert got == pytest.approx(min(per_state), abs=1e-12)


# -- item 12: impossible designs are failed points ------------------------------------------
def test_impossible_geometries_are_failed_with_the_hardpoint_checks_reason(tmp_path):
    """An upper ball joint 2 m up (or 0.9 m down) is no suspension: those points are
    `failed` with the reason the hardpoint file's own check gives for that geometry (a
    file written with the coordinate and loaded), the plausible point is ok."""
    study = load_study(ROOT / "studies" / "minicar_front_kinematics.toml")
    path = "axle.front.hardpoints.uca_outer.z"
    z0 = study.inputs.get(path).value
    plan = _plan(study, path, [2000.0, -900.0, z0], travel_mm=[-40.0, 40.0], stations=5)
    df = run_sweep(study, plan, tmp_path / "o", workers=1, plots=False).frame
    assert df["status"].tolist() == ["failed", "failed", "ok"]
    src = (HP / "minicar_front.toml").read_text()
    line = next(x for x in src.splitlines() if x.startswith("uca_outer ="))
    # the file's frame has the study's z (x and y may be mirrored): z maps one to one
    assert load_hardpoints(HP / "minicar_front.toml").points["uca_outer"][2] == z0
    for k, z in enumerate((2000.0, -900.0)):
        bad = tmp_path / f"bad{k}.toml"
        x, y, _ = line.split("[")[1].split("]")[0].split(",")
        bad.write_text(src.replace(line, f"uca_outer = [{x}, {y}, {z}]"))
        with pytest.raises(InputError) as err:
            load_hardpoints(bad)
        assert df.loc[k, "error"] == f"front: {err.value.key}: {err.value.reason}"
        assert df.loc[k, list(plan.quantities)].isna().all()
    assert np.isfinite(df.loc[2, ["front.caster_deg", "front.kpi_deg"]].to_numpy(float)).all()


# -- item 12: a resumed sweep never mixes inputs ---------------------------------------------
def _copy_example(tmp_path, name="minicar_front_kinematics.toml"):
    (tmp_path / "studies").mkdir()
    (tmp_path / "hardpoints").mkdir()
    shutil.copy(ROOT / "studies" / name, tmp_path / "studies" / name)
    for f in HP.glob("minicar_*.toml"):
        shutil.copy(f, tmp_path / "hardpoints" / f.name)
    return tmp_path / "studies" / name


SPRING = ["--param", "axle.front.spring_rate_N_per_mm=20,25,30"]


def test_resume_refuses_a_changed_hardpoint_file(tmp_path, capsys):
    f = _copy_example(tmp_path)
    out = tmp_path / "o"
    args = ["sweep", str(f), "--out", str(out), "--workers", "1", "--quiet", "--no-plots",
            "--mode", "analyse"] + SPRING
    assert main(args) == 0
    hp = tmp_path / "hardpoints" / "minicar_front.toml"
    original = hp.read_text()
    hp.write_text(original.replace("# upper ball joint", "# the upper ball joint", 1)
                  .replace("88.7]", "90.7]", 1))
    capsys.readouterr()
    before = (out / "sweep.sqlite").read_bytes()
    assert main(args + ["--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "minicar_front.toml" in err[0] and "changed" in err[0], err
    assert (out / "sweep.sqlite").read_bytes() == before
    hp.write_text(original)                          # restored: the resume goes on
    assert main(args + ["--resume"]) == 0


def test_resume_refuses_a_changed_curve_file(tmp_path, capsys):
    f = _copy_example(tmp_path)
    z = np.linspace(-40.0, 40.0, 9)
    curve = tmp_path / "studies" / "toe.csv"
    curve.write_text("travel_mm,toe_deg\n" + "".join(f"{a:g},{0.0015 * a:.6f}\n" for a in z))
    text = f.read_text().replace('over_travel_mm = [-40.0, 40.0]\nmin = -0.10\nmax = 0.10',
                                 'curve = "toe.csv"\ntolerance = 0.01')
    assert 'curve = "toe.csv"' in text
    f.write_text(text)
    args = ["sweep", str(f), "--out", str(tmp_path / "o"), "--workers", "1", "--quiet",
            "--no-plots", "--mode", "analyse"] + SPRING
    assert main(args) == 0
    curve.write_text(curve.read_text().replace("0.060000", "0.070000"))
    capsys.readouterr()
    assert main(args + ["--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "toe.csv" in err[0] and "curve" in err[0], err


def test_a_worker_refuses_inputs_changed_after_the_start(tmp_path):
    """The worker loads the study itself: a hardpoint file changed after the parent
    checked it is refused there too (one InputError), not evaluated."""
    f = _copy_example(tmp_path)
    study = load_study(f)
    plan = _plan(study, "axle.front.spring_rate_N_per_mm", [20.0, 30.0])
    spec = workers.worker_spec(plan, study)
    hp = tmp_path / "hardpoints" / "minicar_front.toml"
    hp.write_text(hp.read_text().replace("88.7]", "90.7]", 1))
    workers._EVALUATORS.clear()
    with pytest.raises(InputError, match="minicar_front.toml.*changed"):
        workers.run_batch(spec, [0, 1], plan.points)


# -- item 12: the store ----------------------------------------------------------------------
N_SMALL = 40          # enough rows that a store limited to its first pages fills up


def _small(tmp_path, n=N_SMALL, workers=1, batch=2):
    f = _copy_example(tmp_path)
    return f, ["sweep", str(f), "--workers", str(workers), "--quiet", "--no-plots",
               "--mode", "analyse", "--batch", str(batch), "--param",
               f"axle.front.spring_rate_N_per_mm=20:{20 + 0.5 * (n - 1)}:0.5"]   # n points


@pytest.mark.parametrize("name", ["sweep.sqlite", "sweep.sqlite-wal"])
def test_a_dangling_store_symlink_is_refused(tmp_path, capsys, name):
    f, args = _small(tmp_path)
    out = tmp_path / "o"
    out.mkdir()
    (out / name).symlink_to(tmp_path / "elsewhere" / "db.sqlite")
    for extra in ([], ["--resume"]):
        assert main(args + ["--out", str(out)] + extra) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "symbolic link" in err[0], err
    assert not (tmp_path / "elsewhere").exists()
    assert sorted(p.name for p in out.iterdir()) == [name]


@pytest.mark.parametrize("content", [b"not a database, just text\n" * 40, b"",
                                     "sqlite-other"])
def test_a_store_that_is_not_a_sweep_store_is_one_line(tmp_path, capsys, content):
    f, args = _small(tmp_path)
    out = tmp_path / "o"
    out.mkdir()
    db = out / "sweep.sqlite"
    if content == "sqlite-other":           # a real SQLite database, someone else's
        with sqlite3.connect(db) as c:
            c.execute("CREATE TABLE t (x)")
    else:
        db.write_bytes(content)
    before = db.read_bytes()
    assert main(args + ["--out", str(out), "--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sweep store" in err[0], err
    assert db.read_bytes() == before


@pytest.fixture(scope="module")
def whole_run(tmp_path_factory):
    """An uninterrupted run of the small sweep (the reference of the resumed ones)."""
    tmp = tmp_path_factory.mktemp("whole")
    f, args = _small(tmp)
    assert main(args + ["--out", str(tmp / "whole")]) == 0
    return tmp / "whole"


def _same_as_whole(out: Path, whole: Path):
    assert (out / "sweep.csv").read_text() == (whole / "sweep.csv").read_text()
    with sqlite3.connect(out / "sweep.sqlite") as c:
        assert c.execute("SELECT count(DISTINCT point_id), count(*) FROM points"
                         ).fetchone() == (N_SMALL, N_SMALL)


def test_a_full_disk_stops_with_one_line_and_resume_completes(tmp_path, capsys,
                                                               monkeypatch, whole_run):
    """The store's file may not grow (SQLite's max_page_count: a real
    SQLITE_FULL from inside a commit): the sweep stops with one line saying how many
    points are committed, those stay, and --resume (with room again) completes the
    sweep to the uninterrupted run's sweep.csv."""
    f, args = _small(tmp_path)
    out = tmp_path / "o"
    real = sqlite3.connect

    def tight(path, *a, **kw):
        db = real(path, *a, **kw)
        if Path(path).name == "sweep.sqlite":
            pages = db.execute("PRAGMA page_count").fetchone()[0]
            db.execute(f"PRAGMA max_page_count = {pages}")
        return db
    monkeypatch.setattr(sweep_store.sqlite3, "connect", tight)
    assert main(args + ["--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "full" in err[0] and "--resume" in err[0], err
    monkeypatch.setattr(sweep_store.sqlite3, "connect", real)
    store = Store(out / "sweep.sqlite")
    kept = store.count()
    store.close()
    assert 0 < kept < N_SMALL and f"{kept} of {N_SMALL} points" in err[0]
    assert not (out / "sweep.csv").exists()
    assert main(args + ["--out", str(out), "--resume"]) == 0
    _same_as_whole(out, whole_run)


# -- item 13: a resume fills every gap -------------------------------------------------------
def test_resume_fills_exactly_the_gaps(tmp_path, whole_run):
    """Rows deleted in the middle of a finished store (the gaps parallel workers leave):
    the resume computes exactly those points -- not the ones after the highest stored
    id, not the stored ones again -- and sweep.csv equals the uninterrupted run's."""
    f, args = _small(tmp_path)
    out = tmp_path / "o"
    out.mkdir()
    shutil.copy(whole_run / "sweep.sqlite", out / "sweep.sqlite")
    gaps = [0, 3, 4, 5, 8, 20, 21, 33]           # 39, the highest id, stays stored
    with sqlite3.connect(out / "sweep.sqlite") as c:
        c.execute(f"DELETE FROM points WHERE point_id IN ({','.join(map(str, gaps))})")
        kept = dict(c.execute("SELECT point_id, finished FROM points"))
    study = load_study(f)
    plan = make_plan(study, params=[SweepParameter(path="axle.front.spring_rate_N_per_mm",
                                                   range=[20.0, 20.0 + 0.5 * (N_SMALL - 1)],
                                                   steps=N_SMALL)],   # _small's points
                     mode="analyse")
    plan.batch = 2
    out_come = run_sweep(study, plan, out, workers=1, resume=True, plots=False)
    assert out_come.computed == len(gaps)
    with sqlite3.connect(out / "sweep.sqlite") as c:
        now = dict(c.execute("SELECT point_id, finished FROM points"))
    assert sorted(now) == list(range(N_SMALL))
    assert {i: now[i] for i in kept} == kept      # the stored points were not redone
    _same_as_whole(out, whole_run)


# -- item 12: Dask and local workers ---------------------------------------------------------
def test_an_unreachable_dask_address_writes_nothing(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(executors, "DASK_CONNECT_S", 1.0)
    f, args = _small(tmp_path)
    out = tmp_path / "o"
    assert main(args + ["--out", str(out), "--dask", "tcp://127.0.0.1:9"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot reach the Dask scheduler" in err[0], err
    assert not out.exists()
    # so that the retry is not refused with "holds a sweep already"
    assert main(args + ["--out", str(out), "--dask", "tcp://127.0.0.1:9"]) == 2
    assert "holds a sweep" not in capsys.readouterr().err


def _cluster(n_workers):
    from dask import distributed               # a dependency: no skip
    return distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1,
                                    processes=False, protocol="tcp", host="127.0.0.1",
                                    dashboard_address=None)


def test_a_dask_cluster_without_workers_stops_with_one_line(tmp_path, monkeypatch, capsys,
                                                             whole_run):
    """Every worker gone (here: none at all) while points wait: one line after
    DASK_IDLE_S saying how many points are committed, and --resume completes it."""
    monkeypatch.setattr(executors, "DASK_IDLE_S", 1.0)
    f, args = _small(tmp_path)
    out = tmp_path / "o"
    with _cluster(0) as cluster:
        assert main(args + ["--out", str(out), "--dask", cluster.scheduler_address]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no Dask worker" in err[0] and f"0 of {N_SMALL} points" in err[0] \
        and "--resume" in err[0], err
    assert main(args + ["--out", str(out), "--resume"]) == 0
    _same_as_whole(out, whole_run)


def test_a_lost_dask_scheduler_stops_with_one_line(tmp_path):
    """The scheduler closed while the sweep waits on it: SweepStopped (one line, the
    count committed), within seconds, not a traceback or a wait for ever."""
    f, args = _small(tmp_path)
    study = load_study(f)
    plan = _plan(study, "axle.front.spring_rate_N_per_mm", [20.0, 30.0])
    cluster = _cluster(0)
    result = {}

    def sweep():
        try:
            run_sweep(study, plan, tmp_path / "o", dask=cluster.scheduler_address,
                      plots=False)
        except BaseException as err:       # noqa: BLE001 (handed to the test thread)
            result["err"] = err
    t = threading.Thread(target=sweep)
    t.start()
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (tmp_path / "o" / "sweep.sqlite").exists():
        time.sleep(0.05)
    time.sleep(0.5)
    cluster.close()
    t.join(timeout=60)
    assert not t.is_alive()
    err = result.get("err")
    assert isinstance(err, SweepStopped), repr(err)
    assert "\n" not in str(err) and "0 of 2 points" in str(err) and "--resume" in str(err)


def _dying_batch(spec, ids, X):
    """The task in a worker that dies (as if killed) on the batch holding point 16. (In
    the spawned worker this module is imported afresh: workers.run_batch is the real
    task there.)"""
    if 16 in ids:
        os._exit(9)
    return workers.run_batch(spec, ids, X)


def test_a_dead_local_worker_stops_with_one_line(tmp_path, monkeypatch, capsys,
                                                 whole_run):
    real = executors.run_batch
    monkeypatch.setattr(executors, "run_batch", _dying_batch)
    f, args = _small(tmp_path, workers=2)
    out = tmp_path / "o"
    assert main(args + ["--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "worker process died" in err[0] and "--resume" in err[0], err
    store = Store(out / "sweep.sqlite")
    kept = store.count()
    store.close()
    assert f"{kept} of {N_SMALL} points" in err[0]
    monkeypatch.setattr(executors, "run_batch", real)
    assert main(args + ["--out", str(out), "--resume"]) == 0
    _same_as_whole(out, whole_run)


def _children(pid: int) -> list[int]:
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                status = (d / "status").read_text()
            except OSError:
                continue
            if f"\nPPid:\t{pid}\n" in status:
                out.append(int(d.name))
    return out


def _alive(pid: int) -> bool:
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    return "\nState:\tZ" not in status            # a zombie has exited


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM], ids=["KILL", "TERM"])
def test_a_killed_sweeps_workers_exit_and_release_its_output(tmp_path, sig):
    """SIGKILL (or SIGTERM) of a `--workers 2` sweep while it runs: its worker processes
    are gone within seconds and the sweep's stdout and stderr pipes reach their end (a
    pipeline reading them does not hang on idle workers)."""
    f, args = _small(tmp_path, n=3000, workers=2, batch=1)
    out = tmp_path / "o"
    args += ["--out", str(out)]
    proc = subprocess.Popen([sys.executable, "-c", "import sys; from suspopt.cli.main import main;"
                             " sys.exit(main(sys.argv[1:]))"] + args,
                            env=dict(os.environ, PYTHONPATH=str(ROOT)),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    db = out / "sweep.sqlite"
    deadline = time.monotonic() + 180
    n = 0
    while time.monotonic() < deadline and proc.poll() is None and n < 4:
        try:
            with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5) as c:
                n = c.execute("SELECT count(*) FROM points").fetchone()[0]
        except sqlite3.Error:
            pass
        time.sleep(0.05)
    assert proc.poll() is None and n >= 4, proc.stderr.read().decode()
    workers = _children(proc.pid)
    assert len(workers) >= 2
    ends = {}

    def drain(name, stream):
        stream.read()
        ends[name] = time.monotonic()
    readers = [threading.Thread(target=drain, args=(k, s), daemon=True)
               for k, s in (("stdout", proc.stdout), ("stderr", proc.stderr))]
    for r in readers:
        r.start()
    proc.send_signal(sig)
    proc.wait()
    t0 = time.monotonic()
    for r in readers:
        r.join(timeout=20)
    assert set(ends) == {"stdout", "stderr"}, "a worker still holds the sweep's output"
    while time.monotonic() - t0 < 20 and any(_alive(p) for p in workers):
        time.sleep(0.1)
    assert not [p for p in workers if _alive(p)]
