"""Whole-body vibration: ISO 2631-1 frequency weightings, weighted RMS, comfort scale.

The weightings are built from the ISO 8041 filter parameters (standards.md):
H(s) = K·H_h(s)·H_l(s)·H_t(s)·H_s(s) with a 2nd-order Butterworth high-pass at f1 and
low-pass at f2 (band limiting), the acceleration–velocity transition
H_t = (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²) and the upward step
H_s = (1 + s/(Q5 ω5) + s²/ω5²)/(1 + s/(Q6 ω6) + s²/ω6²)·(ω5/ω6)², ωi = 2π fi, a
factor whose frequencies are infinite being 1. Each weighting is held as a list of
sections (numerator, denominator polynomials in s, highest power first) from which
both the magnitude (CasADi-compatible, for spectral RMS) and the state space (for
time-domain filtering) are formed.

``H2631_genta`` is seed 000's third-order fit (after Genta), offered as a named
alternative, not as Wk.
"""

from __future__ import annotations

import math
from functools import lru_cache

import casadi as ca
import numpy as np

from suspopt.dynamics.lti import c_abs2, simulate, trapezoid_weights
from suspopt.errors import InputError

INF = math.inf
_Q_BUTTER = 1 / math.sqrt(2)

# name: (f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K); INF = factor absent (standards.md)
ISO2631_PARAMETERS = {
    "Wk": (0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0),
    "Wd": (0.4, 100.0, 2.0, 2.0, 0.63, INF, None, INF, None, 1.0),
    "Wc": (0.4, 100.0, 8.0, 8.0, 0.63, INF, None, INF, None, 1.0),
    "We": (0.4, 100.0, 1.0, 1.0, 0.63, INF, None, INF, None, 1.0),
    "Wj": (0.4, 100.0, INF, INF, None, 3.75, 0.91, 5.32, 0.91, 1.0),
    "Wf": (0.08, 0.63, INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1.0),
}
# seed 000: H_2631(s) = (80.03 s² + 989 s + 0.02108)/(s³ + 78.92 s² + 2412 s + 5614)
H2631_GENTA = ([80.03, 989.0, 0.02108], [1.0, 78.92, 2412.0, 5614.0])
WEIGHTINGS = tuple(ISO2631_PARAMETERS) + ("H2631_genta",)

# Seated comfort axis factors (ISO 2631-1): x, y, z
AXIS_FACTORS = (1.4, 1.4, 1.0)

# ISO 2631-1 Annex C (standards.md, unverified there): overlapping ranges, m/s²
COMFORT_SCALE = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, INF, "extremely uncomfortable"),
)


def _w(f):
    return 2 * math.pi * f


@lru_cache(maxsize=None)
def sections(name: str) -> tuple[tuple[tuple[float, ...], tuple[float, ...]], ...]:
    """The weighting as a cascade of sections (num, den), polynomials in s (rad/s),
    highest power first; the overall gain is folded into the first section."""
    if name == "H2631_genta":
        return (tuple(H2631_GENTA[0]), tuple(H2631_GENTA[1])),
    if name not in ISO2631_PARAMETERS:
        raise InputError(f"unknown frequency weighting {name!r} (expected one of "
                         f"{', '.join(WEIGHTINGS)})", key="weighting")
    f1, f2, f3, f4, q4, f5, q5, f6, q6, gain = ISO2631_PARAMETERS[name]
    out = []
    w1, w2 = _w(f1), _w(f2)
    out.append(((gain, 0.0, 0.0), (1.0, w1 / _Q_BUTTER, w1 ** 2)))        # high-pass
    out.append(((w2 ** 2,), (1.0, w2 / _Q_BUTTER, w2 ** 2)))              # low-pass
    if f4 != INF:                                                         # a-v transition
        w4 = _w(f4)
        num = (1.0,) if f3 == INF else (1 / _w(f3), 1.0)
        out.append((num, (1 / w4 ** 2, 1 / (q4 * w4), 1.0)))
    if f5 != INF:                                                         # upward step
        w5, w6 = _w(f5), _w(f6)
        k = (w5 / w6) ** 2
        out.append(((k / w5 ** 2, k / (q5 * w5), k), (1 / w6 ** 2, 1 / (q6 * w6), 1.0)))
    return tuple(out)


def _poly_jw(coeffs, w):
    """(re, im) of the polynomial (highest power first) at s = iω, elementwise."""
    re, im = 0.0, 0.0
    deg = len(coeffs) - 1
    for p, a in enumerate(coeffs):
        k = deg - p                      # power of s; i^k cycles 1, i, −1, −i
        term = a * w ** k if k else a + 0 * w
        if k % 4 == 0:
            re = re + term
        elif k % 4 == 1:
            im = im + term
        elif k % 4 == 2:
            re = re - term
        else:
            im = im - term
    return re, im


