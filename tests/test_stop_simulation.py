"""The time-domain stop against the closed forms it verifies, a second integrator and
conservation laws; locking order and ABS."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from suspopt.dynamics import brake_balance as bb
from suspopt.dynamics import braking_distance as bd
from suspopt.dynamics import stop_simulation as sim
from suspopt.dynamics.tyre_longitudinal import DRY

G = 9.80665            # the project's standard gravity (the seeds round it to 9.81)
V100 = 100 / 3.6


def minicar(anti_dive=0.0779, **kw):
    """Seed 001 minicar laden: 700 kg, a = b = 1175 mm, h = 350 mm; ride rates 12.61 /
    16.99 N/mm, wheel damping 0.82 / 1.08 N s/mm per wheel (Tables 19-20); I_yy ~ 785."""
    args = dict(mass=700.0, front_fraction=0.5, cg_height=0.35, wheelbase=2.35,
                pitch_inertia=785.0, ride_rate_front=2 * 12.61e3,
                ride_rate_rear=2 * 16.99e3, damping_front=2 * 820.0,
                damping_rear=2 * 1080.0, anti_dive_slope=anti_dive, wheel_radius=0.343,
                wheel_inertia=1.0)
    args.update(kw)
    return sim.StopVehicle(**args)


def hardware(veh, share, lag=0.06):
    return sim.with_share(veh, sim.BrakeHardware(time_constant=lag), share)


def test_magic_formula_peak_is_mu_fz():
    k = np.linspace(0, 1, 200001)
    f = np.array(DRY.force(k, 4000.0, 0.8)).ravel()
    assert f.max() == pytest.approx(0.8 * 4000.0, rel=1e-9)
    assert k[np.argmax(f)] == pytest.approx(DRY.peak_slip, abs=1e-4)


@pytest.mark.parametrize("t_r,t_b,lag", [(0.0, 0.2, 0.06), (0.8, 0.4, 0.0), (0.3, 0.0, 0.1)])
def test_ideal_non_locking_stop_reproduces_the_closed_form(t_r, t_b, lag):
    """Well below the friction limit, no drag: the simulated stop travels the closed
    form's distance (reaction, build-up, lag) to 0.5 % (the tyre slip and the wheels'
    spin-down make the rest), and holds the demanded deceleration."""
    veh, share, j = minicar(), 0.70, 0.6
    hw = hardware(veh, share, lag)
    p = sim.line_pressure_for_decel(j, share, veh, hw)
    r = sim.simulate_stop(veh, hw, sim.BrakeCommand(p, t_r, t_b), V100, 1.0)
    closed = float(bd.stopping_distance(V100, j * G, t_r, t_b, max(lag, sim.MIN_LAG)))
    assert r.distance == pytest.approx(closed, rel=5e-3)
    assert not r.locks
    mid = np.argmin(abs(r.speed - V100 / 2))
    assert r.decel_g[mid] == pytest.approx(j, rel=5e-3)
    # the front share of the tyre force is the design's (rear delivery ratio)
    share_sim = r.outputs["fx_f"][mid] / (r.outputs["fx_f"][mid] + r.outputs["fx_r"][mid])
    assert share_sim == pytest.approx(share, abs=2e-3)
    t_closed = float(bd.time_to_speed(V100, 0.0, j * G, t_r, t_b, max(lag, sim.MIN_LAG)))
    assert r.stop_time == pytest.approx(t_closed, rel=5e-3)


def test_stop_with_drag_and_rolling_resistance():
    """Drag and rolling resistance against the closed form + RK4 of
    :func:`distance_resisted` with the same brake deceleration."""
    veh = minicar(drag_area=0.69, rolling=0.006)
    share, j = 0.70, 0.5
    hw = hardware(veh, share, 0.0)
    p = sim.line_pressure_for_decel(j, share, veh, hw)
    r = sim.simulate_stop(veh, hw, sim.BrakeCommand(p, 0.5, 0.3), V100, 1.0)
    closed = float(bd.distance_resisted(V100, 0.0, j * G, veh.mass, 0.5 + sim.MIN_LAG, 0.3,
                                        0.69, 1.2, 0.006))
    assert r.distance == pytest.approx(closed, rel=5e-3)
    assert r.distance < float(bd.stopping_distance(V100, j * G, 0.5, 0.3)) - 1.0


def test_steady_load_transfer_is_the_closed_forms():
    """Once the pitch has settled, the front load has grown by (F_x1 + F_x2)·h/L whatever
    the anti-dive (moment balance of the whole vehicle), and the anti-dive only shrinks
    the pitch."""
    pitches = []
    for ad in (0.0, 0.15):
        veh = minicar(anti_dive=ad)
        hw = hardware(veh, 0.7)
        p = sim.line_pressure_for_decel(0.7, 0.7, veh, hw)
        r = sim.simulate_stop(veh, hw, sim.BrakeCommand(p, 0.0, 0.2), V100, 1.0)
        k = np.argmin(abs(r.speed - V100 / 3))
        fx = r.outputs["fx_f"][k] + r.outputs["fx_r"][k]
        static = veh.mass * G * 0.5
        assert r.outputs["fz_f"][k] - static == pytest.approx(fx * 0.35 / 2.35, rel=2e-3)
        assert r.outputs["fz_r"][k] - static == pytest.approx(-fx * 0.35 / 2.35, rel=2e-3)
        # the springs carry what the linkage does not: δ1 - δ2 = L·θ
        f1, f2 = r.outputs["fx_f"][k], r.outputs["fx_r"][k]
        d1 = (fx * 0.35 / 2.35 - f1 * ad) / veh.ride_rate_front
        d2 = (-fx * 0.35 / 2.35 + f2 * veh.anti_lift_slope) / veh.ride_rate_rear
        assert r.pitch_deg[k] == pytest.approx(math.degrees((d1 - d2) / 2.35), rel=5e-3)
        pitches.append(r.pitch_deg[k])
    assert pitches[1] < pitches[0] and pitches[0] > 0          # nose down, less with anti


@pytest.mark.parametrize("share,mu,grade_pct", [(0.70, 1.0, 0), (0.659, 1.0, 0),
                                                (0.62, 1.0, 0), (0.50, 0.3, 0),
                                                (0.659, 0.3, 0), (0.66, 0.65, 0),
                                                (0.70, 0.8, 10), (0.60, 0.8, -8)])
def test_lock_test_finds_the_closed_form_limit(share, mu, grade_pct):
    """A slowly rising pressure: the first axle to lock is the closed forms' and at the
    deceleration its lock line gives (within 1 %), on the level and on grades."""
    gr = math.atan(grade_pct / 100)
    veh = minicar(grade=gr)
    hw = hardware(veh, share)
    j = float(bb.max_decel_g(share, mu, 0.5, 0.35, 2.35, gr))
    lt = sim.lock_test(veh, hw, share, V100, mu, j)
    assert lt.axle == ("front" if bb.locking_order(share, mu, 0.5, 0.35, 2.35) > 0 else "rear")
    assert lt.decel_g == pytest.approx(j, rel=0.01)


def test_rear_biased_set_up_locks_the_rear_first_on_low_mu():
    """β = 0.5 on μ = 0.3 (ideal 0.545): braking at the ideal 0.3 g locks the rear wheels
    and not the front; the front-biased set-up locks the front instead."""
    veh = minicar()
    for share, first in ((0.50, "rear"), (0.70, "front")):
        hw = hardware(veh, share)
        p = sim.line_pressure_for_decel(0.3, share, veh, hw)
        r = sim.simulate_stop(veh, hw, sim.BrakeCommand(p, 0.0, 0.2), V100, 0.3)
        assert r.first_lock == first, r.locks
        k = int(np.searchsorted(r.t, r.locks[first]))
        assert r.outputs[f"slip_{first[0]}"][k:].max() > sim.LOCK_SLIP
        other = "front" if first == "rear" else "rear"
        assert other not in r.locks or r.locks[other] > r.locks[first]


def test_abs_keeps_the_wheels_turning():
    """Over-braking on μ = 0.5: without ABS the front locks and slides (the locked
    Magic Formula keeps 0.915 of the peak); with the slip-threshold ABS no wheel stays
    locked and the stop is shorter, yet not shorter than a stop at μ·g from the start."""
    veh = minicar()
    hw = hardware(veh, 0.70)
    p = sim.line_pressure_for_decel(0.9, 0.70, veh, hw)
    locked = sim.simulate_stop(veh, hw, sim.BrakeCommand(p, 0.0, 0.2), V100, 0.5)
    anti = sim.simulate_stop(veh, hw, sim.BrakeCommand(p, 0.0, 0.2, abs=True), V100, 0.5)
    assert "front" in locked.locks
    moving = anti.speed > 2.0
    for a in "fr":
        assert np.mean(anti.outputs[f"slip_{a}"][moving] > sim.LOCK_SLIP) < 0.02
    assert anti.distance < locked.distance
    assert anti.distance > float(bd.stopping_distance(V100, 0.5 * G))


def test_rk4_against_scipy_on_the_same_equations():
    """The compiled fixed-step RK4 against scipy's adaptive RK45 on the same right-hand
    side: the distance to 3 m/s agrees to a centimetre."""
    veh = minicar()
    hw = hardware(veh, 0.7)
    cmd = sim.BrakeCommand(sim.line_pressure_for_decel(0.8, 0.7, veh, hw), 0.2, 0.2)
    r = sim.simulate_stop(veh, hw, cmd, V100, 1.0)
    f = sim.rhs_function()
    P = sim.params_vector(veh, hw, DRY, 1.0, cmd)
    x0 = sim.initial_state(veh, V100, cmd)[:sim.N_STATE]
    ev = lambda t, x: x[1] - 3.0  # noqa: E731
    ev.terminal = True
    sol = solve_ivp(lambda t, x: np.array(f(t, x, [0, 0], P)[0]).ravel(), (0, 10), x0,
                    method="RK45", rtol=1e-8, atol=1e-8, events=ev)
    s_ref = sol.y_events[0][0][0]
    s_rk4 = float(np.interp(-3.0, -r.speed, r.states["s"]))
    assert s_rk4 == pytest.approx(s_ref, abs=0.01)
    assert not math.isnan(r.distance)


def test_seed001_straight_line_braking_simulated():
    """Seed 001 §5.4: from 90 km/h at the 1 g grip limit (μ = 1, the ideal 65 % split,
    unladen 625 kg) about 37 m; here with a 0.4 s build-up (the digest's reading of the
    extra 5 m over 31.9 m), the seed 000 brake lag and ABS."""
    veh = minicar(mass=625.0, pitch_inertia=0.1425 * 625 * 2.35 * 3.2)
    share = float(bb.ideal_front_share(1.0, 0.5, 0.35, 2.35))
    hw = hardware(veh, share)
    p = sim.line_pressure_for_decel(1.0, share, veh, hw)
    r = sim.simulate_stop(veh, hw, sim.BrakeCommand(p, 0.0, 0.4, abs=True), 25.0, 1.0)
    assert r.distance == pytest.approx(37.0, abs=2.0)
    assert not r.locks


def test_torque_table():
    """A torque table instead of coefficients: the straight table of 650/320 N·m/MPa
    stops as the coefficients do; a rear limiting valve (the rear torque's slope falls to
    30 % above 0.8 MPa) gives the deceleration and split of the wheels' torque balance
    a·(m + 4·I_w/R²) = 2·(T1 + T2)/R."""
    veh = minicar()
    lin = sim.BrakeHardware(time_constant=0.06)
    table = sim.BrakeHardware(time_constant=0.06, torque_table=(
        (0.0, 5e6), (0.0, 650e-6 * 5e6), (0.0, 320e-6 * 5e6)))
    cmd = sim.BrakeCommand(1.2e6, 0.0, 0.2)
    a = sim.simulate_stop(veh, lin, cmd, V100, 1.0)
    b = sim.simulate_stop(veh, table, cmd, V100, 1.0)
    assert b.distance == pytest.approx(a.distance, abs=1e-9)
    p = np.array([0.0, 0.8e6, 8e6])
    valve = sim.BrakeHardware(time_constant=0.06, torque_table=(
        tuple(p), tuple(650e-6 * p), (0.0, 320e-6 * 0.8e6, 320e-6 * (0.8e6 + 0.3 * 7.2e6))))
    p_line = 1.0e6
    t1, t2 = 650e-6 * p_line, 320e-6 * (0.8e6 + 0.3 * 0.2e6)
    acc = 2 * (t1 + t2) / 0.343 / (700.0 + 4 * 1.0 / 0.343 ** 2)
    r = sim.simulate_stop(veh, valve, sim.BrakeCommand(p_line, 0.0, 0.2), V100, 1.0)
    mid = np.argmin(abs(r.speed - V100 / 2))
    assert r.decel_g[mid] * G == pytest.approx(acc, rel=5e-3)
    f1 = 2 * (t1 - 1.0 * acc / 0.343) / 0.343
    assert r.outputs["fx_f"][mid] == pytest.approx(f1, rel=5e-3)
    assert valve.pressure(valve.torque(3.7e6, "rear"), "rear") == pytest.approx(3.7e6)
    with pytest.raises(ValueError, match="sets the brake split"):
        sim.with_share(veh, valve, 0.7)
