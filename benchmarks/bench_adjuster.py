"""The height adjuster's lift simulation (the verification of every ``adjuster.*`` lift
quantity): suspopt's compiled CVODES integration of the fuller CasADi model (the load
varying over the lift, the screw torque from the thread force balance at each instant,
the supply's current limit) against the baseline an engineer writes without suspopt,
scipy ``solve_ivp`` (Radau: the start-up is stiff) on the same model written in numpy,
with events at the start of motion and the lift's end, in the same run and to the same
tolerance.

Designs: every catalogue motor x three screws (Tr 60x9, Tr 70x10, Tr 70x10 two-start)
x three reductions, seed 000's 50 mm lift against a corner load of 3.12 kN rising 2.5 %
over the lift (the generic MacPherson's), at 12 V with a 60 A supply limit.
Also shown: the condensed closed form the NLP uses, compiled and mapped over the same
designs (what IPOPT evaluates at each iteration).

Run: python benchmarks/bench_adjuster.py
"""

from __future__ import annotations

import math
import time

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from suspopt.dynamics import adjuster as ad
from suspopt.dynamics.motor import CATALOGUE

KEYS = ("k_t_N_m_per_A", "k_e_V_s_per_rad", "resistance_ohm", "inductance_mH",
        "inertia_kg_cm2", "no_load_current_A", "rated_current_A", "rated_power_W")


LIMIT_A = 60.0


def load(s_mm, lift=50.0):
    """The corner's load over the lift (about the generic MacPherson's), N."""
    return 3120.0 * (1.0 + 0.025 * s_mm / lift)


def designs():
    base = dict(load_N=3120.0, lift_mm=50.0, supply_voltage_V=12.0, friction=0.10,
                wall_mm=2.0, ball_diameter_mm=0.0, collar_friction=0.003,
                collar_diameter_mm=80.0, reduction_efficiency=0.90,
                screw_inertia_kg_cm2=6.0, damper_tube_diameter_mm=50.0)
    out = []
    for m in CATALOGUE.values():
        for d, p, n in ((60.0, 9.0, 1), (70.0, 10.0, 1), (70.0, 10.0, 2)):
            for tau in (25.0, 40.0, 55.0):
                q = base | {k: getattr(m, k) for k in KEYS}
                q |= dict(diameter_mm=d, pitch_mm=p, starts=n, reduction=tau)
                if ad.closed_form("trapezoidal", q | {"load_N": load(50.0)}
                                  )["running_current_A"] < 0.9 * min(
                        LIMIT_A, q["supply_voltage_V"] / q["resistance_ohm"]):   # it moves
                    out.append(q)
    return out


