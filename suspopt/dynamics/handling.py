"""Steady-state cornering of the linear two-axle (bicycle) model with the suspension's
own steer and camber (DESIGN.md, "Handling"); floats or CasADi symbols alike.

Signs (ISO 8855): a left turn has a_y > 0, the body rolls left side up (φ > 0, the
roll gradient φ′ > 0), an axle's steer is + to the left, its slip angle α the angle
from the wheel's velocity to its heading (+ gives a lateral force to the left).

**Understeer gradient.** With δ the front road-wheel steer, s_a an axle's own steer
(roll steer ε_a·φ, compliance steer) and F_a its lateral force (W_a·a_y/g; with
pneumatic trail from the yaw balance with the aligning moments,
:func:`axle_lateral_forces_N_per_g`),
α_f = δ + s_f − (v + a·r)/U, α_r = s_r − (v − b·r)/U, so
δ = L/R + α_f − α_r − s_f + s_r. Each axle's force is C_a·α_a + T_a (T_a camber
thrust), so α_a = (F_a − T_a)/C_a and per g

    K = (F_f − τ_f)/C_f − (F_r − τ_r)/C_r + (s′_r − s′_f)   [rad/g]

τ_a the camber thrust per g, s′_a = ε_travel,a·φ′_s,a + ε_body,a·φ′ + c_a the axle's
steer per g (roll steer through the travel and with the body, c_a the compliance steer);
DESIGN.md's (ε_r − ε_f)·φ′ + (c_r − c_f) with each roll as below.

**Which roll.** DESIGN.md writes the roll-steer term with "φ′ the roll gradient"; the
handling quantities split it per axle a into the suspension's roll φ′_s,a (the body
against the wheels: the wheel travel ±t/2·φ_s that the travel's steer ε_travel and
camber follow) and the body's roll to the ground φ′ (the body's rotation of the wheels,
ε_body·φ, and the tyres' tilt, φ − φ_s, in the camber to the ground), both from
:func:`suspopt.dynamics.roll.roll_with_tyres`: the two-axle statics with the roll
centres, each axle's tyres as vertical springs under the whole lateral transfer, the
unsprung masses at wheel-centre height with their couples about the instant centres,
the static loads through the roll centres and the contact's rise with camber. Not
``roll_gradient_deg_per_g`` (DESIGN.md's condensed formula, its tyres rolled by the
elastic moment alone, φ_s = K_a/K_s·φ′): on seed 001's minicar it rolls the suspension
8-10 % less than the kinematics do (the roll ramp), which through the rear's roll
steer is 5 % of the understeer gradient; with the fuller roll the condensed gradient
meets the ramp steer within 0.05 %. Per tyre, for the
left wheel (the right one is its mirror; rig loads of the K&C quantities toward the
centre, moments counter-clockwise from above, left corner):

- lateral-force steer: the inner (left) wheel's force F_L points outward, a rig load
  −F_L: Δtoe_L = −k_toe·F_L, its steer −Δtoe_L = k_toe·F_L; the outer one's the same
  with F_R; the axle's mean: c = k_toe·F_a/2.
- aligning-torque steer: M_z = −t_p·F_y (the force acts t_p behind the contact point);
  the left wheel's rig moment is M_z, the right's −M_z (mirror): c = k_mz·t_p·F_a/2.
- camber thrust T = C_γ·(γ_L − γ_R) (camber + top outward; the thrust points where the
  top leans): roll camber γ_L = κ·φ, γ_R = −κ·φ (κ = ``roll_camber_coeff``, to the
  ground; with tyre roll (κ + 1)·φ_s − φ) gives 2·C_γ·κ·φ; the lateral-force camber
  compliance −C_γ·k_γ·F_a, the aligning one −C_γ·k_γm·t_p·F_a;
- static toe-in τ_0 (left wheel steered −τ_0, right +τ_0) under the transfer Δ:
  τ_0·(C(F_0 + Δ) − C(F_0 − Δ)) = 2·τ_0·Δ·dC/dF_z, a thrust of the first order in a_y
  that the load dependence of C gives (dC/dF_z = C_0/F_0·(1 − λ·(2F_z − F_0)), so the
  LLTD acts here at first order through λ), zero for zero static toe.

**Load sensitivity through the lateral load transfer.** A tyre's cornering stiffness
at load F_z = F_0 + ΔF is C(F_z) = C_0·(F_z/F_0)·(1 − λ·ΔF) (λ per kN,
``load_sensitivity_per_kN``). In a turn the outer tyre gains ΔF = Δ (the axle's transfer,
Δ = LLTD share · m·g·h/t · a_y/g), the inner loses it; the axle's stiffness is

    C_a = C(F_0 + Δ) + C(F_0 − Δ) = 2·C_0·(1 − λ·Δ²/F_0)

(the terms odd in Δ cancel between the sides): it drops with the square of the
transfer, so the front-to-rear balance moves with the LLTD, but only at second order
in a_y. The gradient at a_y → 0 of DESIGN.md (:func:`understeer_gradient_rad_per_g`)
has no LLTD term of the axle stiffness; the load sensitivity enters it through the
static toe's thrust above and the load state's static tyre loads
(:func:`.tyre_lateral.cornering_stiffness_N_per_rad` at F_0 of the state against the design
state's), and the transfer's effect is the cubic term of the steer against a_y,
:func:`lltd_steer_cubic_rad` (what the ramp steer of :mod:`.steady_state` shows beyond
its linear range).
"""

