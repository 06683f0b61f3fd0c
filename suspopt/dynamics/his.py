"""Hydraulic interconnected suspension (seed 002): two double-acting cylinders, one per
side, cross-connected (the upper chamber of each to the lower chamber of the other), one
gas accumulator and one restrictor per line.

Roll moves both lines' fluid by (A_U + A_D)·x = (2A_p - A_r)·x, heave only by the rod
area A_r·x (the chambers' changes cancel but for the rod), so the gas springs stiffen
roll through (2A_p - A_r)² and heave through A_r² (the digest's §5.3/5.7 derivation,
re-derived in :func:`mode_stiffness`). Linearised about the static line pressure;
fluid incompressible, lines rigid. The roll damping is seed 002's measured
characteristic (Table 6.2), not derived from the restrictor's size. SI inside, study
units at the interface. Floats or CasADi symbols alike.
"""

from __future__ import annotations

import math

import numpy as np

from .roll import DEG

P_ATM = 101325.0          # Pa


def areas_m2(piston_radius_mm, rod_radius_mm):
    """(full-bore area A_U, annulus area A_D, rod area A_r), m²."""
    a_p = math.pi * (piston_radius_mm / 1000) ** 2
    a_r = math.pi * (rod_radius_mm / 1000) ** 2
    return a_p, a_p - a_r, a_r


def gas_state(volume_l, precharge_bar, liquid_volume_l, polytropic_index=1.4):
    """Accumulator gas at the static state: (absolute pressure Pa, gas volume m³).

    ``precharge_bar`` is the gauge pressure with the fluid chamber empty (gas filling
    the whole ``volume_l``); the static liquid volume compresses it polytropically:
    p = (P0 + p_atm)·(V / (V - V_liq))^k."""
    v, v_liq = volume_l / 1000, liquid_volume_l / 1000
    v_gas = v - v_liq
    return (precharge_bar * 1e5 + P_ATM) * (v / v_gas) ** polytropic_index, v_gas


def line_stiffness(volume_l, precharge_bar, liquid_volume_l, polytropic_index=1.4):
    """dp/dV of a line (the accumulator's gas spring), Pa/m³: k·p/V_gas."""
    p, v_gas = gas_state(volume_l, precharge_bar, liquid_volume_l, polytropic_index)
    return polytropic_index * p / v_gas


def mode_stiffness(piston_radius_mm, rod_radius_mm, beta_Pa_per_m3):
    """(heave, roll) stiffness at each cylinder, N/m, for line stiffness β.

    Line 1 = upper chamber left + lower chamber right, line 2 the other pair; a
    cylinder compressed by x pushes A_U·x out of its upper chamber and draws A_D·x into
    its lower one. Heave (x_L = x_R = x): both lines lose A_r·x, Δp = β·A_r·x, the
    piston force A_U·Δp1 - A_D·Δp2 = β·A_r²·x. Roll (x_L = -x_R = x): line 1 loses
    (A_U + A_D)·x, line 2 gains it, force β·(A_U + A_D)²·x."""
    a_u, a_d, a_r = areas_m2(piston_radius_mm, rod_radius_mm)
    return beta_Pa_per_m3 * a_r ** 2, beta_Pa_per_m3 * (a_u + a_d) ** 2


def his_rates(piston_radius_mm, rod_radius_mm, volume_l, precharge_bar, liquid_volume_l,
              motion_ratio, track_mm, polytropic_index=1.4):
    """(heave wheel rate per corner N/mm, axle roll stiffness N·m/deg) of the HIS with
    cylinder motion ratio ``motion_ratio`` (cylinder stroke / wheel travel)."""
    beta = line_stiffness(volume_l, precharge_bar, liquid_volume_l, polytropic_index)
    k_heave, k_roll = mode_stiffness(piston_radius_mm, rod_radius_mm, beta)
    heave = k_heave * motion_ratio ** 2 / 1000
    roll = k_roll * motion_ratio ** 2 * (track_mm / 1000) ** 2 / 2 * DEG
    return heave, roll


def static_force_N(rod_radius_mm, volume_l, precharge_bar, liquid_volume_l,
                   polytropic_index=1.4):
    """The static lift of one cylinder, (p - p_atm)·A_r, N: the rod area sees the
    line pressure's difference (it carries part of the corner weight)."""
    p, _ = gas_state(volume_l, precharge_bar, liquid_volume_l, polytropic_index)
    return (p - P_ATM) * math.pi * (rod_radius_mm / 1000) ** 2


#: seed 002 Table 6.2 (Model 2, restrictor radius 1.1 mm, the rear axle of its SUV): the
#: damping torque at constant roll rates, T_dam = T - T_spring, (deg/s, N·m)
TABLE_6_2 = ((0.5, 9.0), (1.0, 32.0), (1.5, 59.0), (3.0, 147.0), (5.0, 298.0),
             (7.5, 550.0), (10.0, 855.0), (12.5, 1230.0), (15.0, 1650.0))


def _power_law(table):
    """Least squares of log T = log c + n·log ω over the table: (c N·m at 1 deg/s, n)."""
    w, t = (np.log(np.array(c, float)) for c in zip(*table))
    n, log_c = np.polyfit(w, t, 1)
    return float(np.exp(log_c)), float(n)


#: the table's power law (c, n): T = c·ω^n, ω in deg/s, T in N·m
SEED002_ROLL_DAMPING = _power_law(TABLE_6_2)


def roll_damping_torque(roll_rate_deg_s, coefficient_N_m=SEED002_ROLL_DAMPING[0],
                        exponent=SEED002_ROLL_DAMPING[1]):
    """Roll damping torque of an HIS at a constant roll rate, N·m, odd in the rate:
    T = c·|ω|^n·sign(ω), ω in deg/s.

    The default (c, n) is the least-squares power law of seed 002's Table 6.2 (its
    Model 2 with the 1.1 mm restrictor: c ≈ 28.8 N·m, n ≈ 1.48; every row within 15 %,
    the worst 10.3 against 9 N·m at 0.5 deg/s, from 3 deg/s up within 6 %),
    valid from 0.5 to 15 deg/s. It is that axle's measured characteristic, not a
    model of its geometry: the thesis withholds the restrictor's loss coefficient, the
    laminar-turbulent transition and the cylinders' motion ratio, and a turbulent
    orifice law on its stated sizes gives 17-83 times the table and ∝ ω² where the
    table goes ∝ ω^1.48. Another HIS needs its own measured (c, n)."""
    return coefficient_N_m * roll_rate_deg_s * abs(roll_rate_deg_s) ** (exponent - 1)


def roll_damping_coefficient(roll_rate_deg_s, **law):
    """Seed 002 Eq. 6.8: c = T_dam / ω, N·m/(deg/s) (Table 6.2's third column)."""
    return roll_damping_torque(roll_rate_deg_s, **law) / roll_rate_deg_s
