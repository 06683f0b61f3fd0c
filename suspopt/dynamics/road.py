"""Road inputs: ISO 8608 roughness spectra, random road realisations, a speed bump.

ISO 8608 (standards.md): G_d(n) = G_d(n0)·(n/n0)^(−w), n0 = 0.1 cycle/m, w = 2, n the
spatial frequency in cycles/m and G_d in m³ (m² per cycle/m). The same road in angular
spatial frequency Ω = 2πn [rad/m]: G_d(Ω) = G_d(n)/(2π) [m³/rad], Ω0 = 1 rad/m, so
G_d(Ω0) = G_d(n0)·2π·n0² (both give the same variance). At a speed V [m/s] the
temporal frequency is f = nV [Hz] and G(f) = G_d(n)/V [m²/Hz]; per rad/s,
G(ω) = G(f)/(2π).

Seed 001's Eq. 16, S = c_r·V^(n−1)·ω^(−n) [m²/Hz] with c_r = G_d(n0)·n0², is G(f) when
its ω is read as the frequency f in Hz (n = w = 2); read as rad/s it would not
integrate to the road's variance in either unit.

The class values are the **geometric means** of each class (not its upper bound). The
spectral functions take floats, numpy arrays or CasADi symbols for the roughness, the
speed and the frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from suspopt.errors import InputError

N0_CYCLES_PER_M = 0.1          # ISO 8608 reference spatial frequency
OMEGA0_RAD_PER_M = 1.0         # its angular counterpart
WAVINESS = 2.0                 # ISO 8608 exponent w

# G_d(n0) [m³], geometric mean of each class (standards.md table, ×1e-6 m³)
ISO8608_GD_N0_M3 = {c: 16e-6 * 4.0 ** i for i, c in enumerate("ABCDEFGH")}

# The band over which ISO 8608 classifies measured profiles, cycles/m (wavelengths
# ≈ 0.35 … 90 m); the default band of realisations and spectral integrals.
ISO8608_BAND_CYCLES_PER_M = (0.011, 2.83)


def road_class_gd_n0(road_class: str) -> float:
    """G_d(n0) [m³] of an ISO 8608 class 'A' … 'H' (its geometric mean)."""
    key = str(road_class).strip().upper()
    if key not in ISO8608_GD_N0_M3:
        raise InputError(f"unknown ISO 8608 road class {road_class!r} (expected one of A-H)",
                         key="road_class")
    return ISO8608_GD_N0_M3[key]


def class_bounds_gd_n0(road_class: str) -> tuple[float, float]:
    """The class's range of G_d(n0) [m³]: ×0.5 … ×2 of its mean; A has no lower bound,
    H no upper bound."""
    g = road_class_gd_n0(road_class)
    key = road_class.strip().upper()
    return (0.0 if key == "A" else g / 2, math.inf if key == "H" else g * 2)


def gd_omega0_from_gd_n0(gd_n0_m3):
    """G_d(Ω0) [m³/rad] at Ω0 = 1 rad/m from G_d(n0) [m³] at n0 = 0.1 cycle/m."""
    return gd_n0_m3 * 2 * math.pi * N0_CYCLES_PER_M ** 2


def psd_spatial(n_cycles_per_m, gd_n0_m3, waviness=WAVINESS):
    """Displacement PSD G_d(n) [m³] at spatial frequency n [cycles/m]."""
    return gd_n0_m3 * (n_cycles_per_m / N0_CYCLES_PER_M) ** (-waviness)


def psd_angular(omega_rad_per_m, gd_omega0_m3, waviness=WAVINESS):
    """Displacement PSD G_d(Ω) [m³/rad] at angular spatial frequency Ω [rad/m], from
    G_d(Ω0) (Ω0 = 1 rad/m; see :func:`gd_omega0_from_gd_n0`)."""
    return gd_omega0_m3 * (omega_rad_per_m / OMEGA0_RAD_PER_M) ** (-waviness)


def psd_temporal(f_hz, speed_m_s, gd_n0_m3, waviness=WAVINESS):
    """Road height PSD G(f) = G_d(f/V)/V [m²/Hz] seen by a wheel at speed V [m/s]."""
    return psd_spatial(f_hz / speed_m_s, gd_n0_m3, waviness) / speed_m_s


def band_variance_closed_form(gd_n0_m3, n1_cycles_per_m, n2_cycles_per_m):
    """σ² [m²] of the road height over the band [n1, n2] for w = 2:
    G_d(n0)·n0²·(1/n1 − 1/n2)."""
    return gd_n0_m3 * N0_CYCLES_PER_M ** 2 * (1 / n1_cycles_per_m - 1 / n2_cycles_per_m)


# -- random realisations ---------------------------------------------------------------

@dataclass(frozen=True)
class RandomRoad:
    """A random road profile with the ISO 8608 spectrum: a sum of cosines
    z(x) = Σ A_k cos(2π n_k x + φ_k), A_k = √(2 G_d(n_k) Δn_k), one component per band
    of [n_min, n_max] cut into ``per_decade`` logarithmic bands per decade (constant
    relative resolution, as the spectrum is a power law), n_k drawn uniformly inside its
    band (no artificial period) and φ_k uniform on [0, 2π) (Shinozuka's method). Its
    mean square is Σ G_d(n_k) Δn_k, the band integral of the spectrum to that
    resolution.

    Build with :meth:`iso8608`; call with x [m] (numpy array) to get heights [m].
    """
    n_cycles_per_m: np.ndarray
    amplitude_m: np.ndarray
    phase_rad: np.ndarray

    @classmethod
    def iso8608(cls, gd_n0_m3: float, *, seed: int, band=ISO8608_BAND_CYCLES_PER_M,
                per_decade: int = 200, waviness: float = WAVINESS) -> "RandomRoad":
        n_min, n_max = (float(v) for v in band)
        if not (0 < n_min < n_max) or per_decade < 1:
            raise InputError(f"bad road band {band} / resolution {per_decade} per decade",
                             key="band")
        rng = np.random.default_rng(seed)
        count = max(1, int(math.ceil(per_decade * math.log10(n_max / n_min))))
        edges = np.geomspace(n_min, n_max, count + 1)
        width = np.diff(edges)
        n = edges[:-1] + rng.uniform(0.0, 1.0, count) * width
        amp = np.sqrt(2.0 * psd_spatial(n, gd_n0_m3, waviness) * width)
        phase = rng.uniform(0.0, 2 * np.pi, count)
        return cls(n, amp, phase)

    def variance(self) -> float:
        """Mean square height [m²] over a long distance."""
        return float(np.sum(self.amplitude_m ** 2) / 2)

    def __call__(self, x_m, chunk: int = 4096):
        x = np.asarray(x_m, dtype=float)
        flat = x.ravel()
        out = np.empty_like(flat)
        k = 2 * np.pi * self.n_cycles_per_m
        for i in range(0, len(flat), chunk):      # bounded memory: chunk × components
            xs = flat[i:i + chunk, None]
            out[i:i + chunk] = np.cos(xs * k + self.phase_rad) @ self.amplitude_m
        return out.reshape(x.shape)


# -- speed bump ------------------------------------------------------------------------

BUMP_SHAPES = ("half_sine", "haversine", "circular_arc")


@dataclass(frozen=True)
class SpeedBump:
    """A single bump on a flat road, starting at ``start_m`` along the road.

    Defaults after seed 003 (Italian road code, ≤ 30 km/h: 1.20 m long, 70 mm high).
    Shapes (the code fixes none): ``half_sine`` h·sin(πξ), ``haversine``
    h·(1 − cos 2πξ)/2 (smooth entry), ``circular_arc`` (chord = length, sagitta = h),
    ξ = (x − start)/length ∈ [0, 1].
    """
    length_m: float = 1.20
    height_m: float = 0.070
    shape: str = "half_sine"
    start_m: float = 1.0

    def __post_init__(self):
        if self.shape not in BUMP_SHAPES:
            raise InputError(f"unknown bump shape {self.shape!r} (expected one of "
                             f"{', '.join(BUMP_SHAPES)})", key="shape")
        if not (self.length_m > 0 and self.height_m > 0):
            raise InputError("bump length and height must be positive", key="length_m")
        if self.shape == "circular_arc" and self.height_m > self.length_m / 2:
            raise InputError("a circular-arc bump cannot be higher than half its length",
                             key="height_m")

    def __call__(self, x_m):
        x = np.asarray(x_m, dtype=float)
        xi = (x - self.start_m) / self.length_m
        on = (xi >= 0) & (xi <= 1)
        h, L = self.height_m, self.length_m
        if self.shape == "half_sine":
            z = h * np.sin(np.pi * xi)
        elif self.shape == "haversine":
            z = h * (1 - np.cos(2 * np.pi * xi)) / 2
        else:
            R = (L ** 2 / 4 + h ** 2) / (2 * h)
            u = (xi - 0.5) * L
            z = np.sqrt(np.maximum(R ** 2 - u ** 2, 0.0)) - (R - h)
        return np.where(on, z, 0.0)
