"""Constant-speed ramp steer as a sequence of nonlinear steady states (ISO 4138 style):
the independent check of the condensed handling quantities (:mod:`.handling`).

At each lateral acceleration a_y (a circle of radius R = U²/a_y, yaw rate r = U/R)
the unknowns are the front steer δ, the body sideslip β and the four tyres' lateral
forces; the equations are each tyre's Magic Formula force at its own slip angle, load
and camber, and the body's lateral and yaw balance. What a wheel sees comes from
outside, per a_y: its vertical load, its road-wheel angle and its camber to the ground
(the roll ramp on both axles' re-solved kinematics and the kinematics at that roll,
:mod:`.roll_ramp`), and its compliance under its own lateral force and aligning moment
(linear, the nonlinear K&C rig's central difference). Nothing of the bicycle model's
axle stiffnesses, roll gradient or roll-steer coefficients enters.

The tyres: :mod:`.tyre_lateral` (the time-domain model's law). Simplifications: the
longitudinal balance (the drive force at constant speed) is not solved, the steering is
parallel (both front wheels at δ plus their own angles), the aligning moment −t_p·F_y.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .handling import DEG
from .springs import G
from .tyre_lateral import lateral_force_N


RESIDUAL_KN = 1e-9         # largest force / moment residual of a steady state (kN, kN m)


@dataclass(frozen=True)
class SteadyTyre:
    cornering_stiffness_N_per_deg: float      # at design_load_N
    design_load_N: float
    load_sensitivity_per_kN: float = 0.0
    camber_stiffness_N_per_deg: float = 0.0
    pneumatic_trail_mm: float = 0.0
    peak_mu: float = 1.0
    shape_factor: float = 1.3

    def force_N(self, slip_rad, load_N, camber_deg, side):
        """Lateral force (+ left) of a tyre on the side ``side`` (+1 left, -1 right) at
        camber ``camber_deg`` (+ top outward): :func:`.tyre_lateral.lateral_force_N`."""
        return lateral_force_N(
            slip_rad, side * camber_deg * DEG, load_N,
            c0_N_per_deg=self.cornering_stiffness_N_per_deg, design_load_N=self.design_load_N,
            sensitivity_per_kN=self.load_sensitivity_per_kN,
            camber_stiffness_N_per_deg=self.camber_stiffness_N_per_deg, peak_mu=self.peak_mu,
            shape_factor=self.shape_factor)


@dataclass(frozen=True)
class SteadyWheel:
    axle: str                                  # "front" | "rear"
    side: float                                # +1 left, -1 right
    x_m: float                                 # ahead of the CG
    y_m: float                                 # left of the centre plane
    tyre: SteadyTyre
    compliance: dict                           # the corner's kc.* (left-corner signs)
    load_N: np.ndarray                         # over the ramp's a_y
    angle_rad: np.ndarray                      # road-wheel angle, + left (kinematics)
    camber_deg: np.ndarray                     # to the ground, + top outward


@dataclass
class RampSteerResult:
    ay_g: np.ndarray
    speed_m_per_s: float
    wheelbase_m: float
    steer_rad: np.ndarray                      # front road-wheel steer input δ
    sideslip_rad: np.ndarray                   # + velocity left of the heading
    forces_N: np.ndarray                       # (n, 4)

    def _odd_fit(self, values, fit_g):
        """Linear coefficient of values ~ k1·a + k3·a³ + k5·a⁵ over the a_y in
        ``fit_g`` (a steady state of a symmetric car is odd in a_y): the gradient at
        a_y → 0 without the curvature's bias a straight line would carry."""
        a = self.ay_g
        keep = (a >= fit_g[0] - 1e-12) & (a <= fit_g[1] + 1e-12)
        A = np.column_stack([a[keep], a[keep] ** 3, a[keep] ** 5])
        return float(np.linalg.lstsq(A, values[keep], rcond=None)[0][0])

    def understeer_rad_per_g(self, fit_g=(0.05, 0.4)):
        ackermann = self.wheelbase_m * self.ay_g * G / self.speed_m_per_s ** 2   # L/R
        return self._odd_fit(self.steer_rad - ackermann, fit_g)

    def secant_understeer_rad_per_g(self, fit_g=(0.05, 0.4)):
        """The straight line's slope through the origin over the range (ISO 4138's)."""
        a = self.ay_g
        keep = (a >= fit_g[0] - 1e-12) & (a <= fit_g[1] + 1e-12)
        y = self.steer_rad - self.wheelbase_m * a * G / self.speed_m_per_s ** 2
        return float(np.dot(a[keep], y[keep]) / np.dot(a[keep], a[keep]))

    def sideslip_rad_per_g(self, fit_g=(0.05, 0.4)):
        return self._odd_fit(self.sideslip_rad, fit_g)

    def yaw_rate_gain_per_s(self, fit_g=(0.05, 0.4)):
        """r/δ at a_y → 0: r = U/R = a_y·g/U against the steer's gradient."""
        return G / self.speed_m_per_s / self._odd_fit(self.steer_rad, fit_g)


