"""The convex rate layer: with the geometry fixed, springs and bars for ride and roll
targets as a convex program (cvxpy: OSQP when it is a QP, Clarabel when a frequency
ratio makes it conic).

In the variables spring rate and bar stiffness (the geometry fixed, so the motion
ratios, roll centres and tracks are numbers) every wheel rate and roll stiffness is
affine; ride-rate, ride-frequency, damping-ratio and deflection bounds are bounds on a
wheel rate (each is monotone in it); roll-gradient and LLTD bounds are linear in the
axles' roll stiffnesses to the ground once multiplied by the (positive) stability margin
K_φ - m_s·g·h. Those are the suspension's in series with the tyres', K_a = K_t - K_t²/(K_s +
K_t), concave in the rates: a roll-gradient upper bound (and the stability margin) is
convex as it stands; a lower bound and the LLTD bands are solved with K_a linearised at
the previous solution, repeated until the rates stop moving (the fixed point satisfies
the exact constraints with their exact gradients: IPOPT's optimum); a bound
on the rear/front frequency ratio is the epigraph of a convex function of the other
axle's wheel rate when it asks the stiffer axle to stay stiffer. The affine maps are
read off the registered quantities themselves (evaluated at unit moves, checked for
linearity), so the physics stays written once. The objective is the NLP's: the scaled
moves' squares x 1e-3, the weighted affine quantities, the squared scaled misses of
equal targets; so both solve the same problem and must agree.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..axles import AXLES, AxleName
from ..dynamics import springs
from .nlp import NlpResult
from .numeric import numeric_context
from .paths import paths
from .problem import Problem
from .targets import Bounds, Target
from .transcription import MOVE_WEIGHT
from .quantity_sets import ride

AFFINE = {"{axle}.wheel_rate_N_per_mm", "{axle}.roll_stiffness_N_m_per_deg"}
ON_WHEEL_RATE = {"{axle}.ride_rate_N_per_mm", "{axle}.ride_frequency_hz",
                 "{axle}.static_deflection_mm", "{axle}.added_deflection_mm",
                 "{axle}.damping_ratio"}
COUPLED = {"roll_gradient_deg_per_g", "lltd_front", "ride_frequency_ratio"}


def _cvxpy():
    """cvxpy, imported on first use: a run that never reaches the rate layer (a study
    that moves hardpoints) does not pay for its import (about 2 s)."""
    import cvxpy
    return cvxpy


class NotConvex(Exception):
    """The study is not a rate problem (the reason names the variable or target)."""


class RateLayer:
    """A study's rate sub-problem at its baseline geometry (see the module docstring).

    ``partial``: keep only the targets the layer can express (a warm start for a mixed
    study) instead of refusing the others."""

    def __init__(self, problem: Problem, *, partial: bool = False):
        self.problem = problem
        self.vars = [v for v in problem.variables if problem.inputs.get(v.path).rate]
        if not partial:
            for v in problem.variables:
                if not problem.inputs.get(v.path).rate:
                    raise NotConvex(f"{v.path} is not a spring rate or bar stiffness")
        for v in self.vars:
            if v.tie:
                raise NotConvex(f"{v.path} carries ties")
        self.values = problem.values()
        self._maps: dict = {}
        self.linearised = False
        self._at = np.array([v.baseline for v in self.vars])
        self.ctx = numeric_context(problem, dict(self.values))
        self.targets = []
        for t in problem.targets:
            reason = self._unsupported(t)
            if reason and not partial:
                raise NotConvex(f"{t.name}: {reason}")
            if not reason:
                self.targets.append(t)

    # -- what can be written convexly ---------------------------------------------------------
    def _unsupported(self, t: Target) -> str | None:
        pattern = t.ref.quantity.pattern
        if len(t.stations) != 1 or t.stations[0] != 0.0:
            return "over travel"
        if pattern in AFFINE:
            return None if t.convex else t.kind
        if pattern in ON_WHEEL_RATE | COUPLED:       # a band through a monotone map only
            return None if isinstance(t, Bounds) else \
                f"a {t.kind} target on a non-affine quantity"
        return "not a rate quantity"

    # -- affine maps read off the quantities -------------------------------------------------
    def _eval(self, fn, x: np.ndarray) -> float:
        for v, xi in zip(self.vars, x):
            self.ctx.values[v.path] = float(xi)
        try:
            return float(fn())
        finally:
            for v in self.vars:
                self.ctx.values[v.path] = self.values[v.path]

    def affine(self, fn):
        """(c, a) with fn(x) = c + a·x over the rate variables, checked for linearity."""
        x0 = np.array([v.baseline for v in self.vars])
        f0 = self._eval(fn, x0)
        a = np.array([self._eval(fn, x0 + e) - f0 for e in np.eye(len(x0))])
        probe = x0 + np.linspace(1.0, 2.0, len(x0))
        if not math.isclose(self._eval(fn, probe), f0 + a @ (probe - x0), rel_tol=1e-9,
                            abs_tol=1e-9):
            raise NotConvex("a rate quantity is not affine in the rates (HIS or bar geometry "
                            "among the variables?)")
        return f0 - a @ x0, a

    def _wheel_rate(self, axle, state, x):
        c, a = self.affine(lambda: ride.wheel_rate(self.ctx, axle, state))
        return c + a @ x

    def _roll(self, axle, state, x):
        key = ("roll", axle, state)
        if key not in self._maps:
            self._maps[key] = self.affine(lambda: ride.roll_stiffness(self.ctx, axle, state))
        c, a = self._maps[key]
        return c + a @ x

    def _series(self, axle, state, x, linear: bool):
        """The axle's roll stiffness to the ground, suspension and tyres in series: the
        exact concave expression, or its tangent at the previous solution."""
        cp = _cvxpy()
        ks = self._roll(axle, state, x)
        kt = float(ride.tyre_roll_stiffness(self.ctx, axle))
        if not linear:
            return kt * (1 - cp.inv_pos(ks / kt + 1))       # scaled for the conic solver
        self.linearised = True
        k0 = float(self._roll(axle, state, self._at))
        return kt * k0 / (k0 + kt) + (kt / (k0 + kt)) ** 2 * (ks - k0)

    # -- constraints ---------------------------------------------------------------------------
    def _wheel_rate_bound(self, pattern, axle, state, bound, upper: bool):
        """The wheel-rate bound equivalent to a bound on a monotone quantity:
        (wheel rate bound, whether it is an upper bound on the wheel rate)."""
        ctx = self.ctx
        m = float(ride._corner_mass(ctx, axle, state))
        kt = ctx.input(paths.axle(axle).tyre_rate_N_per_mm)
        if pattern.endswith("ride_rate_N_per_mm"):
            return springs.wheel_rate_for_ride_rate(bound, kt), upper
        if pattern.endswith("ride_frequency_hz"):
            return springs.wheel_rate_for_ride_rate(springs.rate_for_frequency(bound, m), kt), upper
        if pattern.endswith("damping_ratio"):               # decreasing in the ride rate
            c = ctx.input(paths.axle(axle).damping_N_s_per_m)
            ride_rate = (c / (2 * bound)) ** 2 / m / 1000
            return springs.wheel_rate_for_ride_rate(ride_rate, kt), not upper
        if pattern.endswith("added_deflection_mm"):
            m = m - float(ride._corner_mass(ctx, axle, ""))
        if m <= 0 or bound <= 0:
            raise NotConvex(f"a deflection bound of {bound:g} mm under {m:g} kg")
        return m * springs.G / bound, not upper               # deflection falls with rate

    def _constraints(self, t: Target, x):
        pattern, axle = t.ref.quantity.pattern, t.ref.axle
        state = self.problem.state(t.ref.state)
        lo, hi = t.interval()
        out = []
        if pattern in AFFINE:
            q = (self._wheel_rate if "wheel_rate" in pattern else self._roll)(axle, state, x)
            out += [q >= lo] if lo is not None else []
            out += [q <= hi] if hi is not None else []
            return out
        if pattern in ON_WHEEL_RATE:
            kw = self._wheel_rate(axle, state, x)
            for bound, upper in ((lo, False), (hi, True)):
                if bound is not None:
                    b, is_upper = self._wheel_rate_bound(pattern, axle, state, bound, upper)
                    out.append(kw <= b if is_upper else kw >= b)
            return out
        if pattern == "roll_gradient_deg_per_g":
            return self._roll_gradient(state, x, lo, hi)
        if pattern == "lltd_front":
            return self._lltd(state, x, lo, hi)
        return self._ratio(state, x, lo, hi)

    def _roll_terms(self, state, x, linear: bool):
        lt = ride._load_transfer(self.ctx, state)
        A = lt.m_s * springs.G * lt.arm_mm / 1000            # N m per rad of roll, per g
        k = {a: self._series(a, state, x, linear) for a in AXLES}
        return lt, A, A * math.pi / 180, k

    def _roll_gradient(self, state, x, lo, hi):
        """phi = A / (S - A·DEG) in deg/g (S in N m/deg): bounds on S."""
        _, A, Ad, k = self._roll_terms(state, x, False)
        S = k[AxleName.FRONT] + k[AxleName.REAR]
        out = [S >= Ad * (1 + 1e-6)]
        if hi is not None:
            out.append(S >= Ad + A / hi)
        if lo is not None:
            _, _, _, kl = self._roll_terms(state, x, True)
            out.append(kl[AxleName.FRONT] + kl[AxleName.REAR] <= Ad + A / lo)
        return out

    def _lltd(self, state, x, lo, hi):
        """Transfer moments M_a = K_a·A/(S - Ad) + G_a; times (S - Ad) > 0 they are affine
        (K_a linearised)."""
        lt, A, Ad, k = self._roll_terms(state, x, True)
        base_phi = lt.roll_deg_per_g
        S = k[AxleName.FRONT] + k[AxleName.REAR]
        t = {a: float(ride._track(self.ctx, a)) / 1000 for a in AXLES}
        G = {a: lt.transfer_N[a] * t[a] - float(lt.k_axle[a]) * base_phi
             for a in AXLES}
        scaled = {a: (k[a] * A + G[a] * (S - Ad)) / t[a] for a in AXLES}
        out = [S >= Ad * (1 + 1e-6)]
        for c, sign in ((lo, 1.0), (hi, -1.0)):
            if c is not None:
                out.append(sign * ((1 - c) * scaled[AxleName.FRONT]
                                   - c * scaled[AxleName.REAR]) >= 0)
        return out

    def _ratio(self, state, x, lo, hi):
        """rear/front ride frequency >= alpha: ride_X >= beta·ride_Y with (X, Y) = (rear,
        front), beta = alpha²·m_X/m_Y; an upper bound swaps them with 1/alpha. In
        compliances 1/k_wX <= (1/beta)/k_wY + c0, c0 = 1/(beta·k_tY) - 1/k_tX; for c0 <= 0
        k_wX >= beta·k_wY/(1 - beta·d·k_wY), d = -c0, which is convex in k_wY."""
        cp = _cvxpy()
        out = []
        for alpha, (X, Y) in ((lo, AXLES[::-1]),
                              (None if hi is None else 1 / hi, AXLES)):
            if alpha is None:
                continue
            m = {a: float(ride._corner_mass(self.ctx, a, state)) for a in (X, Y)}
            kt = {a: self.ctx.input(paths.axle(a).tyre_rate_N_per_mm) for a in (X, Y)}
            beta = alpha ** 2 * m[X] / m[Y]
            c0 = 1 / (beta * kt[Y]) - 1 / kt[X]
            if c0 > 0:
                raise NotConvex("this ride-frequency ratio bound asks the softer axle to "
                                "stay softer: not convex in the rates")
            kx, ky = self._wheel_rate(X, state, x), self._wheel_rate(Y, state, x)
            d = -c0
            if d == 0:
                out.append(kx >= beta * ky)
            else:
                out += [beta * d * ky <= 1 - 1e-9,
                        kx >= (cp.inv_pos(1 - beta * d * ky) - 1) / d]
        return out

    # -- the program ------------------------------------------------------------------------
    def solve(self) -> NlpResult:
        t0 = time.perf_counter()
        x0 = np.array([v.baseline for v in self.vars])
        sc = np.array([v.scale for v in self.vars])
        self._at, iterations = x0, 0
        for _ in range(50):                      # one pass unless K_a is linearised
            prob, x, solver = self._program(x0, sc)
            iterations += int(prob.solver_stats.num_iters or 0)
            if prob.status != "optimal" or not self.linearised:
                break
            step = np.max(np.abs((np.asarray(x.value, float) - self._at) / sc))
            self._at = np.asarray(x.value, float)
            if step < 1e-10:
                break
        if prob.status != "optimal":
            status = "infeasible" if "infeasible" in prob.status else "failed"
            return NlpResult(status, self.values, {}, message=f"{solver}: {prob.status}",
                             time_s=time.perf_counter() - t0)
        xv = np.clip(np.asarray(x.value, float), [v.lower for v in self.vars],
                     [v.upper for v in self.vars])
        moved = {v.path: float(xi) for v, xi in zip(self.vars, xv)}
        values = self.problem.values(moved)
        return NlpResult("optimal", values, self._predicted(values),
                         message=f"convex rate layer ({solver}: {prob.status})",
                         iterations=iterations,
                         time_s=time.perf_counter() - t0,
                         objective=float(prob.value),
                         kkt={"solver": solver, "status": prob.status})

    def _program(self, x0, sc):
        """The convex program at the current linearisation point; solved."""
        cp = _cvxpy()
        self.linearised = False
        x = cp.Variable(len(self.vars))
        obj = MOVE_WEIGHT * cp.sum_squares(cp.multiply(1 / sc, x - x0))
        cons = [x >= [v.lower for v in self.vars], x <= [v.upper for v in self.vars]]
        for t in self.targets:
            cons += self._constraints(t, x)
            if t.in_objective:
                state = self.problem.state(t.ref.state)
                pattern = t.ref.quantity.pattern
                q = (self._wheel_rate if "wheel_rate" in pattern else self._roll)(
                    t.ref.axle, state, x)
                obj += t.convex_objective(q, cp.square)
        prob = cp.Problem(cp.Minimize(obj), cons)
        conic = not prob.is_qp()
        if conic:
            prob.solve(solver=cp.CLARABEL, tol_gap_abs=1e-10, tol_gap_rel=1e-10,
                       tol_feas=1e-10)
        else:
            prob.solve(solver=cp.OSQP, eps_abs=1e-10, eps_rel=1e-10, max_iter=200000,
                       polishing=True)
        return prob, x, "Clarabel" if conic else "OSQP"

    def _predicted(self, values) -> dict[str, float]:
        ctx = numeric_context(self.problem, values, self.ctx.hardpoints)
        return {t.name: float(t.ref.evaluate(ctx, 0.0)) for t in self.problem.targets}


def warm_start(problem: Problem) -> dict[str, float] | None:
    """The rate variables' optimum of the rate targets at the baseline geometry, to start
    IPOPT from in a study where hardpoints move too (None when there is nothing to do)."""
    if not any(problem.inputs.get(v.path).rate for v in problem.variables):
        return None
    try:
        layer = RateLayer(problem, partial=True)
        if not layer.targets:
            return None
        res = layer.solve()
    except NotConvex:
        return None
    if res.status != "optimal":
        return None
    return {v.path: res.values[v.path] for v in layer.vars}
