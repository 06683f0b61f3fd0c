"""The brushed DC motor of seed 000's design procedure, and a small motor catalogue.

State space (seed 000, "EM Power Computation"; the OCR's left-hand side read as
``{ω̇, θ̇, İ}``)::

    J_eq ω̇ = k_t I − T_r,     θ̇ = ω,     L İ = V − R I − k_e ω

SI units inside: k_t N·m/A, k_e V·s/rad, R Ω, L H, J kg·m², ω rad/s, T_r N·m (every
resisting torque at the motor shaft: the reflected load and the motor's own friction).
The functions take floats or CasADi symbols.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca


@dataclass(frozen=True)
class Motor:
    """A catalogue motor, in the units a data sheet uses."""

    name: str
    k_t_N_m_per_A: float
    k_e_V_s_per_rad: float
    resistance_ohm: float            # terminal resistance (winding + brushes)
    inductance_mH: float
    inertia_kg_cm2: float            # rotor
    no_load_current_A: float         # its friction torque is k_t · I_0
    rated_current_A: float           # continuous duty
    rated_power_W: float             # mechanical output at the rated current, 12 V
    voltage_V: float = 12.0
    description: str = ""


#: Representative 12 V brushed permanent-magnet DC motors of the 80–320 W class
#: (ferrite magnets, 52–80 mm frames, as used for window lifts, seat adjusters, fans and
#: electric parking brakes). These are NOT one vendor's data sheet: the constants are
#: typical of the class and consistent with one another (k_t = k_e in SI; no-load speed
#: V/k_e, stall current V/R; rated power = k_t (I_r − I_0) (V − R I_r)/k_e at the rated
#: current, checked by the tests).
CATALOGUE: dict[str, Motor] = {m.name: m for m in (
    Motor("pm12-085", 0.018, 0.018, 0.20, 0.15, 0.25, 1.5, 10.0, 85.0,
          description="52 mm frame, 6400 rpm no-load, 60 A stall"),
    Motor("pm12-160", 0.022, 0.022, 0.12, 0.10, 0.45, 2.0, 18.0, 157.0,
          description="62 mm frame, 5200 rpm no-load, 100 A stall"),
    Motor("pm12-190", 0.025, 0.025, 0.10, 0.08, 0.60, 2.5, 22.0, 191.0,
          description="66 mm frame, 4600 rpm no-load, 120 A stall"),
    Motor("pm12-260", 0.030, 0.030, 0.075, 0.07, 0.90, 3.0, 30.0, 263.0,
          description="72 mm frame, 3800 rpm no-load, 160 A stall"),
    Motor("pm12-310", 0.040, 0.040, 0.060, 0.06, 1.60, 3.5, 35.0, 312.0,
          description="80 mm frame, 2900 rpm no-load, 200 A stall"),
)}


def steady_state(voltage_V, torque_N_m, k_t, k_e, resistance_ohm):
    """(current A, speed rad/s) at steady state against the resisting torque ``T_r``:
    ``I = T_r/k_t``, ``ω = (V − R I)/k_e`` (the motor's torque–speed line)."""
    current = torque_N_m / k_t
    return current, (voltage_V - resistance_ohm * current) / k_e


def rhs(omega, current, voltage_V, torque_N_m, k_t, k_e, resistance_ohm, inductance_H,
        inertia_kg_m2, moving=1.0):
    """(ω̇, İ) of the state space. ``moving`` is 1 while the rotor turns and 0 while it is
    held at rest: at start-up the motor torque is below the resisting torque and the
    drive does not turn backwards (a self-locking screw holds it, or a brake), so the
    current rises with the rotor still until ``k_t I`` reaches ``T_r``."""
    return (moving * (k_t * current - torque_N_m) / inertia_kg_m2,
            (voltage_V - resistance_ohm * current - k_e * omega) / inductance_H)


def start_up(voltage_V, torque_N_m, k_t, k_e, resistance_ohm, inductance_H, inertia_kg_m2):
    """The closed-form start-up of the state space from rest, switched on at t = 0
    against a constant ``T_r``; a dict of:

    - ``hold_s``: the current rises as ``(V/R)(1 − e^{−tR/L})`` with the rotor held
      until ``k_t I = T_r``, i.e. until ``I`` reaches its steady value ``T_r/k_t``;
    - then a linear second-order system with ``(ω − ω_ss, I − I_ss)`` starting at
      ``(−ω_ss, 0)``: characteristic ``s² + (R/L) s + k_t k_e/(J L)``;
    - ``lag_s``: ``∫(ω_ss − ω) dt / ω_ss`` over the motion, the mechanical time constant
      ``R J/(k_t k_e)``: the travel trails the steady one by ``ω_ss · lag``;
    - ``extra_charge_C``: ``∫(I − I_ss) dt`` over the motion, ``J ω_ss / k_t`` (the
      angular momentum given to the rotor), and ``hold_charge_C`` during the hold;
    - ``peak_current_A``: the current overshoot's maximum, ``I_ss + (k_e ω_ss/L) e^{σt*}
      sinh(a t*)/a`` at ``t* = atanh(a/−σ)/a`` (σ = −R/2L, a² = σ² − k_t k_e/(JL);
      the sin/atan forms when under-damped).
    """
    i_ss, w_ss = steady_state(voltage_V, torque_N_m, k_t, k_e, resistance_ohm)
    tau_e = inductance_H / resistance_ohm
    # (stalled, R I_ss >= V, it never starts: kept finite for the optimiser's sake)
    hold = -tau_e * ca.log(ca.fmax(1.0 - resistance_ohm * i_ss / voltage_V, 1e-9))
    sigma = -0.5 / tau_e
    disc = sigma ** 2 - k_t * k_e / (inertia_kg_m2 * inductance_H)
    root = ca.sqrt(ca.fabs(disc) + 1e-12 * sigma ** 2)
    t_over = ca.atanh(root / -sigma) / root
    t_under = ca.atan(root / -sigma) / root
    t_peak = ca.if_else(disc > 0, t_over, t_under)
    shape = ca.if_else(disc > 0, ca.sinh(root * t_peak), ca.sin(root * t_peak)) / root
    peak = i_ss + k_e * w_ss / inductance_H * ca.exp(sigma * t_peak) * shape
    return {"current_A": i_ss, "speed_rad_s": w_ss, "hold_s": hold,
            "lag_s": resistance_ohm * inertia_kg_m2 / (k_t * k_e),
            "extra_charge_C": inertia_kg_m2 * w_ss / k_t,
            "hold_charge_C": voltage_V / resistance_ohm * hold - tau_e * i_ss,
            "peak_current_A": peak, "peak_time_s": hold + t_peak}
