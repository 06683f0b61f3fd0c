"""Braking distance and time of a straight stop, and MFDD (UN ECE R13-H Annex 4).

The deceleration profile of the closed forms: nothing during the reaction time t_r, a
linear build-up to ``decel`` over t_b, then ``decel`` held (seed 000 "Braking - ideal
case" with t_r = t_b = 0: t = V/(μ·g), s = V²/(2·μ·g)). A first-order brake lag τ
(seed 000's CarSim fluid dynamics) is taken exactly in the limit: a lagged ramp loses
speed like the ramp delayed by τ and lies a·τ²/2 behind it in distance, once the lag has
settled (e^(-t/τ) negligible), which is where the stop ends for any τ well below the
stopping time. Speeds in m/s, decelerations in m/s², times in s, distances in m; every
function takes CasADi symbols or floats alike.

:func:`distance_resisted` adds aerodynamic drag, rolling resistance and grade: closed
form while the braking force is constant (reaction and full braking), a fixed-step RK4
over the build-up, where the force varies with time and no elementary solution exists.
"""

from __future__ import annotations

import casadi as ca

from .brake_balance import G

RAMP_STEPS = 40        # RK4 steps over the build-up (distance error < 1e-6 m at 100 km/h)


def _guard(x):
    return ca.fmax(x, 1e-12)


def distance_to_speed(speed, speed_end, decel, reaction_time=0.0, build_up_time=0.0,
                      lag=0.0):
    """Distance (m) from ``speed`` until the speed has fallen to ``speed_end`` (m/s),
    with the reaction, linear build-up and lag above; ``decel`` > 0 (m/s²)."""
    t_b = build_up_time
    v_ramp = speed - decel * t_b / 2                  # speed when the build-up ends
    # inside the build-up: v = V - a t^2/(2 t_b), s = V t - a t^3/(6 t_b)
    t = ca.sqrt(2 * _guard(t_b) * ca.fmax(speed - speed_end, 0) / decel)
    in_ramp = speed * t - decel * t ** 3 / (6 * _guard(t_b))
    after = speed * t_b - decel * t_b ** 2 / 6 + (v_ramp ** 2 - speed_end ** 2) / (2 * decel)
    s = ca.if_else(speed_end >= v_ramp, in_ramp, after - decel * lag ** 2 / 2)
    return speed * (reaction_time + lag) + s


def stopping_distance(speed, decel, reaction_time=0.0, build_up_time=0.0, lag=0.0):
    """Distance (m) from ``speed`` (m/s) to rest; seed 000: V²/(2a) without ramp."""
    return distance_to_speed(speed, 0.0, decel, reaction_time, build_up_time, lag)


def time_to_speed(speed, speed_end, decel, reaction_time=0.0, build_up_time=0.0, lag=0.0):
    """Time (s) from the start until the speed is ``speed_end``; seed 000:
    (V1 - V2)/a without ramp."""
    t_b = build_up_time
    v_ramp = speed - decel * t_b / 2
    in_ramp = ca.sqrt(2 * _guard(t_b) * ca.fmax(speed - speed_end, 0) / decel)
    after = t_b + (v_ramp - speed_end) / decel
    return reaction_time + lag + ca.if_else(speed_end >= v_ramp, in_ramp, after)


def mfdd(speed, decel, reaction_time=0.0, build_up_time=0.0, lag=0.0):
    """Mean fully developed deceleration (m/s²), UN ECE R13-H Annex 4:
    (v_b² - v_e²)/(25.92·(s_e - s_b)) with v_b = 0.8·v0, v_e = 0.1·v0 in km/h and m,
    i.e. (v_b² - v_e²)/(2·(s_e - s_b)) in SI."""
    vb, ve = 0.8 * speed, 0.1 * speed
    sb = distance_to_speed(speed, vb, decel, reaction_time, build_up_time, lag)
    se = distance_to_speed(speed, ve, decel, reaction_time, build_up_time, lag)
    return (vb ** 2 - ve ** 2) / (2 * (se - sb))


