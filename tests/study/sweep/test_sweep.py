"""Batch sweeps (issue 11): the batched analysis against each point alone, the LHS,
failing points, SIGKILL and resume, Dask against the local pool, optimise mode, the
store and its exports, bad input."""

from __future__ import annotations

import csv
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from conftest import HP, ROOT
from suspopt.cli.main import main
from suspopt.study.loader import load_study
from suspopt.study.schema.sweep import Sweep
from suspopt.study.sweep.evaluate import Analyser, single_point
from suspopt.study.sweep.points import make_plan, point_study
from suspopt.study.sweep.run import run_sweep
from suspopt.study.sweep.store import Store, load, load_curves


VEHICLE = f"""
[vehicle]
wheelbase_mm = 2350.0
overall_length_mm = 3200.0
roof_height_mm = 1200.0
[load_states.unladen]
mass_kg = 625.0
front_fraction = 0.5
cg_height_mm = 350.0
[load_states.laden]
mass_kg = 700.0
front_fraction = 0.5
cg_height_mm = 350.0
[axle.front]
hardpoints = "{HP / 'minicar_front.toml'}"
unsprung_mass_kg = 18.0
tyre_rate_N_per_mm = 200.0
spring_rate_N_per_mm = 32.9
damping_N_s_per_m = 820.0
arb_N_m_per_deg = 75.0
[axle.rear]
hardpoints = "{HP / 'minicar_rear.toml'}"
unsprung_mass_kg = 18.0
tyre_rate_N_per_mm = 200.0
spring_rate_N_per_mm = 22.65
damping_N_s_per_m = 1076.0
arb_N_m_per_deg = 0.0
"""

# one quantity set for every analyse test here (its compiled function is built once)
QUANTITIES = """quantities = ["front.ride_frequency_hz", "rear.ride_frequency_hz",
  "ride_frequency_ratio@laden", "front.wheel_rate_N_per_mm", "roll_gradient_deg_per_g",
  "roll_gradient_deg_per_g@laden", "lltd_front", "front.rc_height_mm", "rear.rc_height_mm",
  "front.camber_gain_deg_per_mm", "front.bump_steer_deg_per_mm", "front.spring_mr",
  "front.anti_dive_pct", "front.scrub_radius_mm", "front.added_deflection_mm@laden",
  "front.spring_mr_gradient_per_mm"]"""


def study_file(tmp_path, sweep: str, name="sweep_test") -> Path:
    p = tmp_path / f"{name}.toml"
    p.write_text(f'[study]\nname = "{name}"\nmode = "analyse"\n{VEHICLE}\n[sweep]\n'
                 f'{QUANTITIES}\n{sweep}\n')
    return p


GRID = """travel_mm = [-40.0, 40.0]
stations = 5
[[sweep.parameters]]
path = "axle.front.spring_rate_N_per_mm"
range = [20.0, 40.0]
steps = 3
[[sweep.parameters]]
path = "axle.front.hardpoints.uca_front.z"
values = [-12.0, 0.0, 9.0]
[[sweep.parameters]]
path = "axle.front.arb_N_m_per_deg"
values = [0.0, 150.0]
"""


