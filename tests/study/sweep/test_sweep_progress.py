"""A sweep's progress (issue 22, item 3): the bar's rate and time left from the points
this run computed over the time it has taken (a fake clock), and the one line that says
where the batches run (on Dask: the scheduler and its workers)."""

from __future__ import annotations

import pytest

from conftest import HP
from suspopt.cli.main import main
from suspopt.study.loader import load_study
from suspopt.study.sweep.points import make_plan
from suspopt.study.sweep.progress import Pace, eta_text, rate_text
from suspopt.study.sweep import run
from suspopt.study.sweep.run import run_sweep

STUDY = f"""[study]
name = "progress_test"
mode = "analyse"
[vehicle]
wheelbase_mm = 2350.0
[load_states.unladen]
mass_kg = 625.0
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
[sweep]
quantities = ["front.ride_frequency_hz", "roll_gradient_deg_per_g"]
[[sweep.parameters]]
path = "axle.front.spring_rate_N_per_mm"
range = [20.0, 40.0]
steps = 4
"""


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_rate_and_time_left_are_this_runs_points_over_its_time():
    clock = Clock()
    pace = Pace(clock)
    assert pace.update(0, 30) == (None, None)          # started: nothing known yet
    clock.t += 2.0
    assert pace.update(10, 30) == (5.0, 4.0)           # 10 points in 2 s: 20 left, 4 s
    clock.t += 4.0
    assert pace.update(25, 30) == (25 / 6, 5 / (25 / 6))
    clock.t += 1.0
    assert pace.update(30, 30) == (30 / 7, 0.0)


def test_a_resumed_sweeps_stored_points_are_not_counted_as_speed():
    clock = Clock()
    pace = Pace(clock)
    assert pace.update(100, 130) == (None, None)       # 100 stored before this run
    clock.t += 3.0
    rate, left = pace.update(106, 130)
    assert rate == 2.0 and left == 12.0                # 6 points in 3 s, not 106 in 3 s
    assert Pace(clock).update(130, 130) == (None, 0.0)  # nothing left to compute


@pytest.mark.parametrize("rate, text", [(None, ""), (3025 / 2.5, "1,210 points/s"),
                                        (12.34, "12.3 points/s"), (0.2857, "0.29 points/s")])
def test_rate_text_keeps_slow_rates_readable(rate, text):
    assert rate_text(rate) == text                     # an optimise sweep: < 1 point/s


@pytest.mark.parametrize("seconds, text", [(None, "ETA —"), (0.0, "ETA 0:00"),
                                           (42.4, "ETA 0:42"), (3723.0, "ETA 1:02:03")])
def test_eta_text(seconds, text):
    assert eta_text(seconds) == text


def test_the_console_says_where_the_sweep_runs(tmp_path, capsys):
    f = tmp_path / "progress_test.toml"
    f.write_text(STUDY)
    assert main(["sweep", str(f), "--out", str(tmp_path / "o"), "--workers", "1",
                 "--no-plots"]) == 0
    out = capsys.readouterr().out
    assert "sweeping 4 points in this process" in out
    assert "ETA 0:00" in out and "points/s" in out


def test_a_dask_run_names_the_scheduler_and_its_workers(tmp_path):
    from dask import distributed                      # a dependency: never skipped
    f = tmp_path / "progress_test.toml"
    f.write_text(STUDY)
    study = load_study(f)
    plan = make_plan(study)
    said = []
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        outcome = run_sweep(study, plan, tmp_path / "dask", dask=cluster.scheduler_address,
                            plots=False, announce=said.append)
        address = cluster.scheduler_address
    assert said == [f"on Dask at {address}: 2 workers"] == [outcome.where]
    assert (outcome.frame["status"] == "ok").all()


def _many(tmp_path, steps=150):
    f = tmp_path / "progress_test.toml"
    f.write_text(STUDY.replace("steps = 4", f"steps = {steps}"))
    study = load_study(f)
    return study, make_plan(study)


def test_a_quick_analysis_stays_in_this_process(tmp_path):
    """Worker processes take seconds to start (suspopt imported, the evaluator built):
    an analysis this process finishes sooner is not sent to them (the rates sweep's
    3025 designs took 24 s on two workers, 14 s here)."""
    study, plan = _many(tmp_path)
    said = []
    outcome = run_sweep(study, plan, tmp_path / "o", plots=False, announce=said.append)
    assert said == ["in this process"] and (outcome.frame["status"] == "ok").all()
    assert len(outcome.frame) == 150


def test_a_long_analysis_goes_to_the_workers(tmp_path, monkeypatch):
    study, plan = _many(tmp_path)
    monkeypatch.setattr(run, "POOL_WORTH_S", 0.0)      # any rest is worth the workers
    monkeypatch.setattr(run, "default_workers", lambda: 2)   # two cores, on any machine
    said = []
    outcome = run_sweep(study, plan, tmp_path / "o", plots=False, announce=said.append)
    assert said == ["on 2 local worker processes"]
    alone = run_sweep(study, plan, tmp_path / "one", workers=1, plots=False).frame
    cols = [c for c in alone.columns if c != "elapsed_s"]
    assert outcome.frame[cols].equals(alone[cols])     # the probe's points kept, once
