"""Power screws: ISO metric trapezoidal (30° thread) and ball screws.

Every function takes floats or CasADi symbols (one expression for the NLP and the
numbers). Lengths in mm, angles in rad unless the name says ``_deg``, forces in N,
torques in N·m. The thread model is the Shigley one (seed 000's design procedure, the
seed 003 digest §5): lead ``l = n·P``, mean diameter ``d_m``, lead angle
``tan λ = l/(π d_m)``, the thread's normal half-angle ``tan α_n = tan α cos λ`` and the
virtual friction angle ``φ' = atan(μ / cos α_n)``; raising efficiency
``η = tan λ / tan(λ + φ')``, back-drive efficiency ``tan(λ − φ')/tan λ`` (≤ 0: the load
cannot drive the screw, it is self-locking exactly when ``λ ≤ φ'``).
"""

from __future__ import annotations

import math

import casadi as ca

#: ISO 2902 (DIN 103-1) metric trapezoidal threads: nominal diameter (mm) -> pitches (mm),
#: fine to coarse; ISO 2904 prefers the middle one where there are three.
TRAPEZOIDAL_SERIES: dict[float, tuple[float, ...]] = {
    8: (1.5,), 9: (1.5, 2), 10: (1.5, 2), 11: (2, 3), 12: (2, 3), 14: (2, 3),
    16: (2, 4), 18: (2, 4), 20: (2, 4), 22: (3, 5, 8), 24: (3, 5, 8), 26: (3, 5, 8),
    28: (3, 5, 8), 30: (3, 6, 10), 32: (3, 6, 10), 34: (3, 6, 10), 36: (3, 6, 10),
    38: (3, 7, 10), 40: (3, 7, 10), 42: (3, 7, 10), 44: (3, 7, 12), 46: (3, 8, 12),
    48: (3, 8, 12), 50: (3, 8, 12), 52: (3, 8, 12), 55: (3, 9, 14), 60: (3, 9, 14),
    65: (4, 10, 16), 70: (4, 10, 16), 75: (4, 10, 16), 80: (4, 10, 16),
    85: (4, 12, 18), 90: (4, 12, 18), 95: (4, 12, 18), 100: (4, 12, 20),
    110: (4, 12, 20), 120: (6, 14, 22),
}
TRAPEZOIDAL_HALF_ANGLE_DEG = 15.0        # ISO 2901: 30° included thread angle


def is_standard_trapezoidal(diameter_mm: float, pitch_mm: float) -> bool:
    """Whether ``Tr d×P`` is in the ISO 2902 series."""
    return any(abs(d - diameter_mm) < 1e-6 and any(abs(p - pitch_mm) < 1e-6 for p in ps)
               for d, ps in TRAPEZOIDAL_SERIES.items())


def nearest_trapezoidal(diameter_mm: float, pitch_mm: float) -> tuple[float, float]:
    """The ISO 2902 size nearest to ``(d, P)`` (relative distance in both)."""
    return min(((d, p) for d, ps in TRAPEZOIDAL_SERIES.items() for p in ps),
               key=lambda dp: ((dp[0] - diameter_mm) / diameter_mm) ** 2
               + ((dp[1] - pitch_mm) / pitch_mm) ** 2)


def size_warning(diameter_mm: float, pitch_mm: float) -> str | None:
    """A note when ``Tr d×P`` is not an ISO 2902 size (an optimiser's continuous answer)."""
    if is_standard_trapezoidal(diameter_mm, pitch_mm):
        return None
    d, p = nearest_trapezoidal(diameter_mm, pitch_mm)
    return (f"Tr {diameter_mm:.4g}x{pitch_mm:.4g} is not an ISO 2902 trapezoidal size "
            f"(nearest Tr {d:g}x{p:g}): round it and re-check the design in analyse mode")


def _clip01(x):
    return ca.fmin(ca.fmax(x, 0.0), 1.0)


def crest_clearance_mm(pitch_mm):
    """ISO 2904 crest clearance ``a_c``: 0.15 mm (P 1.5), 0.25 (P 2–5), 0.5 (P 6–12),
    1 (P 14–44). Between standard pitches it is interpolated linearly, so that the NLP
    sees a continuous function that is exact at every standard pitch."""
    p = pitch_mm
    return (0.15 + 0.10 * _clip01((p - 1.5) / 0.5) + 0.25 * _clip01(p - 5.0)
            + 0.50 * _clip01((p - 12.0) / 2.0))


def trapezoidal_mean_diameter_mm(diameter_mm, pitch_mm):
    """Pitch (mean) diameter ``d_2 = d − P/2`` (ISO 2904), mm."""
    return diameter_mm - 0.5 * pitch_mm


def trapezoidal_minor_diameter_mm(diameter_mm, pitch_mm):
    """Screw minor (root) diameter ``d_3 = d − 2 h_3``, ``h_3 = P/2 + a_c`` (ISO 2904), mm."""
    return diameter_mm - pitch_mm - 2.0 * crest_clearance_mm(pitch_mm)


def ball_minor_diameter_mm(diameter_mm, ball_diameter_mm):
    """Root diameter of a ball screw of ball-circle diameter ``d_0``: ``d_0 − D_w``
    (the groove depth is about half the ball; catalogues give it within a few %), mm."""
    return diameter_mm - ball_diameter_mm


