"""Steady-state roll and pitch: roll stiffness, anti-roll bar, roll gradient, lateral
load transfer (LLTD), pitch gradients with the anti-features of the kinematics.

Linear, small-angle (``roll_gradient_deg_per_g``, docs/conventions.md): each axle's suspension
roll stiffness (springs + bar + HIS) in series with its tyres' (tyre rate·t²/2), the
tyres' roll of the elastic moment only; floats or CasADi symbols alike. Lengths in mm
at the interface, stiffnesses in N·m/deg at the interface (N·m/rad inside), masses in
kg. Results per g of acceleration.
"""

from __future__ import annotations

import math

from ..axles import AXLES, AxleName
from .springs import G

DEG = math.pi / 180


def wheel_pair_roll_stiffness(wheel_rate_N_per_mm, track_mm):
    """Roll stiffness of an axle's two springs: k_w·t²/2 per rad, returned per deg
    (seed 001 Eq. 14 with K_wheel, as its Table 19 is computed)."""
    return 1000.0 * wheel_rate_N_per_mm * (track_mm / 1000) ** 2 / 2 * DEG


def tyre_roll_stiffness(tyre_rate_N_per_mm, track_mm):
    """Roll stiffness of an axle's two tyres as vertical springs at the contact points:
    k_t·t²/2 per rad, returned per deg (``<axle>.tyre_roll_stiffness``, docs/reference/quantities.md)."""
    return wheel_pair_roll_stiffness(tyre_rate_N_per_mm, track_mm)


def series_roll_stiffness(suspension_N_m_per_deg, tyre_N_m_per_deg):
    """The axle's roll stiffness to the ground: suspension and tyres in series,
    K_a = K_s·K_t / (K_s + K_t) (the same moment through both, their rolls adding)."""
    return suspension_N_m_per_deg * tyre_N_m_per_deg / (suspension_N_m_per_deg
                                                        + tyre_N_m_per_deg)


def bar_torsional_rate(diameter_mm, active_length_mm, shear_modulus_MPa=79300.0):
    """Torsional rate of a solid round bar G·J/L, N·m/rad (J = π d⁴/32)."""
    j = math.pi * diameter_mm ** 4 / 32                        # mm^4
    return shear_modulus_MPa * j / active_length_mm / 1000     # N·mm/rad -> N·m/rad


def bar_roll_stiffness(torsional_rate_N_m_per_rad, lever_mm, installation_ratio, track_mm):
    """An anti-roll bar's roll stiffness at the axle, N·m/deg.

    Body roll φ moves the wheels ±(t/2)·φ, the bar ends ±IR·(t/2)·φ (IR = bar-end
    travel / wheel travel), twisting the bar by IR·t·φ/lever; its torque returns a
    force IR·T/lever at each wheel, a couple over the track: K = k_bar·(IR·t/lever)²."""
    return torsional_rate_N_m_per_rad * (installation_ratio * track_mm / lever_mm) ** 2 * DEG


def roll_axis_height_mm(rc_front_mm, rc_rear_mm, cg_from_front_mm, wheelbase_mm):
    """Height of the roll axis (through both roll centres) at a station a behind the
    front axle."""
    return rc_front_mm + (rc_rear_mm - rc_front_mm) * cg_from_front_mm / wheelbase_mm


def roll_gradient_deg_per_g(sprung_mass_kg, roll_arm_mm, roll_stiffness_N_m_per_deg):
    """φ/a_y = m_s·g·h / (K_φ - m_s·g·h) in deg/g: the lateral inertia force at the CG
    and the overturning moment of the rolled CG, against the total roll stiffness."""
    m_gh = sprung_mass_kg * G * roll_arm_mm / 1000            # N·m (per rad of roll)
    return m_gh / (roll_stiffness_N_m_per_deg / DEG - m_gh) / DEG


