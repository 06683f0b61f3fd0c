"""Metric expressions of one corner (docs/conventions.md: definitions and sign conventions).

All quantities are CasADi expressions of the pose q, travel z, rack travel, body roll
and the hardpoint/vehicle parameters. Derivatives come from the exact constraint
Jacobian: dq/dz = -J_q^-1 J_z (implicit function theorem), never finite differences.

Ground-referenced quantities (scrub, trail, roll-centre and instant-centre heights)
are measured from the horizontal ground plane through the *current* contact point: the
tyre stays on the road as the body moves. At the design position this is the
contact-point plane of docs/conventions.md. The velocity-based ("kinematic") roll centre and the
instant centres use the velocity of the knuckle point that coincides with the current
contact point.
"""

from __future__ import annotations

import math

import casadi as ca

from ..geometry.hardpoints import PARAM_TABLES
from ..validation import input_meta
from .primitives import EZ, unit
from .templates import Corner

DEG = 180.0 / math.pi
OMEGA_AT_INFINITY = 1e-12      # rad/mm: knuckle rotation rate below which an IC is at infinity

#: metric name -> (unit, short description); the order is the column order.
METRICS = {
    "camber_deg": ("deg", "camber, + top of wheel outboard"),
    "toe_deg": ("deg", "toe, + toe-in"),
    "caster_deg": ("deg", "caster, + top of steering axis rearward"),
    "kpi_deg": ("deg", "kingpin inclination, + top inboard"),
    "scrub_radius_mm": ("mm", "scrub radius, + axis ground intercept inboard of the CP "
                              "(wheel axes)"),
    "mechanical_trail_mm": ("mm", "mechanical trail, + intercept ahead of the CP (wheel axes)"),
    "kingpin_offset_wc_mm": ("mm", "wheel centre to steering axis at WC height, + axis inboard"),
    "contact_point_x_mm": ("mm", "contact point x (ISO 8855, ground frame)"),
    "contact_point_y_mm": ("mm", "contact point y (ISO 8855, ground frame)"),
    "contact_point_z_mm": ("mm", "contact point z (ISO 8855, ground frame)"),
    "half_track_mm": ("mm", "|y| of the contact point"),
    "track_change_mm": ("mm", "change of full track for symmetric travel"),
    "wheelbase_change_mm": ("mm", "x change of the wheel centre, + forward"),
    "rc_height_mm": ("mm", "kinematic (velocity-based) roll-centre height"),
    "rc_height_geometric_mm": ("mm", "geometric roll-centre height (link planes)"),
    "fvsa_mm": ("mm", "front-view swing-arm length"),
    "fvic_height_mm": ("mm", "front-view instant-centre height"),
    "svsa_mm": ("mm", "side-view swing-arm length"),
    "svic_height_mm": ("mm", "side-view instant-centre height"),
    "anti_dive_pct": ("%", "anti-dive (front axle, braking)"),
    "anti_lift_pct": ("%", "anti-lift (front: traction; rear: braking)"),
    "anti_squat_pct": ("%", "anti-squat (rear axle, traction)"),
    "spring_length_mm": ("mm", "spring length"),
    "damper_length_mm": ("mm", "damper length"),
    "spring_mr": ("-", "spring motion ratio -dL/dz"),
    "spring_mr_gradient_per_mm": ("1/mm", "d(spring MR)/dz"),
    "damper_mr": ("-", "damper motion ratio -dL/dz"),
    "wheel_rate_N_per_mm": ("N/mm", "k MR^2 + F dMR/dz"),
    "camber_gain_deg_per_mm": ("deg/mm", "d camber / dz"),
    "bump_steer_deg_per_mm": ("deg/mm", "d toe / dz"),
    "roll_camber_coeff": ("deg/deg", "d(camber to ground)/d(body roll)"),
    "road_wheel_angle_deg": ("deg", "road-wheel steer angle, + to the left (yaw)"),
    "steer_gain_deg_per_mm": ("deg/mm", "d(road-wheel angle)/d(rack)"),
    "steering_ratio": ("-", "d(steering-wheel angle)/d(road-wheel angle)"),
    "tierod_arm_angle_deg": ("deg", "angle between tie rod and steering arm (toggle at 0/180)"),
}

