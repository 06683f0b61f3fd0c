"""Fixed-step RK4 of the handling model, compiled and repeated with ``mapaccum``; the
steering open loop (a steering-wheel trace) or from the preview driver."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ...errors import InputError
from ...kinematics.compiled import compiled
from .equations import N_STATE, STATE_NAMES, Y_NAMES, rhs_function
from .params import P_NAMES, HandlingVehicle, params_vector

DT = 1e-3               # s; RK4 stable while U/σ·DT and the body modes stay far below 2.8
CHUNK = 1000            # steps per compiled call
N_TRANS = 4             # S-curve transitions of the driver's path
D_NAMES = ("on", "preview_m", "gain", "max_sw")


def path_y(x, path):
    """The path's lateral position at x: y0 + Σ Δy_k·S((x − x_s,k)/(x_e,k − x_s,k)),
    S the S-curve of two parabolas (S(u) = 2u² to u = ½, 1 − 2(1 − u)² after, clipped
    to [0, 1]): the transition of least peak curvature, 4·Δy/ℓ², for its length ℓ.
    ``path`` = [y0, (x_s, x_e, Δy) × :data:`N_TRANS`]; floats or CasADi."""
    y = path[0]
    for k in range(N_TRANS):
        xs, xe, dy = path[1 + 3 * k], path[2 + 3 * k], path[3 + 3 * k]
        u = ca.fmin(ca.fmax((x - xs) / (xe - xs), 0), 1)
        y = y + dy * ca.if_else(u < 0.5, 2 * u ** 2, 1 - 2 * (1 - u) ** 2)
    return y


def driver_steer(x, D, path, P):
    """The preview driver's steering-wheel angle (rad) at state x.

    Single-point preview: the path point at the preview distance l_p ahead along the
    heading, x_p = X + l_p·cos ψ, its lateral offset in the vehicle frame
    e_p = −(x_p − X)·sin ψ + (y_path(x_p) − Y)·cos ψ (≈ e_y + l_p·(ψ_path − ψ): the
    lateral error at the preview point plus the heading error weighted by l_p); the arc
    through it has curvature κ = 2·e_p/l_p² (pure pursuit), steered with the steady-state
    gain of the linear car: δ = gain·(L + K_us·U²)·κ, K_us the tyres' understeer
    (W_f/C_f − W_r/C_r per m/s²); δ_sw = δ/ratio, limited to ±max_sw."""
    p = dict(zip(P_NAMES, ca.vertsplit(P)))
    d = dict(zip(D_NAMES, ca.vertsplit(D)))
    X, Y, psi = x[8], x[9], x[10]
    lp = d["preview_m"]
    xp = X + lp * ca.cos(psi)
    ep = -(xp - X) * ca.sin(psi) + (path_y(xp, path) - Y) * ca.cos(psi)
    kappa = 2 * ep / lp ** 2
    delta = d["gain"] * (p["a"] + p["b"] + p["Kus"] * p["U"] ** 2) * kappa
    sw = delta / p["ratio"]
    return d["on"] * ca.fmin(ca.fmax(sw, -d["max_sw"]), d["max_sw"])


def _step(x, P, u, D, path, h):
    """One RK4 step: the open-loop steering-wheel angle linear from u[0] to u[1] over
    the step, plus the driver's at each stage (``D`` None: open loop only)."""
    f = rhs_function()

    def sw(xs, frac):
        open_loop = u[0] + frac * (u[1] - u[0])
        return open_loop if D is None else open_loop + driver_steer(xs, D, path, P)
    d1 = sw(x, 0.0)
    k1, y = f(x, d1, P)
    k2, _ = f(x + h / 2 * k1, sw(x + h / 2 * k1, 0.5), P)
    k3, _ = f(x + h / 2 * k2, sw(x + h / 2 * k2, 0.5), P)
    k4, _ = f(x + h * k3, sw(x + h * k3, 1.0), P)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), ca.vertcat(y, d1)


@lru_cache(maxsize=2)
def step_function(closed: bool) -> ca.Function:
    """(x, P, u, D, path) -> (x after DT, [outputs; δ_sw] at x); open loop (D and
    path unused) or with the driver."""
    x, P = ca.SX.sym("x", N_STATE), ca.SX.sym("P", len(P_NAMES))
    u, D = ca.SX.sym("u", 2), ca.SX.sym("D", len(D_NAMES))
    path = ca.SX.sym("path", 1 + 3 * N_TRANS)
    name = "handling_driver_step" if closed else "handling_step"
    return ca.Function(name, [x, P, u, D, path],
                       list(_step(x, P, u, D if closed else None, path, DT)))