def test_grid_sweep_equals_each_point_alone(tmp_path):
    """The batched, vectorised analysis (one function of the swept inputs, mapped; the
    compiled continuation over every design at once) against each point analysed
    alone: its own study and problem, the continuation solver on its corners and the
    quantities evaluated numerically one by one."""
    study = load_study(study_file(tmp_path, GRID))
    plan = make_plan(study)
    assert plan.n == 18 and plan.points.shape == (18, 3)
    # the grid is the full factorial, the last parameter fastest
    assert plan.points[:2].tolist() == [[20.0, -12.0, 0.0], [20.0, -12.0, 150.0]]
    out = run_sweep(study, plan, tmp_path / "out", workers=1, plots=False)
    df = out.frame
    assert (df["status"] == "ok").all()
    curves = load_curves(tmp_path / "out")
    for k in range(plan.n):
        ref, ref_curves = single_point(study, plan, plan.points[k])
        row = df.iloc[k]
        for name, v in ref.items():
            assert row[name] == pytest.approx(v, rel=1e-9, abs=1e-9), (k, name)
        for c, vals in ref_curves.items():
            got = curves[(curves.point_id == k) & (curves.curve == c)]["value"].to_numpy()
            np.testing.assert_allclose(got, vals, rtol=1e-9, atol=1e-9)
    # and DESIGN.md's closed forms: the ride frequency from the wheel rate and the tyre
    # in series on the sprung corner mass; the wheel rate from the swept spring rate
    ms = 625.0 / 2 / 2 - 18.0
    kw = df["front.wheel_rate_N_per_mm"].to_numpy()
    ride = kw * 200.0 / (kw + 200.0) * 1000.0
    np.testing.assert_allclose(df["front.ride_frequency_hz"], np.sqrt(ride / ms) / 2 / np.pi,
                               rtol=1e-12)
    # seed 001 Eq. 10: k MR^2 + F_s dMR/dz, F_s the sprung corner weight / MR (standard
    # gravity, ISO 80000-3)
    mr = df["front.spring_mr"].to_numpy()
    np.testing.assert_allclose(kw, df["axle.front.spring_rate_N_per_mm"] * mr ** 2
                               + ms * 9.80665 / mr * df["front.spring_mr_gradient_per_mm"],
                               rtol=1e-12)
    # a stiffer spring, a higher wheel rate, at every geometry and bar
    for _, g in df.groupby(["axle.front.hardpoints.uca_front.z", "axle.front.arb_N_m_per_deg"]):
        assert np.all(np.diff(g.sort_values("axle.front.spring_rate_N_per_mm")[
            "front.wheel_rate_N_per_mm"]) > 0)


def test_analysis_matches_suspopt_run_results(tmp_path):
    """Two points against ``suspopt run``'s results.json quantities (the verification
    path: hardpoint files written, read back, the continuation solver) for every
    quantity that the verification computes by the same formula."""
    from suspopt.study.runner import evaluate
    from suspopt.optimise.quantities import resolve
    study = load_study(study_file(tmp_path, GRID))
    plan = make_plan(study)
    a = Analyser(study, plan)
    batch = a.run([3, 16], plan.points[[3, 16]])
    for j, k in enumerate([3, 16]):
        res = evaluate(point_study(study, plan.paths, plan.points[k]))
        p = res.problem
        for i, name in enumerate(plan.quantities):
            if resolve(name, tuple(p.axles), p.states).quantity.verify is None and \
                    "@" not in name:
                assert batch.outputs[j, i] == pytest.approx(res.quantities[name], rel=1e-9,
                                                            abs=1e-9), name


def test_lhs_reproducible_from_its_seed(tmp_path):
    sweep = """method = "lhs"
samples = 40
seed = 7
[[sweep.parameters]]
path = "axle.front.spring_rate_N_per_mm"
range = [20.0, 40.0]
[[sweep.parameters]]
path = "axle.rear.spring_rate_N_per_mm"
range = [15.0, 35.0]
"""
    study = load_study(study_file(tmp_path, sweep))
    a, b = make_plan(study), make_plan(study)
    np.testing.assert_array_equal(a.points, b.points)
    assert a.digest() == b.digest()
    c = make_plan(study, seed=8)
    assert not np.array_equal(a.points, c.points) and a.digest() != c.digest()
    # a Latin hypercube: every one of the 40 equal strata of each range holds one point
    for k, (lo, hi) in enumerate([(20.0, 40.0), (15.0, 35.0)]):
        strata = np.floor((a.points[:, k] - lo) / (hi - lo) * 40).astype(int)
        assert sorted(strata) == list(range(40))


