"""Quarter car: 1-DOF and 2-DOF ride models, their frequency responses, natural
frequencies, damping and the optimum damping of seeds 000 and 001.

The single-DOF ride frequency, damping ratio and static deflection in study units are
in :mod:`suspopt.dynamics.springs`.

Symbols (SI throughout: kg, N/m, N·s/m, rad/s): ``m_s`` sprung (corner) mass, ``m_u``
unsprung mass, ``k`` the wheel rate (suspension stiffness at the wheel; seed 000's K),
``c`` the wheel damping (seed 000's c), ``k_t`` the tyre vertical rate (seed 000's P),
``c_t`` the tyre damping (0 unless given). Every function takes floats or CasADi
symbols; frequency grids are fixed numeric arrays.

Outputs and signs: displacements up; ``suspension_travel`` is the wheel's travel
relative to the body, z_u − z_s (+ = bump, the kinematics' sign); ``tyre_load`` is the
dynamic part of the tyre's vertical load, k_t(h − z_u) + c_t(ḣ − ż_u) (+ = more load).
Frequency responses are per unit road displacement h or, with
``per="velocity"``, per unit road velocity ḣ (divided by iω).
"""

from __future__ import annotations

import math
from functools import lru_cache

import casadi as ca
import numpy as np

from suspopt.dynamics import road
from suspopt.dynamics.comfort import weighted_rms, weighted_rms_spectral
from suspopt.dynamics.lti import c_abs2, c_div, c_mul, numeric, simulate, state_space
from suspopt.errors import InputError

OUTPUTS = ("body_displacement", "wheel_displacement", "body_acceleration",
           "suspension_travel", "tyre_load")

# points of the default spectral grid (spectral_grid_hz)
DEFAULT_GRID_POINTS = 400


def _sqrt(x):
    return ca.sqrt(x) if isinstance(x, (ca.SX, ca.MX, ca.DM)) else np.sqrt(x)


# -- closed forms ----------------------------------------------------------------------

def critical_damping(k, m):
    """c_cr = 2√(k m) [N·s/m]."""
    return 2 * _sqrt(k * m)


def optimal_damping_1dof(k, m):
    """Seed 000: c_opt = √(K m/2) = c_cr/(2√2) [N·s/m] (K the wheel rate, m the sprung
    mass), ζ = 0.354. The seed's comfort rule as given: it names no criterion, and no
    peak of this module's 1-DOF responses (displacement or acceleration, per unit road
    displacement or velocity) is smallest at it."""
    return _sqrt(k * m / 2)


def optimal_damping_2dof(k, m_s, k_t):
    """Seed 000 / seed 001 Eq. 19: c_opt = √(K m_s/2)·√((P + 2K)/P) [N·s/m] (K the wheel
    rate, m_s the sprung corner mass, P = k_t the tyre rate). Seed 001 says it
    "minimises the maximum acceleration"; as a rule of thumb only: for seed 001's front
    corner (1095 N·s/m) the peak of |z_s''/h| of :func:`frf_2dof` is smallest near
    1450 N·s/m, that of |z_s''/ḣ| near 1730 N·s/m."""
    return _sqrt(k * m_s / 2) * _sqrt((k_t + 2 * k) / k_t)


def damper_rate_from_wheel(c_wheel, motion_ratio):
    """Damping at the damper [N·s/m] from damping at the wheel: c_wheel / MR² (seed 001
    Eq. 20), MR = damper travel / wheel travel."""
    return c_wheel / motion_ratio ** 2


def two_dof_natural_frequencies_hz(m_s, m_u, k, k_t):
    """Undamped natural frequencies (body, wheel hop) [Hz] of the 2-DOF quarter car:
    the roots of det(K − ω²M) = 0, a quadratic in ω²."""
    a = m_s * m_u
    b = m_s * (k + k_t) + m_u * k
    disc = _sqrt(b * b - 4 * a * k * k_t)
    w2_body = (b - disc) / (2 * a)
    w2_hop = (b + disc) / (2 * a)
    return _sqrt(w2_body) / (2 * math.pi), _sqrt(w2_hop) / (2 * math.pi)


