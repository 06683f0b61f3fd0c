"""The full-car ride model's matrices, from the vehicle record.

Frames and signs: ISO 8855 (x forward, y left, z up). q = [z, θ, φ, z_fl, z_fr,
z_rl, z_rr(, z_seat)]: heave z [m, up], pitch θ [rad, + nose down: a right-hand turn
about +y], roll φ [rad, + left side up: about +x]. A body point at (x, y) from the CG
moves z − xθ + yφ (seed 003 Eq. 1–5, front axle at x = +a, rear at x = −b). Suspension
travel of a corner is z_wheel − z_body_point (+ = bump); the dynamic tyre load is
k_t(r − z_wheel) + c_t(ṙ − ż_wheel) (+ = more load); r is the road height under the
tyre. The rear wheels see the front track's road delayed by the wheelbase over the
speed.

Elements: a spring (the wheel rate) and a linear damper (the wheel damping) per
corner between body and wheel; an anti-roll bar per axle with roll stiffness K_bar
[N·m/rad], the moment of an axle with its wheels held when the body rolls, i.e. the
energy ½·(K_bar/t²)·(s_left − s_right)² of the two corners' travels s; the tyre a
spring (and an optional damper) to the road; the seat a spring and damper between the
seat mass and the body point below it. The body is the vehicle's sprung mass (less the
seat's), at the sprung mass's CG (:attr:`Vehicle.body`), with the vehicle's inertias.
The matrices are built in CasADi from the :class:`~suspopt.dynamics.vehicle.Vehicle`
record (SI), so they serve symbols and numbers alike.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ...axles import AXLES
from ...errors import InputError
from ..vehicle import Vehicle

DOF_NAMES = ("heave", "pitch", "roll", "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr")
CORNERS = ("fl", "fr", "rl", "rr")


def n_dof(v: Vehicle) -> int:
    return 7 if v.seat is None else 8


def dof_names(v: Vehicle) -> tuple[str, ...]:
    return DOF_NAMES + (("seat",) if v.seat is not None else ())


def per_corner(v: Vehicle, name: str) -> list:
    """An axle field for the four corners fl, fr, rl, rr."""
    return [getattr(v.front, name)] * 2 + [getattr(v.rear, name)] * 2


def _symbolic(value) -> bool:
    return isinstance(value, (ca.SX, ca.MX))


def check(v: Vehicle) -> Vehicle:
    """Refuse what the ride model cannot take (InputError naming the field): no roll or
    pitch inertia, a non-physical or non-finite number; symbolic fields pass."""
    if v.roll_inertia_kg_m2 is None or v.pitch_inertia_kg_m2 is None:
        raise InputError("the ride model needs the roll and pitch inertias",
                         key="vehicle.roll_inertia_kg_m2")

    def refuse(key, value, rule):
        if _symbolic(value):
            return
        x = float(value)
        ok = math.isfinite(x) and (rule == "finite" or (x > 0 if rule == "positive" else x >= 0))
        if not ok:
            want = {"positive": "> 0 and finite", "nonneg": "≥ 0 and finite",
                    "finite": "finite"}[rule]
            raise InputError(f"must be {want}, got {value}", key=key)

    for key, value, rule in (("mass_kg", v.mass_kg, "positive"),
                             ("wheelbase_m", v.wheelbase_m, "positive"),
                             ("pitch_inertia_kg_m2", v.pitch_inertia_kg_m2, "positive"),
                             ("roll_inertia_kg_m2", v.roll_inertia_kg_m2, "positive"),
                             ("driver_x_m", v.driver_x_m, "finite"),
                             ("driver_y_m", v.driver_y_m, "finite")):
        refuse(key, value, rule)
    for name in AXLES:
        ax = v.axle(name)
        for f, rule in (("track_m", "positive"), ("unsprung_mass_kg", "positive"),
                        ("wheel_rate_N_per_m", "positive"), ("tyre_rate_N_per_m", "positive"),
                        ("damping_N_s_per_m", "nonneg"), ("tyre_damping_N_s_per_m", "nonneg"),
                        ("bar_N_m_per_rad", "nonneg")):
            refuse(f"{name}.{f}", getattr(ax, f), rule)
    if v.seat is not None:
        for f, rule in (("mass_kg", "positive"), ("stiffness_N_per_m", "positive"),
                        ("damping_N_s_per_m", "nonneg")):
            refuse(f"seat.{f}", getattr(v.seat, f), rule)
    # the body: what the unsprung corners (and the seat) leave of each axle's load
    mass, a, b = v.body
    if not any(_symbolic(x) for x in (mass, a, b)):
        if not mass > 0:
            raise InputError(f"leaves no sprung body: {mass} kg past the unsprung corners "
                             "and the seat", key="mass_kg")
        if not min(a, b) > 0:
            raise InputError(f"puts the sprung CG outside the axles (a = {a} m, b = {b} m)",
                             key="front_fraction")
    return v


def corner_geometry(v: Vehicle):
    """x, y of the four corners from the sprung CG (fl, fr, rl, rr)."""
    _, a, b = v.body
    x = [a, a, -b, -b]
    y = [v.front.track_m / 2, -v.front.track_m / 2, v.rear.track_m / 2, -v.rear.track_m / 2]
    return x, y


def _row(n, entries):
    r = [0.0] * n
    for i, value in entries:
        r[i] = value
    return r


def _mat(rows):
    return ca.vertcat(*[ca.horzcat(*r) for r in rows])


def _diag(values):
    return ca.diag(ca.vertcat(*values))


def matrices(v: Vehicle):
    """(M, C, K, Bk, Bc) of M q'' + C q' + K q = Bk r + Bc r', r = [r_fl, r_fr, r_rl,
    r_rr] the road heights under the tyres [m]; CasADi (DM for numeric parameters)."""
    n = n_dof(v)
    S = travel_matrix(v)                     # suspension travels s = S q
    W = _mat([_row(n, [(3 + i, 1.0)]) for i in range(4)])         # wheel heights
    k_s, c_s = per_corner(v, "wheel_rate_N_per_m"), per_corner(v, "damping_N_s_per_m")
    k_t, c_t = per_corner(v, "tyre_rate_N_per_m"), per_corner(v, "tyre_damping_N_s_per_m")
    K = S.T @ _diag(k_s) @ S + W.T @ _diag(k_t) @ W
    C = S.T @ _diag(c_s) @ S + W.T @ _diag(c_t) @ W
    for left, axle in ((0, v.front), (2, v.rear)):
        d = S[left, :] - S[left + 1, :]                           # s_left − s_right
        K = K + (axle.bar_N_m_per_rad / axle.track_m ** 2) * (d.T @ d)
    body, _, _ = v.body
    masses = [body, v.pitch_inertia_kg_m2, v.roll_inertia_kg_m2] + per_corner(
        v, "unsprung_mass_kg")
    if v.seat is not None:
        s = v.seat
        masses.append(s.mass_kg)
        e = _mat([_row(n, [(0, -1.0), (1, s.x_m), (2, -s.y_m), (7, 1.0)])])  # seat − body
        K = K + s.stiffness_N_per_m * (e.T @ e)
        C = C + s.damping_N_s_per_m * (e.T @ e)
    M = _diag(masses)
    return M, C, K, W.T @ _diag(k_t), W.T @ _diag(c_t)


def travel_matrix(v: Vehicle):
    """S with s = S q, the four corners' suspension travels (+ = bump) [m]."""
    n = n_dof(v)
    x, y = corner_geometry(v)
    return _mat([_row(n, [(0, -1.0), (1, x[i]), (2, -y[i]), (3 + i, 1.0)]) for i in range(4)])


def driver_row(v: Vehicle):
    """The row d with the driver's vertical displacement d·q (the seat mass, or the
    body point at the driver's position)."""
    n = n_dof(v)
    if v.seat is not None:
        return ca.DM(_row(n, [(7, 1.0)])).T
    return _mat([_row(n, [(0, 1.0), (1, -v.driver_x_m), (2, v.driver_y_m)])])


def numeric_matrices(v: Vehicle) -> list[np.ndarray]:
    return [np.array(ca.DM(X), dtype=float) for X in matrices(v)]
