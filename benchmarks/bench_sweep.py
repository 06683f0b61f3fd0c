"""Batch sweep throughput (issue 11), and the kinematics command's CSV cost per station.

1. Analyse mode, 10 000 designs of the seed 001 minicar (Table 9 front, Table 10 rear):
   a Latin hypercube over the front spring rate and three front hardpoint heights; per
   design the front kinematics at 11 travel stations (camber, toe, roll centre over
   +-40 mm, by the continuation solver), the design-position kinematic metrics, ride
   (wheel and ride rates, ride frequencies and their ratio, static deflection) and roll
   (roll stiffness, roll gradient, LLTD). suspopt: batches of designs on 1 and 2 local
   worker processes: points per second of evaluation (the points over the busiest
   worker's time in its batches: the workers' start-up and function building left
   out); also over the whole run (spawning the workers, building, committing every
   batch to the SQLite store, exporting sweep.csv and sweep.parquet).
   Baseline, in the same run: a loop over points calling the single-design analysis
   (each point's own study and problem, the continuation solver on its corners, every
   quantity evaluated numerically), timed on 300 of the points.
   Floor: >= 5 000 evaluations per second on 2 workers.
2. ``suspopt kinematics`` with ``--csv`` over 1 001 travel stations against 11: the
   cost per extra station of the whole command (solve, metrics, CSV). Baseline: the
   same table written by ``DataFrame.to_csv`` (the same shortest round-trip digits,
   formatted value by value), against suspopt's writer (Arrow's C++ CSV writer).
   Floor: <= 15 us per station.

3. Optimise mode over a target's goal: ``studies/minicar_front_kinematics_sweep.toml``
   (the roll-centre goal 66-84 mm, 10 warm-started IPOPT solves of 9 hardpoint
   variables) in one worker. The goal is the NLP's parameter, so one transcription
   and one IPOPT instance serve every point. Baseline, in the same run: the same
   solves with the NLP built anew for each point (the NLP cache cleared), as when a
   goal was a constant of the NLP. No floor.

4. Designs per second for each quantity family (issue 22): the example studies' design-
   state quantities, grouped by the module that defines them (kinematics, ride and roll,
   comfort spectra, K&C, handling, braking, adjuster, strut), each family alone over a
   grid of designs of one swept input: the batched, compiled evaluation (the corners'
   continuation included) against, in the same run, the loop over designs calling the
   single-design analysis on a few of them; the quantities of large graphs (the comfort
   spectra, the handling model's) also against their MX graph on CasADi's virtual
   machine (how a sweep evaluated them before issue 22). No floor.

Run: python benchmarks/bench_sweep.py
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

from suspopt.cli.main import main
from suspopt.study.loader import load_study
from suspopt.study.sweep.evaluate import single_point
from suspopt.study.sweep.points import make_plan
from suspopt.study.sweep.run import run_sweep

ROOT = Path(__file__).resolve().parents[1]
N = 10_000
BASELINE_POINTS = 300

STUDY = """[study]
name = "bench_sweep"
mode = "analyse"
[vehicle]
wheelbase_mm = 2350.0
[load_states.unladen]
mass_kg = 625.0
front_fraction = 0.5
cg_height_mm = 350.0
[axle.front]
hardpoints = "{hp}/minicar_front.toml"
unsprung_mass_kg = 18.0
tyre_rate_N_per_mm = 200.0
spring_rate_N_per_mm = 32.9
damping_N_s_per_m = 820.0
arb_N_m_per_deg = 75.0
[axle.rear]
hardpoints = "{hp}/minicar_rear.toml"
unsprung_mass_kg = 18.0
tyre_rate_N_per_mm = 200.0
spring_rate_N_per_mm = 22.65
damping_N_s_per_m = 1076.0
arb_N_m_per_deg = 0.0
[sweep]
method = "lhs"
samples = {n}
seed = 1
travel_mm = [-40.0, 40.0]
stations = 11
curves = ["front.camber_deg", "front.toe_deg", "front.rc_height_mm"]
quantities = ["front.camber_deg", "front.toe_deg", "front.caster_deg", "front.kpi_deg",
  "front.scrub_radius_mm", "front.mechanical_trail_mm", "front.rc_height_mm",
  "front.camber_gain_deg_per_mm", "front.bump_steer_deg_per_mm", "front.spring_mr",
  "front.wheel_rate_N_per_mm", "front.ride_rate_N_per_mm", "front.ride_frequency_hz",
  "rear.ride_frequency_hz", "ride_frequency_ratio", "front.static_deflection_mm",
  "front.roll_stiffness_N_m_per_deg", "roll_gradient_deg_per_g", "lltd_front"]
