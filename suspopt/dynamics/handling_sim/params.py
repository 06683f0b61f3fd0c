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
from ..roll import AxleRoll
from ..springs import G

DEG = math.pi / 180


@dataclass(frozen=True)
class AxleHandling:
    """One axle's data for the handling model (both wheels alike, mirrored).

    Tyres (:mod:`suspopt.dynamics.tyre_lateral`): ``cornering_stiffness_N_per_rad`` of
    one tyre at ``design_load_N`` (None: the axle's static load in the simulated state);
    ``load_sensitivity_per_kN`` λ; ``peak_mu``, ``shape_factor`` the Magic Formula's
    D = μ·F_z and C; ``relaxation_length_m`` σ (the slip lags with σ/U);
    ``camber_stiffness_N_per_rad`` (thrust per rad of inclination towards +y);
    ``pneumatic_trail_m`` (aligning moment −t_p·F_y of each tyre on the body).
    Roll: ``track_m``; ``roll_stiffness_N_m_per_rad`` the suspension's (springs, bar,
    HIS: body to axle) and ``roll_damping_N_m_s_per_rad``; ``tyre_roll_stiffness_N_m_per_rad``
    (the two tyres' vertical rates, k_t·t²/2; None: rigid tyres), in series: the tyres
    carry the axle's whole transfer, the suspension its elastic part;
    ``roll_centre_height_m``; ``unsprung_mass_kg`` (two corners) at
    ``unsprung_cg_height_m``; the contact point's rise in the body frame per wheel
    travel, ``contact_rise`` (dz_cp/dz) and ``contact_rise_curvature_per_m``
    (d²z_cp/dz²): with the camber gain (the camber curve's slope at the design position)
    the terms of :class:`suspopt.dynamics.roll.AxleRoll`, whose statics the roll follows.
    The corner (the left one; the right is its mirror), over its wheel travel z (m, +
    bump; z = ∓φ_s·t/2 left/right, φ_s the suspension's roll): ``steer_over_travel``
    its road-wheel angle (rad, + left) and ``camber_over_travel`` its camber (rad, + top
    outward, to the body), each
    a lookup ``((z_1, z_2, ...), (value_1, ...))`` (z increasing, at most
    :data:`N_LOOKUP` points, linear between and beyond) or a coefficient per m of travel.
    Compliance under the wheel's own lateral force F (N, + left) and its aligning
    moment: ``steer_over_force`` (the left wheel's steer, rad, + left) and
    ``inclination_over_force`` (its inclination towards +y, rad), lookups over F
    (increasing) or coefficients per N. :meth:`from_practical_units` takes the study's units and
    the roll steer and roll camber per degree of body roll instead of the travel curves.
    """

    cornering_stiffness_N_per_rad: float
    peak_mu: float
    shape_factor: float
    relaxation_length_m: float
    track_m: float
    roll_stiffness_N_m_per_rad: float
    roll_centre_height_m: float
    load_sensitivity_per_kN: float = 0.0
    camber_stiffness_N_per_rad: float = 0.0
    pneumatic_trail_m: float = 0.0
    roll_damping_N_m_s_per_rad: float = 0.0
    unsprung_mass_kg: float = 0.0
    unsprung_cg_height_m: float = 0.0
    tyre_roll_stiffness_N_m_per_rad: float | None = None
    contact_rise: float = 1.0
    contact_rise_curvature_per_m: float = 0.0
    steer_over_travel: float | tuple = 0.0
    camber_over_travel: float | tuple = 0.0
    steer_over_force: float | tuple = 0.0
    inclination_over_force: float | tuple = 0.0
    design_load_N: float | None = None

    @classmethod
    def from_practical_units(cls, *, cornering_stiffness_N_per_deg, peak_mu, shape_factor,
                             relaxation_length_mm, track_mm, roll_stiffness_N_m_per_deg,
                             roll_centre_height_mm, load_sensitivity_per_kN=0.0,
                             camber_stiffness_N_per_deg=0.0, pneumatic_trail_mm=0.0,
                             roll_damping_N_m_s_per_deg=0.0, unsprung_mass_kg=0.0,
                             unsprung_cg_height_mm=0.0, roll_steer_deg_per_deg=0.0,
                             roll_camber_deg_per_deg=0.0,
                             compliance_steer_deg_per_kN=0.0) -> "AxleHandling":
        """The record from the study's units (N/deg, mm, N·m/deg, deg/kN), the tyres
        rigid in roll, the corner from its roll steer ε (axle steer + left per body
        roll) and roll camber κ (inclination towards +y per body roll; a solid axle 0, a
        wheel fixed to the body −1), each a coefficient or a lookup in deg over deg of
        roll: as travel curves, steer_L(z) = ε(φ) and camber_L(z) = κ(φ) + φ at
        z = −φ·t/2."""
        t = track_mm / 1000
        return cls(cornering_stiffness_N_per_deg / DEG, peak_mu, shape_factor,
                   relaxation_length_mm / 1000, t,
                   roll_stiffness_N_m_per_deg / DEG, roll_centre_height_mm / 1000,
                   load_sensitivity_per_kN, camber_stiffness_N_per_deg / DEG,
                   pneumatic_trail_mm / 1000, roll_damping_N_m_s_per_deg / DEG,
                   unsprung_mass_kg, unsprung_cg_height_mm / 1000,
                   steer_over_travel=_roll_to_travel(roll_steer_deg_per_deg, t, 0.0),
                   camber_over_travel=_roll_to_travel(roll_camber_deg_per_deg, t, 1.0),
                   steer_over_force=compliance_steer_deg_per_kN * DEG / 1000)