#: scalar parameters of a corner model, after its hardpoint coordinates (NaN where
#: unknown): name -> the corner's (table, field) that holds it, as the corner tables'
#: fields declare them (``InputMeta(param=...)``); structural choices (axle, brakes,
#: spring preload) are model options instead
SCALAR_PARAMS: dict[str, tuple[str, str]] = {
    m.param: (table, name) for table, model in PARAM_TABLES.items()
    for name, f in model.model_fields.items() if (m := input_meta(f)) is not None and m.param}


def contact_point(wc, spin_inboard, loaded_radius):
    """Wheel centre + loaded radius along the wheel plane's downward direction."""
    down = unit(-(EZ - spin_inboard[2] * spin_inboard))
    return wc + loaded_radius * down


def wheel_angles(spin_inboard, side_sign):
    """(camber, toe) in rad of a wheel with unit spin axis ``spin_inboard`` (pointing
    inboard): camber + top outward, toe + toe-in (DESIGN.md)."""
    return (ca.asin(spin_inboard[2]),
            ca.atan2(-spin_inboard[0], -side_sign * spin_inboard[1]))


def roll_rotation(phi):
    """Body-to-ground rotation for body roll phi (rad, + = left side up, ISO 8855)."""
    c, s = ca.cos(phi), ca.sin(phi)
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def design_values(P, loaded_radius, side_sign):
    """Contact point and half track at the design position."""
    a0 = unit(P["spindle"] - P["wheel_center"])
    cp0 = contact_point(P["wheel_center"], a0, loaded_radius)
    return cp0, side_sign * cp0[1]


def roll_travel(phi, P, loaded_radius, side_sign):
    """Body-relative wheel travel (mm) of this corner for body roll phi (rad)."""
    _, half_track0 = design_values(P, loaded_radius, side_sign)
    return -side_sign * half_track0 * ca.tan(phi)


def total_dz(f, q, z, qz, qzz):
    """d f / dz along the travel path of f(q, qz, z): q' = qz, qz' = qzz."""
    return ca.jacobian(f, q) @ qz + ca.jacobian(f, qz) @ qzz + ca.jacobian(f, z)


def sensitivity_residuals(C: Corner, q, z, sens):
    """Equations the pose sensitivities satisfy (implicit function theorem): dq/dz,
    d2q/dz2 and dq/drack. Zero residual <=> ``sens`` are the exact derivatives."""
    res = C.closure(z)
    Jq = ca.jacobian(res, q)
    qz, qr, qzz = sens["qz"], sens["qr"], sens["qzz"]
    r_z = Jq @ qz + ca.jacobian(res, z)
    return {"qz": r_z, "qzz": total_dz(r_z, q, z, qz, qzz),
            "qr": Jq @ qr + ca.jacobian(res, C.rack)}


def sensitivity_solution(C: Corner, q, z, sens):
    """The sensitivities as explicit expressions of q (linear solves of the residuals)."""
    r = sensitivity_residuals(C, q, z, sens)
    Jq = ca.jacobian(C.closure(z), q)
    zero = {k: ca.SX.zeros(6) for k in sens}
    qz = -ca.solve(Jq, ca.substitute(r["qz"], sens["qz"], zero["qz"]))
    qr = -ca.solve(Jq, ca.substitute(r["qr"], sens["qr"], zero["qr"]))
    rzz = ca.substitute(ca.substitute(r["qzz"], sens["qzz"], zero["qzz"]), sens["qz"], qz)
    return {"qz": qz, "qr": qr, "qzz": -ca.solve(Jq, rzz)}


def roll_sensitivity(C: Corner, q, z):
    """dq/dw of a coupled corner: the pose's rate with the other wheel's travel (an
    explicit linear solve; zero on an independent corner)."""
    res = C.closure(z)
    return -ca.solve(ca.jacobian(res, q), ca.jacobian(res, C.w))


