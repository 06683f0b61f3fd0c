"""Full-vehicle ride: the 7-DOF model (heave, pitch, roll, four wheel hops) and seed
003's 8-DOF model with a driver seat; modal analysis, the flat-ride (Olley) check and
exact time-domain runs over a bump or a random road.

Frames and signs: ISO 8855 (x forward, y left, z up). q = [z, θ, φ, z_fl, z_fr,
z_rl, z_rr(, z_seat)]: heave z [m, up], pitch θ [rad, + nose down: a right-hand turn
about +y], roll φ [rad, + left side up: about +x]. A body point at (x, y) from the CG
moves z − xθ + yφ (seed 003 Eq. 1–5, front axle at x = +a, rear at x = −b). Suspension
travel of a corner is z_wheel − z_body_point (+ = bump); the dynamic tyre load is
k_t(r − z_wheel) + c_t(ṙ − ż_wheel) (+ = more load); r is the road height under the
tyre. The rear wheels see the front track's road delayed by the wheelbase over the
speed.

Elements: a spring (the wheel rate) and a linear damper (the wheel damping) per
corner between body and wheel; an anti-roll bar per axle with roll stiffness K_bar
[N·m/rad], the moment of an axle with its wheels held when the body rolls, i.e. the
energy ½·(K_bar/t²)·(s_left − s_right)² of the two corners' travels s; the tyre a
spring (and an optional damper) to the road; the seat a spring and damper between the
seat mass and the body point below it. The matrices are built in CasADi from
:class:`RideParams`, so they serve symbols and numbers alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np
from scipy.linalg import eigh

from suspopt.dynamics import lti, quarter_car, road
from suspopt.dynamics.comfort import weighted_rms, weighted_rms_spectral
from suspopt.errors import InputError

DOF_NAMES = ("heave", "pitch", "roll", "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr")
CORNERS = ("fl", "fr", "rl", "rr")


@dataclass(frozen=True)
class Seat:
    """Driver seat (seed 003's 8th DOF): seat + driver mass on a spring and damper to
    the body point (x_m forward of the CG, y_m left of the centre plane) below it."""
    mass_kg: float
    stiffness_N_per_m: float
    damping_N_s_per_m: float
    x_m: float
    y_m: float


@dataclass(frozen=True)
class RideParams:
    """Parameters of the full-vehicle ride model, SI units (study files use mm and
    N/mm: convert at the boundary). Any field may be a CasADi symbol.

    Rates and damping are per corner **at the wheel** (the wheel rate, including the
    spring through its motion ratio; damping = damper rate · MR²); ``arb_*`` is the
    bar's roll stiffness of its axle [N·m/rad] (0: no bar). ``sprung_mass_kg`` is the
    body (without the unsprung corners, and without the seat mass when a seat is
    modelled); ``a_m``/``b_m`` the CG's distances to the front/rear axle; inertias
    about the sprung mass's CG. ``driver_x_m``/``driver_y_m`` place the driver (where
    comfort is evaluated) when no seat is modelled; with a seat, the seat mass is the
    driver.
    """
    sprung_mass_kg: float
    pitch_inertia_kg_m2: float
    roll_inertia_kg_m2: float
    a_m: float
    b_m: float
    track_front_m: float
    track_rear_m: float
    wheel_rate_front_N_per_m: float
    wheel_rate_rear_N_per_m: float
    damping_front_N_s_per_m: float
    damping_rear_N_s_per_m: float
    tyre_rate_front_N_per_m: float
    tyre_rate_rear_N_per_m: float
    unsprung_mass_front_kg: float
    unsprung_mass_rear_kg: float
    arb_front_N_m_per_rad: float = 0.0
    arb_rear_N_m_per_rad: float = 0.0
    tyre_damping_front_N_s_per_m: float = 0.0
    tyre_damping_rear_N_s_per_m: float = 0.0
    seat: Seat | None = None
    driver_x_m: float = 0.0
    driver_y_m: float = 0.0

    @classmethod
    def from_vehicle(cls, vehicle, *, seat: Seat | None = None, driver_x_m: float = 0.0,
                     driver_y_m: float = 0.0, tyre_damping_front_N_s_per_m: float = 0.0,
                     tyre_damping_rear_N_s_per_m: float = 0.0) -> "RideParams":
        """The ride model of a :class:`suspopt.dynamics.vehicle.Vehicle` (study units:
        mm, N/mm, N·m/deg) in SI. The body is the sprung mass, its CG station from the
        sprung corner masses (the whole vehicle's CG moved by the unsprung masses); the
        inertias are the vehicle's (they must be given or filled by the empirical
        formulas, which estimate the whole vehicle's). A seat's mass is taken from the
        sprung mass."""
        if vehicle.roll_inertia_kg_m2 is None or vehicle.pitch_inertia_kg_m2 is None:
            raise InputError("the ride model needs the roll and pitch inertias",
                             key="vehicle.roll_inertia_kg_m2")
        L = vehicle.wheelbase_mm / 1000
        ms_f = 2 * vehicle.sprung_corner_mass_kg("front")
        ms_r = 2 * vehicle.sprung_corner_mass_kg("rear")
        body = ms_f + ms_r - (0.0 if seat is None else seat.mass_kg)
        f, r = vehicle.front, vehicle.rear
        per_rad = 180 / math.pi
        return cls(
            sprung_mass_kg=body, pitch_inertia_kg_m2=vehicle.pitch_inertia_kg_m2,
            roll_inertia_kg_m2=vehicle.roll_inertia_kg_m2,
            a_m=L * ms_r / (ms_f + ms_r), b_m=L * ms_f / (ms_f + ms_r),
            track_front_m=f.track_mm / 1000, track_rear_m=r.track_mm / 1000,
            wheel_rate_front_N_per_m=1000 * f.wheel_rate_N_per_mm,
            wheel_rate_rear_N_per_m=1000 * r.wheel_rate_N_per_mm,
            damping_front_N_s_per_m=f.damping_N_s_per_m,
            damping_rear_N_s_per_m=r.damping_N_s_per_m,
            tyre_rate_front_N_per_m=1000 * f.tyre_rate_N_per_mm,
            tyre_rate_rear_N_per_m=1000 * r.tyre_rate_N_per_mm,
            unsprung_mass_front_kg=f.unsprung_mass_kg,
            unsprung_mass_rear_kg=r.unsprung_mass_kg,
            arb_front_N_m_per_rad=f.bar_N_m_per_deg * per_rad,
            arb_rear_N_m_per_rad=r.bar_N_m_per_deg * per_rad,
            tyre_damping_front_N_s_per_m=tyre_damping_front_N_s_per_m,
            tyre_damping_rear_N_s_per_m=tyre_damping_rear_N_s_per_m,
            seat=seat, driver_x_m=driver_x_m, driver_y_m=driver_y_m)

    @property
    def wheelbase_m(self):
        return self.a_m + self.b_m

    @property
    def n_dof(self) -> int:
        return 7 if self.seat is None else 8

    def dof_names(self) -> tuple[str, ...]:
        return DOF_NAMES + (("seat",) if self.seat is not None else ())

    def check(self) -> "RideParams":
        """Refuse non-physical numeric parameters (InputError naming the field);
        symbolic fields pass."""
        def bad(value, positive):
            if isinstance(value, (ca.SX, ca.MX)):
                return False
            v = float(value)
            return not math.isfinite(v) or (v <= 0 if positive else v < 0)

        for name, value in self.__dict__.items():
            if name == "seat":
                continue
            if name.startswith("driver_"):
                positive, nonneg = False, False
            else:
                nonneg = name.startswith(("arb_", "tyre_damping_", "damping_"))
                positive = not nonneg
            if (positive or nonneg) and bad(value, positive):
                raise InputError(f"must be {'> 0' if positive else '≥ 0'} and finite, "
                                 f"got {value}", key=name)
            if not (positive or nonneg) and not isinstance(value, (ca.SX, ca.MX)) \
                    and not math.isfinite(float(value)):
                raise InputError(f"must be finite, got {value}", key=name)
        if self.seat is not None:
            for name, positive in (("mass_kg", True), ("stiffness_N_per_m", True),
                                   ("damping_N_s_per_m", False)):
                if bad(getattr(self.seat, name), positive):
                    raise InputError(f"must be {'> 0' if positive else '≥ 0'}, got "
                                     f"{getattr(self.seat, name)}", key=f"seat.{name}")
        return self


def _corner_geometry(p: RideParams):
    """x, y of the four corners from the CG (fl, fr, rl, rr)."""
    x = [p.a_m, p.a_m, -p.b_m, -p.b_m]
    y = [p.track_front_m / 2, -p.track_front_m / 2, p.track_rear_m / 2,
         -p.track_rear_m / 2]
    return x, y


def _row(n, entries):
    r = [0.0] * n
    for i, v in entries:
        r[i] = v
    return r


def _mat(rows):
    return ca.vertcat(*[ca.horzcat(*r) for r in rows])


def _diag(v):
    return ca.diag(ca.vertcat(*v))


def matrices(p: RideParams):
    """(M, C, K, Bk, Bc) of M q'' + C q' + K q = Bk r + Bc r', r = [r_fl, r_fr, r_rl,
    r_rr] the road heights under the tyres [m]; CasADi (DM for numeric parameters)."""
    n = p.n_dof
    S = travel_matrix(p)                     # suspension travels s = S q
    W = _mat([_row(n, [(3 + i, 1.0)]) for i in range(4)])         # wheel heights
    k_s = [p.wheel_rate_front_N_per_m] * 2 + [p.wheel_rate_rear_N_per_m] * 2
    c_s = [p.damping_front_N_s_per_m] * 2 + [p.damping_rear_N_s_per_m] * 2
    k_t = [p.tyre_rate_front_N_per_m] * 2 + [p.tyre_rate_rear_N_per_m] * 2
    c_t = [p.tyre_damping_front_N_s_per_m] * 2 + [p.tyre_damping_rear_N_s_per_m] * 2
    K = S.T @ _diag(k_s) @ S + W.T @ _diag(k_t) @ W
    C = S.T @ _diag(c_s) @ S + W.T @ _diag(c_t) @ W
    for left, bar, track in ((0, p.arb_front_N_m_per_rad, p.track_front_m),
                             (2, p.arb_rear_N_m_per_rad, p.track_rear_m)):
        d = S[left, :] - S[left + 1, :]                           # s_left − s_right
        K = K + (bar / track ** 2) * (d.T @ d)
    masses = [p.sprung_mass_kg, p.pitch_inertia_kg_m2, p.roll_inertia_kg_m2,
              p.unsprung_mass_front_kg, p.unsprung_mass_front_kg,
              p.unsprung_mass_rear_kg, p.unsprung_mass_rear_kg]
    if p.seat is not None:
        s = p.seat
        masses.append(s.mass_kg)
        e = _mat([_row(n, [(0, -1.0), (1, s.x_m), (2, -s.y_m), (7, 1.0)])])  # seat − body
        K = K + s.stiffness_N_per_m * (e.T @ e)
        C = C + s.damping_N_s_per_m * (e.T @ e)
    M = _diag(masses)
    return M, C, K, W.T @ _diag(k_t), W.T @ _diag(c_t)


def travel_matrix(p: RideParams):
    """S with s = S q, the four corners' suspension travels (+ = bump) [m]."""
    n = p.n_dof
    x, y = _corner_geometry(p)
    return _mat([_row(n, [(0, -1.0), (1, x[i]), (2, -y[i]), (3 + i, 1.0)]) for i in range(4)])


def driver_row(p: RideParams):
    """The row d with the driver's vertical displacement d·q (the seat mass, or the
    body point at the driver's position)."""
    n = p.n_dof
    if p.seat is not None:
        return ca.DM(_row(n, [(7, 1.0)])).T
    return _mat([_row(n, [(0, 1.0), (1, -p.driver_x_m), (2, p.driver_y_m)])])


def _numeric_matrices(p: RideParams):
    return [np.array(ca.DM(X), dtype=float) for X in matrices(p)]


# -- modal analysis --------------------------------------------------------------------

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
        axle = "front" if i == 3 else "rear"
        same = np.real(shape[i] * np.conj(shape[i + 1])) > 0
        return f"{axle}_wheel_hop" if same else f"{axle}_wheel_tramp"
    return top


def modes(p: RideParams) -> list[Mode]:
    """The vibration modes, lowest natural frequency first: one per complex-conjugate
    eigenvalue pair of the state matrix; an overdamped DOF shows as two real roots
    (ζ = 1 each, two entries). Numeric parameters only."""
    M, C, K, Bk, Bc = _numeric_matrices(p.check())
    n = M.shape[0]
    A = np.asarray(lti.state_space(*(ca.DM(X) for X in (M, C, K, Bk, Bc)))[0])
    lam, vec = np.linalg.eig(A)
    w_und, phi_und = eigh(K, M)
    w_und = np.sqrt(np.maximum(w_und, 0.0))
    names = p.dof_names()
    mass_norm = np.sqrt(np.einsum("ij,ij->j", phi_und, M @ phi_und))
    out = []
    for j in np.argsort(np.abs(lam)):
        if lam[j].imag < -1e-9 * abs(lam[j]):     # the conjugate of a listed root
            continue
        v = vec[:n, j]
        v = v / v[np.argmax(np.abs(v))]
        ke = np.abs(v) ** 2 * np.diag(M)
        energy = dict(zip(names, ke / ke.sum()))
        # the undamped mode with the largest mass-weighted overlap with this shape
        overlap = np.abs(phi_und.T @ M @ v) / mass_norm / np.sqrt(np.real(
            np.conj(v) @ M @ v))
        ju = int(np.argmax(overlap))
        out.append(Mode(_classify(energy, v), abs(lam[j]) / (2 * math.pi),
                        abs(lam[j].imag) / (2 * math.pi), -lam[j].real / abs(lam[j]),
                        w_und[ju] / (2 * math.pi), v, energy))
    return sorted(out, key=lambda m: m.natural_frequency_hz)


def mode_of_kind(mode_list: list[Mode], kind: str) -> Mode:
    """The lowest mode of a kind ('heave', 'pitch', 'roll', 'front_wheel_hop', ...)."""
    for m in mode_list:
        if m.kind == kind:
            return m
    raise InputError(f"no {kind} mode among {[m.kind for m in mode_list]}", key="kind")


# -- flat ride (Olley) -----------------------------------------------------------------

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


def flat_ride_check(p: RideParams, *, rear_to_front=(1.1, 1.2),
                    pitch_to_heave_max=1.2, max_frequency_hz: float | None = None) -> FlatRide:
    """Olley's flat-ride check of a design (numeric parameters). ``max_frequency_hz``:
    optional ceiling on the heave and pitch frequencies (Olley's 1.3 Hz for passenger
    cars)."""
    L = float(p.wheelbase_m)
    m = float(p.sprung_mass_kg)
    # static corner sprung masses from the moment balance about each axle
    ms_f, ms_r = m * float(p.b_m) / L / 2, m * float(p.a_m) / L / 2
    f_front = quarter_car.two_dof_natural_frequencies_hz(
        ms_f, float(p.unsprung_mass_front_kg), float(p.wheel_rate_front_N_per_m),
        float(p.tyre_rate_front_N_per_m))[0]
    f_rear = quarter_car.two_dof_natural_frequencies_hz(
        ms_r, float(p.unsprung_mass_rear_kg), float(p.wheel_rate_rear_N_per_m),
        float(p.tyre_rate_rear_N_per_m))[0]
    ml = modes(p)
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
    di = float(p.pitch_inertia_kg_m2) / (m * float(p.a_m) * float(p.b_m))
    return FlatRide(f_front, f_rear, ratio, fh, fp, fr, p2h, di, checks)


# -- time domain -----------------------------------------------------------------------

@dataclass(frozen=True)
class RideResponse:
    """A time-domain run. Arrays over the time grid ``t_s``:
    ``q`` displacements (N×n, DOF order of the params), ``heave_acc_m_s2``,
    ``pitch_acc_rad_s2``, ``roll_acc_rad_s2``, ``driver_acc_m_s2`` (seat or body point),
    ``travel_m`` (N×4, fl fr rl rr, + = bump), ``tyre_load_N`` (N×4, dynamic part,
    + = more load), ``road_m`` (N×4 road heights under the tyres); and the driver's
    ISO 2631-1 Wk-weighted RMS ``driver_aw_m_s2`` over the run."""
    t_s: np.ndarray
    q: np.ndarray
    heave_acc_m_s2: np.ndarray
    pitch_acc_rad_s2: np.ndarray
    roll_acc_rad_s2: np.ndarray
    driver_acc_m_s2: np.ndarray
    travel_m: np.ndarray
    tyre_load_N: np.ndarray
    road_m: np.ndarray
    driver_aw_m_s2: float

    def peak(self, name: str) -> float:
        """Largest absolute value of an array field."""
        return float(np.max(np.abs(getattr(self, name))))


@lru_cache(maxsize=None)
def _output_function(n: int) -> ca.Function:
    """(M, C, K, Bk, Bc, S, kt, ct, d) → (A, B, Cy, Dy): state space and the outputs
    y = [q'' (n), s (4), tyre load (4), driver acceleration (1)] = Cy x + Dy u,
    x = [q; q'], u = [r; r']."""
    M, C, K = (ca.SX.sym(s, n, n) for s in "MCK")
    Bk, Bc, S = ca.SX.sym("Bk", n, 4), ca.SX.sym("Bc", n, 4), ca.SX.sym("S", 4, n)
    kt, ct, d = ca.SX.sym("kt", 4), ca.SX.sym("ct", 4), ca.SX.sym("d", 1, n)
    A, B = lti.state_space(M, C, K, Bk, Bc)
    Ca, Da = A[n:, :], B[n:, :]
    W = ca.horzcat(ca.DM.zeros(4, 3), ca.DM.eye(4), ca.DM.zeros(4, n - 7))
    Z4 = ca.DM.zeros(4, n)
    Cy = ca.vertcat(Ca, ca.horzcat(S, Z4), ca.horzcat(-ca.diag(kt) @ W, -ca.diag(ct) @ W),
                    d @ Ca)
    Dy = ca.vertcat(Da, ca.DM.zeros(4, 8), ca.horzcat(ca.diag(kt), ca.diag(ct)), d @ Da)
    return ca.Function("ride_ss", [M, C, K, Bk, Bc, S, kt, ct, d], [A, B, Cy, Dy])


def state_space(p: RideParams):
    """(A, B, Cy, Dy) of the model, x = [q; q'], u = [r (4); r' (4)], outputs
    y = [q'' (n), travel (4), tyre load (4), driver acceleration]; numpy arrays."""
    Ms = matrices(p.check())
    kt = [p.tyre_rate_front_N_per_m] * 2 + [p.tyre_rate_rear_N_per_m] * 2
    ct = [p.tyre_damping_front_N_s_per_m] * 2 + [p.tyre_damping_rear_N_s_per_m] * 2
    out = _output_function(p.n_dof)(*Ms, travel_matrix(p), ca.vertcat(*kt),
                                    ca.vertcat(*ct), driver_row(p))
    return tuple(np.array(X, dtype=float) for X in out)


def time_grid(speed_m_s: float, wheelbase_m: float, t_end_s: float, dt_max_s: float):
    """(dt, delay steps): the largest step ≤ dt_max with the wheelbase delay L/V an
    integer number of steps, so the rear input is the front input shifted exactly."""
    delay = wheelbase_m / speed_m_s
    steps = max(1, math.ceil(delay / dt_max_s - 1e-9))
    return delay / steps, steps


def road_inputs(left, right, speed_m_s: float, wheelbase_m: float, t_end_s: float,
                dt_max_s: float = 1e-3):
    """Road heights under the four tyres on the time grid: (t, r (N×4), r' (N×4), dt).

    ``left``/``right``: callables x [m] → height [m] (numpy-vectorised) along the left
    and right wheel tracks, the front axle at x = V·t (the rear at V·t − L). The road is
    sampled once on x_k = V·(k·dt) for k ≥ −delay steps; the rear columns are the
    front's samples shifted by the delay, exactly. r' is the centred difference of the
    samples (only a tyre damper uses it)."""
    if not (speed_m_s > 0 and t_end_s > 0 and dt_max_s > 0):
        raise InputError("speed, duration and time step must be positive", key="speed_m_s")
    dt, nd = time_grid(speed_m_s, wheelbase_m, t_end_s, dt_max_s)
    N = int(math.floor(t_end_s / dt + 1e-9)) + 1
    k = np.arange(-nd, N)
    x = speed_m_s * dt * k
    zl, zr = np.asarray(left(x), float), np.asarray(right(x), float)
    r = np.column_stack([zl[nd:], zr[nd:], zl[:N], zr[:N]])
    rd = np.gradient(np.column_stack([zl, zr]), dt, axis=0)
    rdot = np.column_stack([rd[nd:, 0], rd[nd:, 1], rd[:N, 0], rd[:N, 1]])
    return dt * np.arange(N), r, rdot, dt


def ride_response(p: RideParams, speed_m_s: float, left, right=None, *, t_end_s: float,
                  dt_max_s: float = 1e-3, comfort_skip_s: float = 0.0) -> RideResponse:
    """Time-domain response from rest to the road ``left``/``right`` (callables of the
    distance along the track [m]; ``right`` defaults to ``left``) at speed V [m/s] for
    t_end [s]. Linear model, exact discretisation (matrix exponential, input linear
    between samples) on a grid whose step fits the wheelbase delay an integer number
    of times (:func:`time_grid`)."""
    right = left if right is None else right
    t, r, rdot, dt = road_inputs(left, right, speed_m_s, float(p.wheelbase_m), t_end_s,
                                 dt_max_s)
    A, B, Cy, Dy = state_space(p)
    u = np.hstack([r, rdot])
    x, y = lti.simulate(A, B, Cy, Dy, u, dt)
    n = p.n_dof
    acc = y[:, :n]
    driver = y[:, n + 8]
    return RideResponse(t, x[:, :n], acc[:, 0], acc[:, 1], acc[:, 2], driver,
                        y[:, n:n + 4], y[:, n + 4:n + 8], r,
                        weighted_rms(driver, dt, "Wk", skip_s=comfort_skip_s))


def bump_response(p: RideParams, speed_kmh: float = 30.0, bump: road.SpeedBump | None = None,
                  *, t_end_s: float = 10.0, dt_max_s: float = 1e-3) -> RideResponse:
    """The run over a speed bump across the whole road (both tracks), seed 003's
    1.20 m × 70 mm at 30 km/h by default."""
    bump = road.SpeedBump() if bump is None else bump
    return ride_response(p, speed_kmh / 3.6, bump, bump, t_end_s=t_end_s, dt_max_s=dt_max_s)


def random_road_response(p: RideParams, speed_kmh: float, gd_n0_m3: float, *, seed: int,
                         t_end_s: float, identical_tracks: bool = False,
                         dt_max_s: float = 1e-3, band=road.ISO8608_BAND_CYCLES_PER_M,
                         comfort_skip_s: float = 2.0) -> RideResponse:
    """The run over an ISO 8608 random road; the left and right tracks independent
    realisations (seeds ``seed``, ``seed + 1``) or the same one."""
    left = road.RandomRoad.iso8608(gd_n0_m3, seed=seed, band=band)
    right = left if identical_tracks else road.RandomRoad.iso8608(gd_n0_m3, seed=seed + 1,
                                                                  band=band)
    return ride_response(p, speed_kmh / 3.6, left, right, t_end_s=t_end_s,
                         dt_max_s=dt_max_s, comfort_skip_s=comfort_skip_s)


# -- spectral RMS ----------------------------------------------------------------------

TRACKS = {"left": ((0, False), (2, True)), "right": ((1, False), (3, True)),
          "both": ((0, False), (1, False), (2, True), (3, True))}


def track_frf(p: RideParams, speed_m_s, f_grid_hz, track: str = "left") -> dict:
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
    M, C, K, Bk, Bc = matrices(p)
    Xre, Xim = lti.frf(M, C, K, Bk, Bc, w)          # n × (4·Nf), input-major per ω
    tau = p.wheelbase_m / speed_m_s
    delay = (ca.cos(ca.DM(w) * tau).T, -ca.sin(ca.DM(w) * tau).T)    # e^{−iωτ}, rows
    n = p.n_dof
    S, d = travel_matrix(p), driver_row(p)
    kt = [p.tyre_rate_front_N_per_m] * 2 + [p.tyre_rate_rear_N_per_m] * 2
    ct = [p.tyre_damping_front_N_s_per_m] * 2 + [p.tyre_damping_rear_N_s_per_m] * 2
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


def spectral_rms(p: RideParams, speed_m_s, gd_n0_m3, f_grid_hz, *,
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
        for key, val in track_frf(p, speed_m_s, f, track).items():
            psd[key] = psd.get(key, 0) + lti.c_abs2(val)
    res = {key: weighted_rms_spectral((val * G.T).T, f, None) for key, val in psd.items()}
    res["driver_aw"] = weighted_rms_spectral((psd["driver_acceleration"] * G.T).T, f,
                                             weighting)
    res["travel"] = ca.vertcat(*[res.pop(f"travel_{c}") for c in CORNERS])
    res["tyre_load"] = ca.vertcat(*[res.pop(f"tyre_load_{c}") for c in CORNERS])
    return {k: lti.numeric(v) for k, v in res.items()}