N_LOOKUP = 13            # points of a lookup in P
TRAVEL_SPAN_M = 0.15     # a coefficient's line is tabulated over ±this (extrapolated beyond)
FORCE_SPAN_N = 5000.0
STEER_SPAN_RAD = 8.0     # a steering ratio's line over ±this steering-wheel angle


def _roll_to_travel(value, track_m, body):
    """A per-roll coefficient or lookup (deg over deg) as the left wheel's curve over
    its travel z = −φ·t/2 (rad over m), ``body`` times the roll added (the body's
    rotation of the wheel's camber)."""
    if isinstance(value, (int, float)):
        return -2 * (value + body) / track_m        # rad/rad of roll -> rad/m of travel
    phi, val = (np.radians(np.asarray(v, float)) for v in value)
    z = -phi * track_m / 2
    return tuple(z[::-1]), tuple((val + body * phi)[::-1])


def lookup_table(value, key: str, span: float) -> tuple[np.ndarray, np.ndarray]:
    """A coefficient or lookup as :data:`N_LOOKUP` points (x, value), the same function
    everywhere: a coefficient c as the line c·x over ±``span``, a shorter lookup
    extended along its last segment (where it is extrapolated anyway)."""
    if isinstance(value, (int, float)):
        x = np.linspace(-span, span, N_LOOKUP)
        return x, value * x
    x, val = (np.asarray(v, float) for v in value)
    if (x.ndim != 1 or x.shape != val.shape or not 2 <= x.size <= N_LOOKUP
            or np.any(np.diff(x) <= 0) or not np.all(np.isfinite(val))):
        raise InputError(f"a lookup needs 2 to {N_LOOKUP} points, increasing", key=key)
    slope = (val[-1] - val[-2]) / (x[-1] - x[-2])
    extra = x[-1] + span * np.arange(1, N_LOOKUP - x.size + 1)
    return np.append(x, extra), np.append(val, val[-1] + slope * (extra - x[-1]))