def corner_metrics(C: Corner, q, z, phi, V: dict, options, sens: dict):
    """Ordered dict of metric expressions (see :data:`METRICS`) of corner C at pose q
    (the symbol C was built with), travel z and body roll phi; ``V`` maps
    :data:`SCALAR_PARAMS` to expressions, ``options`` is the model's :class:`Options`,
    ``sens`` the pose sensitivities dq/dz ("qz"), d2q/dz2 ("qzz") and dq/drack ("qr"):
    symbols, which :func:`sensitivity_solution` or the optimiser's constraints bind."""
    s, P, rack, typ = C.s, C.P, C.rack, C.type
    loaded_radius = V["loaded_radius_mm"]
    qz, qr, qzz = sens["qz"], sens["qr"], sens["qzz"]
    inf, nan = ca.DM(float("inf")), ca.DM(float("nan"))
    # the roll (opposite-travel) motion: this wheel +1, the other -1 (w = -2); the same
    # as bump on an independent suspension, its own on a coupled axle (twist beam)
    q_roll = qz - 2 * roll_sensitivity(C, q, z) if typ.coupled else qz

    def d_dz(f):
        return total_dz(f, q, z, qz, qzz)

    def d_dr(f):
        return ca.jacobian(f, q) @ qr + ca.jacobian(f, rack)

    cp0, half_track0 = design_values(P, loaded_radius, s)
    Rphi = roll_rotation(phi)
    origin = ca.vertcat(0, 0, cp0[2])           # roll axis: centre plane, design ground

    def G(X):                                   # body -> ground-frame position
        return origin + Rphi @ (X - origin)

    wc_b = C.knuckle(P["wheel_center"])
    a = Rphi @ (C.R @ unit(P["spindle"] - P["wheel_center"]))
    wc = G(wc_b)
    cp = contact_point(wc, a, loaded_radius)
    camber, toe = wheel_angles(a, s)

    # wheel axes in the ground plane (SAE J670): inboard along the spin axis, heading
    inboard = unit(ca.vertcat(a[0], a[1], 0))
    heading = s * ca.cross(EZ, inboard)
    axis = C.steering_axis()
    if axis is not None:
        lo, up = G(axis[0]), G(axis[1])
        u = unit(up - lo)
        caster = ca.atan2(-u[0], u[2])
        kpi = ca.atan2(-s * u[1], u[2])
        gi = lo + u * (cp[2] - lo[2]) / u[2]    # axis intercept with the ground plane
        ak = lo + u * (wc[2] - lo[2]) / u[2]    # axis point at wheel-centre height
        scrub, trail = ca.dot(gi - cp, inboard), ca.dot(gi - cp, heading)
        kingpin_offset = ca.dot(ak - wc, inboard)
    else:                                       # no steering axis: reasons.py says why
        caster = kpi = scrub = trail = kingpin_offset = nan
    half_track = s * cp[1]

    # velocities per unit bump travel (body motion, expressed in the ground frame)
    def velocities(dq):
        """Knuckle angular velocity and the velocities of the knuckle points at the
        contact point and the wheel centre for pose rate dq (ground frame)."""
        R_dot = ca.reshape(ca.jacobian(ca.vec(C.R), q) @ dq, 3, 3)
        W = R_dot @ C.R.T
        cp_b = origin + Rphi.T @ (cp - origin)
        return (Rphi @ ca.vertcat(W[2, 1], W[0, 2], W[1, 0]),
                Rphi @ (dq[0:3] + W @ (cp_b - wc_b)), Rphi @ dq[0:3])

    omega, v_cp, v_wc = velocities(qz)
    v_cp_roll = velocities(q_roll)[1] if typ.coupled else v_cp

    rc = cp[1] * v_cp_roll[1] / v_cp_roll[2]
    # an instant centre farther than 1e12 mm is at infinity (parallel links): say so
    # with inf / NaN rather than a huge number made of round-off
    fv_inf = ca.fabs(omega[0]) < OMEGA_AT_INFINITY
    sv_inf = ca.fabs(omega[1]) < OMEGA_AT_INFINITY
    fvic_h = ca.if_else(fv_inf, nan, v_cp[1] / omega[0])
    fvsa = ca.if_else(fv_inf, inf, ca.sqrt(v_cp[1] ** 2 + v_cp[2] ** 2) / ca.fabs(omega[0]))
    svic_h = ca.if_else(sv_inf, nan, -v_cp[0] / omega[1])
    svsa = ca.if_else(sv_inf, inf, ca.sqrt(v_cp[0] ** 2 + v_cp[2] ** 2) / ca.fabs(omega[1]))

    # anti-features (virtual work: longitudinal over vertical velocity of the point the
    # force acts through: CP for outboard brakes, WC for inboard brakes and for drive)
    lh = V["wheelbase_mm"] / V["cg_height_mm"]
    v_brk = v_wc if options.brakes == "inboard" else v_cp
    slope_brk = v_brk[0] / v_brk[2]
    slope_drv = v_wc[0] / v_wc[2]
    fb, fd = V["brake_front_fraction"], V["drive_front_fraction"]
    if options.axle == "front":
        anti_dive = 100 * fb * lh * slope_brk
        anti_lift = 100 * fd * lh * slope_drv
        anti_squat = nan
    else:
        anti_dive = nan
        anti_lift = -100 * (1 - fb) * lh * slope_brk
        anti_squat = -100 * (1 - fd) * lh * slope_drv

    # springs and dampers
    su, sl = C.spring_ends()
    du, dl = C.damper_ends()
    Ls = ca.norm_2(su - sl)
    Ld = ca.norm_2(du - dl)
    mr_s = -d_dz(Ls)
    mr_d = -d_dz(Ld)
    dmr = d_dz(mr_s)
    k = V["spring_rate_N_per_mm"]
    wheel_rate = k * mr_s ** 2
    if options.spring_preload:                  # F dMR/dz, F from the free length
        wheel_rate += k * (V["spring_free_length_mm"] - Ls) * dmr

    # roll: body-relative travel z(phi) = -s * half_track0 * tan(phi)
    # (the other wheel's travel w = -2 z on a coupled axle: along the roll motion)
    dz_dphi = -s * half_track0 / ca.cos(phi) ** 2
    roll_camber = ca.jacobian(camber, phi) + (ca.jacobian(camber, q) @ q_roll
                                              + ca.jacobian(camber, z)) * dz_dphi

    yaw = -s * toe
    if typ.steered:
        # steering arm: from the steering axis, perpendicular, to the outer tie-rod joint
        to = G(C.knuckle(P["tierod_outer"]))
        foot = lo + u * ca.dot(to - lo, u)
        tierod = G(C.tierod_inner()) - to
        tierod_arm = ca.acos(ca.dot(unit(to - foot), unit(tierod)))
        steer_gain = d_dr(yaw) * DEG
        ratio = (360.0 / V["c_factor_mm_per_rev"]) / ca.fabs(steer_gain)
    else:
        tierod_arm = steer_gain = ratio = nan

    # geometric roll centre: the line from the CP through the type's front-view pole
    # (homogeneous (y, z, w) in the plane x = x_wc)
    ic_h = typ.front_view_pole(C, G, Rphi, wc[0])
    if ic_h is not None:
        line = ca.cross(ca.vertcat(cp[1], cp[2], 1.0), ic_h)
        rc_geo = -line[2] / line[1] - cp[2]
    else:
        rc_geo = nan

    out = {
        "camber_deg": camber * DEG,
        "toe_deg": toe * DEG,
        "caster_deg": caster * DEG,
        "kpi_deg": kpi * DEG,
        "scrub_radius_mm": scrub,
        "mechanical_trail_mm": trail,
        "kingpin_offset_wc_mm": kingpin_offset,
        "contact_point_x_mm": cp[0],
        "contact_point_y_mm": cp[1],
        "contact_point_z_mm": cp[2],
        "half_track_mm": half_track,
        "track_change_mm": 2 * (half_track - half_track0),
        "wheelbase_change_mm": wc[0] - P["wheel_center"][0],
        "rc_height_mm": rc,
        "rc_height_geometric_mm": rc_geo,
        "fvsa_mm": fvsa,
        "fvic_height_mm": fvic_h,
        "svsa_mm": svsa,
        "svic_height_mm": svic_h,
        "anti_dive_pct": anti_dive,
        "anti_lift_pct": anti_lift,
        "anti_squat_pct": anti_squat,
        "spring_length_mm": Ls,
        "damper_length_mm": Ld,
        "spring_mr": mr_s,
        "spring_mr_gradient_per_mm": dmr,
        "damper_mr": mr_d,
        "wheel_rate_N_per_mm": wheel_rate,
        "camber_gain_deg_per_mm": d_dz(camber) * DEG,
        "bump_steer_deg_per_mm": d_dz(toe) * DEG,
        "roll_camber_coeff": roll_camber,
        "road_wheel_angle_deg": yaw * DEG,
        "steer_gain_deg_per_mm": steer_gain,
        "steering_ratio": ratio,
        "tierod_arm_angle_deg": tierod_arm * DEG,
    }
    assert list(out) == list(METRICS)
    return out