class LoadTransfer:
    """Lateral load transfer per axle in a steady turn, N per g.

    Front: [K_af·φ + m_sf·g·z_rf + 2·m_uf·g·r_f] / t_f: the elastic part (through the
    axle's series stiffness K_a of springs, bar and HIS with the tyres, φ the body's
    roll to the ground), the geometric part (the sprung axle load through its roll centre)
    and the unsprung part (wheel masses at their centres). φ per g from
    :func:`roll_gradient_deg_per_g` on the sprung CG height above the roll axis at the
    sprung CG's station (both derived from the load state, the unsprung masses and the
    loaded radii)."""

    def __init__(self, mass_kg, front_fraction, cg_height_mm, wheelbase_mm, axles):
        """``axles``: {"front"|"rear": dict(track_mm, unsprung_mass_kg, roll_stiffness
        (N·m/deg, springs + bar + HIS), rc_height_mm, loaded_radius_mm, and
        tyre_roll_stiffness (N·m/deg; absent: rigid tyres))}."""
        f, r = (axles[a] for a in AXLES)
        mu_f, mu_r = 2 * f["unsprung_mass_kg"], 2 * r["unsprung_mass_kg"]
        self.m_sf = mass_kg * front_fraction - mu_f
        self.m_sr = mass_kg * (1 - front_fraction) - mu_r
        self.m_s = self.m_sf + self.m_sr
        self.a_s = wheelbase_mm * self.m_sr / self.m_s          # sprung CG station, mm
        self.h_s = (mass_kg * cg_height_mm - mu_f * f["loaded_radius_mm"]
                    - mu_r * r["loaded_radius_mm"]) / self.m_s  # sprung CG height, mm
        self.h_ra = roll_axis_height_mm(f["rc_height_mm"], r["rc_height_mm"], self.a_s,
                                        wheelbase_mm)
        self.arm_mm = self.h_s - self.h_ra
        self.k_axle = {a: ax["roll_stiffness"] if ax.get("tyre_roll_stiffness") is None
                       else series_roll_stiffness(ax["roll_stiffness"],
                                                  ax["tyre_roll_stiffness"])
                       for a, ax in axles.items()}               # N·m/deg, to the ground
        k = self.k_axle[AxleName.FRONT] + self.k_axle[AxleName.REAR]
        self.roll_deg_per_g = roll_gradient_deg_per_g(self.m_s, self.arm_mm, k)
        phi = self.roll_deg_per_g                               # deg per g
        self.transfer_N = {}
        for name, ax, m_s_axle, m_u in zip(AXLES, (f, r), (self.m_sf, self.m_sr),
                                           (mu_f, mu_r)):
            moment = self.k_axle[name] * phi + G * (m_s_axle * ax["rc_height_mm"]
                                                      + m_u * ax["loaded_radius_mm"]) / 1000
            self.transfer_N[name] = moment / (ax["track_mm"] / 1000)

    @property
    def lltd_front(self):
        """Front share of the total lateral load transfer (forces)."""
        t = self.transfer_N
        return t[AxleName.FRONT] / (t[AxleName.FRONT] + t[AxleName.REAR])


def pitch_gradient_deg_per_g(mass_kg, cg_height_mm, wheelbase_mm, wheel_rates_N_per_mm,
                             tyre_rates_N_per_mm, anti_pct):
    """Body pitch per g of longitudinal acceleration, deg/g (seed 001 Eqs. 11-13 with
    the anti-features): the load transfer m·g·h/L splits equally between an axle's
    corners; the linkage reacts ``anti_pct`` of it at each axle, the springs the rest,
    the tyres all of it. ``wheel_rates``/``tyre_rates``/``anti_pct``: (front, rear); for
    braking the front anti-dive and the rear anti-lift, for traction the front anti-lift
    and the rear anti-squat (docs/conventions.md, anti-features)."""
    dF = mass_kg * G * cg_height_mm / wheelbase_mm / 2          # per corner, N
    dz = sum(dF * ((1 - a / 100) / kw + 1 / kt)
             for kw, kt, a in zip(wheel_rates_N_per_mm, tyre_rates_N_per_mm, anti_pct))
    return dz / wheelbase_mm / DEG                               # small angle
