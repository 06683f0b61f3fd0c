"""Vehicle data: masses per axle and corner, CG station, inertias.

A load state is the whole vehicle's mass, its static front share and its CG height;
with the unsprung corner masses that gives every corner's sprung mass. Inertias follow
van der Jagt's empirical formulas (seed 001, Eqs. 24-26) when they are not given.
Floats or CasADi symbols alike.
"""

from __future__ import annotations

from dataclasses import dataclass


def axle_mass_kg(mass_kg, front_fraction, axle: str):
    """Static mass on an axle (both corners, unsprung included), kg."""
    return mass_kg * (front_fraction if axle == "front" else 1 - front_fraction)


def sprung_corner_mass_kg(mass_kg, front_fraction, axle: str, unsprung_corner_kg):
    """Sprung mass over one corner: axle static mass / 2 - unsprung corner mass (DESIGN.md)."""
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


@dataclass(frozen=True)
class Axle:
    """One axle's data for the vehicle-level models (per corner where it says)."""

    track_mm: float
    unsprung_mass_kg: float          # per corner
    wheel_rate_N_per_mm: float       # per corner
    tyre_rate_N_per_mm: float
    damping_N_s_per_m: float = 0.0   # per corner, at the wheel
    bar_N_m_per_deg: float = 0.0     # roll stiffness of the bar (and HIS), whole axle
    rc_height_mm: float = 0.0
    loaded_radius_mm: float = 300.0  # the unsprung CG height


@dataclass(frozen=True)
class Vehicle:
    """A vehicle at one load state, usable on its own from Python."""

    mass_kg: float                   # whole vehicle, unsprung included
    front_fraction: float            # static share of the weight on the front axle
    cg_height_mm: float
    wheelbase_mm: float
    front: Axle
    rear: Axle
    roll_inertia_kg_m2: float | None = None
    pitch_inertia_kg_m2: float | None = None
    yaw_inertia_kg_m2: float | None = None

    def axle(self, name: str) -> Axle:
        return self.front if name == "front" else self.rear

    @property
    def sprung_mass_kg(self):
        return self.mass_kg - 2 * (self.front.unsprung_mass_kg + self.rear.unsprung_mass_kg)

    def sprung_corner_mass_kg(self, axle: str):
        return sprung_corner_mass_kg(self.mass_kg, self.front_fraction, axle,
                                     self.axle(axle).unsprung_mass_kg)

    @property
    def cg_from_front_mm(self):
        return cg_from_front_mm(self.wheelbase_mm, self.front_fraction)