def two_dof_modes(m_s, m_u, k, c, k_t, c_t=0.0):
    """Damped modes of the 2-DOF quarter car (numeric parameters): [(natural frequency
    |λ|/2π [Hz], damping ratio −Re λ/|λ|)] for the body and the wheel-hop mode, from
    the eigenvalues of the state matrix of :func:`matrices_2dof` (the mode whose shape
    is mostly the body first). An overdamped mode gives ζ ≥ 1 from its slower root."""
    mats = [ca.DM(X) for X in matrices_2dof(m_s, m_u, k, c, k_t, c_t)]
    A = np.array(state_space(*mats)[0], dtype=float)
    lam, vec = np.linalg.eig(A)
    M = np.diag([float(m_s), float(m_u)])
    out = {}
    for j in np.argsort(np.abs(lam)):
        if lam[j].imag < 0:
            continue
        v = vec[:2, j]
        body = np.abs(v[0]) ** 2 * M[0, 0] >= np.abs(v[1]) ** 2 * M[1, 1]
        key = "body" if body else "wheel_hop"
        out.setdefault(key, (abs(lam[j]) / (2 * math.pi), -lam[j].real / abs(lam[j])))
    return [out["body"], out["wheel_hop"]]


# -- model matrices --------------------------------------------------------------------

def _mat(rows):
    return ca.vertcat(*[ca.horzcat(*r) for r in rows])


def matrices_1dof(m, k, c):
    """(M, C, K, Bk, Bc) of the 1-DOF car m z'' + c z' + k z = c h' + k h."""
    return _mat([[m]]), _mat([[c]]), _mat([[k]]), _mat([[k]]), _mat([[c]])


def matrices_2dof(m_s, m_u, k, c, k_t, c_t=0.0):
    """(M, C, K, Bk, Bc) of the 2-DOF quarter car, q = [z_s, z_u] (seed 000):
    M = diag(m_s, m_u), C = [[c, −c], [−c, c + c_t]], K = [[k, −k], [−k, k + k_t]],
    road input Bk = [0, k_t]ᵀ, Bc = [0, c_t]ᵀ."""
    return (_mat([[m_s, 0], [0, m_u]]), _mat([[c, -c], [-c, c + c_t]]),
            _mat([[k, -k], [-k, k + k_t]]), _mat([[0], [k_t]]), _mat([[0], [c_t]]))


# -- frequency responses ---------------------------------------------------------------

def _grid(omega):
    """A numeric frequency grid as a DM column (so every result is a DM or a symbol)."""
    if isinstance(omega, (ca.SX, ca.MX, ca.DM)):
        return omega
    return ca.DM(np.asarray(omega, dtype=float).reshape(-1, 1))


def _per(H, w, per):
    if per == "displacement":
        return H
    if per == "velocity":                 # divide by iω
        return H[1] / w, -H[0] / w
    raise InputError(f"per must be 'displacement' or 'velocity', got {per!r}", key="per")


def frf_1dof(omega, m, k, c, per="displacement"):
    """Frequency responses of the 1-DOF car (seed 000: m z'' + c z' + K z = c h' + K h)
    at ω [rad/s] as {output: (re, im)}: body_displacement z/h, body_acceleration z''/h,
    suspension_travel (h − z)/h (the wheel follows the road) and tyre_load, the force
    through the suspension into the ground, K(h − z) + c(ḣ − ż) = m z''."""
    w = _grid(omega)
    M, C, K, Bk, Bc = matrices_1dof(m, k, c)
    D = (K[0, 0] - w ** 2 * M[0, 0], w * C[0, 0])
    z = c_div((Bk[0, 0] + 0 * w, w * Bc[0, 0]), D)
    acc = (-w ** 2 * z[0], -w ** 2 * z[1])
    out = {"body_displacement": z, "body_acceleration": acc,
           "suspension_travel": (1 - z[0], -z[1]),
           "tyre_load": (m * acc[0], m * acc[1])}
    return {key: _per(v, w, per) for key, v in out.items()}