def lead_mm(pitch_mm, starts):
    """Lead ``l = n·P``: axial travel per screw turn, mm."""
    return starts * pitch_mm


def lead_angle(lead_mm_, mean_diameter_mm):
    """Lead angle ``λ = atan(l / (π d_m))``, rad."""
    return ca.atan(lead_mm_ / (math.pi * mean_diameter_mm))


def friction_angle(mu, half_angle_deg, lead_angle_rad):
    """Virtual friction angle ``φ' = atan(μ / cos α_n)``, ``tan α_n = tan α cos λ``
    (``α`` the thread half-angle: 15° trapezoidal, 0° square or ball), rad."""
    tan_an = math.tan(math.radians(half_angle_deg)) * ca.cos(lead_angle_rad)
    cos_an = 1.0 / ca.sqrt(1.0 + tan_an ** 2)
    return ca.atan(mu / cos_an)


def efficiency_raise(lam, phi):
    """Efficiency driving the load (raising): ``tan λ / tan(λ + φ')``."""
    return ca.tan(lam) / ca.tan(lam + phi)


def efficiency_lower(lam, phi):
    """Efficiency of the load driving the screw (back-drive): ``tan(λ − φ')/tan λ``;
    ≤ 0 when self-locking (the load alone cannot turn it)."""
    return ca.tan(lam - phi) / ca.tan(lam)


def torque_raise_N_m(load_N, mean_diameter_mm, lam, phi):
    """Screw torque that raises the axial load: ``F d_m/2 · tan(λ + φ')`` (= F l/(2π η)),
    N·m (collar friction not included)."""
    return load_N * 0.5e-3 * mean_diameter_mm * ca.tan(lam + phi)


def torque_lower_N_m(load_N, mean_diameter_mm, lam, phi):
    """Screw torque that lowers the load: ``F d_m/2 · tan(φ' − λ)``, N·m: positive (it
    must be driven down, self-locking) or negative (the load back-drives it)."""
    return load_N * 0.5e-3 * mean_diameter_mm * ca.tan(phi - lam)


def collar_torque_N_m(load_N, collar_mu, collar_diameter_mm):
    """Thrust collar (or bearing) friction ``F μ_c d_c / 2``, N·m."""
    return load_N * collar_mu * 0.5e-3 * collar_diameter_mm


def thread_force_balance(load_N, mean_diameter_mm, lead_mm_, half_angle_deg, mu):
    """Raising and lowering torques (N·m) from the force balance of the nut on one thread
    element (the derivation, solved as a linear system, rather than its closed form):
    unknowns the thread normal force N and the torque T; the normal has direction
    ``(cos α_n cos λ, cos α_n sin λ)`` in (axial, tangential), friction ``μ N`` opposes
    the sliding along the helix. Used to verify the closed forms above."""
    lam = ca.atan(lead_mm_ / (math.pi * mean_diameter_mm))
    an = ca.atan(math.tan(math.radians(half_angle_deg)) * ca.cos(lam))
    r = 0.5e-3 * mean_diameter_mm
    out = []
    for sense in (1.0, -1.0):          # raising: friction down the helix; lowering: up
        # axial:      N cos α_n cos λ − s μ N sin λ            = F
        # tangential: N cos α_n sin λ + s μ N cos λ − T / r    = 0
        a = ca.vertcat(ca.horzcat(ca.cos(an) * ca.cos(lam) - sense * mu * ca.sin(lam), 0),
                       ca.horzcat(ca.cos(an) * ca.sin(lam) + sense * mu * ca.cos(lam),
                                  -1.0 / r))
        sol = ca.solve(a, ca.vertcat(load_N, 0))
        out.append(sense * sol[1])
    return out[0], out[1]


def thread_drive_torque_N_m(load_N, mean_diameter_mm, lead_mm_, half_angle_deg, mu,
                            direction=1.0):
    """Torque that drives the nut against an axial load ``F`` in the direction of motion
    (``+1`` raising the load, ``−1`` lowering it), from the force balance of the nut on
    one thread element eliminated by hand (no friction angle): the thread normal force
    ``N`` has the direction ``(cos α_n cos λ, cos α_n sin λ)`` (axial, tangential) and
    the friction ``μ N`` opposes the sliding along the helix, so

        axial:      N (cos α_n cos λ − d μ sin λ) = F
        tangential: T / r = N (cos α_n sin λ + d μ cos λ) · d

    (``d`` the direction). Negative while lowering a screw that is not self-locking:
    the load back-drives it. Ball screws: ``α = 0`` and ``μ`` the rolling friction.
    The lift simulation's screw model; floats or CasADi symbols."""
    lam = ca.atan(lead_mm_ / (math.pi * mean_diameter_mm))
    tan_a = ca.tan(half_angle_deg * (math.pi / 180.0))
    cos_an = 1.0 / ca.sqrt(1.0 + (tan_a * ca.cos(lam)) ** 2)
    normal = load_N / (cos_an * ca.cos(lam) - direction * mu * ca.sin(lam))
    return direction * 0.5e-3 * mean_diameter_mm * normal * (
        cos_an * ca.sin(lam) + direction * mu * ca.cos(lam))