@dataclass(frozen=True)
class HandlingVehicle:
    """The vehicle: ``mass_kg`` (total), ``front_share`` of the static weight on the
    front axle (so the CG is a = L·(1 − share) behind the front axle), ``wheelbase_m``,
    ``sprung_mass_kg`` at ``sprung_cg_height_m``, ``steering_ratio`` (road-wheel angle
    per steering-wheel angle at the centre, e.g. 1/16), the axles, optionally
    ``steering``: the left front wheel's road-wheel angle (rad, + left) over the
    steering-wheel angle (rad), a lookup as :class:`AxleHandling`'s (the rack and the
    steering linkage; the right wheel is its mirror, so the two differ by the
    Ackermann geometry; None: ``steering_ratio``·δ_sw on both), ``yaw_inertia_kg_m2``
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
    steering: tuple | None = None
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


#: per axle: (name in P, the record's field, its span)
LOOKUPS = (("steer", "steer_over_travel", TRAVEL_SPAN_M),
           ("camber", "camber_over_travel", TRAVEL_SPAN_M),
           ("csteer", "steer_over_force", FORCE_SPAN_N),
           ("cincl", "inclination_over_force", FORCE_SPAN_N))
AXLE_FIELDS = ("C0", "F0", "lam", "mu", "C", "sigma", "t", "Ks", "ft", "rise", "Glink",
               "hrc", "Cg", "tp", "Cphi", "W") + tuple(
    f"{tab}_{xy}{i}" for tab, _, _ in LOOKUPS for xy in "xv" for i in range(N_LOOKUP))
P_NAMES = ("U", "m", "h", "ms", "hs", "a", "b", "Iz", "Ix", "ratio", "Kus") + tuple(
    f"sw_{xy}{i}" for xy in "xv" for i in range(N_LOOKUP)) + tuple(
    f"{k}_{ax}" for ax in "fr" for k in AXLE_FIELDS)


def _put(vals, prefix, table):
    x, v = table
    vals.update({f"{prefix}_x{i}": x[i] for i in range(N_LOOKUP)})
    vals.update({f"{prefix}_v{i}": v[i] for i in range(N_LOOKUP)})


def camber_gain_rad_per_m(axle: AxleHandling) -> float:
    """The camber curve's slope at the design position (its lookup's, piecewise
    linear: the mean of the segments on either side of z = 0)."""
    z, v = lookup_table(axle.camber_over_travel, "camber_over_travel", TRAVEL_SPAN_M)
    h = 1e-6
    return float((np.interp(h, z, v) - np.interp(-h, z, v)) / (2 * h))


def axle_roll(axle: AxleHandling, sprung_mass_kg: float) -> AxleRoll:
    """The axle's terms of the roll statics (:class:`~suspopt.dynamics.roll.AxleRoll`):
    ``sprung_mass_kg`` its share of the sprung mass."""
    kt = axle.tyre_roll_stiffness_N_m_per_rad
    return AxleRoll(axle.roll_stiffness_N_m_per_rad * DEG, math.inf if kt is None else kt * DEG,
                    sprung_mass_kg, axle.unsprung_mass_kg / 2, axle.track_m * 1000,
                    axle.roll_centre_height_m * 1000, axle.unsprung_cg_height_m * 1000,
                    camber_gain_rad_per_m(axle) / 1000 / DEG, axle.contact_rise,
                    axle.contact_rise_curvature_per_m / 1000)


def params_vector(v: HandlingVehicle, speed_m_s: float) -> np.ndarray:
    """P (:data:`P_NAMES`) for the equations at the constant speed U."""
    v.check()
    h = (v.sprung_mass_kg * v.sprung_cg_height_m + v.front.unsprung_mass_kg
         * v.front.unsprung_cg_height_m + v.rear.unsprung_mass_kg
         * v.rear.unsprung_cg_height_m) / v.mass_kg
    vals = dict(U=speed_m_s, m=v.mass_kg, h=h, ms=v.sprung_mass_kg, hs=v.sprung_cg_height_m,
                a=v.a, b=v.b, Iz=v.yaw_inertia, Ix=v.roll_inertia, ratio=v.steering_ratio,
                Kus=v.linear_understeer_rad_per_m_s2())
    _put(vals, "sw", lookup_table(v.steering_ratio if v.steering is None else v.steering,
                                  "steering", STEER_SPAN_RAD))
    for ax, axle in (("f", v.front), ("r", v.rear)):
        name = "front" if ax == "f" else "rear"
        w = v.axle_weight_N(name)
        roll = axle_roll(axle, w / G - axle.unsprung_mass_kg)
        x = dict(C0=axle.cornering_stiffness_N_per_rad,
                 F0=w / 2 if axle.design_load_N is None else axle.design_load_N,
                 lam=axle.load_sensitivity_per_kN, mu=axle.peak_mu, C=axle.shape_factor,
                 sigma=axle.relaxation_length_m, t=axle.track_m,
                 Ks=roll.stiffness_N_m_per_rad, ft=1 / roll.tyre_N_m_per_rad,
                 rise=roll.contact_rise, Glink=roll.linkage_kg_m,
                 hrc=axle.roll_centre_height_m, Cg=axle.camber_stiffness_N_per_rad,
                 tp=axle.pneumatic_trail_m, Cphi=axle.roll_damping_N_m_s_per_rad,
                 W=w)
        for tab, fld, span in LOOKUPS:
            _put(x, tab, lookup_table(getattr(axle, fld), f"{name}.{fld}", span))
        vals.update({f"{k}_{ax}": val for k, val in x.items()})
    return np.array([vals[k] for k in P_NAMES], float)