def frf_2dof(omega, m_s, m_u, k, c, k_t, c_t=0.0, per="displacement"):
    """Frequency responses of the 2-DOF quarter car at ω [rad/s] (numpy grid or CasADi
    column) as {output: (re, im)}; outputs in :data:`OUTPUTS` (module docstring).

    Solved by Cramer's rule on the dynamic stiffness D(ω) = K − ω²M + iωC of
    :func:`matrices_2dof`.
    """
    w = _grid(omega)
    M, C, K, Bk, Bc = matrices_2dof(m_s, m_u, k, c, k_t, c_t)
    d = lambda i, j: (K[i, j] - w ** 2 * M[i, j], w * C[i, j])
    d11, d12, d22 = d(0, 0), d(0, 1), d(1, 1)
    a, b = c_mul(d11, d22), c_mul(d12, d12)
    det = (a[0] - b[0], a[1] - b[1])
    f2 = (Bk[1, 0] + 0 * w, w * Bc[1, 0])
    zs = c_div(c_mul((-d12[0], -d12[1]), f2), det)
    zu = c_div(c_mul(d11, f2), det)
    acc = (-w ** 2 * zs[0], -w ** 2 * zs[1])
    travel = (zu[0] - zs[0], zu[1] - zs[1])
    rel = (1 - zu[0], -zu[1])                        # (h − z_u)/h
    load = c_mul((k_t + 0 * w, w * c_t), rel)
    out = {"body_displacement": zs, "wheel_displacement": zu, "body_acceleration": acc,
           "suspension_travel": travel, "tyre_load": load}
    return {key: _per(v, w, per) for key, v in out.items()}


def frf_2dof_complex(f_hz, m_s, m_u, k, c, k_t, c_t=0.0, per="displacement"):
    """:func:`frf_2dof` at frequencies f [Hz] as numpy complex arrays (numeric
    parameters)."""
    w = ca.DM(2 * math.pi * np.asarray(f_hz, dtype=float))
    out = frf_2dof(w, m_s, m_u, k, c, k_t, c_t, per)
    return {key: np.atleast_1d(numeric(re)) + 1j * np.atleast_1d(numeric(im))
            for key, (re, im) in out.items()}


# -- spectral RMS on an ISO 8608 road --------------------------------------------------

def spectral_grid_hz(speed_m_s: float, band=road.ISO8608_BAND_CYCLES_PER_M,
                     points: int = DEFAULT_GRID_POINTS) -> np.ndarray:
    """A fixed logarithmic frequency grid [Hz] covering the road band at speed V."""
    n1, n2 = band
    return np.geomspace(n1 * speed_m_s, n2 * speed_m_s, points)


def quarter_car_spectral_rms(m_s, m_u, k, c, k_t, speed_m_s, gd_n0_m3, f_grid_hz,
                             c_t=0.0, weighting="Wk"):
    """RMS responses of the 2-DOF quarter car on a random road with the ISO 8608
    spectrum G_d(n0) [m³] at speed V [m/s]: √(∫ |H(f)|² G(f) df) over the fixed grid
    f [Hz] (trapezoidal), G(f) = G_d(f/V)/V [m²/Hz].

    Returns {"body_acceleration" [m/s²], "weighted_body_acceleration" [m/s², the
    ``weighting`` applied], "suspension_travel" [m], "tyre_load" [N]}. Parameters and
    speed may be CasADi symbols (the grid is fixed, so the result is one smooth
    expression for the optimiser); numeric inputs give floats.
    """
    f = np.asarray(f_grid_hz, dtype=float)
    H = frf_2dof(ca.DM(2 * math.pi * f), m_s, m_u, k, c, k_t, c_t)
    G = road.psd_temporal(ca.DM(f), speed_m_s, gd_n0_m3)
    res = {}
    for name, key in (("body_acceleration", "body_acceleration"),
                      ("suspension_travel", "suspension_travel"),
                      ("tyre_load", "tyre_load")):
        res[name] = weighted_rms_spectral(c_abs2(H[key]) * G, f, None)
    res["weighted_body_acceleration"] = weighted_rms_spectral(
        c_abs2(H["body_acceleration"]) * G, f, weighting)
    return {key: numeric(v) for key, v in res.items()}


