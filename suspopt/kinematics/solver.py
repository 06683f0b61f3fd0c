"""Continuation solver: sweeps of wheel travel, rack travel and body roll.

The fast path runs a whole continuation path (tangent predictor + Newton per station)
as one compiled call (:mod:`.continuation`, the same one the sweeps run over batches of
designs). Every station's closure residual and assembly-branch signs are checked
afterwards; a path that fails them is re-solved by a careful continuation with step
halving, which either succeeds or locates the position the geometry cannot reach, and
says so. The full-factorial sweep with the axle metrics is :meth:`.axle.Axle.sweep`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..errors import InputError, KinematicsError
from ..geometry import HardpointSet
from .batched import evaluate
from .continuation import TOL_MM
from .metrics import METRICS
from .model import KinematicModel, model_for

MIN_STEP = 1e-4           # smallest continuation step (mm) before giving up
INPUT_COLUMNS = ("travel_mm", "rack_mm", "roll_deg", "wheel_travel_mm")
SINGULAR_COND = 1e12      # design Jacobian condition number of a linkage that does not
                          # fix the knuckle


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
        self._compiled = m.batched
        self._design = None
        self.branch0 = np.sign(np.array(m.branch(np.zeros(6), 0.0, self.p)).ravel())
        J0 = np.array(m.residual(np.zeros(6), 0.0, 0.0, self.p)[1])
        if not np.all(np.isfinite(J0)) or np.linalg.cond(J0) > SINGULAR_COND:
            raise InputError(f"the {hp.type} linkage does not fix the wheel at the design "
                             "position (its constraints are dependent: links or axes "
                             "aligned?)", file=hp.file, key="hardpoints")
        if np.any(self.branch0 == 0):
            raise InputError("the design position sits on a dead point (a link is "
                             "tangent to its circle)", file=hp.file, key="hardpoints")

    # -- solving --------------------------------------------------------------------------
    def solve(self, travel_mm, rack_mm=0.0, roll_deg=0.0, *, opposite=False) -> Solution:
        """Solve the stations given by broadcasting travel, rack and roll arrays.

        ``opposite=True`` solves the axle's other corner as this one's mirror image (at
        negated rack and roll): the poses are this corner's, the messages the other's."""
        t, r, f = np.broadcast_arrays(np.atleast_1d(np.asarray(travel_mm, float)),
                                      np.atleast_1d(np.asarray(rack_mm, float)),
                                      np.atleast_1d(np.asarray(roll_deg, float)))
        t, r, f = t.ravel(), r.ravel(), f.ravel()
        sign = -1.0 if opposite else 1.0
        for key, arr in (("travel_mm", t), ("rack_mm", r), ("roll_deg", f)):
            if not np.all(np.isfinite(arr)):
                raise InputError("values must be finite", key=key)
        if np.any(np.abs(f) >= 45):
            raise InputError("roll angles must be within ±45 deg", key="roll_deg")
        r, f = sign * r, sign * f
        try:
            return self._solve(t, r, f)
        except KinematicsError as err:
            if not hasattr(err, "parts"):
                raise
            zt = self._wheel_travel(t, f)
            raise self._described(err, t, zt, f, sign) from None

    def _wheel_travel(self, t, f):
        """Body-relative wheel travel of heave t with body roll f (deg)."""
        if not np.any(f != 0):
            return t
        n = len(t)
        return t + evaluate(self._compiled.roll_travel(n), np.radians(f), self.p)[0].ravel()

    def _solve(self, t, r, f) -> Solution:
        zt = self._wheel_travel(t, f)
        coupled = self.model.type.coupled
        # the other wheel's travel - this one's: a coupled axle (twist beam) needs it
        w = -2.0 * (zt - t) if coupled else np.zeros_like(t)
        q = np.zeros((6, len(t)))
        racks = np.unique(r)
        if np.any(racks != 0):
            q_rack, worst = self._path(np.zeros(6), 0.0, 0.0, np.zeros_like(racks), racks,
                                       what="rack")
        else:
            q_rack, worst = np.zeros((6, 1)), 0.0
        for j, rv in enumerate(racks):
            at_rack = np.nonzero(r == rv)[0]
            if not np.any(w[at_rack] != 0):
                zs, pos = np.unique(zt[at_rack], return_inverse=True)
                qz, res = self._path(q_rack[:, j], 0.0, rv, zs, np.full_like(zs, rv),
                                     what="travel")
                worst = max(worst, res)
                q[:, at_rack] = qz[:, pos]
                continue
            # a coupled axle in roll: heave both wheels first, then from each heave twist
            # the beam (this wheel t - w/2, the other t + w/2) along one path
            ts, pos_t = np.unique(t[at_rack], return_inverse=True)
            q_t, res = self._path(q_rack[:, j], 0.0, rv, ts, np.full_like(ts, rv),
                                  what="travel")
            worst = max(worst, res)
            for k, tv in enumerate(ts):
                idx = at_rack[pos_t == k]
                ws, pos = np.unique(w[idx], return_inverse=True)
                zs = np.empty_like(ws)
                zs[pos] = zt[idx]                     # = tv - ws / 2
                qw, res = self._path(q_t[:, k], tv, rv, zs, np.full_like(ws, rv),
                                     what="twist", ws=ws)
                worst = max(worst, res)
                q[:, idx] = qw[:, pos]
        return Solution(t, r, f, zt, q, worst)

    def _path(self, q0, z0, r0, zs, rs, what, w0=0.0, ws=None):
        """Solve stations (zs, rs[, ws]) by continuation from the solved point
        (q0, z0, r0[, w0]); ``what`` ("travel", "rack" or "twist") is the input that
        moves. Stations are visited outward from the start in both directions."""
        n = len(zs)
        out = np.zeros((6, n))
        rows = [zs, rs] + ([np.zeros(n) + w0 if ws is None else ws]
                           if self.model.type.coupled else [])
        U_all = np.vstack(rows)
        key = {"travel": zs - z0, "rack": rs - r0, "twist": U_all[-1] - w0}[what]
        worst = 0.0
        for sel in (np.nonzero(key >= 0)[0], np.nonzero(key < 0)[0][::-1]):
            if len(sel) == 0:
                continue
            sel = sel[np.argsort(np.abs(key[sel]), kind="stable")]
            U = U_all[:, sel]
            Q, res = self._fast_path(q0, z0, r0, U, w0)
            if Q is None:
                Q, res = self._careful_path(q0, z0, r0, U, what, w0)
            out[:, sel] = Q
            worst = max(worst, res)
        return out, worst

    def _fast_path(self, q0, z0, r0, U, w0=0.0):
        """The compiled continuation through stations U (rows travel, rack and, on a
        coupled type, w); (None, None) unless every station closes on the design
        branch."""
        start = [z0, r0, w0] if self.model.type.coupled else [z0, r0]
        Q, worst, ok = self._compiled.paths(np.concatenate([q0, start]), U, self.p, self.branch0)
        if not ok[0]:
            return None, None
        return Q[:, :, 0], float(worst[0])

    def _careful_path(self, q0, z0, r0, U, what, w0=0.0):
        """Python continuation with step halving; raises where the geometry fails."""
        q = np.array(q0, float)
        u = np.array([z0, r0, w0], float)
        out = np.zeros((6, U.shape[1]))
        worst = 0.0
        for k in range(U.shape[1]):
            ut = np.array([U[0, k], U[1, k], U[2, k] if U.shape[0] > 2 else w0])
            h = 1.0
            while np.any(u != ut):
                un = u + h * (ut - u)
                qn, ok, res = self._newton(q, u[0], u[1], un[0], un[1], u[2], un[2])
                if ok:
                    q, u = qn, un
                    worst = max(worst, res)
                    h = min(1.0, 2 * h)
                    continue
                h *= 0.5
                if h * np.max(np.abs(ut - u)) < MIN_STEP:
                    raise self._unreachable(what, ut, u, qn)
            out[:, k] = q
        return out, worst

    def _newton(self, q, z, r, zn, rn, w=0.0, wn=0.0):
        """Predictor-corrector from (q, z, r, w) to (zn, rn, wn)."""
        u, un = np.array([z, r, w], float), np.array([zn, rn, wn], float)
        m = self.model
        if m.type.coupled:
            fn, Ju = m.residual_u, m.input_jacobian_u(q, u, self.p)
        else:                                  # w does not enter: the public functions
            fn = lambda q_, u_, p_: m.residual(q_, u_[0], u_[1], p_)  # noqa: E731
            Ju = np.hstack([np.array(m.input_jacobian(q, z, r, self.p)), np.zeros((6, 1))])
        res, J = (np.array(a) for a in fn(q, u, self.p))
        try:
            qn = q - np.linalg.solve(J, res.ravel() + np.array(Ju) @ (un - u))
        except np.linalg.LinAlgError:
            return q, False, np.inf
        for _ in range(30):
            res, J = (np.array(a) for a in fn(qn, un, self.p))
            res = res.ravel()
            nr = float(np.max(np.abs(res)))
            if not np.isfinite(nr) or nr > 1e3:
                return qn, False, nr
            if nr <= TOL_MM:
                signs = np.sign(np.array(self.model.branch(qn, un[1], self.p)).ravel())
                return qn, bool(np.all(signs == self.branch0)), nr
            try:
                dq = np.linalg.solve(J, res)
            except np.linalg.LinAlgError:
                return qn, False, nr
            if np.linalg.cond(J) > 1e12:
                return qn, False, nr
            qn = qn - dq
        return qn, False, nr

    def _unreachable(self, what, ut, u, q_fail):
        signs = np.sign(np.array(self.model.branch(q_fail, ut[1], self.p)).ravel())
        names = self.model.type.branch_names
        flipped = [names[i] for i in np.nonzero(signs != self.branch0)[0]]
        why = (f"the {', '.join(flipped)} would pass its dead point (assembly-branch change)"
               if flipped else "the linkage cannot close")
        err = KinematicsError(why, file=self.hp.file,
                              key="roll_deg" if what == "twist" else f"{what}_mm")
        err.station = ut[0] if what == "travel" else None
        err.parts = (what, ut, u, why)
        return err

    def _described(self, err, t, zt, f, sign):
        """The unreachable-position error in the caller's terms: the requested travel and
        roll, the rack value, and which corner (``sign`` -1: the opposite corner, solved
        as this one's mirror image at negated rack and roll)."""
        what, u_asked, u_got, why = err.parts
        (z_asked, r_asked, w_asked), (z_got, r_got, w_got) = u_asked, u_got
        # the reach is printed rounded toward the design position, so it is reachable
        trunc = lambda v: math.trunc(v * 100) / 100  # noqa: E731
        if what == "travel":
            asked, got = f"wheel travel {z_asked:+.2f} mm", f"{trunc(z_got):+.2f} mm"
            if r_asked != 0:
                asked += f" at rack {sign * r_asked:+.2f} mm"
        elif what == "twist":
            asked = f"opposite travel of the two wheels {-w_asked:+.2f} mm"
            got = f"{trunc(-w_got):+.2f} mm"
        else:
            asked = f"rack travel {sign * r_asked:+.2f} mm"
            got = f"{trunc(sign * r_got):+.2f} mm"
        reason = (f"{asked}, out of reach: {why}; the geometry reaches {got} at most in "
                  "that direction")
        key = err.key
        if what == "travel" and np.any(f != 0):
            k = int(np.argmin(np.abs(zt - z_asked)))
            reason = f"travel {t[k]:+.2f} mm at roll {sign * f[k]:+.2f} deg needs {reason}"
            key = "travel_mm/roll_deg"
        if sign < 0:
            other = "right" if self.hp.suspension.side == "left" else "left"
            reason = f"the {other} corner (mirror image): {reason}"
        new = KinematicsError(reason, file=err.file, key=key)
        new.station = err.station
        return new

    # -- metrics --------------------------------------------------------------------------
    def metrics(self, sol: Solution) -> pd.DataFrame:
        """Metric table of solved stations (the column names of docs/reference/quantities.md)."""
        n = sol.q.shape[1]
        M, = evaluate(self._compiled.metrics(n), sol.q, sol.wheel_travel_mm, sol.rack_mm,
                      np.radians(sol.roll_deg), self.p)
        data = np.vstack([sol.travel_mm, sol.rack_mm, sol.roll_deg, sol.wheel_travel_mm, M])
        return pd.DataFrame(data.T, columns=INPUT_COLUMNS + tuple(METRICS))

    def design(self) -> dict[str, float]:
        """Metrics at the design position."""
        if self._design is None:
            m = np.array(self.model.metrics(np.zeros(6), 0.0, 0.0, 0.0, self.p))
            self._design = dict(zip(METRICS, m.ravel().tolist()))
        return dict(self._design)

    def points(self, q, rack=0.0) -> dict[str, np.ndarray]:
        """Positions (ISO 8855 mm) of the moving points at pose q."""
        out = np.array(self._compiled.points(q, rack, self.p)).reshape(-1, 3)
        return dict(zip(self._compiled.point_names, out))

