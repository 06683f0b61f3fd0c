"""The vehicle record: masses per axle and corner, CG, inertias, per-axle rates, the
driver's place; the one record every vehicle-level model reads (the full-car ride
model, the straight-line stop).

Units: **SI** (kg, m, N/m, N·s/m, N·m/rad), as the models' equations are written.
Study files and hardpoint files use mm, N/mm and N·m/deg: :meth:`AxleData.from_study_units`
and :meth:`Vehicle.from_study_units` convert by the field's name (``track_mm`` ->
``track_m``), the one place the two conventions meet. Fields may be CasADi symbols
where a model takes them so (the ride model in the NLP); NaN: not known.

The load-state relations in study units (corner masses from a mass and a front share,
the empirical inertias of seed 001 Eqs. 24-26) are functions here too, used by the
condensed quantities in study units and by the record's properties alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..axles import AxleName
from .springs import series_rate


def axle_mass_kg(mass_kg, front_fraction, axle: str):
    """Static mass on an axle (both corners, unsprung included), kg."""
    return mass_kg * (front_fraction if axle == AxleName.FRONT else 1 - front_fraction)


def sprung_corner_mass_kg(mass_kg, front_fraction, axle: str, unsprung_corner_kg):
    """Sprung mass over one corner: axle static mass / 2 - unsprung corner mass (docs/conventions.md)."""
    return axle_mass_kg(mass_kg, front_fraction, axle) / 2 - unsprung_corner_kg


def cg_from_front_mm(wheelbase_mm, front_fraction):
    """Longitudinal CG station behind the front axle, a = L·(1 - front share), mm."""
    return wheelbase_mm * (1 - front_fraction)


def roll_inertia_kg_m2(mass_kg, roof_height_mm, cg_height_mm, track_mm):
    """Seed 001 Eq. 24: I_xx = 0.1274·M·(h_roof + h_g)·t (metres)."""
    return 0.1274 * mass_kg * (roof_height_mm + cg_height_mm) / 1000 * track_mm / 1000


def pitch_inertia_kg_m2(mass_kg, wheelbase_mm, length_mm):
    """Seed 001 Eq. 25: I_yy = 0.1425·M·l·L (metres)."""
    return 0.1425 * mass_kg * wheelbase_mm / 1000 * length_mm / 1000


def yaw_inertia_kg_m2(mass_kg, wheelbase_mm, length_mm):
    """Seed 001 Eq. 26: I_zz = 0.1478·M·l·L (metres)."""
    return 0.1478 * mass_kg * wheelbase_mm / 1000 * length_mm / 1000


def anti_slopes(anti_dive_pct, anti_lift_pct, share, cg_height, wheelbase):
    """tan θ of the front and rear side-view force lines from the anti-dive and
    (rear, braking) anti-lift percentages, which count them against the load transfer
    of each axle's braking share: AD = 100·β·(L/h)·tan θ1 (docs/conventions.md, anti-features).
    ``cg_height`` and ``wheelbase`` in one length unit."""
    return (anti_dive_pct / 100 * cg_height / (wheelbase * max(share, 1e-6)),
            anti_lift_pct / 100 * cg_height / (wheelbase * max(1 - share, 1e-6)))


# study unit suffix -> (SI suffix, conversion); the longer suffixes first
_TO_SI = (("_N_m_per_deg", "_N_m_per_rad", lambda v: v * (180 / math.pi)),
          ("_N_per_mm", "_N_per_m", lambda v: 1000 * v),
          ("_mm", "_m", lambda v: v / 1000))


def _si(values: dict) -> dict:
    """Study-unit fields (``track_mm``, ``wheel_rate_N_per_mm``, ``bar_N_m_per_deg``)
    renamed and converted to the record's SI fields; the rest as given."""
    out = {}
    for key, value in values.items():
        for suffix, si, convert in _TO_SI:
            if key.endswith(suffix):
                key, value = key[:-len(suffix)] + si, convert(value)
                break
        out[key] = value
    return out


@dataclass(frozen=True)
class Seat:
    """Driver seat (seed 003's 8th DOF of the ride model): seat + driver mass on a
    spring and damper to the body point (x_m forward of the CG, y_m left of the centre
    plane) below it."""
    mass_kg: float
    stiffness_N_per_m: float
    damping_N_s_per_m: float
    x_m: float
    y_m: float