def scipy_lift(p):
    """Baseline: the same model in numpy, solve_ivp with events (hold phase, then the
    free motion until the lift)."""
    k_t, k_e, r = p["k_t_N_m_per_A"], p["k_e_V_s_per_rad"], p["resistance_ohm"]
    ind, v, lift, tau = 1e-3 * p["inductance_mH"], p["supply_voltage_V"], p["lift_mm"], \
        p["reduction"]
    dm, lead = p["diameter_mm"] - p["pitch_mm"] / 2, p["starts"] * p["pitch_mm"]
    lam = math.atan(lead / (math.pi * dm))
    an = math.atan(math.tan(math.radians(15.0)) * math.cos(lam))
    mu = p["friction"]
    per_newton = (0.5e-3 * dm * (math.cos(an) * math.sin(lam) + mu * math.cos(lam))
                  / (math.cos(an) * math.cos(lam) - mu * math.sin(lam))
                  + p["collar_friction"] * 0.5e-3 * p["collar_diameter_mm"])
    j = float(ad.inertia_kg_m2(p, lead))
    gear = lead / (2 * math.pi * tau)

    def t_r(x):
        return load(x) * per_newton / (tau * p["reduction_efficiency"]) \
            + k_t * p["no_load_current_A"]

    def volts(w):
        return min(v, r * LIMIT_A + k_e * w)

    def held(t, y):
        return [0.0, (volts(0.0) - r * y[1]) / ind, 0.0, volts(0.0) * y[1]]

    def free(t, y):
        u = volts(y[0])
        return [(k_t * y[1] - t_r(y[2])) / j, (u - r * y[1] - k_e * y[0]) / ind,
                gear * y[0], u * y[1]]

    def starts(t, y):
        return k_t * y[1] - t_r(0.0)
    starts.terminal = True

    def lifted(t, y):
        return y[2] - lift
    lifted.terminal = True
    a = solve_ivp(held, (0, 1.0), [0, 0, 0, 0], method="Radau", events=starts,
                  rtol=1e-10, atol=1e-12)
    t0, y0 = a.t_events[0][0], a.y_events[0][0]
    b = solve_ivp(free, (t0, t0 + 100.0), y0, method="Radau", events=lifted, rtol=1e-10,
                  atol=1e-12, dense_output=True)
    t1, y1 = b.t_events[0][0], b.y_events[0][0]
    # the peak current: the largest over the solver's steps, refined on its dense output
    k = int(np.argmax(b.y[1]))
    lo, hi = b.t[max(k - 1, 0)], b.t[min(k + 1, len(b.t) - 1)]
    ts = np.linspace(lo, hi, 2001)
    peak = float(b.sol(ts)[1].max())
    return {"lift_time_s": t1, "energy_J": y1[3], "peak_current_A": peak}


def ours(p):
    return ad.simulate("trapezoidal", p, load=load(ad.load_nodes_mm(p["lift_mm"])),
                       current_limit_A=LIMIT_A)


def main():
    ds = designs()
    print(f"{len(ds)} designs (catalogue motors x screws x reductions), 50 mm lift, "
          f"12 V, {LIMIT_A:g} A limit, the load rising 2.5 %")
    ours(ds[0])                                           # build the integrators once
    t = time.perf_counter()
    sims = [ours(p) for p in ds]
    t_ours = time.perf_counter() - t
    t = time.perf_counter()
    base = [scipy_lift(p) for p in ds]
    t_base = time.perf_counter() - t
    dev = {k: max(abs(a[k] / b[k] - 1) for a, b in zip(sims, base))
           for k in ("lift_time_s", "energy_J", "peak_current_A")}
    # the NLP's closed form, compiled and mapped over the designs
    x = ca.SX.sym("x", 4)
    sym = dict(ds[0]) | {"diameter_mm": x[0], "pitch_mm": x[1], "reduction": x[2],
                         "k_t_N_m_per_A": x[3]}
    f = ca.Function("lift", [x], [ad.closed_form("trapezoidal", sym)["lift_time_s"]])
    fm = f.map(len(ds))
    xs = np.array([[p["diameter_mm"], p["pitch_mm"], p["reduction"], p["k_t_N_m_per_A"]]
                   for p in ds]).T
    fm(xs)
    t = time.perf_counter()
    for _ in range(100):
        fm(xs)
    t_cf = (time.perf_counter() - t) / 100
    print(f"{'method':48s} {'time':>10s} {'per lift':>10s}")
    print(f"{'suspopt: fuller CasADi model, CVODES, events':48s} {t_ours:9.3f}s "
          f"{1e3 * t_ours / len(ds):8.2f}ms")
    print(f"{'baseline: scipy solve_ivp Radau + events':48s} {t_base:9.3f}s "
          f"{1e3 * t_base / len(ds):8.2f}ms")
    print(f"{'(NLP closed form, compiled, mapped)':48s} {t_cf:9.6f}s "
          f"{1e6 * t_cf / len(ds):7.2f}µs")
    print(f"ratio baseline / suspopt simulation: {t_base / t_ours:.1f}x")
    print("largest relative difference suspopt vs baseline: " +
          ", ".join(f"{k} {v:.1e}" for k, v in dev.items()))
    assert all(math.isfinite(v) for v in dev.values())


if __name__ == "__main__":
    main()