def mfdd_from_trace(speed_kmh, distance_m, v0_kmh):
    """MFDD (m/s²) per R13-H from a measured speed (km/h) and distance (m) trace, speed
    falling: s_b and s_e interpolated at 0.8·v0 and 0.1·v0."""
    import numpy as np

    v = np.asarray(speed_kmh, float)
    s = np.asarray(distance_m, float)
    vb, ve = 0.8 * v0_kmh, 0.1 * v0_kmh
    sb = float(np.interp(-vb, -v, s))
    se = float(np.interp(-ve, -v, s))
    return (vb ** 2 - ve ** 2) / (25.92 * (se - sb))


# -- with drag, rolling resistance and grade ----------------------------------------------
def _coast(v1, v2, acc0, k):
    """Distance for v1 -> v2 under dv/dt = -(acc0 + k v²) (acc0 > 0, k >= 0)."""
    kk = _guard(k)
    s_drag = ca.log((acc0 + kk * v1 ** 2) / (acc0 + kk * v2 ** 2)) / (2 * kk)
    return ca.if_else(k < 1e-9, (v1 ** 2 - v2 ** 2) / (2 * acc0), s_drag)


def resistance_decel(speed, mass, drag_area=0.0, air_density=1.2, rolling=0.0, grade=0.0):
    """Deceleration (m/s²) of the resistances alone: ½ρ·CxS·V²/m + f·g·cos α + g·sin α."""
    return 0.5 * air_density * drag_area * speed ** 2 / mass + \
        rolling * G * ca.cos(grade) + G * ca.sin(grade)


def distance_resisted(speed, speed_end, brake_decel, mass, reaction_time=0.0,
                      build_up_time=0.0, drag_area=0.0, air_density=1.2, rolling=0.0,
                      grade=0.0):
    """Distance (m) from ``speed`` to ``speed_end`` (m/s) when the brakes add
    ``brake_decel`` (m/s², force/mass) after the reaction, built up linearly, and drag
    (CxS ``drag_area`` m², ρ kg/m³), rolling resistance f and grade act throughout.

    Reaction and full braking: dv/dt = -(A + k·v²), closed form
    s = ln((A + k·v1²)/(A + k·v2²))/(2k). Build-up: RK4 on (v, s) over t_b. The
    coasting phase must keep A > 0 (a downhill grade steeper than the rolling
    resistance is not a stop)."""
    k = 0.5 * air_density * drag_area / mass
    a0 = rolling * G * ca.cos(grade) + G * ca.sin(grade)
    # reaction: coasting on the resistances (speed_end not reached during it)
    r = ca.sqrt(_guard(k) / _guard(a0))
    v_drag = ca.if_else(a0 < 1e-9, speed / (1 + k * speed * reaction_time),
                        ca.tan(ca.atan(speed * r) - ca.sqrt(_guard(a0 * k)) * reaction_time)
                        / r)
    v_r = ca.if_else(k < 1e-9, speed - a0 * reaction_time, v_drag)
    s_coast = _coast(speed, v_r, _guard(a0), k)
    s_r = ca.if_else(k < 1e-9, speed * reaction_time - a0 * reaction_time ** 2 / 2,
                     ca.if_else(a0 < 1e-9, ca.log(1 + k * speed * reaction_time) / _guard(k),
                                s_coast))
    # build-up: brake deceleration rising linearly
    n = RAMP_STEPS
    h = build_up_time / n

    def f(t, v):
        return -(a0 + k * v ** 2 + brake_decel * t / _guard(build_up_time))

    v, s = v_r, s_r
    for i in range(n):
        t = i * h
        k1 = f(t, v)
        k2 = f(t + h / 2, v + h / 2 * k1)
        k3 = f(t + h / 2, v + h / 2 * k2)
        k4 = f(t + h, v + h * k3)
        s = s + h * (v + h / 6 * (k1 + k2 + k3))       # exact for the RK4 stage velocities
        v = v + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    s_b = _coast(v, speed_end, a0 + brake_decel, k)
    return s + s_b