def weighting_gain_squared(f_hz, name: str = "Wk"):
    """|W(i2πf)|² of a weighting at f [Hz] (float, numpy array or CasADi symbol)."""
    w = 2 * math.pi * f_hz
    g2 = 1.0
    for num, den in sections(name):      # product of sections: no huge coefficients
        g2 = g2 * c_abs2(_poly_jw(num, w)) / c_abs2(_poly_jw(den, w))
    return g2


def weighting_gain(f_hz, name: str = "Wk"):
    """|W(i2πf)| of a weighting at f [Hz]."""
    g2 = weighting_gain_squared(f_hz, name)
    return ca.sqrt(g2) if isinstance(g2, (ca.SX, ca.MX, ca.DM)) else np.sqrt(g2)


@lru_cache(maxsize=None)
def state_space(name: str):
    """(A, B, C, D) of the weighting filter (the sections in series), numpy arrays."""
    from scipy import signal            # on first use: scipy.signal takes ~1 s to import
    A = np.zeros((0, 0)); B = np.zeros((0, 1)); C = np.zeros((1, 0)); D = np.ones((1, 1))
    for num, den in sections(name):
        a2, b2, c2, d2 = signal.tf2ss(num, den)
        n1, n2 = A.shape[0], a2.shape[0]
        A = np.block([[A, np.zeros((n1, n2))], [b2 @ C, a2]])
        B = np.vstack([B, b2 @ D])
        C = np.hstack([d2 @ C, c2])
        D = d2 @ D
    return A, B, C, D


def weighted_time_history(acc_m_s2, dt_s: float, name: str = "Wk"):
    """The weighted acceleration [m/s²] of a sampled history (uniform step dt [s],
    starting from rest), filtered exactly for an input linear between samples."""
    A, B, C, D = state_space(name)
    a = np.asarray(acc_m_s2, dtype=float).reshape(-1, 1)
    return simulate(A, B, C, D, a, dt_s)[1][:, 0]


def weighted_rms(acc_m_s2, dt_s: float, name: str = "Wk", skip_s: float = 0.0) -> float:
    """Frequency-weighted RMS acceleration a_w [m/s²] of a sampled history (ISO 2631-1
    basic method); ``skip_s`` leaves out the start (the filter's transient)."""
    aw = weighted_time_history(acc_m_s2, dt_s, name)
    k0 = int(round(skip_s / dt_s))
    return float(np.sqrt(np.mean(aw[k0:] ** 2)))


def weighted_rms_spectral(psd_m2_s4_per_hz, f_grid_hz, name: str | None = "Wk"):
    """a_w = √(∫ |W(f)|² S_a(f) df) [m/s²] of an acceleration PSD S_a [(m/s²)²/Hz]
    given on the grid f [Hz] (trapezoidal rule). ``name=None``: unweighted RMS.
    The PSD may be a CasADi expression (column), the grid is fixed."""
    f = np.asarray(f_grid_hz, dtype=float)
    wts = trapezoid_weights(f)
    g2 = 1.0 if name is None else weighting_gain_squared(f, name)
    if isinstance(psd_m2_s4_per_hz, (ca.SX, ca.MX, ca.DM)):
        return ca.sqrt(ca.dot(ca.DM(wts * g2), psd_m2_s4_per_hz))
    return float(np.sqrt(np.sum(wts * g2 * np.asarray(psd_m2_s4_per_hz))))


def vibration_total_value(a_wx, a_wy, a_wz, factors=AXIS_FACTORS):
    """Point vibration total value √((kx a_wx)² + (ky a_wy)² + (kz a_wz)²) [m/s²]."""
    kx, ky, kz = factors
    s = (kx * a_wx) ** 2 + (ky * a_wy) ** 2 + (kz * a_wz) ** 2
    return ca.sqrt(s) if isinstance(s, (ca.SX, ca.MX, ca.DM)) else np.sqrt(s)


def comfort_labels(a_w_m_s2: float) -> list[str]:
    """The ISO 2631-1 Annex C comfort labels whose range holds a_w (the ranges overlap,
    so a value can carry two)."""
    a = float(a_w_m_s2)
    if not (a >= 0):
        raise InputError(f"a weighted acceleration must be ≥ 0, got {a_w_m_s2}",
                         key="a_w_m_s2")
    return [label for lo, hi, label in COMFORT_SCALE if lo <= a < hi]


def comfort_label(a_w_m_s2: float) -> str:
    """The comfort scale reading of a_w, overlapping labels joined with ' / '."""
    return " / ".join(comfort_labels(a_w_m_s2))