@lru_cache(maxsize=2)
def _integrator(closed: bool) -> ca.Function:
    """CHUNK steps as one call, compiled to C once per machine (cached library)."""
    return compiled(step_function(closed).mapaccum("handling_run", CHUNK))


@dataclass(frozen=True)
class Driver:
    """The preview driver (:func:`driver_steer`): preview time (s, the distance
    U·preview_time_s), gain on the linear car's steady-state steer, steering-wheel
    limit (rad). The defaults clear the ISO 3888-2 cones with the seed 001-sized car
    at 60 km/h (0.79 g peak); 0.30 s does too, while 0.40 s, or a gain of 0.8 or 1.2
    at 0.35 s, touches one cone: the margin is thin, as the manoeuvre is meant to be."""

    preview_time_s: float = 0.35
    gain: float = 1.0
    max_sw_rad: float = math.radians(720.0)


@dataclass
class Run:
    """A simulated run: time, states and outputs (:data:`STATE_NAMES`,
    :data:`Y_NAMES`, and ``delta_sw``) at the start of each step."""

    t: np.ndarray
    states: dict[str, np.ndarray]
    outputs: dict[str, np.ndarray]
    speed: float

    def __getitem__(self, name: str) -> np.ndarray:
        return self.outputs[name] if name in self.outputs else self.states[name]


def simulate(vehicle: HandlingVehicle, speed_m_s: float, t_end_s: float,
             steer=None, driver: Driver | None = None, path=None,
             x0: np.ndarray | None = None) -> Run:
    """Run at constant speed for t_end: ``steer`` a callable t -> steering-wheel angle
    (rad, vectorised) added to the driver's (``driver`` following ``path``, a
    :class:`Path`), from rest in yaw and roll at the origin heading +X (or ``x0``)."""
    P = params_vector(vehicle, speed_m_s)
    n = max(1, math.ceil(t_end_s / DT - 1e-9))
    chunks = math.ceil((n + 1) / CHUNK)
    t = DT * np.arange(chunks * CHUNK + 1)
    sw = np.zeros_like(t) if steer is None else np.asarray(steer(t), float) + 0 * t
    if driver is None:
        D, path_v = np.zeros(len(D_NAMES)), Path().vector()
    else:
        D = np.array([1.0, driver.preview_time_s * speed_m_s, driver.gain, driver.max_sw_rad])
        path_v = (path or Path()).vector()
    x = np.zeros(N_STATE) if x0 is None else np.asarray(x0, float)
    run = _integrator(driver is not None)
    xs, ys = [x[:, None]], []
    for c in range(chunks):
        k = c * CHUNK
        u = np.vstack([sw[k:k + CHUNK], sw[k + 1:k + CHUNK + 1]])
        Xc, Yc = run(x, P, u, D, path_v)
        xs.append(Xc.full())
        ys.append(Yc.full())
        x = xs[-1][:, -1]
    Xs, Ys = np.hstack(xs)[:, :n + 1], np.hstack(ys)[:, :n + 1]
    states = {k: Xs[i] for i, k in enumerate(STATE_NAMES)}
    outputs = {k: Ys[i] for i, k in enumerate(Y_NAMES + ("delta_sw",))}
    return Run(t[:n + 1], states, outputs, speed_m_s)


@dataclass(frozen=True)
class Path:
    """The driver's path (:func:`path_y`): ``y0`` and up to :data:`N_TRANS`
    transitions (x_s, x_e, Δy), m."""

    y0: float = 0.0
    transitions: tuple[tuple[float, float, float], ...] = ()

    def vector(self) -> np.ndarray:
        if len(self.transitions) > N_TRANS:
            raise InputError(f"at most {N_TRANS} transitions", key="path")
        out = [self.y0]
        for k in range(N_TRANS):
            xs, xe, dy = self.transitions[k] if k < len(self.transitions) else (0.0, 1.0, 0.0)
            if not xe > xs:
                raise InputError("a transition must end after it starts", key="path")
            out += [xs, xe, dy]
        return np.array(out, float)

    def y(self, x) -> np.ndarray:
        f = np.vectorize(lambda s: float(path_y(s, self.vector())))
        return f(np.asarray(x, float))
