"""The handling model's right-hand side, written once in CasADi (SX).

State x = [v_y, r, φ, p, α_fl, α_fr, α_rl, α_rr, X, Y, ψ]; input the steering-wheel
angle δ_sw (rad). See :mod:`suspopt.dynamics.handling_sim` for the equations.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca

from ..springs import G
from ..tyre_lateral import DEG, lateral_force_N
from .params import N_LOOKUP, P_NAMES

STATE_NAMES = ("vy", "r", "phi", "p", "alpha_fl", "alpha_fr", "alpha_rl", "alpha_rr",
               "X", "Y", "psi")
N_STATE = len(STATE_NAMES)
Y_NAMES = ("ay", "r", "phi", "beta", "steer_f", "delta_f", "delta_r",
           "fz_fl", "fz_fr", "fz_rl", "fz_rr", "fy_fl", "fy_fr", "fy_rl", "fy_rr",
           "slip_fl", "slip_fr", "slip_rl", "slip_rr")
WHEELS = ("fl", "fr", "rl", "rr")
LOAD_PASSES = 3          # fixed-point passes of the loads <-> forces loop (see the package)


def tyre_force(alpha, inclination, fz, p, ax):
    """A wheel's lateral force (N) by :func:`~suspopt.dynamics.tyre_lateral.lateral_force_N`
    with the axle ``ax``'s tyre parameters from ``p``."""
    return lateral_force_N(alpha, inclination, fz, c0_N_per_deg=p[f"C0_{ax}"] * DEG,
                           design_load_N=p[f"F0_{ax}"], sensitivity_per_kN=p[f"lam_{ax}"],
                           camber_stiffness_N_per_deg=p[f"Cg_{ax}"] * DEG,
                           peak_mu=p[f"mu_{ax}"], shape_factor=p[f"C_{ax}"])


