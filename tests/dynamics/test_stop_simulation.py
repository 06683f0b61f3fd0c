"""The time-domain stop against the closed forms it verifies, a second integrator and
conservation laws; locking order and ABS."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from suspopt.dynamics import brake_balance as bb
from suspopt.dynamics import braking_distance as bd
from suspopt.dynamics.stop.brakes import (BrakeCommand, BrakeHardware,
                                          line_pressure_for_decel, with_share)
from suspopt.dynamics.stop.equations import (ABS_MIN_SPEED, LOCK_SLIP, MIN_LAG, N_STATE,
                                             P_NAMES, StopConditions, params_vector,
                                             rhs_function)
from suspopt.dynamics.stop.simulate import initial_state, lock_test, simulate_stop
from suspopt.dynamics.tyre_longitudinal import DRY
from suspopt.dynamics.vehicle import AxleData, Vehicle

G = 9.80665            # the project's standard gravity (the seeds round it to 9.81)
V100 = 100 / 3.6


def minicar(anti_dive=0.0779, mass=700.0, pitch_inertia=785.0, drag_area=0.0):
    """Seed 001 minicar laden: 700 kg, a = b = 1175 mm, h = 350 mm; ride rates 12.61 /
    16.99 N/mm per wheel (Table 18: the tyre in series, a ride rate as a whole), wheel
    damping 0.82 / 1.08 N s/mm per wheel (Table 21); I_yy ~ 785."""
    front = AxleData(wheel_rate_N_per_m=12.61e3, damping_N_s_per_m=820.0, anti_slope=anti_dive)
    rear = AxleData(wheel_rate_N_per_m=16.99e3, damping_N_s_per_m=1080.0)
    return Vehicle(mass, 0.5, 0.35, 2.35, front, rear, pitch_inertia_kg_m2=pitch_inertia,
                   wheel_radius_m=0.343, wheel_inertia_kg_m2=1.0, drag_area_m2=drag_area)


def hardware(veh, share, lag=0.06):
    return with_share(veh, BrakeHardware(time_constant=lag), share)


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
    p = line_pressure_for_decel(j, share, veh, hw)
    r = simulate_stop(veh, hw, BrakeCommand(p, t_r, t_b), V100, 1.0)
    closed = float(bd.stopping_distance(V100, j * G, t_r, t_b, max(lag, MIN_LAG)))
    assert r.distance == pytest.approx(closed, rel=5e-3)
    assert not r.locks
    mid = np.argmin(abs(r.speed - V100 / 2))
    assert r.decel_g[mid] == pytest.approx(j, rel=5e-3)
    # the front share of the tyre force is the design's (rear delivery ratio)
    share_sim = r.outputs["fx_f"][mid] / (r.outputs["fx_f"][mid] + r.outputs["fx_r"][mid])
    assert share_sim == pytest.approx(share, abs=2e-3)
    t_closed = float(bd.time_to_speed(V100, 0.0, j * G, t_r, t_b, max(lag, MIN_LAG)))
    assert r.stop_time == pytest.approx(t_closed, rel=5e-3)


def test_stop_with_drag_and_rolling_resistance():
    """Drag and rolling resistance against the closed form + RK4 of
    :func:`distance_resisted` with the same brake deceleration."""
    veh = minicar(drag_area=0.69)
    share, j = 0.70, 0.5
    hw = hardware(veh, share, 0.0)
    p = line_pressure_for_decel(j, share, veh, hw)
    r = simulate_stop(veh, hw, BrakeCommand(p, 0.5, 0.3), V100, 1.0,
                      conditions=StopConditions(rolling=0.006))
    closed = float(bd.distance_resisted(V100, 0.0, j * G, veh.mass_kg, 0.5 + MIN_LAG, 0.3,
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
        p = line_pressure_for_decel(0.7, 0.7, veh, hw)
        r = simulate_stop(veh, hw, BrakeCommand(p, 0.0, 0.2), V100, 1.0)
        k = np.argmin(abs(r.speed - V100 / 3))
        fx = r.outputs["fx_f"][k] + r.outputs["fx_r"][k]
        static = veh.mass_kg * G * 0.5
        assert r.outputs["fz_f"][k] - static == pytest.approx(fx * 0.35 / 2.35, rel=2e-3)
        assert r.outputs["fz_r"][k] - static == pytest.approx(-fx * 0.35 / 2.35, rel=2e-3)
        # the springs carry what the linkage does not: δ1 - δ2 = L·θ
        f1, f2 = r.outputs["fx_f"][k], r.outputs["fx_r"][k]
        d1 = (fx * 0.35 / 2.35 - f1 * ad) / (2 * veh.front.ride_rate_N_per_m)
        d2 = (-fx * 0.35 / 2.35 + f2 * veh.rear.anti_slope) / (2 * veh.rear.ride_rate_N_per_m)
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
    veh = minicar()
    hw = hardware(veh, share)
    j = float(bb.max_decel_g(share, mu, 0.5, 0.35, 2.35, gr))
    lt = lock_test(veh, hw, share, V100, mu, j, conditions=StopConditions(grade=gr))
    assert lt.axle == ("front" if bb.locking_order(share, mu, 0.5, 0.35, 2.35) > 0 else "rear")
    assert lt.decel_g == pytest.approx(j, rel=0.01)


def test_rear_biased_set_up_locks_the_rear_first_on_low_mu():
    """β = 0.5 on μ = 0.3 (ideal 0.545): braking at the ideal 0.3 g locks the rear wheels
    and not the front; the front-biased set-up locks the front instead."""
    veh = minicar()
    for share, first in ((0.50, "rear"), (0.70, "front")):
        hw = hardware(veh, share)
        p = line_pressure_for_decel(0.3, share, veh, hw)
        r = simulate_stop(veh, hw, BrakeCommand(p, 0.0, 0.2), V100, 0.3)
        assert r.first_lock == first, r.locks
        k = int(np.searchsorted(r.t, r.locks[first]))
        assert r.outputs[f"slip_{first[0]}"][k:].max() > LOCK_SLIP
        other = "front" if first == "rear" else "rear"
        assert other not in r.locks or r.locks[other] > r.locks[first]


def test_abs_keeps_the_wheels_turning():
    """Over-braking on μ = 0.5: without ABS the front locks and slides (the locked
    Magic Formula keeps 0.915 of the peak); with the slip-threshold ABS no wheel stays
    locked and the stop is shorter, yet not shorter than a stop at μ·g from the start."""
    veh = minicar()
    hw = hardware(veh, 0.70)
    p = line_pressure_for_decel(0.9, 0.70, veh, hw)
    locked = simulate_stop(veh, hw, BrakeCommand(p, 0.0, 0.2), V100, 0.5)
    anti = simulate_stop(veh, hw, BrakeCommand(p, 0.0, 0.2, abs=True), V100, 0.5)
    assert "front" in locked.locks
    moving = anti.speed > 2.0
    for a in "fr":
        assert np.mean(anti.outputs[f"slip_{a}"][moving] > LOCK_SLIP) < 0.02
    assert anti.distance < locked.distance
    assert anti.distance > float(bd.stopping_distance(V100, 0.5 * G))


def test_rk4_against_scipy_on_the_same_equations():
    """The compiled fixed-step RK4 against scipy's adaptive RK45 on the same right-hand
    side: the distance to 3 m/s agrees to a centimetre."""
    veh = minicar()
    hw = hardware(veh, 0.7)
    cmd = BrakeCommand(line_pressure_for_decel(0.8, 0.7, veh, hw), 0.2, 0.2)
    r = simulate_stop(veh, hw, cmd, V100, 1.0)
    f = rhs_function()
    P = params_vector(veh, hw, DRY, 1.0, cmd)
    x0 = initial_state(veh, V100, cmd)[:N_STATE]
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
    p = line_pressure_for_decel(1.0, share, veh, hw)
    r = simulate_stop(veh, hw, BrakeCommand(p, 0.0, 0.4, abs=True), 25.0, 1.0)
    assert r.distance == pytest.approx(37.0, abs=2.0)
    assert not r.locks


def test_torque_table():
    """A torque table instead of coefficients: the straight table of 650/320 N·m/MPa
    stops as the coefficients do; a rear limiting valve (the rear torque's slope falls to
    30 % above 0.8 MPa) gives the deceleration and split of the wheels' torque balance
    a·(m + 4·I_w/R²) = 2·(T1 + T2)/R."""
    veh = minicar()
    lin = BrakeHardware(time_constant=0.06)
    table = BrakeHardware(time_constant=0.06, torque_table=(
        (0.0, 5e6), (0.0, 650e-6 * 5e6), (0.0, 320e-6 * 5e6)))
    cmd = BrakeCommand(1.2e6, 0.0, 0.2)
    a = simulate_stop(veh, lin, cmd, V100, 1.0)
    b = simulate_stop(veh, table, cmd, V100, 1.0)
    assert b.distance == pytest.approx(a.distance, abs=1e-9)
    p = np.array([0.0, 0.8e6, 8e6])
    valve = BrakeHardware(time_constant=0.06, torque_table=(
        tuple(p), tuple(650e-6 * p), (0.0, 320e-6 * 0.8e6, 320e-6 * (0.8e6 + 0.3 * 7.2e6))))
    p_line = 1.0e6
    t1, t2 = 650e-6 * p_line, 320e-6 * (0.8e6 + 0.3 * 0.2e6)
    acc = 2 * (t1 + t2) / 0.343 / (700.0 + 4 * 1.0 / 0.343 ** 2)
    r = simulate_stop(veh, valve, BrakeCommand(p_line, 0.0, 0.2), V100, 1.0)
    mid = np.argmin(abs(r.speed - V100 / 2))
    assert r.decel_g[mid] * G == pytest.approx(acc, rel=5e-3)
    f1 = 2 * (t1 - 1.0 * acc / 0.343) / 0.343
    assert r.outputs["fx_f"][mid] == pytest.approx(f1, rel=5e-3)
    assert valve.pressure(valve.torque(3.7e6, "rear"), "rear") == pytest.approx(3.7e6)
    with pytest.raises(ValueError, match="sets the brake split"):
        with_share(veh, valve, 0.7)


# -- the end of the stop (issue 18 item 10) -------------------------------------------------
def _chatter(r, window):
    """Total variation (g) and number of turning points of the deceleration over the
    last ``window`` seconds, and its least value there."""
    d = r.decel_g[r.t > r.t[-1] - window]
    dd = np.diff(d)
    return np.abs(dd).sum(), int(np.sum(np.sign(dd[1:]) != np.sign(dd[:-1]))), d.min()


@pytest.mark.parametrize("t_r,t_b,lag", [(0.0, 0.2, 0.06), (0.8, 0.4, 0.0)])
def test_a_stop_runs_to_rest_with_the_impulse_of_its_brakes(t_r, t_b, lag):
    """Below the friction limit the stop runs to v = 0 (not to a cut-off speed and an
    extrapolation): the vehicle's and wheels' momentum m·V + 4·I_w·V/R² is the brake
    torques' impulse 2·∫(T1 + T2)·dt/R whatever the tyre does, so the time to rest is the
    closed form's (the torques follow the commanded pressure) to 1e-6; the distance is
    the closed form's plus the tyre's relaxation delay, less than 0.3 %; the deceleration
    holds without chatter to the end."""
    veh, share, j = minicar(), 0.70, 0.6
    hw = hardware(veh, share, lag)
    p = line_pressure_for_decel(j, share, veh, hw)
    r = simulate_stop(veh, hw, BrakeCommand(p, t_r, t_b), V100, 1.0)
    assert abs(r.speed[-1]) * 3.6 < 0.01 and r.speed.min() >= 0
    t_closed = float(bd.time_to_speed(V100, 0.0, j * G, t_r, t_b, max(lag, MIN_LAG)))
    assert r.stop_time == pytest.approx(t_closed, rel=1e-6)
    assert r.t[-1] == r.stop_time and r.states["s"][-1] == r.distance
    closed = float(bd.stopping_distance(V100, j * G, t_r, t_b, max(lag, MIN_LAG)))
    assert closed < r.distance < 1.003 * closed
    tv, turns, least = _chatter(r, 1.0)
    assert tv < 1e-4 and least > 0.59


def test_a_locked_stop_slides_to_rest_on_the_locked_friction():
    """Over-braked, no ABS: both axles lock during the build-up and the wheels stay
    held at ω = 0 (the brake holds them, it does not drive them back); the vehicle then
    slides at the Magic Formula's κ = 1 friction, μ·sin(C·atan(B - E·(B - atan B))), to
    rest: once the body's heave has settled (1.5 s) the deceleration is that to 0.2 %
    and the rest of the stop v²/(2·μ_slide·g) long."""
    veh = minicar()
    hw = hardware(veh, 0.65)
    p = 2.5 * line_pressure_for_decel(1.0, 0.65, veh, hw)
    mu = 0.8
    r = simulate_stop(veh, hw, BrakeCommand(p, 0.0, 0.2), V100, mu)
    assert set(r.locks) == {"front", "rear"} and max(r.locks.values()) < 0.3
    k = int(np.searchsorted(r.t, 1.5))
    assert np.all(r.states["omega_f"][k:] == 0) and np.all(r.states["omega_r"][k:] == 0)
    slide = mu * math.sin(1.9 * math.atan(10 - 0.97 * (10 - math.atan(10))))
    assert r.decel_g[k:] == pytest.approx(slide, rel=2e-3)
    assert abs(r.speed[-1]) * 3.6 < 0.01
    assert r.distance - r.states["s"][k] == pytest.approx(r.speed[k] ** 2 / (2 * slide * G),
                                                          rel=2e-3)
    assert r.stop_time - r.t[k] == pytest.approx(r.speed[k] / (slide * G), rel=2e-3)


def test_energy_of_the_stop():
    """With drag and rolling resistance: the initial kinetic energy ½·m·V² is the work
    of the tyre forces, drag and rolling resistance along the trace; with the wheels'
    ½·4·I_w·(V/R)² it is the brakes' heat 2·∫T·ω dt (T from the calliper pressure) plus
    the tyres' slip work ∫F_x·(V - ω·R) dt plus the resistances' (trapezoidal rule over
    the 2 ms trace, to 1e-6)."""
    veh = minicar(drag_area=0.69)
    hw = hardware(veh, 0.7)
    p = line_pressure_for_decel(0.5, 0.7, veh, hw)
    r = simulate_stop(veh, hw, BrakeCommand(p, 0.5, 0.3), V100, 1.0,
                      conditions=StopConditions(rolling=0.006))
    v, t, R = r.speed, r.t, veh.wheel_radius_m
    fx = r.outputs["fx_f"] + r.outputs["fx_r"]
    resist = 0.5 * 1.2 * 0.69 * v ** 2 + 0.006 * 700 * G
    ke0 = 0.5 * 700 * V100 ** 2
    assert np.trapezoid((fx + resist) * v, t) == pytest.approx(ke0, rel=1e-6)
    wf, wr = r.states["omega_f"], r.states["omega_r"]
    heat = np.trapezoid(2 * hw.torque(r.states["p_f"], "front") * wf
                        + 2 * hw.torque(r.states["p_r"], "rear") * wr, t)
    slip = np.trapezoid(r.outputs["fx_f"] * (v - wf * R) + r.outputs["fx_r"] * (v - wr * R), t)
    total = ke0 + 0.5 * 4 * veh.wheel_inertia_kg_m2 * (V100 / R) ** 2
    assert heat + slip + np.trapezoid(resist * v, t) == pytest.approx(total, rel=1e-6)
    assert heat > 0.8 * total and slip > 0


def full_vehicle_optimum():
    """studies/full_vehicle.toml's optimum, unladen (the stop of its report): seed 003's
    sedan, 1849 kg, 55 % front, CG 550 mm, front share 0.762, ABS, drag and rolling
    resistance; ride rates, dampers and anti-dive/lift slopes as its kinematics give."""
    veh = Vehicle(1849.22, 0.55, 0.55, 2.72043, pitch_inertia_kg_m2=3476.8,
                  front=AxleData(wheel_rate_N_per_m=40616.0 / 2, damping_N_s_per_m=2000.0,
                                 anti_slope=0.0701),
                  rear=AxleData(wheel_rate_N_per_m=34481.0 / 2, damping_N_s_per_m=2500.0,
                                anti_slope=-0.0316),
                  wheel_radius_m=0.34, wheel_inertia_kg_m2=1.0, drag_area_m2=0.68)
    share = 0.7622
    hw = hardware(veh, share)
    j = float(bb.max_decel_g(share, 1.0, 0.55, 0.55, 2.72043))
    return veh, hw, BrakeCommand(line_pressure_for_decel(j, share, veh, hw), 0.0,
                                     0.2, abs=True)


def test_the_full_vehicle_abs_stop_comes_to_rest_without_chatter():
    """Issue 18: on the full-vehicle optimum the deceleration oscillated between 0.14
    and 0.98 g over the last half second (27 Hz: the ABS against the undamped wheel on
    its tyre at low speed) and the trace ended at 3.6 km/h. Now: at rest, the
    deceleration over the last second never below 0.5 g, a few ABS cycles (8 turning
    points, 0.85 g of total variation in the last 0.5 s where there were 24 and 13.7 g),
    and the distance between the closed forms at μ·g with drag and at 0.9·μ·g."""
    veh, hw, cmd = full_vehicle_optimum()
    r = simulate_stop(veh, hw, cmd, V100, 1.0, conditions=StopConditions(rolling=0.01))
    assert abs(r.speed[-1]) * 3.6 < 0.01
    assert _chatter(r, 1.0)[2] > 0.5
    tv, turns, least = _chatter(r, 0.5)
    assert tv < 2.0 and turns <= 12 and least > 0.5
    assert float(bd.distance_resisted(V100, 0.0, G, veh.mass_kg, 0.06, 0.2, 0.68, 1.2, 0.01)) \
        < r.distance < float(bd.stopping_distance(V100, 0.9 * G, 0.0, 0.2, 0.06))
    # the ABS rests below its speed: the front pressure only rises there
    slow = r.speed < ABS_MIN_SPEED - 0.1
    assert np.all(np.diff(r.states["p_f"][slow]) >= -1e-6)


def test_carcass_damping_at_standstill():
    """The tyre at V = 0 is the carcass spring c_x = μ·F_z·B·C/σ with the damper
    t_c·c_x: a wheel (inertia I) kicked on it rings at ω_n = R·sqrt(c_x/I) with damping
    ratio ω_n·t_c/2 (the closed form of the damped oscillator, against scipy on the
    module's deflection_rate/transient_slip). Without t_c it would not decay at all."""
    from suspopt.dynamics import tyre_longitudinal as tl

    mu, fz, R, inertia = 1.0, 4000.0, 0.34, 1.0
    sigma, tc = DRY.relaxation_length_m, DRY.carcass_damping_s
    cx = mu * fz * DRY.B * DRY.C / sigma
    wn = R * math.sqrt(cx / inertia)
    zeta = wn * tc / 2

    def rhs(t, y):
        u, w = y
        ud = float(tl.deflection_rate(0.0, -w * R, u, sigma, tc))
        f = float(DRY.force(tl.transient_slip(u, ud, sigma, tc), fz, mu))
        return [ud, f * R / inertia]
    period = 2 * math.pi / (wn * math.sqrt(1 - zeta ** 2))
    sol = solve_ivp(rhs, (0, 3 * period), [0.0, 0.01], rtol=1e-10, atol=1e-13,
                    dense_output=True)
    w1, w2 = sol.sol(0.0)[1], sol.sol(period)[1]
    assert w2 / w1 == pytest.approx(math.exp(-zeta * wn * period), rel=1e-3)
    assert 0.1 < zeta < 0.5                    # damped, not overdamped
    # and the steady characteristic is untouched: u' = 0 gives κ' = V_sx/V at any speed
    for v, vs in ((30.0, 3.0), (2.0, 0.3)):
        u = vs / v * sigma
        assert float(tl.deflection_rate(v, vs, u, sigma, tc)) == pytest.approx(0.0, abs=1e-12)
        assert float(tl.transient_slip(u, 0.0, sigma, tc)) == pytest.approx(vs / v)


@pytest.mark.parametrize("v,vs,u", [(20.0, 2.0, 0.01), (3.0, -0.5, 0.05), (-4.0, 0.3, 0.0)])
def test_carcass_and_contact_balance_at_speed(v, vs, u):
    """Out of the steady state, at speed: the deflection rate makes the carcass force
    c_x·(u + t_c·u') equal to the slipping contact's C_Fκ·(V_sx - u')/|V| (the two
    elements in series, C_Fκ = c_x·σ), and the force the Magic Formula gets is that
    transient slip's (the definition of the model, not its code)."""
    from suspopt.dynamics import tyre_longitudinal as tl

    sigma, tc = 0.3, 0.003
    ud = float(tl.deflection_rate(v, vs, u, sigma, tc))
    kappa = float(tl.transient_slip(u, ud, sigma, tc))
    assert (u + tc * ud) / sigma == pytest.approx((vs - ud) / abs(v), rel=1e-12)
    assert kappa == pytest.approx((vs - ud) / abs(v), rel=1e-12)


def test_the_stop_reads_the_vehicle_record():
    """The one vehicle record (SI, per corner) feeds the stop: each axle's ride rate
    for both wheels is 2·k_w·k_t/(k_w + k_t) (wheel and tyre in series, written out
    here), its damping 2·c per corner, the anti slopes front and rear, the CG and
    wheelbase in metres, the grade and resistances from the conditions."""
    veh = Vehicle(700.0, 0.5, 0.35, 2.35, pitch_inertia_kg_m2=785.0,
                  front=AxleData(wheel_rate_N_per_m=14e3, tyre_rate_N_per_m=200e3,
                                 damping_N_s_per_m=820.0, anti_slope=0.07),
                  rear=AxleData(wheel_rate_N_per_m=18e3, tyre_rate_N_per_m=210e3,
                                damping_N_s_per_m=1080.0, anti_slope=-0.03),
                  wheel_radius_m=0.343, drag_area_m2=0.6)
    hw = hardware(veh, 0.7)
    P = dict(zip(P_NAMES, params_vector(veh, hw, DRY, 0.9, BrakeCommand(1e6),
                                        StopConditions(grade=0.1, rolling=0.01))))
    assert P["k1"] == pytest.approx(2 * 14e3 * 200e3 / 214e3, rel=1e-14)
    assert P["k2"] == pytest.approx(2 * 18e3 * 210e3 / 228e3, rel=1e-14)
    assert (P["c1"], P["c2"], P["tan1"], P["tan2"]) == (1640.0, 2160.0, 0.07, -0.03)
    assert (P["h"], P["L"], P["R"], P["cxs"]) == (0.35, 2.35, 0.343, 0.6)
    assert (P["grade"], P["f"], P["rho"], P["mu"]) == (0.1, 0.01, 1.2, 0.9)