def test_failing_points_are_recorded_and_the_sweep_completes(tmp_path):
    """A tie rod shortened by moving its outer point 150 mm inboard cannot close at
    +32 mm of travel: that point fails with the reason, the others are computed."""
    sweep = """travel_mm = [-40.0, 40.0]
stations = 5
[[sweep.parameters]]
path = "axle.front.hardpoints.tierod_outer.y"
values = [0.0, -150.0, 10.0]
"""
    study = load_study(study_file(tmp_path, sweep))
    y0 = study.inputs.get("axle.front.hardpoints.tierod_outer.y").value
    plan = make_plan(study, params=[Sweep.model_validate({"parameters": [
        {"path": "axle.front.hardpoints.tierod_outer.y",
         "values": [y0, y0 - 150.0, y0 + 10.0]}]}).parameters[0]])
    out = run_sweep(study, plan, tmp_path / "out", workers=1, plots=False)
    df = out.frame
    assert df["status"].tolist() == ["ok", "failed", "ok"]
    assert "cannot close" in df.loc[1, "error"] and "front" in df.loc[1, "error"]
    assert df.loc[1, plan.quantities[0]] != df.loc[1, plan.quantities[0]]      # NaN
    assert np.isfinite(df.loc[[0, 2], list(plan.quantities)].to_numpy()).all()
    text = (tmp_path / "out" / "sweep.csv").read_text().splitlines()
    assert len(text) == 4 and next(csv.reader(text[2:3]))[1] == "failed"


KILL_SWEEP = """[[sweep.parameters]]
path = "axle.front.spring_rate_N_per_mm"
range = [20.0, 40.0]
steps = 30
[[sweep.parameters]]
path = "axle.rear.arb_N_m_per_deg"
range = [0.0, 100.0]
steps = 8
"""


def test_sigkill_then_resume_keeps_every_point_once(tmp_path):
    """A sweep killed with SIGKILL while it commits, then resumed: every point is stored
    exactly once and the numbers equal an uninterrupted run's."""
    f = study_file(tmp_path, KILL_SWEEP)
    out = tmp_path / "killed"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-c", "import sys; from suspopt.cli.main import main; "
                             "sys.exit(main(sys.argv[1:]))", "sweep", str(f), "--out",
                             str(out), "--workers", "1", "--batch", "3", "--quiet",
                             "--no-plots"], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    db = out / "sweep.sqlite"
    deadline = time.time() + 120
    n = 0
    while time.time() < deadline and proc.poll() is None:
        if db.exists():
            try:
                with sqlite3.connect(db, timeout=5) as c:
                    n = c.execute("SELECT count(*) FROM points").fetchone()[0]
            except sqlite3.OperationalError:
                n = 0
            if n >= 9:
                break
        time.sleep(0.02)
    assert proc.poll() is None, proc.stderr.read().decode()   # still running: kill it
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    store = Store(db)
    done = store.count()
    store.close()
    assert 9 <= done < 240
    assert main(["sweep", str(f), "--out", str(out), "--workers", "1", "--quiet"]) == 2
    assert main(["sweep", str(f), "--out", str(out), "--workers", "1", "--resume",
                 "--quiet", "--no-plots"]) == 0
    resumed = load(out)
    assert len(resumed) == 240 and resumed["point_id"].tolist() == list(range(240))
    with sqlite3.connect(db) as c:
        assert c.execute("SELECT count(DISTINCT point_id), count(*) FROM points"
                         ).fetchone() == (240, 240)
    study = load_study(f)
    whole = run_sweep(study, make_plan(study), tmp_path / "whole", workers=1, plots=False)
    cols = [c for c in whole.frame.columns if c != "elapsed_s"]
    pd.testing.assert_frame_equal(resumed[cols], whole.frame[cols], rtol=1e-12)
    # the CSV export read back is the store
    csv = pd.read_csv(out / "sweep.csv", keep_default_na=False, na_values=["nan"])
    np.testing.assert_allclose(csv[list(study.spec.sweep.quantities)].to_numpy(float),
                               resumed[list(study.spec.sweep.quantities)].to_numpy(float),
                               rtol=1e-8)


