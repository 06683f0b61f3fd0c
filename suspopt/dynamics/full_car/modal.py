"""The full car's vibration modes and Olley's flat-ride check."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ...axles import AxleName
from ...errors import InputError
from .. import lti, quarter_car
from ..vehicle import Vehicle
from .model import check, dof_names, numeric_matrices


@dataclass(frozen=True)
class Mode:
    """One vibration mode. ``natural_frequency_hz`` = |λ|/2π and ``damping_ratio`` =
    −Re λ/|λ| of the damped eigenvalue λ; ``damped_frequency_hz`` = Im λ/2π;
    ``undamped_frequency_hz`` from the undamped problem (K − ω²M)φ = 0, paired by
    shape; ``shape`` the (complex) displacement shape, largest entry 1;
    ``energy`` the share of modal kinetic energy per DOF; ``kind`` a label."""
    kind: str
    natural_frequency_hz: float
    damped_frequency_hz: float
    damping_ratio: float
    undamped_frequency_hz: float
    shape: np.ndarray = field(repr=False)
    energy: dict = field(repr=False)


def _classify(energy: dict, shape: np.ndarray) -> str:
    groups = {"heave": energy["heave"], "pitch": energy["pitch"], "roll": energy["roll"],
              "front_wheels": energy["wheel_fl"] + energy["wheel_fr"],
              "rear_wheels": energy["wheel_rl"] + energy["wheel_rr"],
              "seat": energy.get("seat", 0.0)}
    top = max(groups, key=groups.get)
    if top in ("front_wheels", "rear_wheels"):
        i = 3 if top == "front_wheels" else 5
        axle = AxleName.FRONT if i == 3 else AxleName.REAR
        same = np.real(shape[i] * np.conj(shape[i + 1])) > 0
        return f"{axle}_wheel_hop" if same else f"{axle}_wheel_tramp"
    return top


def modes(v: Vehicle) -> list[Mode]:
    """The vibration modes, lowest natural frequency first: one per complex-conjugate
    eigenvalue pair of the state matrix; an overdamped DOF shows as two real roots
    (ζ = 1 each, two entries). Numeric parameters only."""
    M, C, K, Bk, Bc = numeric_matrices(check(v))
    n = M.shape[0]
    A = np.asarray(lti.state_space(*(ca.DM(X) for X in (M, C, K, Bk, Bc)))[0])
    lam, vec = np.linalg.eig(A)
    from scipy.linalg import eigh       # on first use (scipy.linalg: ~0.5 s to import)

    w_und, phi_und = eigh(K, M)
    w_und = np.sqrt(np.maximum(w_und, 0.0))
    names = dof_names(v)
    mass_norm = np.sqrt(np.einsum("ij,ij->j", phi_und, M @ phi_und))
    out = []
    for j in np.argsort(np.abs(lam)):
        if lam[j].imag < -1e-9 * abs(lam[j]):     # the conjugate of a listed root
            continue
        s = vec[:n, j]
        s = s / s[np.argmax(np.abs(s))]
        ke = np.abs(s) ** 2 * np.diag(M)
        energy = dict(zip(names, ke / ke.sum()))
        # the undamped mode with the largest mass-weighted overlap with this shape
        overlap = np.abs(phi_und.T @ M @ s) / mass_norm / np.sqrt(np.real(
            np.conj(s) @ M @ s))
        ju = int(np.argmax(overlap))
        out.append(Mode(_classify(energy, s), abs(lam[j]) / (2 * math.pi),
                        abs(lam[j].imag) / (2 * math.pi), -lam[j].real / abs(lam[j]),
                        w_und[ju] / (2 * math.pi), s, energy))
    return sorted(out, key=lambda m: m.natural_frequency_hz)


def mode_of_kind(mode_list: list[Mode], kind: str) -> Mode:
    """The lowest mode of a kind ('heave', 'pitch', 'roll', 'front_wheel_hop', ...)."""
    for m in mode_list:
        if m.kind == kind:
            return m
    raise InputError(f"no {kind} mode among {[m.kind for m in mode_list]}", key="kind")


@dataclass(frozen=True)
class FlatRide:
    """Olley's flat-ride rules, with the numbers they judge.

    ``front_ride_hz``/``rear_ride_hz``: each axle's body-mode frequency as a quarter car
    (corner sprung mass from the static axle load); ``rear_to_front`` their ratio (rear
    stiffer: the rear catches up with the front's pitch after a bump; practice 1.1–1.2);
    ``pitch_hz``/``heave_hz`` from the modal analysis and their ratio
    (``pitch_to_heave``, Olley: within 1.2 of each other); ``dynamic_index`` =
    I_yy/(m a b) (1: the axles' motions uncouple); ``checks`` each rule → pass."""
    front_ride_hz: float
    rear_ride_hz: float
    rear_to_front: float
    heave_hz: float
    pitch_hz: float
    roll_hz: float
    pitch_to_heave: float
    dynamic_index: float
    checks: dict


def flat_ride_check(v: Vehicle, *, rear_to_front=(1.1, 1.2),
                    pitch_to_heave_max=1.2, max_frequency_hz: float | None = None) -> FlatRide:
    """Olley's flat-ride check of a design (numeric parameters). ``max_frequency_hz``:
    optional ceiling on the heave and pitch frequencies (Olley's 1.3 Hz for passenger
    cars)."""
    m, a, b = (float(x) for x in v.body)
    L = a + b
    # static corner sprung masses from the moment balance about each axle
    ms_f, ms_r = m * b / L / 2, m * a / L / 2
    f_front, f_rear = (quarter_car.two_dof_natural_frequencies_hz(
        ms, float(ax.unsprung_mass_kg), float(ax.wheel_rate_N_per_m),
        float(ax.tyre_rate_N_per_m))[0] for ms, ax in ((ms_f, v.front), (ms_r, v.rear)))
    ml = modes(v)
    fh = mode_of_kind(ml, "heave").natural_frequency_hz
    fp = mode_of_kind(ml, "pitch").natural_frequency_hz
    fr = mode_of_kind(ml, "roll").natural_frequency_hz
    ratio = f_rear / f_front
    p2h = max(fh, fp) / min(fh, fp)
    checks = {"rear_stiffer": ratio > 1.0,
              "rear_to_front_in_range": rear_to_front[0] <= ratio <= rear_to_front[1],
              "pitch_heave_close": p2h <= pitch_to_heave_max}
    if max_frequency_hz is not None:
        checks["frequencies_low"] = max(fh, fp) <= max_frequency_hz
    di = float(v.pitch_inertia_kg_m2) / (m * a * b)
    return FlatRide(f_front, f_rear, ratio, fh, fp, fr, p2h, di, checks)
