"""A longitudinal tyre force: Pacejka's Magic Formula, pure slip, with a relaxation
length and carcass damping for the transient slip.

F_x = D·sin(C·atan(B·κ - E·(B·κ - atan(B·κ)))), D = μ·F_z (the peak force; no load
sensitivity of μ, so the peak is exactly μ·F_z as the brake-balance closed forms assume).
κ the longitudinal slip, positive braking: κ = (V - ω·R)/V in the steady state.

Coefficients (:data:`DRY`): B = 10, C = 1.9, E = 0.97, the "dry tarmac" set quoted with
Pacejka's formula in MathWorks' Tire-Road Interaction (Magic Formula) documentation; the
peak is at κ ≈ 0.18 and a locked wheel (κ = 1) keeps 0.915 of the peak.

Transient slip (Pacejka, "Tyre and Vehicle Dynamics", ch. 7, the contact point on a
carcass spring c_x = C_Fκ/σ, σ the relaxation length) with a damper k_x = t_c·c_x in
parallel (a Kelvin-Voigt carcass, t_c the damping time):

    F_x = c_x·(u + t_c·u')  and  F_x = C_Fκ·(V_sx - u')/|V|  (the slipping contact)
    =>  u' = (V_sx - |V|·u/σ) / (1 + t_c·|V|/σ),   κ' = (u + t_c·u')/σ,

V_sx = V - ω·R the slip speed and κ' the slip the Magic Formula is evaluated at. In the
steady state (u' = 0) κ' = V_sx/|V|, the steady characteristic at every speed; nothing
divides by V, and at standstill the tyre is the spring c_x with the damper k_x between
the wheel and the road. Without t_c the wheel on that spring is undamped at rest (the
relaxation damps it by |V|/σ only) and rings at ~30 Hz through the last metres of a stop.
t_c: the "DAMP_RESIDUAL" (0.002, damping proportional to stiffness) plus "DAMP_VLOW"
(0.001, added at low speed) of MF 6.2 tyre property files, taken together at all speeds
(it changes no steady force).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

CARCASS_DAMPING_S = 0.003      # t_c (s): MF 6.2 DAMP_RESIDUAL 0.002 + DAMP_VLOW 0.001


def shape(slip, B, C, E):
    """The force per unit peak, sin(C·atan(B·κ - E·(B·κ - atan(B·κ))))."""
    bk = B * slip
    return ca.sin(C * ca.atan(bk - E * (bk - ca.atan(bk))))


def deflection_rate(speed, slip_speed, deflection, sigma, damping_time):
    """u' (m/s) of the contact point's deflection u (m): (V_sx - |V|·u/σ)/(1 +
    t_c·|V|/σ)."""
    v = ca.fabs(speed)
    return (slip_speed - v * deflection / sigma) / (1 + damping_time * v / sigma)


def transient_slip(deflection, deflection_rate, sigma, damping_time):
    """κ' = (u + t_c·u')/σ: the slip the force is evaluated at."""
    return (deflection + damping_time * deflection_rate) / sigma


@dataclass(frozen=True)
class MagicFormula:
    B: float = 10.0               # stiffness factor
    C: float = 1.9                # shape factor
    E: float = 0.97               # curvature factor
    relaxation_length_m: float = 0.3
    carcass_damping_s: float = CARCASS_DAMPING_S

    def force(self, slip, normal_load, mu):
        """Braking force (N, positive opposing the motion) at slip κ."""
        return mu * normal_load * shape(slip, self.B, self.C, self.E)

    @property
    def peak_slip(self) -> float:
        """κ of the force peak: C·atan(φ) = π/2 (needs C > 1)."""
        from scipy.optimize import brentq    # on first use (~1 s to import)

        phi = math.tan(math.pi / (2 * self.C))
        return brentq(lambda k: self.B * k - self.E * (self.B * k - math.atan(self.B * k))
                      - phi, 1e-6, 1.0)

    @property
    def slip_stiffness(self) -> float:
        """dF_x/dκ at κ = 0 per unit peak force: B·C (D·B·C the slip stiffness)."""
        return self.B * self.C


DRY = MagicFormula()
