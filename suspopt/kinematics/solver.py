"""Continuation solver: sweeps of wheel travel, rack travel and body roll.

The fast path runs a whole continuation path (tangent predictor + Newton per station)
as one compiled ``mapaccum`` call. Every station's closure residual and assembly-branch
signs are checked afterwards; a path that fails them is re-solved by a careful
continuation with step halving, which either succeeds or locates the position the
geometry cannot reach, and says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pandas as pd

from ..errors import KinematicsError
from ..geometry import HardpointSet
from .compiled import compiled
from .metrics import METRICS, ackermann, axle_roll_centre
from .model import KinematicModel, model_for
from .templates import Corner

TOL_MM = 1e-10            # closure residual accepted (link-length error, mm)
MIN_STEP = 1e-4           # smallest continuation step (mm) before giving up
INPUT_COLUMNS = ("travel_mm", "rack_mm", "roll_deg", "wheel_travel_mm")
BRANCH_NAMES = {"double_wishbone": ("lower arm", "upper arm", "tie rod"),
                "macpherson": ("lower arm", "strut", "tie rod")}

_ack_sym = [ca.SX.sym(n) for n in ("dl", "dr", "t", "L")]
_ACKERMANN = ca.Function("ackermann", _ack_sym, list(ackermann(*_ack_sym)))
_rc_sym = [ca.SX.sym(n) for n in ("y1", "z1", "h1", "y2", "z2", "h2")]
_AXLE_RC = ca.Function("axle_rc", _rc_sym, list(axle_roll_centre(*_rc_sym)))


@dataclass
class Solution:
    """Solved poses of a set of stations (columns), with the inputs that produced them."""

    travel_mm: np.ndarray        # requested (heave) travel
    rack_mm: np.ndarray
    roll_deg: np.ndarray
    wheel_travel_mm: np.ndarray  # body-relative wheel-centre travel actually solved
    q: np.ndarray                # 6 x N knuckle poses
    max_residual_mm: float = 0.0


class CornerSolver:
    """Numeric kinematics of one hardpoint set (compiled, cached per model)."""

    def __init__(self, hp: HardpointSet):
        self.hp = hp
        self.model: KinematicModel = model_for(hp)
        m = self.model
        self.p = m.pack(hp)
        self.veh = m.vehicle_vector(hp)
        self._fast = _compiled_parts(m)
        self._tiles = {}
        self._design = None
        self.branch0 = np.sign(np.array(m.branch(np.zeros(6), 0.0, self.p)).ravel())
        if np.any(self.branch0 == 0):
            raise KinematicsError("the design position sits on a dead point (a link is "
                                  "tangent to its circle)", file=hp.file)

    # -- solving --------------------------------------------------------------------------
    def solve(self, travel_mm, rack_mm=0.0, roll_deg=0.0) -> Solution:
        """Solve the stations given by broadcasting travel, rack and roll arrays."""
        t, r, f = np.broadcast_arrays(np.atleast_1d(np.asarray(travel_mm, float)),
                                      np.atleast_1d(np.asarray(rack_mm, float)),
                                      np.atleast_1d(np.asarray(roll_deg, float)))
        t, r, f = t.ravel(), r.ravel(), f.ravel()
        for name, arr in (("travel", t), ("rack", r), ("roll", f)):
            if not np.all(np.isfinite(arr)):
                raise KinematicsError(f"{name} values must be finite", file=self.hp.file,
                                      key=f"--{name}")
        if np.any(np.abs(f) >= 45):
            raise KinematicsError("roll angles must be within ±45 deg", file=self.hp.file,
                                  key="--roll")
        n = len(t)
        zt = t
        if np.any(f != 0):
            zt = t + np.array(self._fast["roll_travel"](n)(np.radians(f)[None, :],
                                                           self._tile(n))).ravel()
        q = np.zeros((6, n))
        racks = np.unique(r)
        if np.any(racks != 0):
            q_rack, worst = self._path(np.zeros(6), 0.0, 0.0, np.zeros_like(racks), racks,
                                       what="rack")
        else:
            q_rack, worst = np.zeros((6, 1)), 0.0
        for j, rv in enumerate(racks):
            idx = np.nonzero(r == rv)[0] if len(racks) > 1 else slice(None)
            zs, pos = np.unique(zt[idx], return_inverse=True)
            try:
                qz, res = self._path(q_rack[:, j], 0.0, rv, zs, np.full_like(zs, rv),
                                     what="travel")
            except KinematicsError as err:
                raise self._with_roll(err, t, f, zt) from None
            worst = max(worst, res)
            q[:, idx] = qz[:, pos]
        return Solution(t, r, f, zt, q, worst)

    def _path(self, q0, z0, r0, zs, rs, what):
        """Solve stations (zs, rs) by continuation from the solved point (q0, z0, r0).
        Stations are visited outward from the start in both directions."""
        n = len(zs)
        out = np.zeros((6, n))
        key = zs - z0 if what == "travel" else rs - r0
        worst = 0.0
        for sel in (np.nonzero(key >= 0)[0], np.nonzero(key < 0)[0][::-1]):
            if len(sel) == 0:
                continue
            sel = sel[np.argsort(np.abs(key[sel]), kind="stable")]
            U = np.vstack([zs[sel], rs[sel]])
            Q, res = self._fast_path(q0, z0, r0, U)
            if Q is None:
                Q, res = self._careful_path(q0, z0, r0, U, what)
            out[:, sel] = Q
            worst = max(worst, res)
        return out, worst

    def _fast_path(self, q0, z0, r0, U):
        n = U.shape[1]
        acc = self._fast["accumulator"](n)
        _, Y = acc(np.concatenate([q0, [z0, r0]]), U, self._tile(n))
        Y = np.array(Y)
        res = Y[6]
        signs = np.sign(Y[7:])
        if not np.all(np.isfinite(Y)) or res.max() > TOL_MM or \
                np.any(signs != self.branch0[:, None]):
            return None, None
        return Y[:6], float(res.max())

    def _careful_path(self, q0, z0, r0, U, what):
        """Python continuation with step halving; raises where the geometry fails."""
        q, z, r = np.array(q0, float), float(z0), float(r0)
        out = np.zeros((6, U.shape[1]))
        worst = 0.0
        for k in range(U.shape[1]):
            zt, rt = U[:, k]
            h = 1.0
            while (z, r) != (zt, rt):
                zn, rn = z + h * (zt - z), r + h * (rt - r)
                qn, ok, res = self._newton(q, z, r, zn, rn)
                if ok:
                    q, z, r = qn, zn, rn
                    worst = max(worst, res)
                    h = min(1.0, 2 * h)
                    continue
                h *= 0.5
                if h * max(abs(zt - z), abs(rt - r)) < MIN_STEP:
                    raise self._unreachable(what, zt, rt, z, r, qn)
            out[:, k] = q
        return out, worst

    def _newton(self, q, z, r, zn, rn):
        """Predictor-corrector from (q, z, r) to (zn, rn)."""
        fn = self.model.residual
        res, J = (np.array(a) for a in fn(q, z, r, self.p))
        Ju = self.model.input_jacobian(q, z, r, self.p)
        try:
            qn = q - np.linalg.solve(J, res.ravel() + np.array(Ju) @ np.array([zn - z, rn - r]))
        except np.linalg.LinAlgError:
            return q, False, np.inf
        for _ in range(30):
            res, J = (np.array(a) for a in fn(qn, zn, rn, self.p))
            res = res.ravel()
            nr = float(np.max(np.abs(res)))
            if not np.isfinite(nr) or nr > 1e3:
                return qn, False, nr
            if nr <= TOL_MM:
                signs = np.sign(np.array(self.model.branch(qn, rn, self.p)).ravel())
                return qn, bool(np.all(signs == self.branch0)), nr
            try:
                dq = np.linalg.solve(J, res)
            except np.linalg.LinAlgError:
                return qn, False, nr
            if np.linalg.cond(J) > 1e12:
                return qn, False, nr
            qn = qn - dq
        return qn, False, nr

    def _unreachable(self, what, zt, rt, z, r, q_fail):
        signs = np.sign(np.array(self.model.branch(q_fail, rt, self.p)).ravel())
        flipped = [BRANCH_NAMES[self.hp.type][i] for i in np.nonzero(signs != self.branch0)[0]]
        # the reach is printed rounded toward the design position, so it is reachable
        trunc = lambda v: math.trunc(v * 100) / 100  # noqa: E731
        if what == "travel":
            asked, got = f"wheel travel {zt:+.2f} mm", f"{trunc(z):+.2f} mm"
        else:
            asked, got = f"rack travel {rt:+.2f} mm", f"{trunc(r):+.2f} mm"
        why = (f"the {', '.join(flipped)} would pass its dead point (assembly-branch change)"
               if flipped else "the linkage cannot close")
        err = KinematicsError(f"{asked}, out of reach: {why}; the geometry reaches "
                              f"{got} at most in that direction", file=self.hp.file,
                              key=f"--{what}")
        err.station = zt if what == "travel" else None
        return err

    @staticmethod
    def _with_roll(err, t, f, zt):
        """Name the travel and roll that asked for an unreachable wheel travel."""
        if not np.any(f != 0) or err.station is None:
            return err
        k = int(np.argmin(np.abs(zt - err.station)))
        return KinematicsError(f"travel {t[k]:+.2f} mm at roll {f[k]:+.2f} deg needs "
                               f"{err.reason}", file=err.file, key="--travel/--roll")

    def _tile(self, n, vec=None):
        vec = self.p if vec is None else vec
        key = (n, id(vec))
        if key not in self._tiles:               # converted once: CasADi copies numpy
            self._tiles[key] = ca.DM(np.tile(vec[:, None], (1, n)))
        return self._tiles[key]

    # -- metrics --------------------------------------------------------------------------
    def metrics(self, sol: Solution) -> pd.DataFrame:
        """Metric table of solved stations (DESIGN.md column names)."""
        n = sol.q.shape[1]
        M = np.array(self._fast["metrics"](n)(sol.q, sol.wheel_travel_mm, sol.rack_mm,
                                               np.radians(sol.roll_deg), self._tile(n),
                                               self._tile(n, self.veh)))
        data = np.vstack([sol.travel_mm, sol.rack_mm, sol.roll_deg, sol.wheel_travel_mm, M])
        return pd.DataFrame(data.T, columns=INPUT_COLUMNS + tuple(METRICS))

    def sweep(self, travel_mm=0.0, rack_mm=0.0, roll_deg=0.0) -> pd.DataFrame:
        """Full-factorial sweep over travel x rack x roll (row order: roll, rack, travel
        with travel fastest).

        Columns: the inputs, :data:`METRICS`, then the axle metrics that need the opposite
        corner (solved as this corner's mirror image): ``ackermann_pct`` and
        ``turning_circle_m`` (rows with rack travel), ``axle_rc_height_mm`` and
        ``axle_rc_lateral_mm`` (roll centre from both corners' force lines).
        """
        T, R, F = np.meshgrid(np.atleast_1d(travel_mm), np.atleast_1d(rack_mm),
                              np.atleast_1d(roll_deg), indexing="ij")
        t, r, f = (a.transpose(2, 1, 0).ravel() for a in (T, R, F))
        sol = self.solve(t, r, f)
        df = self.metrics(sol)
        worst = sol.max_residual_mm
        # the opposite wheel at a station is this corner's mirror image at (-rack, -roll)
        if np.any(r != 0) or np.any(f != 0):
            mirror_sol = self.solve(t, -r, -f)
            other = self.metrics(mirror_sol)
            worst = max(worst, mirror_sol.max_residual_mm)
        else:
            other = df
        pct, circle = self.ackermann(df["road_wheel_angle_deg"].to_numpy(),
                                     -other["road_wheel_angle_deg"].to_numpy())
        df["ackermann_pct"] = np.where(r != 0, pct, np.nan)
        df["turning_circle_m"] = np.where(r != 0, circle, np.nan)
        y, h = (np.array(a).ravel() for a in _AXLE_RC.map(len(df))(
            df["contact_point_y_mm"].to_numpy(), df["contact_point_z_mm"].to_numpy(),
            df["rc_height_mm"].to_numpy(), -other["contact_point_y_mm"].to_numpy(),
            other["contact_point_z_mm"].to_numpy(), other["rc_height_mm"].to_numpy()))
        df["axle_rc_height_mm"] = h
        df["axle_rc_lateral_mm"] = y
        df.attrs["max_residual_mm"] = worst
        return df

    def ackermann(self, delta_this, delta_other):
        n = len(delta_this)
        track = 2 * float(self.design()["half_track_mm"])
        L = self.hp.vehicle.wheelbase_mm or float("nan")
        pct, circle = _ACKERMANN.map(n)(delta_this, delta_other, track, L)
        return np.array(pct).ravel(), np.array(circle).ravel()

    def design(self) -> dict[str, float]:
        """Metrics at the design position."""
        if self._design is None:
            m = np.array(self.model.metrics(np.zeros(6), 0.0, 0.0, 0.0, self.p, self.veh))
            self._design = dict(zip(METRICS, m.ravel().tolist()))
        return dict(self._design)

    def points(self, q, rack=0.0) -> dict[str, np.ndarray]:
        """Positions (ISO 8855 mm) of the moving points at pose q."""
        out = np.array(self._fast["points"](q, rack, self.p)).reshape(-1, 3)
        return dict(zip(self._fast["point_names"], out))


def _compiled_parts(m: KinematicModel) -> dict:
    """Compiled step/metrics plus helpers, built once per model (kept on the model)."""
    if getattr(m, "_numeric_parts", None) is not None:
        return m._numeric_parts

    step = compiled(m.step)
    metrics = compiled(m.metrics)
    q, r = ca.SX.sym("q", 6), ca.SX.sym("r")
    p = ca.SX.sym("p", m.n_p)
    P, _ = m._unpack(p)
    moving = Corner(m.kind, P, q, r, m.side_sign, m.spring_lower_body).moving_points()
    parts = {
        "accumulator": _BySize(lambda n: step.mapaccum("path", n, [0], [0])),
        "metrics": _BySize(metrics.map),
        "roll_travel": _BySize(m.roll_travel.map),
        "points": ca.Function("points", [q, r, p], [ca.vertcat(*moving.values())]),
        "point_names": tuple(moving),
    }
    m._numeric_parts = parts
    return parts


class _BySize:
    """Vectorised variants of a function, built once per number of stations."""

    def __init__(self, make):
        self.make = make
        self.cache = {}

    def __call__(self, n: int) -> ca.Function:
        if n not in self.cache:
            self.cache[n] = self.make(n)
        return self.cache[n]
