"""A longitudinal tyre force: Pacejka's Magic Formula, pure slip, with a relaxation
length for the transient slip.

F_x = D·sin(C·atan(B·κ - E·(B·κ - atan(B·κ)))), D = μ·F_z (the peak force; no load
sensitivity of μ, so the peak is exactly μ·F_z as the brake-balance closed forms assume).
κ the longitudinal slip, positive braking: κ = (V - ω·R)/V in the steady state.

Coefficients (:data:`DRY`): B = 10, C = 1.9, E = 0.97, the "dry tarmac" set quoted with
Pacejka's formula in MathWorks' Tire-Road Interaction (Magic Formula) documentation; the
peak is at κ ≈ 0.18 and a locked wheel (κ = 1) keeps 0.915 of the peak. The transient
slip follows the tread deflection u with relaxation length σ (Pacejka, "Tyre and
Vehicle Dynamics", ch. 7): du/dt = (V - ω·R) - |V|·u/σ, κ' = u/σ, which stays
well-behaved down to standstill (no division by V).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
from scipy.optimize import brentq


def shape(slip, B, C, E):
    """The force per unit peak, sin(C·atan(B·κ - E·(B·κ - atan(B·κ))))."""
    bk = B * slip
    return ca.sin(C * ca.atan(bk - E * (bk - ca.atan(bk))))


@dataclass(frozen=True)
class MagicFormula:
    B: float = 10.0               # stiffness factor
    C: float = 1.9                # shape factor
    E: float = 0.97               # curvature factor
    relaxation_length_m: float = 0.3

    def force(self, slip, normal_load, mu):
        """Braking force (N, positive opposing the motion) at slip κ."""
        return mu * normal_load * shape(slip, self.B, self.C, self.E)

    @property
    def peak_slip(self) -> float:
        """κ of the force peak: C·atan(φ) = π/2 (needs C > 1)."""
        phi = math.tan(math.pi / (2 * self.C))
        return brentq(lambda k: self.B * k - self.E * (self.B * k - math.atan(self.B * k))
                      - phi, 1e-6, 1.0)

    @property
    def slip_stiffness(self) -> float:
        """dF_x/dκ at κ = 0 per unit peak force: B·C (D·B·C the slip stiffness)."""
        return self.B * self.C


DRY = MagicFormula()