def _equations(x, delta_sw, P):
    p = dict(zip(P_NAMES, ca.vertsplit(P)))
    vy, r, phi, pr, af_l, af_r, ar_l, ar_r, _X, _Y, psi = ca.vertsplit(x)
    U, m, ms, a, b = p["U"], p["m"], p["ms"], p["a"], p["b"]
    L = a + b
    alphas = (af_l, af_r, ar_l, ar_r)
    ax_of = ("f", "f", "r", "r")
    side = (1, -1, 1, -1)                       # +1 left wheel (y > 0)
    xw = (a, a, -b, -b)
    yw = tuple(s * p[f"t_{ax}"] / 2 for s, ax in zip(side, ax_of))
    fz0 = {ax: p[f"W_{ax}"] / 2 for ax in "fr"}

    def lookup(tab, at, ax=None):
        end = "" if ax is None else f"_{ax}"
        return ca.pw_lin(at, ca.vertcat(*(p[f"{tab}_x{i}{end}"] for i in range(N_LOOKUP))),
                         ca.vertcat(*(p[f"{tab}_v{i}{end}"] for i in range(N_LOOKUP))))
    # the rack: each front wheel's own angle (the right the mirror of the left)
    steer_in = [side[i] * lookup("sw", side[i] * delta_sw) if ax == "f" else 0.0
                for i, ax in enumerate(ax_of)]

    def roll_statics(ay_est):
        """Each axle's suspension roll φ_s and overturning moment M at its contact
        patches (:func:`suspopt.dynamics.roll.roll_with_tyres`' statics): the wheels
        c·M = K′_s·φ_s + G·(a_y + g·φ), the tyres M = K_t·(φ − φ_s) (1/K_t = ft)."""
        phi_s, moment = {}, {}
        for ax in "fr":
            c, ks, gl, ft = p[f"rise_{ax}"], p[f"Ks_{ax}"], p[f"Glink_{ax}"], p[f"ft_{ax}"]
            link = gl * (ay_est + G * phi)
            phi_s[ax] = (c * phi - ft * link) / (c + ft * ks)
            moment[ax] = (ks * phi_s[ax] + link) / c
        return phi_s, moment

    def forces(ay_est, fy_est):
        phi_s, moment = roll_statics(ay_est)
        # each corner at its travel z = −s·φ_s·t/2 (the right one the left's mirror)
        travel = [-side[i] * phi_s[ax] * p[f"t_{ax}"] / 2 for i, ax in enumerate(ax_of)]
        steer = [side[i] * lookup("steer", travel[i], ax) for i, ax in enumerate(ax_of)]
        incl = [side[i] * lookup("camber", travel[i], ax) - phi for i, ax in enumerate(ax_of)]
        fz, fy = [], []
        for i, ax in enumerate(ax_of):
            dfz = (moment[ax] + p[f"Cphi_{ax}"] * pr) / p[f"t_{ax}"]
            fz.append(fz0[ax] - side[i] * dfz)
            comp = side[i] * lookup("cincl", side[i] * fy_est[i], ax)
            fy.append(tyre_force(alphas[i], incl[i] + comp, fz[i], p, ax))
        return fz, fy, steer

    # the loads and the suspension's roll depend on a_y, the camber compliance on the
    # wheel's own force
    ay_est, fy = 0.0, [0.0] * 4
    for _ in range(LOAD_PASSES):
        fz, fy, kin_steer = forces(ay_est, fy)
        ay_est = (fy[0] + fy[1] + fy[2] + fy[3]) / m
    # steer of each wheel: the driver's (front), roll steer, compliance steer
    delta = [steer_in[i] + kin_steer[i] + side[i] * lookup("csteer", side[i] * fy[i], ax)
             for i, ax in enumerate(ax_of)]
    slip = [delta[i] - ca.atan2(vy + r * xw[i], U - r * yw[i]) for i in range(4)]
    alpha_dot = [U / p[f"sigma_{ax}"] * (slip[i] - alphas[i]) for i, ax in enumerate(ax_of)]
    fy_body = [fy[i] * ca.cos(delta[i]) for i in range(4)]
    sum_fy = fy_body[0] + fy_body[1] + fy_body[2] + fy_body[3]
    mz = sum(xw[i] * fy_body[i] + yw[i] * fy[i] * ca.sin(delta[i])
             - p[f"tp_{ax}"] * fy[i] for i, ax in enumerate(ax_of))
    # roll about the roll axis: the sprung CG e above it
    h_ra = p["hrc_f"] + (p["hrc_r"] - p["hrc_f"]) * a / L
    e = p["hs"] - h_ra
    c_roll = p["Cphi_f"] + p["Cphi_r"]
    ix = p["Ix"] + ms * e ** 2

    def unbalanced(ay):
        """The vehicle's moment about the road's centre line that the contact patches
        do not hold (zero in a steady state): m·h·(a_y + g·φ) − g·ΣG·φ_s − ΣM."""
        phi_s, moment = roll_statics(ay)
        return (m * p["h"] * (ay + G * phi) - sum(G * p[f"Glink_{ax}"] * phi_s[ax]
                                                  + moment[ax] for ax in "fr"))
    # affine in a_y; a_y = (ΣF_y + m_s·e·p')/m couples the roll to the lateral motion
    r0 = unbalanced(sum_fy / m)
    r1 = unbalanced(1.0) - unbalanced(0.0)
    p_dot = (r0 - c_roll * pr) / (ix - r1 * ms * e / m)
    ay = (sum_fy + ms * e * p_dot) / m          # v_y' + U·r
    vy_dot = ay - U * r
    r_dot = mz / p["Iz"]
    X_dot = U * ca.cos(psi) - vy * ca.sin(psi)
    Y_dot = U * ca.sin(psi) + vy * ca.cos(psi)
    xd = ca.vertcat(vy_dot, r_dot, pr, p_dot, *alpha_dot, X_dot, Y_dot, r)
    # the vehicle CG's lateral acceleration (ΣF_y/m; the roll axis' point, ay, differs
    # by m_s·e·p'/m while the body's roll accelerates)
    y = ca.vertcat(sum_fy / m, r, phi, ca.atan2(vy, U), (steer_in[0] + steer_in[1]) / 2,
                   (delta[0] + delta[1]) / 2,
                   (delta[2] + delta[3]) / 2, *fz, *fy, *slip)
    return xd, y


@lru_cache(maxsize=1)
def rhs_function() -> ca.Function:
    """rhs(x, δ_sw, P) -> (dx/dt, outputs :data:`Y_NAMES`)."""
    x, d, P = ca.SX.sym("x", N_STATE), ca.SX.sym("delta_sw"), ca.SX.sym("P", len(P_NAMES))
    return ca.Function("handling_rhs", [x, d, P], list(_equations(x, d, P)),
                       ["x", "delta_sw", "P"], ["xdot", "y"])
