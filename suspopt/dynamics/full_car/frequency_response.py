"""The full car in the frequency domain: responses per unit height of a wheel track and
the RMS responses on an ISO 8608 road (CasADi expressions: the NLP's ride model)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ...errors import InputError
from .. import lti, road
from ..comfort import weighted_rms_spectral
from ..vehicle import Vehicle
from .model import CORNERS, driver_row, matrices, n_dof, per_corner, travel_matrix

TRACKS = {"left": ((0, False), (2, True)), "right": ((1, False), (3, True)),
          "both": ((0, False), (1, False), (2, True), (3, True))}


def track_frf(v: Vehicle, speed_m_s, f_grid_hz, track: str = "left") -> dict:
    """Frequency responses per unit height of one wheel track at speed V [m/s]:
    ``track`` 'left', 'right' (its front tyre at V·t, its rear tyre the same road
    delayed by τ = L/V, factor e^{−iωτ}) or 'both' (the two tracks one road).

    Returns {output: (re, im)} rows over the grid f [Hz]: "heave_acceleration" [m/s²
    per m], "pitch_acceleration", "roll_acceleration" [rad/s² per m],
    "driver_acceleration", "travel_<corner>" [m/m], "tyre_load_<corner>" [N/m],
    corners fl fr rl rr. CasADi expressions for symbolic parameters (use MX in an NLP:
    the per-frequency solve stays one mapped call), DM for numbers."""
    if track not in TRACKS:
        raise InputError(f"track must be one of {', '.join(TRACKS)}, got {track!r}",
                         key="track")
    f = np.asarray(f_grid_hz, dtype=float)
    w = 2 * math.pi * f
    M, C, K, Bk, Bc = matrices(v)
    Xre, Xim = lti.frf(M, C, K, Bk, Bc, w)          # n × (4·Nf), input-major per ω
    tau = v.wheelbase_m / speed_m_s
    delay = (ca.cos(ca.DM(w) * tau).T, -ca.sin(ca.DM(w) * tau).T)    # e^{−iωτ}, rows
    n = n_dof(v)
    S, d = travel_matrix(v), driver_row(v)
    kt, ct = per_corner(v, "tyre_rate_N_per_m"), per_corner(v, "tyre_damping_N_s_per_m")
    wrow = ca.DM(w).T
    corners = dict(TRACKS[track])
    qre, qim = 0, 0
    for corner, delayed in corners.items():          # q per unit height of the track
        xr, xi = Xre[:, corner::4], Xim[:, corner::4]
        if delayed:
            cd, sd = ca.repmat(delay[0], n, 1), ca.repmat(delay[1], n, 1)
            xr, xi = cd * xr - sd * xi, cd * xi + sd * xr
        qre, qim = qre + xr, qim + xi
    w2 = ca.repmat(wrow ** 2, n, 1)
    acc = (-w2 * qre, -w2 * qim)
    out = {"heave_acceleration": (acc[0][0, :], acc[1][0, :]),
           "pitch_acceleration": (acc[0][1, :], acc[1][1, :]),
           "roll_acceleration": (acc[0][2, :], acc[1][2, :]),
           "driver_acceleration": (d @ acc[0], d @ acc[1])}
    tre, tim = S @ qre, S @ qim
    for i, name in enumerate(CORNERS):
        out[f"travel_{name}"] = (tre[i, :], tim[i, :])
        # the road under this tyre per unit track height: 0, 1 or e^{−iωτ}
        if i not in corners:
            road_f = (0.0, 0.0)
        elif corners[i]:
            road_f = delay
        else:
            road_f = (1.0, 0.0)
        rel = (road_f[0] - qre[3 + i, :], road_f[1] - qim[3 + i, :])
        out[f"tyre_load_{name}"] = lti.c_mul((kt[i] + 0 * wrow, ct[i] * wrow), rel)
    return out


def spectral_rms(v: Vehicle, speed_m_s, gd_n0_m3, f_grid_hz, *,
                 identical_tracks: bool = False, weighting: str = "Wk"):
    """RMS responses on an ISO 8608 road from the frequency responses of
    :func:`track_frf`: the two tracks independent (their output spectra add) or
    identical (one road under both: 'both').

    Returns {"driver_acceleration", "driver_aw" (weighted), "heave_acceleration"
    [m/s²], "pitch_acceleration", "roll_acceleration" [rad/s²], "travel" (4) [m],
    "tyre_load" (4) [N]}: CasADi expressions for symbolic parameters, else numbers.
    In an NLP use MX symbols: the per-frequency solve then stays one mapped call
    (300 frequencies: built in ~0.05 s, value and gradient in ~20 ms) where SX would
    inline every solve."""
    f = np.asarray(f_grid_hz, dtype=float)
    G = road.psd_temporal(ca.DM(f), speed_m_s, gd_n0_m3)
    psd = {}
    for track in (("both",) if identical_tracks else ("left", "right")):
        for key, val in track_frf(v, speed_m_s, f, track).items():
            psd[key] = psd.get(key, 0) + lti.c_abs2(val)
    res = {key: weighted_rms_spectral((val * G.T).T, f, None) for key, val in psd.items()}
    res["driver_aw"] = weighted_rms_spectral((psd["driver_acceleration"] * G.T).T, f,
                                             weighting)
    res["travel"] = ca.vertcat(*[res.pop(f"travel_{c}") for c in CORNERS])
    res["tyre_load"] = ca.vertcat(*[res.pop(f"tyre_load_{c}") for c in CORNERS])
    return {k: lti.numeric(v) for k, v in res.items()}