[[sweep.parameters]]
path = "axle.front.spring_rate_N_per_mm"
range = [20.0, 45.0]
{points}
"""
POINTS = ("uca_front", "uca_rear", "lca_front")


def bench_sweep(tmp: Path) -> None:
    f = tmp / "bench_sweep.toml"
    base = load_study(_write(f, 2))
    points = ""
    for p in POINTS:
        z = base.inputs.get(f"axle.front.hardpoints.{p}.z").value
        points += (f'[[sweep.parameters]]\npath = "axle.front.hardpoints.{p}.z"\n'
                   f"range = [{z - 10.0}, {z + 10.0}]\n")
    study = load_study(_write(f, N, points))
    plan = make_plan(study)
    run_sweep(study, plan, tmp / "warm", workers=1, plots=False)     # compile caches
    t0 = time.perf_counter()
    for k in range(BASELINE_POINTS):
        single_point(study, plan, plan.points[k])
    base_rate = BASELINE_POINTS / (time.perf_counter() - t0)
    print(f"analyse-mode sweep, {N} designs (front kinematics at 11 stations + "
          f"{len(plan.quantities)} quantities: kinematics, ride, roll)")
    print(f"  baseline loop (single-design analysis):  {base_rate:10.0f} points/s")
    for workers in (1, 2):
        t0 = time.perf_counter()
        out = run_sweep(study, plan, tmp / f"w{workers}", workers=workers, plots=False)
        dt = time.perf_counter() - t0
        assert out.failed == 0 and len(out.frame) == N
        rate = N / out.busy_s
        print(f"  suspopt sweep, {workers} worker(s):          {rate:10.0f} points/s "
              f"({rate / base_rate:.0f}x the baseline; {N / dt:.0f} points/s over the whole "
              f"{dt:.2f} s run with the workers' start-up, the store and the exports)"
              + ("\n    floor >= 5000 points/s on 2 workers: " + ("PASS" if rate >= 5000
                                                                 else "FAIL")
                 if workers == 2 else ""))


def _write(f: Path, n: int, points: str = "") -> Path:
    f.write_text(STUDY.format(hp=ROOT / "hardpoints", n=n, points=points))
    return f


def bench_kinematics_csv(tmp: Path) -> None:
    import pandas as pd

    from suspopt.geometry import load_hardpoints
    from suspopt.kinematics.axle import Axle
    from suspopt.tables import csv_bytes
    hp = ROOT / "hardpoints" / "minicar_front.toml"

    def command(travel):
        """Best wall and CPU time of the whole command (the CPU time is what this
        process used: on a machine shared with other work the wall time also counts
        the waits for a core)."""
        best, cpu = np.inf, np.inf
        for _ in range(7):
            t, c = time.perf_counter(), time.process_time()
            assert main(["kinematics", str(hp), "--travel", travel, "--csv",
                         str(tmp / "k.csv"), "--quiet"]) == 0
            best = min(best, time.perf_counter() - t)
            cpu = min(cpu, time.process_time() - c)
        return best, cpu
    command("-50:50:10")
    (t11, c11), (t1001, c1001) = command("-50:50:10"), command("-50:50:0.1")
    per = (t1001 - t11) / 990 * 1e6
    per_cpu = (c1001 - c11) / 990 * 1e6
    table = Axle(load_hardpoints(hp)).sweep(np.linspace(-50, 50, 1001)).table + 0.0

    def best_of(fn, k=5):
        best = np.inf
        for _ in range(k):
            t = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t)
        return best / len(table) * 1e6
    pandas_us = best_of(lambda: table.to_csv(index=False))
    ours_us = best_of(lambda: csv_bytes(table))
    print(f"suspopt kinematics --csv: 11 stations {t11 * 1e3:.1f} ms, 1001 stations "
          f"{t1001 * 1e3:.1f} ms -> {per:.1f} us per station wall, {per_cpu:.1f} us CPU "
          f"({table.shape[1]} columns; floor <= 15: {'PASS' if per <= 15 else 'FAIL'})")
    print(f"  the CSV alone: suspopt {ours_us:.1f} us per station, baseline pandas to_csv "
          f"{pandas_us:.1f} us ({pandas_us / ours_us:.1f}x)")
    assert isinstance(table, pd.DataFrame)


def bench_goal_sweep() -> None:
    from suspopt.optimise import nlp, transcription
    from suspopt.study.sweep.points import point_study

    study = load_study(ROOT / "studies" / "minicar_front_kinematics_sweep.toml")
    plan = make_plan(study)
    problems = [point_study(study, plan.paths, x).problem() for x in plan.points]

    def run(rebuild: bool):
        """The sweep's solves, each warm-started from the last optimum (as a sweep
        batch does); the NLP built once, or anew for every point."""
        transcription.CACHE.clear()
        start, status = None, []
        t = time.perf_counter()
        for p in problems:
            if rebuild:
                transcription.CACHE.clear()
            r = nlp.solve(p, start=start)
            if r.status == "optimal":
                start = {v.path: r.values[v.path] for v in p.variables}
            status.append(r.status)
        return time.perf_counter() - t, status
    run(False)                                            # compiled libraries loaded
    (shared, status), (rebuilt, again) = run(False), run(True)
    assert status == again
    print(f"optimise-mode sweep over a target goal ({plan.n} points, "
          f"{status.count('optimal')} optimal, the rest infeasible and diagnosed): "
          f"{shared / plan.n * 1e3:.0f} ms per point with one NLP; baseline, the NLP "
          f"built per point, {rebuilt / plan.n * 1e3:.0f} ms ({rebuilt / shared:.1f}x)")


#: (study, swept input, its range): each study's families over a grid of that input
FAMILY_STUDIES = (("minicar_rates.toml", "axle.front.spring_rate_N_per_mm", (20.0, 45.0)),
                  ("minicar_brakes.toml", "brakes.front_share", (0.5, 0.8)),
                  ("height_adjuster.toml", "adjuster.lift_mm", (40.0, 60.0)),
                  ("minicar_handling.toml", "axle.front.arb_N_m_per_deg", (0.0, 300.0)))
FAMILY_DESIGNS = 1000
FAMILY_BASELINE = 5


def _family(q) -> str:
    module = q.quantity.fn.__module__.rpartition(".")[2]
    return {"quantities": "kinematics", "ride": "ride and roll",
            "comfort": "comfort spectra", "kc": "K&C"}.get(module, module)


def bench_families() -> None:
    import dataclasses

    from suspopt.kinematics.batched import evaluate
    from suspopt.optimise.quantities import resolve
    from suspopt.study.schema.sweep import Sweep, SweepParameter
    from suspopt.study.sweep.evaluate import Analyser, analysis_study

    print(f"designs per second by quantity family ({FAMILY_DESIGNS} designs each, one "
          f"process; baseline: the single-design loop on {FAMILY_BASELINE})")
    seen = set()
    for name, path, (lo, hi) in FAMILY_STUDIES:
        study = analysis_study(load_study(ROOT / "studies" / name))
        sweep = Sweep(parameters=[SweepParameter(path=path, range=[lo, hi],
                                                 steps=FAMILY_DESIGNS)])
        plan = make_plan(study, sweep)
        problem = study.problem()
        families: dict[str, list[str]] = {}
        for q in plan.quantities:
            fam = _family(resolve(q, tuple(problem.axles), problem.states))
            families.setdefault(fam, []).append(q)
        for fam, names in families.items():
            if fam in seen:
                continue
            seen.add(fam)
            sub = dataclasses.replace(plan, quantities=tuple(names), curves=(), pareto=None)
            a = Analyser(study, sub)
            a.run([0], plan.points[:1])                   # mapped functions built
            t = time.perf_counter()
            b = a.run(list(range(plan.n)), plan.points)
            rate = plan.n / (time.perf_counter() - t)
            ok = b.status.count("ok")
            t = time.perf_counter()
            for x in plan.points[:FAMILY_BASELINE]:
                single_point(study, sub, x)
            base = FAMILY_BASELINE / (time.perf_counter() - t)
            print(f"  {fam:16s} {len(names):3d} quantities ({name}): {rate:9.0f} designs/s "
                  f"compiled, batched; baseline {base:7.1f} designs/s ({rate / base:.0f}x)"
                  + ("" if ok == plan.n else f"; {plan.n - ok} designs failed"))
            if a.F_heavy is not None:
                # the large graphs on CasADi's VM (how a sweep evaluated them before; the
                # spectral model's two wheel tracks were then two solves, twice the work)
                os.environ["SUSPOPT_NO_COMPILE"] = "1"
                try:
                    vm = Analyser(study, sub).F_heavy
                finally:
                    del os.environ["SUSPOPT_NO_COMPILE"]
                n = 50
                args = [np.zeros((vm.size1_in(i), n)) for i in range(vm.n_in())]
                args[0] = (plan.points[:n] - a.x0).T
                rates = []
                for f in (a.F_heavy, vm):
                    t = time.perf_counter()
                    evaluate(f.map(n), *args)
                    rates.append(n / (time.perf_counter() - t))
                print(f"    its {int(a.heavy.sum())} quantities of large graphs alone (compiled "
                      f"as MX graphs, not expanded): compiled "
                      f"{rates[0]:7.0f} designs/s; baseline, the same graph on the VM "
                      f"{rates[1]:6.0f} ({rates[0] / rates[1]:.1f}x)")

if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as d:
        bench_families()
        bench_kinematics_csv(Path(d))
        bench_goal_sweep()
        bench_sweep(Path(d))
