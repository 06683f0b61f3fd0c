"""The handling model's right-hand side, written once in CasADi (SX).

State x = [v_y, r, φ, p, α_fl, α_fr, α_rl, α_rr, X, Y, ψ]; input the steering-wheel
angle δ_sw (rad). See :mod:`suspopt.dynamics.handling_sim` for the equations.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca

from ..springs import G
from .params import N_LOOKUP, P_NAMES

STATE_NAMES = ("vy", "r", "phi", "p", "alpha_fl", "alpha_fr", "alpha_rl", "alpha_rr",
               "X", "Y", "psi")
N_STATE = len(STATE_NAMES)
Y_NAMES = ("ay", "r", "phi", "beta", "delta_f", "delta_r",
           "fz_fl", "fz_fr", "fz_rl", "fz_rr", "fy_fl", "fy_fr", "fy_rl", "fy_rr",
           "slip_fl", "slip_fr", "slip_rl", "slip_rr")
WHEELS = ("fl", "fr", "rl", "rr")
LOAD_PASSES = 3          # fixed-point passes of the loads <-> forces loop (see the package)
MIN_LOAD = 1e-3          # share of the wheel's static load below which D is floored


def tyre_force(alpha, gamma, fz, fz0, C0, lam, mu, C, Cg):
    """A wheel's lateral force (N): the Magic Formula D·sin(C·atan(B·α_e)) with
    D = μ·F_z, B·C·D = C_α(F_z) = C_α0·max(1 + λ·(F_z/F_z0 − 1), 0) and the camber as
    an equivalent slip α_e = α + C_γ·γ/C_α0 (so F_y = C_α·α + C_γ·γ·C_α/C_α0 at
    small angles, sharing the friction limit)."""
    c_alpha = C0 * ca.fmax(1 + lam * (fz / fz0 - 1), 0)
    d = mu * ca.fmax(fz, MIN_LOAD * fz0)
    alpha_e = alpha + Cg * gamma / C0
    return d * ca.sin(C * ca.atan(c_alpha * alpha_e / (C * d)))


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
    ms_ax = {"f": ms * b / L, "r": ms * a / L}
    fz0 = {ax: p[f"W_{ax}"] / 2 for ax in "fr"}

    def lookup(tab, ax):
        return ca.pw_lin(phi, ca.vertcat(*(p[f"{tab}_phi{i}_{ax}"] for i in range(N_LOOKUP))),
                         ca.vertcat(*(p[f"{tab}_val{i}_{ax}"] for i in range(N_LOOKUP))))
    roll_steer = {ax: lookup("eps", ax) for ax in "fr"}
    gamma = {ax: lookup("kap", ax) for ax in "fr"}

    def forces(ay_est):
        fz, fy = [], []
        for i, ax in enumerate(ax_of):
            dfz = (ms_ax[ax] * ay_est * p[f"hrc_{ax}"] + p[f"mu_kg_{ax}"] * ay_est * p[f"hu_{ax}"]
                   + p[f"K_{ax}"] * phi + p[f"Cphi_{ax}"] * pr) / p[f"t_{ax}"]
            fz.append(fz0[ax] - side[i] * dfz)
            fy.append(tyre_force(alphas[i], gamma[ax], fz[i], fz0[ax],
                                 p[f"C0_{ax}"], p[f"lam_{ax}"], p[f"mu_{ax}"], p[f"C_{ax}"],
                                 p[f"Cg_{ax}"]))
        return fz, fy

    ay_est = 0.0
    for _ in range(LOAD_PASSES):
        fz, fy = forces(ay_est)
        ay_est = (fy[0] + fy[1] + fy[2] + fy[3]) / m
    # steer of each wheel: the driver's (front), roll steer, compliance steer
    delta = [(p["ratio"] * delta_sw if ax == "f" else 0.0) + roll_steer[ax]
             + p[f"cs_{ax}"] * fy[i] for i, ax in enumerate(ax_of)]
    slip = [delta[i] - ca.atan2(vy + r * xw[i], U - r * yw[i]) for i in range(4)]
    alpha_dot = [U / p[f"sigma_{ax}"] * (slip[i] - alphas[i]) for i, ax in enumerate(ax_of)]
    fy_body = [fy[i] * ca.cos(delta[i]) for i in range(4)]
    sum_fy = fy_body[0] + fy_body[1] + fy_body[2] + fy_body[3]
    mz = sum(xw[i] * fy_body[i] + yw[i] * fy[i] * ca.sin(delta[i])
             - p[f"tp_{ax}"] * fy[i] for i, ax in enumerate(ax_of))
    # roll about the roll axis: the sprung CG e above it
    h_ra = p["hrc_f"] + (p["hrc_r"] - p["hrc_f"]) * a / L
    e = p["hs"] - h_ra
    k_roll = p["K_f"] + p["K_r"]
    c_roll = p["Cphi_f"] + p["Cphi_r"]
    ix = p["Ix"] + ms * e ** 2
    roll_rhs = ms * G * e * phi - k_roll * phi - c_roll * pr
    p_dot = (roll_rhs + ms * e * sum_fy / m) / (ix - (ms * e) ** 2 / m)
    ay = (sum_fy + ms * e * p_dot) / m          # v_y' + U·r
    vy_dot = ay - U * r
    r_dot = mz / p["Iz"]
    X_dot = U * ca.cos(psi) - vy * ca.sin(psi)
    Y_dot = U * ca.sin(psi) + vy * ca.cos(psi)
    xd = ca.vertcat(vy_dot, r_dot, pr, p_dot, *alpha_dot, X_dot, Y_dot, r)
    y = ca.vertcat(ay, r, phi, ca.atan2(vy, U), (delta[0] + delta[1]) / 2,
                   (delta[2] + delta[3]) / 2, *fz, *fy, *slip)
    return xd, y


@lru_cache(maxsize=1)
def rhs_function() -> ca.Function:
    """rhs(x, δ_sw, P) -> (dx/dt, outputs :data:`Y_NAMES`)."""
    x, d, P = ca.SX.sym("x", N_STATE), ca.SX.sym("delta_sw"), ca.SX.sym("P", len(P_NAMES))
    return ca.Function("handling_rhs", [x, d, P], list(_equations(x, d, P)),
                       ["x", "delta_sw", "P"], ["xdot", "y"])
