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


# -- the roll with the tyres' deflection under the whole transfer ------------------------
class AxleRoll:
    """One axle in the two-axle roll model with roll centres, the tyres as vertical
    springs in series and the unsprung masses at wheel-centre height (the statics of
    :func:`roll_with_tyres`); floats or CasADi symbols.

    ``suspension_N_m_per_deg`` springs + bar + HIS (the suspension's roll stiffness),
    ``tyre_N_m_per_deg`` the tyres' (k_t·t²/2), ``sprung_mass_kg`` the axle's share of
    the sprung mass, ``unsprung_mass_kg`` per corner, ``track_mm``, ``rc_height_mm`` the
    kinematic roll centre, ``wheel_centre_height_mm`` (the loaded radius),
    ``camber_gain_deg_per_mm`` (body frame, + top outward in bump), and the contact
    point's height in the body frame against wheel travel: ``contact_rise`` its slope
    dz_cp/dz (1 when the travel is the contact's) and ``contact_rise_curvature_per_mm``
    d²z_cp/dz² (r·γ′² for an upright wheel: a cambering wheel lifts its contact)."""

    def __init__(self, suspension_N_m_per_deg, tyre_N_m_per_deg, sprung_mass_kg,
                 unsprung_mass_kg, track_mm, rc_height_mm, wheel_centre_height_mm,
                 camber_gain_deg_per_mm, contact_rise=1.0, contact_rise_curvature_per_mm=0.0):
        t = track_mm / 1000
        self.track_m = t
        self.tyre_N_m_per_rad = tyre_N_m_per_deg / DEG
        self.contact_rise = contact_rise
        # the tyres' static load F_0 on the contact's curvature c_2: the potential
        # F_0·c_2·u²/2 per wheel at the antisymmetric travel u = t/2·φ_s softens the roll
        static_tyre_load_N = (sprung_mass_kg / 2 + unsprung_mass_kg) * G
        self.stiffness_N_m_per_rad = suspension_N_m_per_deg / DEG - static_tyre_load_N \
            * contact_rise_curvature_per_mm * 1000 * t ** 2 / 2
        # G_a: the mass moment (kg m) the linkage passes to the contact patches without
        # the springs: the sprung axle load through the roll centre and each wheel's
        # inertia and weight about its instant centre (its centre moves r·γ' sideways
        # per travel against the contact: none for parallel links, all of it for a
        # swing axle pivoted at the centre plane)
        self.linkage_kg_m = sprung_mass_kg * contact_rise * rc_height_mm / 1000 \
            - unsprung_mass_kg * wheel_centre_height_mm / 1000 \
            * camber_gain_deg_per_mm * DEG * 1000 * t

    def _suspension_share(self):
        """φ_s = α·φ − β·(1 + φ) (per g, rad): (α, β)."""
        d = self.contact_rise * self.tyre_N_m_per_rad + self.stiffness_N_m_per_rad
        return self.contact_rise * self.tyre_N_m_per_rad / d, G * self.linkage_kg_m / d


def roll_with_tyres(mass_kg, cg_height_mm, axles):
    """(body roll to the ground φ′, {axle: suspension roll φ′_s,a}, {axle: lateral load
    transfer ΔF_a}) per g of a steady turn: deg/g, deg/g, N/g per tyre; ``axles``
    {name: :class:`AxleRoll`}, ``mass_kg`` and ``cg_height_mm`` the whole vehicle's.

    Statics to first order in a_y (φ in rad, a_y in g), per axle with the overturning
    moment M_a = ΔF_a·t_a at its contact patches:

    - the tyres: M_a = K_t,a·(φ − φ_s,a), their roll under the whole transfer;
    - the wheels (virtual work of each wheel about the body, the tyres' static loads F_0
      turned with the body): c_a·M_a = K′_s,a·φ_s,a + g·G_a·(a_y + φ), with K′_s the
      suspension's stiffness less F_0·c_2·t²/2 and G_a = m_s,a·c_a·h_rc − m_u·r·γ′·t
      (:class:`AxleRoll`);
    - the vehicle about the road's centre line (the contact patches fixed on average):
      Σ M_a = g·m·h·(a_y + φ) − g·Σ G_a·φ_s,a, the weights displaced with the body's
      roll about the roll centres (φ_s) and on the tyres (φ − φ_s), and the wheel
      centres' sideways motion against their contacts.

    So φ_s,a = α_a·φ − β_a·(a_y + φ) (α = c·K_t/(c·K_t + K′_s), β = g·G/(c·K_t + K′_s))
    and φ follows from the vehicle's balance. With rigid tyres and no unsprung mass
    φ/a_y = g·m_s·(h_s − h_ra) / (K_s − g·m_s·(h_s − h_ra) + g·m_s·h_ra): the static
    loads through the roll centres stabilise (g·m_s·h_ra) what
    :func:`roll_gradient_deg_per_g` leaves out, and the tyres' roll under the geometric
    and unsprung transfer, and the wheels' couples the linkage passes to the body, add
    roll it does not see."""
    gm_h = G * mass_kg * cg_height_mm / 1000
    num, den = gm_h, -gm_h
    for ax in axles.values():
        al, be = ax._suspension_share()
        kt, g_link = ax.tyre_N_m_per_rad, G * ax.linkage_kg_m
        num = num - be * (kt + g_link)
        den = den + kt * (1 - al) + kt * be + g_link * al - g_link * be
    phi = num / den                                                 # rad per g
    suspension, transfer = {}, {}
    for name, ax in axles.items():
        al, be = ax._suspension_share()
        phi_s = al * phi - be * (1 + phi)
        suspension[name] = phi_s / DEG
        transfer[name] = ax.tyre_N_m_per_rad * (phi - phi_s) / ax.track_m
    return phi / DEG, suspension, transfer
