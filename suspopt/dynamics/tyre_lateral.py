"""A lateral tyre force: Pacejka's Magic Formula with E = 0, the cornering stiffness
falling with load, camber as an equivalent slip; floats, numpy arrays or CasADi alike.

One law for every handling model: the quasi-static ramp steer
(:mod:`.steady_state`) and the time-domain model (:mod:`.handling_sim`); the condensed
bicycle model (:mod:`.handling`) is its slope at zero slip.

- cornering stiffness at load F_z (DESIGN.md, ``[axle.<a>.tyre]``):
  C_α(F_z) = C_0·(F_z/F_0)·(1 − λ·(F_z − F_0)), C_0 at the design state's static load
  F_0, λ per kN (``load_sensitivity_per_kN``), floored at a small positive value;
- F_y = D·sin(C·atan(B·α_e)), D = μ·F_z (floored at :data:`MIN_LOAD` of F_0, so that
  a wheel that lifts keeps a finite B), B·C·D = C_α(F_z);
- camber thrust through the equivalent slip α_e = α + C_γ·γ/C_α(F_z), γ the wheel's
  inclination towards +y (the top leaning left): at small angles
  F_y = C_α·α + C_γ·γ exactly (the condensed model's sum), and slip and camber share
  the friction limit D.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

DEG = math.pi / 180
MIN_LOAD = 1e-3          # share of the static load below which D is floored
MIN_STIFFNESS = 1e-3     # share of C_0 below which C_α is floored


def _is_symbolic(*xs) -> bool:
    return any(isinstance(x, (ca.SX, ca.MX, ca.DM)) for x in xs)


def cornering_stiffness_N_per_rad(c0_N_per_deg, load_N, design_load_N, sensitivity_per_kN):
    """One tyre's cornering stiffness at vertical load ``load_N`` (N/rad):
    C_0·(F_z/F_0)·(1 − λ·(F_z − F_0)), C_0 (N/deg) at the design state's static load
    F_0 (N), λ per kN; unfloored (the condensed model's slope)."""
    return c0_N_per_deg / DEG * load_N / design_load_N * (
        1 - sensitivity_per_kN * (load_N - design_load_N) / 1000)


def lateral_force_N(slip_rad, inclination_rad, load_N, *, c0_N_per_deg, design_load_N,
                    sensitivity_per_kN=0.0, camber_stiffness_N_per_deg=0.0, peak_mu=1.0,
                    shape_factor=1.3):
    """Lateral force (N, + left) of a tyre at slip angle ``slip_rad`` (+ gives a force
    to the left), inclination towards +y ``inclination_rad`` and load ``load_N``."""
    fmax = ca.fmax if _is_symbolic(slip_rad, inclination_rad, load_N, c0_N_per_deg,
                                   sensitivity_per_kN) else np.maximum
    sin, atan = (ca.sin, ca.atan) if fmax is ca.fmax else (np.sin, np.arctan)
    c0 = c0_N_per_deg / DEG
    c_alpha = fmax(cornering_stiffness_N_per_rad(c0_N_per_deg, load_N, design_load_N,
                                                 sensitivity_per_kN), MIN_STIFFNESS * c0)
    d = peak_mu * fmax(load_N, MIN_LOAD * design_load_N)
    alpha_e = slip_rad + camber_stiffness_N_per_deg / DEG * inclination_rad / c_alpha
    return d * sin(shape_factor * atan(c_alpha * alpha_e / (shape_factor * d)))