def axle_roll_centre(y1, z1, h1, y2, z2, h2):
    """Axle roll centre from both corners' force lines (front view, ground frame, mm).

    Each corner's line runs from its contact point (y, z) through the point its own
    roll-centre construction puts on the centre plane, (0, z + h). The lines meet at the
    axle's kinematic roll centre; returned as (lateral y, height above the mean contact-
    point height). For a symmetric axle this is (0, h).
    """
    # line i: z = z_i + h_i * (1 - y / y_i)
    k1, k2 = h1 / y1, h2 / y2
    y = ((z2 + h2) - (z1 + h1)) / (k2 - k1)
    z = z1 + h1 - k1 * y
    return y, z - 0.5 * (z1 + z2)


def ackermann_percentages(delta_left, delta_right, track, wheelbase):
    """Both Ackermann percentages and the turning-circle diameter from both road-wheel
    angles: (ideal outer %, ideal inner %, circle m).

    Angles in deg (same sign for both wheels in a turn), track and wheelbase in mm; d_i
    the inner (larger) angle, d_o the outer, pure Ackermann cot d_o - cot d_i = t/L.
    * ideal outer (``ackermann_pct``, ``ackermann_ideal_outer_pct``): the actual
      toe-out against the ideal outer angle for the actual inner one,
      (d_i - d_o) / (d_i - d_o,ideal), cot d_o,ideal = cot d_i + t/L;
    * ideal inner (``ackermann_ideal_inner_pct``, seed 001's 90 %): against the ideal
      inner angle for the actual outer one, (d_i - d_o) / (d_i,ideal - d_o),
      cot d_i,ideal = cot d_o - t/L.
    Both are 100 % for pure Ackermann and 0 for parallel steer; they differ in between
    because the ideal toe-out grows with the angle it is built on.
    Turning circle = 2 L / sin d_o (outer front wheel path), in m.
    """
    di = ca.fmax(ca.fabs(delta_left), ca.fabs(delta_right)) / DEG
    do = ca.fmin(ca.fabs(delta_left), ca.fabs(delta_right)) / DEG
    do_ideal = ca.atan(1.0 / (1.0 / ca.tan(di) + track / wheelbase))
    di_ideal = ca.atan2(1.0, 1.0 / ca.tan(do) - track / wheelbase)
    circle = 2 * wheelbase / ca.sin(do) / 1000.0
    return 100 * (di - do) / (di - do_ideal), 100 * (di - do) / (di_ideal - do), circle


def ackermann(delta_left, delta_right, track, wheelbase):
    """Ackermann percentage (ideal outer angle for the actual inner one: see
    :func:`ackermann_percentages`) and turning-circle diameter (m)."""
    pct, _, circle = ackermann_percentages(delta_left, delta_right, track, wheelbase)
    return pct, circle