from __future__ import annotations

import math

from .springs import G

DEG = math.pi / 180


def axle_lateral_forces_N_per_g(mass_kg, cg_to_front_mm, cg_to_rear_mm, trail_front_mm=0.0,
                                trail_rear_mm=0.0):
    """(front, rear) axle lateral force per g of a steady turn, N: the lateral balance
    F_f + F_r = m·g and the yaw balance with each tyre's aligning moment −t_p·F_y (the
    force acts t_p behind its axle), F_f·(a − t_f) = F_r·(b + t_r). Without trail the
    static axle loads W_f = m·g·b/L, W_r = m·g·a/L."""
    arm = cg_to_front_mm + cg_to_rear_mm - trail_front_mm + trail_rear_mm
    w = mass_kg * G
    return w * (cg_to_rear_mm + trail_rear_mm) / arm, w * (cg_to_front_mm - trail_front_mm) / arm


def understeer_gradient_rad_per_g(force_front_N, force_rear_N, cf_N_per_rad, cr_N_per_rad,
                                  thrust_front_N_per_g=0.0, thrust_rear_N_per_g=0.0,
                                  steer_front_rad_per_g=0.0, steer_rear_rad_per_g=0.0):
    """K = (F_f − τ_f)/C_f − (F_r − τ_r)/C_r − s_f + s_r, rad/g: F the axle lateral forces
    per g (:func:`axle_lateral_forces_N_per_g`: the static axle loads W without
    pneumatic trail), C the axle cornering stiffnesses (two tyres, N/rad), τ the camber
    thrust (N/g), s the axle's own steer per g (+ left): roll steer ε·φ′ and compliance
    steer; DESIGN.md's W_f/C_f − W_r/C_r + (ε_r − ε_f)·φ′ + ... ."""
    return ((force_front_N - thrust_front_N_per_g) / cf_N_per_rad
            - (force_rear_N - thrust_rear_N_per_g) / cr_N_per_rad
            - steer_front_rad_per_g + steer_rear_rad_per_g)


def axle_compliance_steer_rad_per_g(weight_N, lateral_toe_deg_per_kN, aligning_toe_deg_per_kN_m,
                                    pneumatic_trail_mm):
    """The axle's mean road-wheel steer per g from its K&C compliances (+ left), rad/g:
    (k_toe + k_mz·t_p)·F_a/2 with F_a = W_a per g (module docstring)."""
    f_kN = weight_N / 1000
    return (lateral_toe_deg_per_kN + aligning_toe_deg_per_kN_m * pneumatic_trail_mm / 1000) \
        * f_kN / 2 * DEG


def axle_camber_thrust_N_per_g(camber_stiffness_N_per_deg, roll_camber_coeff, roll_deg_per_g,
                               weight_N, lateral_camber_deg_per_kN, aligning_camber_deg_per_kN_m,
                               pneumatic_trail_mm):
    """The axle's camber thrust per g, N/g: C_γ·[2·κ·φ′ − (k_γ + k_γm·t_p)·F_a]."""
    f_kN = weight_N / 1000
    return camber_stiffness_N_per_deg * (
        2 * roll_camber_coeff * roll_deg_per_g
        - (lateral_camber_deg_per_kN + aligning_camber_deg_per_kN_m * pneumatic_trail_mm / 1000)
        * f_kN)


def yaw_rate_gain_per_s(speed_m_per_s, wheelbase_m, understeer_rad_per_g):
    """Steady yaw rate per rad of front steer: U/(L + K·U²/g), 1/s."""
    return speed_m_per_s / (wheelbase_m + understeer_rad_per_g * speed_m_per_s ** 2 / G)


def characteristic_speed_m_per_s(wheelbase_m, understeer_rad_per_g):
    """√(g·L/|K|): the characteristic speed (K > 0) or the critical one (K < 0), m/s."""
    return (G * wheelbase_m / ((understeer_rad_per_g ** 2) ** 0.5)) ** 0.5


def sideslip_gradient_rad_per_g(speed_m_per_s, cg_to_rear_m, weight_rear_N, cr_N_per_rad,
                                thrust_rear_N_per_g=0.0, rear_steer_rad_per_g=0.0):
    """Body sideslip at the CG per g, + velocity left of the heading, rad/g:
    β = b/R + s_r − α_r, so β′ = b·g/U² − (W_r − τ_r)/C_r + s_r′ (s_r′ the rear axle's own
    steer per g, roll and compliance)."""
    return (cg_to_rear_m * G / speed_m_per_s ** 2
            - (weight_rear_N - thrust_rear_N_per_g) / cr_N_per_rad + rear_steer_rad_per_g)


def lltd_steer_cubic_rad(weight_N, c0_N_per_rad, sensitivity_per_kN, static_load_N,
                         transfer_N_per_g):
    """The axle's slip angle's cubic term in a_y (rad per g³) from the load sensitivity:
    α = W·a/(2C_0(1 − λΔ²/F_0)) ≈ W·a/(2C_0)·(1 + λ·(Δ′a)²/F_0), Δ′ the transfer per g
    (N/g), λ per kN, F_0 the static tyre load in kN."""
    return weight_N / (2 * c0_N_per_rad) * sensitivity_per_kN * (transfer_N_per_g / 1000) ** 2 \
        / (static_load_N / 1000)