@dataclass(frozen=True)
class AxleData:
    """One axle, per corner where it says. Rates and damping **at the wheel** (the
    wheel rate includes the spring through its motion ratio; damping = damper rate·MR²);
    ``bar_N_m_per_rad`` the roll stiffness of the axle's bar (and HIS); ``anti_slope``
    tan θ of the side-view force line in braking (front: anti-dive, rear: anti-lift)."""

    track_m: float = math.nan
    unsprung_mass_kg: float = math.nan     # per corner
    wheel_rate_N_per_m: float = math.nan   # per corner
    tyre_rate_N_per_m: float = math.nan    # per corner
    damping_N_s_per_m: float = 0.0         # per corner
    tyre_damping_N_s_per_m: float = 0.0    # per corner
    bar_N_m_per_rad: float = 0.0           # whole axle
    rc_height_m: float = 0.0
    loaded_radius_m: float = 0.3           # the unsprung CG height
    anti_slope: float = 0.0

    @classmethod
    def from_study_units(cls, **values) -> "AxleData":
        """From fields in study units (``track_mm``, ``wheel_rate_N_per_mm``,
        ``bar_N_m_per_deg``, ...; SI names pass as they are)."""
        return cls(**_si(values))

    @property
    def ride_rate_N_per_m(self) -> float:
        """Wheel and tyre in series per corner (numbers); the wheel rate alone when the
        tyre's is not known (a ride rate measured as a whole)."""
        k, kt = self.wheel_rate_N_per_m, self.tyre_rate_N_per_m
        return float(series_rate(k, kt)) if math.isfinite(kt) else k


@dataclass(frozen=True)
class Vehicle:
    """A vehicle at one load state. ``mass_kg`` the whole vehicle (unsprung included),
    ``front_fraction`` the static share of its weight on the front axle; inertias of
    the whole vehicle (None: not given). ``seat`` (with the driver on it) and the
    driver's place ``driver_x_m``/``driver_y_m`` (from the CG; where comfort is judged
    without a seat); ``wheel_radius_m``, ``wheel_inertia_kg_m2`` (wheel + brake per
    wheel: seed 000's ABS example uses 1 kg m²) and ``drag_area_m2`` for a stop."""

    mass_kg: float
    front_fraction: float
    cg_height_m: float
    wheelbase_m: float
    front: AxleData = field(default_factory=AxleData)
    rear: AxleData = field(default_factory=AxleData)
    roll_inertia_kg_m2: float | None = None
    pitch_inertia_kg_m2: float | None = None
    yaw_inertia_kg_m2: float | None = None
    seat: Seat | None = None
    driver_x_m: float = 0.0
    driver_y_m: float = 0.0
    wheel_radius_m: float = 0.3
    wheel_inertia_kg_m2: float = 1.0
    drag_area_m2: float = 0.0

    @classmethod
    def from_study_units(cls, **values) -> "Vehicle":
        """From fields in study units (``cg_height_mm``, ``wheelbase_mm``, ...)."""
        return cls(**_si(values))

    def axle(self, name: str) -> AxleData:
        return self.front if name == AxleName.FRONT else self.rear

    def sprung_corner_mass_kg(self, axle: str):
        return sprung_corner_mass_kg(self.mass_kg, self.front_fraction, axle,
                                     self.axle(axle).unsprung_mass_kg)

    @property
    def sprung_mass_kg(self):
        return self.mass_kg - 2 * (self.front.unsprung_mass_kg + self.rear.unsprung_mass_kg)

    @property
    def body(self):
        """(mass, a, b) of the ride model's body: the sprung mass less the seat's, and
        the sprung mass's CG from the front and rear axles (the whole vehicle's CG
        moved by the unsprung corners), from the sprung axle loads."""
        ms_f = 2 * self.sprung_corner_mass_kg(AxleName.FRONT)
        ms_r = 2 * self.sprung_corner_mass_kg(AxleName.REAR)
        L = self.wheelbase_m
        mass = ms_f + ms_r - (0.0 if self.seat is None else self.seat.mass_kg)
        return mass, L * ms_r / (ms_f + ms_r), L * ms_f / (ms_f + ms_r)
