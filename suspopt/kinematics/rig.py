"""The K&C rig's verification: the compliant corner's full nonlinear equilibrium.

Stationarity of U(x) - W(x) + nu^T c(x) -- the bushings' exact stored energy, the work of
dead loads at the contact point and the wheel centre and of a moment about z, the
constraints of :class:`~.compliance.CompliantCorner` -- solved by Newton with the exact
Hessian of that Lagrangian (the constraints' curvature, a wound-up bushing's preload and
the loads' change of lever all in it), from the rigid pose. The compliance is the
central difference of the equilibria at +-1 kN (+-1 kN m), about the unloaded
equilibrium (which a bushing wound up by travel moves off the rigid pose); nothing of
the linear compliance's KKT solve is used.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np

from ..errors import InputError
from .compliance import (KN, KN_M, LOADS, TESTS, CompliantCorner, Joint, kc_values,
                         split_loads, test_loads)

NEWTON_TOL = 1e-9          # largest residual (N, N mm, mm) of a converged equilibrium
NEWTON_MAX = 30
STEP_TOL = 1e-11           # a Newton step this small (mm, Cayley) has converged


@lru_cache(maxsize=64)
def _kkt(model, joints: tuple[Joint, ...], hold: str) -> tuple[ca.Function, int, int]:
    cc = CompliantCorner(model, joints, hold)
    n, m = cc.x.numel(), cc.c.numel()
    nu = ca.SX.sym("nu", m)
    load = ca.SX.sym("load", len(LOADS))
    L = cc.energy() - cc.work(*split_loads(load)) + ca.dot(nu, cc.c)
    r = ca.vertcat(ca.gradient(L, cc.x), cc.c)
    y = ca.vertcat(cc.x, nu)
    # link forces: a link row's multiplier is the force along it (rows are lengths)
    f = ca.Function("rig_kkt", [y, cc.q0, cc.p, cc.rates, load],
                    [r, ca.jacobian(r, y), cc.responses,
                     ca.vertcat(*(K @ v for v, K in cc.translational))
                     if cc.translational else ca.DM.zeros(0)], {"cse": True})
    return f, n, m


class Rig:
    """The nonlinear rig of one corner: :meth:`equilibrium` under given loads,
    :meth:`compliance` by central difference (the K&C quantities)."""

    def __init__(self, model, joints: tuple[Joint, ...], p, rates, *, what: str = "corner",
                 hold: str = "contact_height"):
        self.model, self.joints = model, joints
        self.p = np.asarray(p, float)
        self.rates = np.asarray(rates, float)
        self.kkt, self.n, self.m = _kkt(model, joints, hold)
        self.what = what

    def equilibrium(self, q0, f_cp=(0, 0, 0), f_wc=(0, 0, 0), m_z=0.0, start=None) -> dict:
        """The loaded corner at reference pose q0: ``x`` (pose and deflections),
        ``multipliers``, ``responses`` (:data:`~.compliance.RESPONSES`), ``bushing_forces``
        (N, 3 per joint: K d), ``residual``."""
        load = np.concatenate([np.asarray(f_cp, float), np.asarray(f_wc, float), [m_z]])
        q0 = np.asarray(q0, float)
        y = np.concatenate([q0, np.zeros(self.n - 6 + self.m)]) if start is None else start
        for _ in range(NEWTON_MAX):
            r, J, *_ = self.kkt(y, q0, self.p, self.rates, load)
            r = np.asarray(r).ravel()
            if np.max(np.abs(r)) < NEWTON_TOL * max(1.0, np.max(np.abs(load))):
                break
            step = np.linalg.solve(np.asarray(J), r)
            y = y - step
            # stiff angular rates put the residual's round-off above NEWTON_TOL: then the
            # pose and deflections no longer move (mm, rad)
            if np.max(np.abs(step[:self.n])) < STEP_TOL:
                break
        else:
            raise InputError(f"the {self.what} on the K&C rig found no equilibrium under "
                             f"{np.max(np.abs(load)):g} N (N mm): a bushing too soft for "
                             "the load, or the linkage locks", key="bushings")
        r, _, resp, fb = self.kkt(y, q0, self.p, self.rates, load)
        return {"y": y, "x": y[:self.n], "multipliers": y[self.n:],
                "responses": np.asarray(resp).ravel(),
                "bushing_forces": np.asarray(fb).ravel().reshape(-1, 3),
                "residual": float(np.max(np.abs(np.asarray(r))))}

    def compliance(self, q0) -> np.ndarray:
        """Responses x tests per N (N mm), by central difference at +-1 kN (+-1 kN m)."""
        T = test_loads(self.model.options.side_sign)
        rest = self.equilibrium(q0)
        cols = []
        for k, where in enumerate(TESTS.values()):
            size = KN_M if where == "moment" else KN
            out = [self.equilibrium(q0, *split_loads(sign * size * T[:, k]),
                                    start=rest["y"])["responses"] for sign in (1.0, -1.0)]
            cols.append((out[0] - out[1]) / (2 * size))
        return np.column_stack(cols)

    def kc(self, q0) -> dict:
        """The K&C quantities at q0 by the nonlinear rig."""
        return kc_values(self.compliance(q0))