def _jacobian(f, u, h=1e-7):
    """Central differences at a fixed step (MINPACK's steps scale with |u|, which the
    near-zero state of a straight run makes useless)."""
    return np.column_stack([(f(u + h * e) - f(u - h * e)) / (2 * h) for e in np.eye(u.size)])


def ramp_steer(wheels: list[SteadyWheel], mass_kg, speed_m_per_s, wheelbase_m, ay_g):
    """The steady states at ``ay_g`` (ascending, the wheels' arrays on the same grid)."""
    ay_g = np.asarray(ay_g, float)
    U = speed_m_per_s
    x = np.array([w.x_m for w in wheels])
    y = np.array([w.y_m for w in wheels])
    front = np.array([w.axle == "front" for w in wheels], float)
    out_d, out_b, out_f = [], [], []
    guess = np.zeros(6)
    for k, a in enumerate(ay_g):
        r = a * G / U

        def residual(u):
            delta, beta, F = u[0], u[1], u[2:] * 1000
            res = []
            for i, w in enumerate(wheels):
                c, tp = w.compliance, w.tyre.pneumatic_trail_mm
                m_z = -tp / 1000 * F[i] / 1000                    # kN m, + about z
                rig_f, rig_m = -w.side * F[i] / 1000, w.side * m_z  # left-corner signs
                toe = c["lateral_toe_deg_per_kN"] * rig_f + c["aligning_toe_deg_per_kN_m"] * rig_m
                cam = c["lateral_camber_deg_per_kN"] * rig_f \
                    + c["aligning_camber_deg_per_kN_m"] * rig_m
                steer = front[i] * delta + w.angle_rad[k] - w.side * toe * DEG
                vx, vy = U * np.cos(beta) - y[i] * r, U * np.sin(beta) + x[i] * r
                slip = steer - np.arctan2(vy, vx)
                res.append((F[i] - w.tyre.force_N(slip, w.load_N[k], w.camber_deg[k] + cam,
                                                  w.side)) / 1000)
            steer_all = front * delta + np.array([w.angle_rad[k] for w in wheels])
            fy = F * np.cos(steer_all)
            res.append((fy.sum() - mass_kg * a * G * np.cos(beta)) / 1000)
            aligning = -np.array([w.tyre.pneumatic_trail_mm for w in wheels]) / 1000 * F
            res.append((np.dot(x, fy) + np.dot(y, F * np.sin(steer_all)) + aligning.sum())
                       / 1000)
            return np.array(res)

        # one Newton step first: MINPACK's first trust region scales with |x0|, which the
        # straight run's round-off would make vanishingly small
        guess = guess - np.linalg.solve(_jacobian(residual, guess), residual(guess))
        from scipy.optimize import root     # on first use (~1 s to import)

        sol = root(residual, guess, method="hybr", tol=1e-12,
                   jac=lambda u: _jacobian(residual, u))
        # hybr's step test can stop at the round-off of a converged state: judge by the
        # residual (kN)
        if np.max(np.abs(residual(sol.x))) > RESIDUAL_KN:
            raise RuntimeError(f"ramp steer: no steady state at {a:g} g ({sol.message})")
        guess = sol.x
        out_d.append(sol.x[0])
        out_b.append(sol.x[1])
        out_f.append(sol.x[2:] * 1000)
    return RampSteerResult(ay_g, U, wheelbase_m, np.array(out_d), np.array(out_b),
                           np.array(out_f))