@lru_cache(maxsize=None)
def spectral_rms_function(f_grid: tuple[float, ...], weighting: str = "Wk") -> ca.Function:
    """The spectral RMS of :func:`quarter_car_spectral_rms` on a fixed grid as one
    CasADi Function (m_s, m_u, k, c, k_t, c_t, V, G_d(n0)) → (a_rms, a_w, travel_rms,
    tyre_load_rms), for repeated numeric use and for embedding in an NLP."""
    s = [ca.SX.sym(n) for n in ("m_s", "m_u", "k", "c", "k_t", "c_t", "V", "gd_n0")]
    r = quarter_car_spectral_rms(s[0], s[1], s[2], s[3], s[4], s[6], s[7],
                                 np.array(f_grid), c_t=s[5], weighting=weighting)
    return ca.Function("quarter_car_rms", s,
                       [r["body_acceleration"], r["weighted_body_acceleration"],
                        r["suspension_travel"], r["tyre_load"]],
                       ["m_s", "m_u", "k", "c", "k_t", "c_t", "V", "gd_n0"],
                       ["a_rms", "a_w", "travel_rms", "tyre_load_rms"])


# -- time domain -----------------------------------------------------------------------

def time_response(m_s, m_u, k, c, k_t, road_fn, speed_m_s: float, t_end_s: float,
                  dt_s: float = 1e-3, c_t: float = 0.0, weighting: str = "Wk",
                  skip_s: float = 0.0) -> dict:
    """The 2-DOF quarter car from rest over a road ``road_fn`` (x [m] → height [m],
    numpy-vectorised) at speed V [m/s]: exact discretisation of the state space of
    :func:`matrices_2dof`, the road sampled at V·t and linear between samples.

    Returns {"t_s", "body_acceleration" [m/s²], "suspension_travel" [m, + = bump],
    "tyre_load" [N, dynamic part], "weighted_rms" [m/s², of the body acceleration
    after ``skip_s``]} (numeric parameters).
    """
    if not (speed_m_s > 0 and t_end_s > 0 and dt_s > 0):
        raise InputError("speed, duration and time step must be positive", key="speed_m_s")
    t = dt_s * np.arange(int(math.floor(t_end_s / dt_s + 1e-9)) + 1)
    h = np.asarray(road_fn(speed_m_s * t), dtype=float)
    mats = [ca.DM(X) for X in matrices_2dof(m_s, m_u, k, c, k_t, c_t)]
    A, B = (np.array(X, dtype=float) for X in state_space(*mats))
    kt, ct = float(k_t), float(c_t)
    # outputs: z_s'' (a row of A, B), z_u − z_s, k_t(h − z_u) + c_t(ḣ − ż_u)
    Cy = np.vstack([A[2], [-1.0, 1.0, 0.0, 0.0], [0.0, -kt, 0.0, -ct]])
    Dy = np.vstack([B[2], [0.0, 0.0], [kt, ct]])
    u = np.column_stack([h, np.gradient(h, dt_s)])
    _, y = simulate(A, B, Cy, Dy, u, dt_s)
    return {"t_s": t, "body_acceleration": y[:, 0], "suspension_travel": y[:, 1],
            "tyre_load": y[:, 2],
            "weighted_rms": weighted_rms(y[:, 0], dt_s, weighting, skip_s=skip_s)}

