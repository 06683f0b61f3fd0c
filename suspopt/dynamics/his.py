"""Hydraulic interconnected suspension (seed 002): two double-acting cylinders, one per
side, cross-connected (the upper chamber of each to the lower chamber of the other), one
gas accumulator and one restrictor per line.

Roll moves both lines' fluid by (A_U + A_D)·x = (2A_p - A_r)·x, heave only by the rod
area A_r·x (the chambers' changes cancel but for the rod), so the gas springs stiffen
roll through (2A_p - A_r)² and heave through A_r² (the digest's §5.3/5.7 derivation,
re-derived in :func:`mode_stiffness`). Linearised about the static line pressure;
fluid incompressible, lines rigid. SI inside, study units at the interface. Floats or
CasADi symbols alike.
"""

from __future__ import annotations

import math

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


def orifice_pressure_drop(flow_m3_s, orifice_radius_mm, density_kg_m3=850.0,
                          discharge_coefficient=0.7):
    """Turbulent orifice law Δp = ρ·Q·|Q| / (2·C_d²·A_o²), Pa."""
    a_o = math.pi * (orifice_radius_mm / 1000) ** 2
    return density_kg_m3 * flow_m3_s * abs(flow_m3_s) / (2 * discharge_coefficient ** 2
                                                        * a_o ** 2)


def roll_damping_torque(roll_rate_deg_s, piston_radius_mm, rod_radius_mm, orifice_radius_mm,
                        motion_ratio, track_mm, density_kg_m3=850.0,
                        discharge_coefficient=0.7):
    """Roll damping torque of the HIS at a constant roll rate, N·m (seed 002 Table 6.2's
    test: restrictor in each line, the accumulator at rest).

    A roll rate ω moves the cylinders at ±MR·(t/2)·ω, each line's flow is
    (A_U + A_D)·v, the restrictor's Δp acts on (A_U + A_D) in both cylinders: the axle
    torque is 2·(A_U + A_D)·Δp·MR·t/2 — progressive, ∝ ω²."""
    a_u, a_d, _ = areas_m2(piston_radius_mm, rod_radius_mm)
    v = motion_ratio * track_mm / 2000 * roll_rate_deg_s * DEG
    q = (a_u + a_d) * v
    dp = orifice_pressure_drop(q, orifice_radius_mm, density_kg_m3, discharge_coefficient)
    return 2 * (a_u + a_d) * dp * motion_ratio * track_mm / 2000
