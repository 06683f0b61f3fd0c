"""Hydraulic brake sizing (seed 001 ch. 6, Eqs. 29-32).

Disc brake torque per wheel T = n·μ_b·p·A·r_e (Eq. 29): n the pads per caliper, μ_b the
pad friction, p the line pressure, A the piston area pressing the pads (all pistons on
one side of the caliper), r_e the effective (mean) disc radius. The master cylinder of
bore D turns the pedal force times the pedal ratio (times a booster's gain) into the
line pressure, F = p·π·D²/4 (Eq. 30). Fluid volume: the calipers swallow
ΔV_p = 2·c·Σ(A of each axle's caliper) for running clearance c, two wheels an axle
(Eq. 31); the master cylinder delivers ΔV_mc = (C_p/τ)·π·D²/4 over the pedal travel C_p
at pedal ratio τ (Eq. 32), which must cover it.

SI units in the arguments (Pa, m, m², N); CasADi symbols or floats alike.
"""

from __future__ import annotations

import casadi as ca


def torque_per_pressure(pads, pad_mu, piston_area, effective_radius):
    """Brake torque per unit line pressure (N·m/Pa), one wheel: n·μ_b·A·r_e."""
    return pads * pad_mu * piston_area * effective_radius


def disc_torque(pressure, pads, pad_mu, piston_area, effective_radius):
    """Eq. 29: T = n·μ_b·p·A·r_e (N·m)."""
    return pressure * torque_per_pressure(pads, pad_mu, piston_area, effective_radius)


def line_pressure(torque, pads, pad_mu, piston_area, effective_radius):
    """The line pressure (Pa) that gives ``torque`` (N·m) at one wheel."""
    return torque / torque_per_pressure(pads, pad_mu, piston_area, effective_radius)


def master_cylinder_force(pedal_force, pedal_ratio, booster_gain=1.0):
    """Force on the master-cylinder piston (N): pedal force × leverage × booster."""
    return pedal_force * pedal_ratio * booster_gain


def master_cylinder_bore(pressure, pedal_force, pedal_ratio, booster_gain=1.0):
    """Eq. 30 solved for the bore (m): D = sqrt(4·F/(π·p))."""
    return ca.sqrt(4 * master_cylinder_force(pedal_force, pedal_ratio, booster_gain)
                   / (ca.pi * pressure))


def pedal_force(pressure, bore, pedal_ratio, booster_gain=1.0):
    """Pedal force (N) that makes ``pressure`` (Pa) in a master cylinder of ``bore`` (m)."""
    return pressure * ca.pi * bore ** 2 / 4 / (pedal_ratio * booster_gain)


def caliper_volume(clearance, front_area, rear_area):
    """Eq. 31: fluid (m³) the four calipers take up to close their clearance c (m),
    2 wheels an axle: 2·c·(A_front + A_rear), A the piston area of one caliper."""
    return 2 * clearance * (front_area + rear_area)


def master_cylinder_volume(bore, pedal_travel, pedal_ratio):
    """Eq. 32: fluid (m³) the master cylinder delivers over the pedal travel (m)."""
    return pedal_travel / pedal_ratio * ca.pi * bore ** 2 / 4


def wheel_torque_for_decel(decel, axle_share, mass, radius, wheel_inertia):
    """Brake torque per wheel (N·m) for a steady deceleration ``decel`` (m/s²) by the
    tyres: the wheel's half of its axle's braking force times the radius (``axle_share``
    of the total, two wheels an axle) plus the wheel's spin-down I_w·a/R."""
    return radius * axle_share * mass * decel / 2 + wheel_inertia * decel / radius


def rear_pressure_ratio(share, mass, radius, wheel_inertia, torque_per_pa_front,
                        torque_per_pa_rear):
    """Rear calliper pressure over the front's that gives front force share β in every
    steady stop: T1/T2 = (β·m + 2·I_w/R²)/((1-β)·m + 2·I_w/R²) for any deceleration,
    p = T/K. Above 1 the split needs more rear pressure than the line's."""
    e = 2 * wheel_inertia / radius ** 2
    return torque_per_pa_front / torque_per_pa_rear * ((1 - share) * mass + e) / \
        (share * mass + e)
