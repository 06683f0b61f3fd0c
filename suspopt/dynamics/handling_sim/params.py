"""The handling model's vehicle record (SI units) and its parameter vector.

Built from plain numbers (no study-file plumbing). Per-axle corner coefficients (roll
steer, roll camber, compliance steer) are the caller's, e.g. from the kinematics and
K&C quantities; zero means a rigid, kinematically neutral corner.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...errors import InputError
from ..springs import G

DEG = math.pi / 180


@dataclass(frozen=True)
class AxleHandling:
    """One axle's data for the handling model (both wheels alike, mirrored).

    ``cornering_stiffness_N_per_rad``: one tyre, at its static load F_z0.
    ``load_sensitivity``: λ in C_α(F_z) = C_α0·(1 + λ·(F_z/F_z0 − 1)) (0: the
    stiffness does not change with load; 1: proportional to load), floored at 0.
    ``peak_mu``: the Magic Formula's D = μ·F_z; ``shape_factor`` its C.
    ``relaxation_length_m``: σ, the slip angle lags with the time constant σ/U.
    ``camber_stiffness_N_per_rad``: thrust per rad of the wheel's inclination towards +y
    (vehicle frame, positive = top leaning left), one tyre.
    ``pneumatic_trail_m``: the aligning moment M_z = −t_p·F_y of each tyre on the body.
    ``track_m``; ``roll_stiffness_N_m_per_rad`` and ``roll_damping_N_m_s_per_rad``
    (the axle's, to the ground); ``roll_centre_height_m``; ``unsprung_mass_kg`` (the
    axle's two corners) at ``unsprung_cg_height_m``.
    ``roll_steer``: the mean road-wheel steer (positive left) per rad of body roll
    (positive left side up), dδ/dφ; ``roll_camber``: the wheels' inclination towards
    +y per rad of body roll, dγ/dφ (a solid axle 0, a wheel fixed to the body −1).
    Either may instead be a lookup ``((φ_1, φ_2, ...), (value_1, value_2, ...))``
    (rad, φ increasing, at most :data:`N_LOOKUP` points, 0 at φ = 0) of the steer or
    inclination over the roll, linear between its points and beyond its ends.
    ``compliance_steer_rad_per_N``: a wheel's steer (positive left) per N of its own
    lateral force (positive left). :meth:`from_practical_units` takes deg and deg/kN.
    """

    cornering_stiffness_N_per_rad: float
    peak_mu: float
    shape_factor: float
    relaxation_length_m: float
    track_m: float
    roll_stiffness_N_m_per_rad: float
    roll_centre_height_m: float
    load_sensitivity: float = 0.0
    camber_stiffness_N_per_rad: float = 0.0
    pneumatic_trail_m: float = 0.0
    roll_damping_N_m_s_per_rad: float = 0.0
    unsprung_mass_kg: float = 0.0
    unsprung_cg_height_m: float = 0.0
    roll_steer: float | tuple = 0.0
    roll_camber: float | tuple = 0.0
    compliance_steer_rad_per_N: float = 0.0

    @classmethod
    def from_practical_units(cls, *, cornering_stiffness_N_per_deg, peak_mu, shape_factor,
                             relaxation_length_mm, track_mm, roll_stiffness_N_m_per_deg,
                             roll_centre_height_mm, load_sensitivity=0.0,
                             camber_stiffness_N_per_deg=0.0, pneumatic_trail_mm=0.0,
                             roll_damping_N_m_s_per_deg=0.0, unsprung_mass_kg=0.0,
                             unsprung_cg_height_mm=0.0, roll_steer_deg_per_deg=0.0,
                             roll_camber_deg_per_deg=0.0,
                             compliance_steer_deg_per_kN=0.0) -> "AxleHandling":
        """The record from the study's units (N/deg, mm, N·m/deg, deg/kN; a roll
        steer or roll camber lookup in deg over deg)."""
        return cls(cornering_stiffness_N_per_deg / DEG, peak_mu, shape_factor,
                   relaxation_length_mm / 1000, track_mm / 1000,
                   roll_stiffness_N_m_per_deg / DEG, roll_centre_height_mm / 1000,
                   load_sensitivity, camber_stiffness_N_per_deg / DEG,
                   pneumatic_trail_mm / 1000, roll_damping_N_m_s_per_deg / DEG,
                   unsprung_mass_kg, unsprung_cg_height_mm / 1000,
                   _lookup_to_rad(roll_steer_deg_per_deg),
                   _lookup_to_rad(roll_camber_deg_per_deg),
                   compliance_steer_deg_per_kN * DEG / 1000)


N_LOOKUP = 9             # points of a roll steer / roll camber lookup in P


def _lookup_to_rad(value):
    if isinstance(value, (int, float)):
        return value                       # deg/deg = rad/rad
    phi, val = value
    return (tuple(x * DEG for x in phi), tuple(x * DEG for x in val))


def lookup_table(value, key: str) -> tuple[np.ndarray, np.ndarray]:
    """A coefficient or lookup as :data:`N_LOOKUP` points (φ, value), the same function
    everywhere: a coefficient c as the line c·φ, a shorter lookup extended along its last
    segment (where it is extrapolated anyway)."""
    if isinstance(value, (int, float)):
        phi = np.linspace(-0.2, 0.2, N_LOOKUP)
        return phi, value * phi
    phi, val = (np.asarray(v, float) for v in value)
    if (phi.ndim != 1 or phi.shape != val.shape or not 2 <= phi.size <= N_LOOKUP
            or np.any(np.diff(phi) <= 0) or not np.all(np.isfinite(val))):
        raise InputError(f"a lookup needs 2 to {N_LOOKUP} points, roll increasing", key=key)
    slope = (val[-1] - val[-2]) / (phi[-1] - phi[-2])
    extra = phi[-1] + 0.1 * np.arange(1, N_LOOKUP - phi.size + 1)
    return np.append(phi, extra), np.append(val, val[-1] + slope * (extra - phi[-1]))


@dataclass(frozen=True)
class HandlingVehicle:
    """The vehicle: ``mass_kg`` (total), ``front_share`` of the static weight on the
    front axle (so the CG is a = L·(1 − share) behind the front axle), ``wheelbase_m``,
    ``sprung_mass_kg`` at ``sprung_cg_height_m``, ``steering_ratio`` (road-wheel angle
    per steering-wheel angle, e.g. 1/16), the axles, and optionally ``yaw_inertia_kg_m2``
    (default m·a·b: a dynamic index k_z²/(a·b) of 1, the usual passenger-car value) and
    ``roll_inertia_kg_m2`` of the sprung mass about its own CG (default
    m_s·(0.39·mean track)²: seed 001's 160 kg·m² for 625 kg on a 1.3 m track). The
    product of inertia I_xz is neglected."""

    mass_kg: float
    front_share: float
    wheelbase_m: float
    sprung_mass_kg: float
    sprung_cg_height_m: float
    steering_ratio: float
    front: AxleHandling
    rear: AxleHandling
    yaw_inertia_kg_m2: float | None = None
    roll_inertia_kg_m2: float | None = None
    name: str = field(default="vehicle", compare=False)

    @property
    def a(self) -> float:
        """CG behind the front axle (m)."""
        return self.wheelbase_m * (1 - self.front_share)

    @property
    def b(self) -> float:
        """CG ahead of the rear axle (m)."""
        return self.wheelbase_m * self.front_share

    @property
    def yaw_inertia(self) -> float:
        if self.yaw_inertia_kg_m2 is not None:
            return self.yaw_inertia_kg_m2
        return self.mass_kg * self.a * self.b

    @property
    def roll_inertia(self) -> float:
        if self.roll_inertia_kg_m2 is not None:
            return self.roll_inertia_kg_m2
        t = (self.front.track_m + self.rear.track_m) / 2
        return self.sprung_mass_kg * (0.39 * t) ** 2

    def axle_weight_N(self, axle: str) -> float:
        share = self.front_share if axle == "front" else 1 - self.front_share
        return self.mass_kg * G * share

    def linear_understeer_rad_per_m_s2(self) -> float:
        """W_f/C_f − W_r/C_r per (m/s²) of lateral acceleration, C the axles' two tyres:
        the driver's feed-forward estimate of the car (tyres only)."""
        cf = 2 * self.front.cornering_stiffness_N_per_rad
        cr = 2 * self.rear.cornering_stiffness_N_per_rad
        return (self.axle_weight_N("front") / cf - self.axle_weight_N("rear") / cr) / G

    def check(self) -> "HandlingVehicle":
        """The record itself, or :class:`InputError` naming the first unusable field."""
        if not 0 < self.front_share < 1:
            raise InputError("must be between 0 and 1", key="front_share")
        for name in ("mass_kg", "wheelbase_m", "sprung_mass_kg", "steering_ratio",
                     "yaw_inertia", "roll_inertia"):
            if not getattr(self, name) > 0:
                raise InputError("must be positive", key=name)
        for axle in ("front", "rear"):
            ax = getattr(self, axle)
            for name in ("cornering_stiffness_N_per_rad", "peak_mu", "shape_factor",
                         "relaxation_length_m", "track_m", "roll_stiffness_N_m_per_rad"):
                if not getattr(ax, name) > 0:
                    raise InputError("must be positive", key=f"{axle}.{name}")
        return self


AXLE_FIELDS = ("C0", "lam", "mu", "C", "sigma", "t", "K", "hrc", "Cg", "tp", "Cphi",
               "mu_kg", "hu", "cs", "W") + tuple(
    f"{tab}{i}" for tab in ("eps_phi", "eps_val", "kap_phi", "kap_val")
    for i in range(N_LOOKUP))
P_NAMES = ("U", "m", "ms", "hs", "a", "b", "Iz", "Ix", "ratio", "Kus") + tuple(
    f"{k}_{ax}" for ax in "fr" for k in AXLE_FIELDS)


def params_vector(v: HandlingVehicle, speed_m_s: float) -> np.ndarray:
    """P (:data:`P_NAMES`) for the equations at the constant speed U."""
    v.check()
    vals = dict(U=speed_m_s, m=v.mass_kg, ms=v.sprung_mass_kg, hs=v.sprung_cg_height_m,
                a=v.a, b=v.b, Iz=v.yaw_inertia, Ix=v.roll_inertia, ratio=v.steering_ratio,
                Kus=v.linear_understeer_rad_per_m_s2())
    for ax, axle in (("f", v.front), ("r", v.rear)):
        x = dict(C0=axle.cornering_stiffness_N_per_rad, lam=axle.load_sensitivity,
                 mu=axle.peak_mu, C=axle.shape_factor, sigma=axle.relaxation_length_m,
                 t=axle.track_m, K=axle.roll_stiffness_N_m_per_rad,
                 hrc=axle.roll_centre_height_m, Cg=axle.camber_stiffness_N_per_rad,
                 tp=axle.pneumatic_trail_m, Cphi=axle.roll_damping_N_m_s_per_rad,
                 mu_kg=axle.unsprung_mass_kg, hu=axle.unsprung_cg_height_m,
                 cs=axle.compliance_steer_rad_per_N,
                 W=v.axle_weight_N("front" if ax == "f" else "rear"))
        name = "front" if ax == "f" else "rear"
        for tab, value, key in (("eps", axle.roll_steer, "roll_steer"),
                                ("kap", axle.roll_camber, "roll_camber")):
            phi, val = lookup_table(value, f"{name}.{key}")
            x.update({f"{tab}_phi{i}": phi[i] for i in range(N_LOOKUP)})
            x.update({f"{tab}_val{i}": val[i] for i in range(N_LOOKUP)})
        vals.update({f"{k}_{ax}": val for k, val in x.items()})
    return np.array([vals[k] for k in P_NAMES], float)