def test_dask_local_cluster_equals_local_pool(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    study = load_study(study_file(tmp_path, GRID))
    plan = make_plan(study)
    plan.batch = 5
    local = run_sweep(study, plan, tmp_path / "local", workers=2, plots=False).frame
    # two threads in one worker (Dask's default is several): the batches are taken one
    # at a time (CasADi's function building is not thread-safe), with a warning
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        outcome = run_sweep(study, plan, tmp_path / "dask", dask=cluster.scheduler_address,
                            plots=False)
    on_dask = outcome.frame
    cols = [c for c in local.columns if c != "elapsed_s"]
    pd.testing.assert_frame_equal(on_dask[cols], local[cols], rtol=1e-12)
    assert (local["status"] == "ok").all() and len(local) == plan.n
    assert len(outcome.warnings) == 1 and "--nthreads 1" in outcome.warnings[0]


def test_batches_in_one_process_run_one_at_a_time(monkeypatch):
    """Threads of one worker process (a Dask worker's) never build or evaluate at the
    same time: the evaluator's build and run are both inside the process's lock."""
    import threading

    from suspopt.study.sweep import workers
    inside, most = [0], [0]
    guard = threading.Lock()

    def busy(*_):
        with guard:
            inside[0] += 1
            most[0] = max(most[0], inside[0])
        time.sleep(0.05)
        with guard:
            inside[0] -= 1

    class Fake:
        def run(self, ids, X):
            busy()
            return ids

    monkeypatch.setattr(workers, "_evaluator", lambda spec: busy() or Fake())
    threads = [threading.Thread(target=workers.run_batch, args=({}, [k], [[0.0]]))
               for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert most[0] == 1


KINEMATIC = f"""[study]
name = "opt_sweep"
mode = "optimise"
[axle.front]
hardpoints = "{HP / 'minicar_front.toml'}"
[[variables]]
path = "axle.front.hardpoints.lca_front.z"
range = [-25.0, 25.0]
[[variables]]
path = "axle.front.hardpoints.lca_rear.z"
range = [-25.0, 25.0]
[[variables]]
path = "axle.front.hardpoints.uca_front.z"
range = [-25.0, 25.0]
[[variables]]
path = "axle.front.hardpoints.uca_rear.z"
range = [-25.0, 25.0]
[[targets]]
quantity = "front.camber_gain_deg_per_mm"
equal = -0.050
tolerance = 0.002
[[targets]]
quantity = "front.rc_height_mm"
equal = 75.0
tolerance = 3.0
[sweep]
mode = "optimise"
quantities = ["front.rc_height_mm", "front.camber_gain_deg_per_mm"]
pareto = ["front.rc_height_mm", "moves.rms"]
"""


def test_optimise_sweep_equals_each_solve_alone(tmp_path):
    """Warm-started solves: the roll-centre goal swept (an NLP parameter) and the
    tie-rod height swept (a variable held by its bounds) give the optima that solving
    each point's own study gives."""
    from suspopt.optimise.nlp import solve
    f = tmp_path / "opt.toml"
    f.write_text(KINEMATIC + """[[sweep.parameters]]
path = "targets.front.rc_height_mm.equal"
values = [65.0, 80.0]
[[sweep.parameters]]
path = "axle.front.hardpoints.tierod_inner.z"
range = [-3.0, 3.0]
steps = 2
""")
    study = load_study(f)
    plan = make_plan(study)
    tz = study.inputs.get("axle.front.hardpoints.tierod_inner.z").value
    plan.points[:, 1] += tz                          # about the study's value
    out = run_sweep(study, plan, tmp_path / "out", workers=1)
    df = out.frame
    assert (df["status"] == "ok").all()
    for k in range(plan.n):
        alone = solve(point_study(study, plan.paths, plan.points[k]).problem())
        assert alone.status == "optimal"
        for v in study.problem().variables:
            assert df.loc[k, f"optimised.{v.path}"] == pytest.approx(alone.values[v.path],
                                                                    abs=1e-4)
        # the quantities at the optimum meet the swept goal within its tolerance
        assert abs(df.loc[k, "front.rc_height_mm"] - plan.points[k, 0]) <= 3.0 + 1e-6
        moves = np.array([alone.values[v.path] - v.baseline
                          for v in study.problem().variables])
        assert df.loc[k, "moves.rms"] == pytest.approx(np.sqrt(np.mean(moves ** 2)), abs=1e-4)
    index = (tmp_path / "out" / "plots.json").read_text()
    assert '"pareto"' in index and (tmp_path / "out" / "pareto.svg").exists()


def test_goals_and_bounds_are_parameters_of_one_nlp(tmp_path, monkeypatch):
    """Problems that differ only in a target's goal or bound share one transcription
    (built once), and each optimum meets its own goal and bound: each camber-gain lower
    bound lies above the unbounded optima (-0.051 to -0.053 deg/mm), so the optimum
    sits on it; the roll centre is within its tolerance of each goal."""
    from suspopt.optimise import nlp, transcription
    f = tmp_path / "opt.toml"
    f.write_text(KINEMATIC.replace("equal = -0.050\ntolerance = 0.002", "min = -0.050"))
    study = load_study(f)
    built = []
    real = transcription.transcribe
    monkeypatch.setattr(transcription, "transcribe", lambda p: built.append(p) or real(p))
    transcription.CACHE.clear()
    paths = ["targets.front.rc_height_mm.equal", "targets.front.camber_gain_deg_per_mm.min"]
    for goal, low in ((70.0, -0.048), (80.0, -0.047), (75.0, -0.049)):
        r = nlp.solve(point_study(study, paths, [goal, low]).problem())
        assert r.status == "optimal"
        # on the bound, the NLP's default margin inside it (1e-3 of 0.01 deg/mm)
        assert r.predicted["front.camber_gain_deg_per_mm"] == pytest.approx(low + 1e-5,
                                                                            abs=1e-6)
        assert abs(r.predicted["front.rc_height_mm"] - goal) <= 3.0 + 1e-7
    assert len(built) == 1


def test_plots_and_index(tmp_path):
    sweep = 'pareto = ["roll_gradient_deg_per_g", "-front.ride_frequency_hz"]\n' + \
        GRID.replace("stations = 5", "stations = 3")
    study = load_study(study_file(tmp_path, sweep))
    plan = make_plan(study)
    out = run_sweep(study, plan, tmp_path / "out", workers=1)
    kinds = {p["kind"] for p in out.plots}
    assert {"overlay", "metric_vs_parameter", "tornado"} <= kinds
    for p in out.plots:
        for name in p["files"].values():
            assert (tmp_path / "out" / name).stat().st_size > 1000
    tornado = next(p for p in out.plots if p["kind"] == "tornado")
    # a stiffer bar, a stiffer spring: less roll; the pareto pair is plotted
    eff = tornado["effects"]["roll_gradient_deg_per_g"]
    assert eff["axle.front.arb_N_m_per_deg"] < 0 and eff["axle.front.spring_rate_N_per_mm"] < 0
    assert "pareto" in kinds


def test_pareto_mask_against_brute_force():
    from suspopt.study.sweep.plots import pareto_mask
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=300), rng.normal(size=300)
    brute = np.array([not np.any((a <= a[k]) & (b <= b[k]) & ((a < a[k]) | (b < b[k])))
                      for k in range(300)])
    np.testing.assert_array_equal(pareto_mask(a, b), brute)


@pytest.mark.parametrize("argv, expect", [
    (["--param", "axle.front.spring_rate_N_per_mmm=1:2:3"], "did you mean"),
    (["--param", "axle.front.spring_rate_N_per_mm"], "--param"),
    (["--param", "axle.front.spring_rate_N_per_mm=a:b:3"], "--param"),
    (["--param", "targets.x.equal=1,2"], "no target named"),
    (["--param", "front.rc_height_mm=1,2"], "unknown input path"),
    (["--method", "lhs"], "samples"),
    (["--workers", "0"], "--workers"),
])
def test_bad_input_one_line_exit_2(tmp_path, capsys, argv, expect):
    f = study_file(tmp_path, GRID)
    code = main(["sweep", str(f), "--out", str(tmp_path / "o"), "--quiet"] + argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and expect in err[0], err
    assert not (tmp_path / "o").exists()


def test_resume_refuses_another_sweep(tmp_path, capsys):
    f = study_file(tmp_path, GRID)
    args = ["sweep", str(f), "--out", str(tmp_path / "o"), "--quiet", "--no-plots",
            "--workers", "1"]
    assert main(args + ["--param", "axle.front.spring_rate_N_per_mm=20,30"]) == 0
    capsys.readouterr()
    assert main(args + ["--resume", "--param", "axle.front.spring_rate_N_per_mm=20,31"]) == 2
    err = capsys.readouterr().err
    assert "another sweep" in err and err.count("\n") == 1


def _significant(text: str) -> str:
    mantissa = text.lower().split("e")[0].lstrip("-").replace(".", "")
    return mantissa.strip("0")


def test_csv_writer_round_trips_every_float(tmp_path):
    """Every float read back (by Python's csv and float) is the same double, written
    with no more digits than Python's shortest repr; text is quoted only where CSV
    needs it, and the file is whole."""
    import csv

    from suspopt.tables import csv_text
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.normal(size=20000) * 10.0 ** rng.integers(-320, 308, 20000),
                        rng.normal(size=20000) * 10.0 ** rng.integers(-6, 10, 20000),
                        np.round(rng.normal(size=5000), 3), np.arange(-50, 50.05, 0.1),
                        [0.0, -0.0, np.nan, np.inf, -np.inf, 5e-324, 1.7976931348623157e308,
                         9.9999999996, 999999999.6, 1e-5, 1e-4, 0.5, 2.5, 0.1 + 0.2]])
    words = ["ok"] * len(x)
    words[:3] = ["a,b", 'say "hi"', None]
    df = pd.DataFrame({"x": x, "s": words, "i": np.arange(len(x))})
    text = csv_text(df)
    rows = list(csv.reader(text.splitlines()))
    assert rows[0] == ["x", "s", "i"] and len(rows) == len(x) + 1
    got = np.array([float(r[0]) for r in rows[1:]])
    assert np.array_equal(got, x, equal_nan=True)
    assert np.array_equal(np.signbit(got), np.signbit(x))
    finite = [k for k, v in enumerate(x) if np.isfinite(v) and v != 0]
    assert all(len(_significant(rows[k + 1][0])) <= len(_significant(repr(float(x[k]))))
               for k in finite)
    assert [r[1] for r in rows[1:4]] == ["a,b", 'say "hi"', ""]
    assert [int(r[2]) for r in rows[1:]] == list(range(len(x)))
    # a table of plain text needs no quotes
    plain = csv_text(pd.DataFrame({"status": ["ok", "failed"], "v": [1.5, np.nan]}))
    assert plain == "status,v\nok,1.5\nfailed,nan\n"


def test_check_validates_the_sweep(tmp_path, capsys):
    bad = study_file(tmp_path, GRID.replace("axle.front.arb_N_m_per_deg", "axle.front.arb"))
    assert main(["check", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sweep.parameters[2].path" in err[0], err
    assert "unknown input path 'axle.front.arb'" in err[0] and "x, y, z" not in err[0]
    for f in ("minicar_rates_sweep.toml", "minicar_front_kinematics_sweep.toml"):
        assert main(["check", str(ROOT / "studies" / f), "--quiet"]) == 0
