"""Quasi-static lateral-acceleration ramp on the real kinematics of both axles.

The independent check of the condensed roll formulas (:mod:`.roll`): no roll centre,
roll stiffness or motion ratio enters. Each corner is its continuation-solver sweep
over wheel travel (contact point, wheel centre, spring length, camber) as splines, the
right-hand corners the mirror images. The body's pose on the road (lateral and vertical
position, roll, pitch, yaw), the four wheel travels and the four tyre deflections are
the unknowns; each tyre is a vertical spring at its contact point (the wheel's contact
point sinks into the road by the deflection, so the body's roll to the ground includes
the tyres'), and each axle's contact points do not slide sideways on average (tyres
laterally rigid; the left/right track change of a rolled axle goes into the tyres). The
equilibrium minimises

    Π = springs + bars + tyres + weights + lateral d'Alembert forces (sprung and unsprung)

under those constraints (IPOPT, exact derivatives through the splines), and the
constraints' multipliers are the road's reactions: every tyre's vertical load and each
axle's lateral force. Springs carry the load state's static corner weight at the
design position (F_s of docs/conventions.md), the tyres the static reactions of the same pose (a
first solve with the tyres held rigid). Turn to the left (+y): the right-hand corners
are outside, positive roll puts the right side down.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..axles import AXLES, AxleName
from .springs import G

CORNERS = tuple((axle, side, sign) for axle in AXLES
                for side, sign in (("left", 1.0), ("right", -1.0)))


@dataclass(frozen=True)
class CornerCurves:
    """One (left-hand) corner over wheel travel, ISO 8855 mm: spline data."""

    x_mm: float
    travel: np.ndarray
    columns: dict              # name -> values over travel: cp_y cp_z wc_y wc_z spring camber

    @classmethod
    def from_table(cls, table, x_mm: float, loaded_radius_mm: float):
        """From a kinematic metric table (``suspopt kinematics`` columns) of a travel sweep."""
        z = table["travel_mm"].to_numpy()
        cam = np.radians(table["camber_deg"].to_numpy())
        cy, cz = table["contact_point_y_mm"].to_numpy(), table["contact_point_z_mm"].to_numpy()
        # the wheel centre sits a loaded radius up the wheel plane from the contact point
        wy = cy + np.sign(cy) * loaded_radius_mm * np.sin(cam)     # + camber: top outboard
        wz = cz + loaded_radius_mm * np.cos(cam)
        return cls(x_mm, z, {"cp_y": cy, "cp_z": cz, "wc_y": wy, "wc_z": wz,
                             "spring": table["spring_length_mm"].to_numpy(),
                             "camber": table["camber_deg"].to_numpy()})

    def spline(self, name: str, label: str):
        return ca.interpolant(label, "bspline", [self.travel], self.columns[name])


@dataclass(frozen=True)
class RampAxle:
    curves: CornerCurves
    spring_rate_N_per_mm: float
    unsprung_mass_kg: float          # per corner
    bar_N_m_per_deg: float           # bar (and HIS) roll stiffness of the axle
    tyre_rate_N_per_mm: float | None = None   # vertical, per tyre; None: rigid


@dataclass
class RampResult:
    ay_g: np.ndarray
    roll_deg: np.ndarray
    pitch_deg: np.ndarray
    travel_mm: dict                  # (axle, "left"|"right") -> array
    fz_N: dict                       # (axle, side) -> array, the road's vertical reaction
    fy_N: dict                       # axle -> array, the road's lateral force on the axle
    camber_to_ground_deg: dict       # (axle, side) -> array, + top outboard
    tyre_deflection_mm: dict = field(default_factory=dict)   # (axle, side), + compressed

    def slope(self, values) -> float:
        """Least-squares slope through the first point against a_y (per g)."""
        a = self.ay_g - self.ay_g[0]
        return float(np.dot(a, values - values[0]) / np.dot(a, a))

    @property
    def roll_gradient_deg_per_g(self) -> float:
        return self.slope(self.roll_deg)

    def load_transfer_N_per_g(self, axle: str) -> float:
        return self.slope((self.fz_N[axle, "right"] - self.fz_N[axle, "left"]) / 2)

    @property
    def lltd_front(self) -> float:
        f, r = (self.load_transfer_N_per_g(a) for a in AXLES)
        return f / (f + r)

    def camber_to_ground_deg_per_g(self, axle: str, side: str = "right") -> float:
        return self.slope(self.camber_to_ground_deg[axle, side])


def _rotation(phi, theta, psi):
    """Body-to-road rotation: yaw psi, pitch theta, roll phi (z-y-x)."""
    def rx(a):
        return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(a), -ca.sin(a)),
                          ca.horzcat(0, ca.sin(a), ca.cos(a)))

    def ry(a):
        return ca.vertcat(ca.horzcat(ca.cos(a), 0, ca.sin(a)), ca.horzcat(0, 1, 0),
                          ca.horzcat(-ca.sin(a), 0, ca.cos(a)))

    def rz(a):
        return ca.vertcat(ca.horzcat(ca.cos(a), -ca.sin(a), 0),
                          ca.horzcat(ca.sin(a), ca.cos(a), 0), ca.horzcat(0, 0, 1))
    return rz(psi) @ ry(theta) @ rx(phi)


class RollRamp:
    """The vehicle of a load state on two axles' kinematics (see the module docstring)."""

    def __init__(self, axles: dict[str, RampAxle], mass_kg, front_fraction, cg_height_mm):
        self.axles = axles
        mu = {a: ax.unsprung_mass_kg for a, ax in axles.items()}
        self.m = mass_kg
        m_sf = mass_kg * front_fraction - 2 * mu[AxleName.FRONT]
        m_sr = mass_kg * (1 - front_fraction) - 2 * mu[AxleName.REAR]
        self.m_s = m_sf + m_sr
        corner_mass = dict(zip(AXLES, (m_sf / 2, m_sr / 2)))
        col = {a: ax.curves.columns for a, ax in axles.items()}
        z0 = {a: int(np.argmin(np.abs(ax.curves.travel))) for a, ax in axles.items()}
        ground = {a: col[a]["cp_z"][z0[a]] for a in axles}
        # the body-frame road height
        self.ground = 0.5 * (ground[AxleName.FRONT] + ground[AxleName.REAR])
        wc_h = {a: col[a]["wc_z"][z0[a]] - ground[a] for a in axles}
        h_s = (mass_kg * cg_height_mm - 2 * sum(mu[a] * wc_h[a] for a in mu)) / self.m_s
        x_f, x_r = axles[AxleName.FRONT].curves.x_mm, axles[AxleName.REAR].curves.x_mm
        # the sprung CG where its weight splits as the axle loads say
        self.c_s = np.array([x_f + (x_r - x_f) * m_sr / self.m_s, 0.0, self.ground + h_s])
        self._build(corner_mass)

    def _build(self, corner_mass):
        T = ca.MX.sym("T", 2)                           # road-frame lateral, vertical shift
        ang = ca.MX.sym("ang", 3)                       # roll, pitch, yaw
        z = ca.MX.sym("z", 4)                           # wheel travels, CORNERS order
        d = ca.MX.sym("d", 4)                           # tyre deflections (+ compressed)
        ay = ca.MX.sym("ay")
        f0 = ca.MX.sym("f0", 4)                         # the tyres' static loads, N
        R = _rotation(ang[0], ang[1], ang[2])
        shift = ca.vertcat(0, T[0], T[1] - self.ground)

        def road(p):                                    # body-frame point -> road frame
            return R @ p + shift

        pot = self.m_s * G * (road(self.c_s)[2] + ay * road(self.c_s)[1])
        g_vert, g_lat, camber, rel = [], {}, [], {}
        spl = {a: {k: ax.curves.spline(k, f"{a}_{k}") for k in ax.curves.columns}
               for a, ax in self.axles.items()}
        for k, (a, side, sgn) in enumerate(CORNERS):
            ax, s, zk = self.axles[a], spl[a], z[k]
            c0 = ax.curves.columns
            L0 = float(np.interp(0.0, ax.curves.travel, c0["spring"]))
            zz = ca.MX.sym("zz")
            mr0 = -float(ca.Function("d", [zz], [ca.jacobian(s["spring"](zz), zz)])(0.0))
            dl = L0 - s["spring"](zk)                       # compression, mm
            preload = corner_mass[a] * G / mr0
            pot += preload * dl + 0.5 * ax.spring_rate_N_per_mm * dl ** 2
            cp = road(ca.vertcat(ax.curves.x_mm, sgn * s["cp_y"](zk), s["cp_z"](zk)))
            wc = road(ca.vertcat(ax.curves.x_mm, sgn * s["wc_y"](zk), s["wc_z"](zk)))
            pot += ax.unsprung_mass_kg * G * (wc[2] + ay * wc[1])
            kt = ax.tyre_rate_N_per_mm or 0.0                   # rigid: d held at 0
            pot += f0[k] * d[k] + 0.5 * kt * d[k] ** 2
            g_vert.append(cp[2] + d[k])
            g_lat[a] = g_lat.get(a, 0) + cp[1] / 2
            rel[a, side] = zk
            camber.append(s["camber"](zk) - sgn * ang[0] * 180 / np.pi)
        for a, ax in self.axles.items():
            t = float(2 * abs(np.interp(0.0, ax.curves.travel, ax.curves.columns["cp_y"])))
            twist = (rel[a, "left"] - rel[a, "right"]) / t                    # rad
            pot += 0.5 * ax.bar_N_m_per_deg * 180 / np.pi * 1000 * twist ** 2
        x = ca.vertcat(T, ang, z, d)
        g = ca.vertcat(*g_vert, *(g_lat[a] for a in AXLES))
        self._rigid = np.array([not self.axles[a].tyre_rate_N_per_mm for a, _, _ in CORNERS])
        self._solver = ca.nlpsol("ramp", "ipopt", {"x": x, "p": ca.vertcat(ay, f0),
                                                   "f": pot / 1000, "g": g},
                                 {"ipopt.print_level": 0, "print_time": False,
                                  "ipopt.tol": 1e-12, "ipopt.sb": "yes"})
        self._camber = ca.Function("camber", [x], [ca.vertcat(*camber)])
        self._design_lat = np.array(ca.Function("g", [x], [g])(np.zeros(13))).ravel()[4:]

    def _solve(self, x0, ay, f0, rigid):
        lbg = ubg = np.concatenate([np.zeros(4), self._design_lat])
        lim = np.concatenate([[500, 500, 0.5, 0.5, 0.5], np.full(8, 1e3)])
        lim[9:][rigid] = 0.0
        sol = self._solver(x0=x0, p=np.concatenate([[ay], f0]), lbg=lbg, ubg=ubg,
                           lbx=-lim, ubx=lim)
        if not self._solver.stats()["success"]:
            raise RuntimeError(f"roll ramp: no equilibrium at {ay:g} g "
                               f"({self._solver.stats()['return_status']})")
        return sol

    def run(self, ay_g=np.linspace(0.0, 0.3, 7)) -> RampResult:
        ay_g = np.asarray(ay_g, float)
        # the static pose with the tyres rigid: its reactions are the tyres' static loads
        static = self._solve(np.zeros(13), 0.0, np.zeros(4), np.ones(4, bool))
        f0 = -1000 * np.array(static["lam_g"]).ravel()[:4]
        x0 = np.array(static["x"]).ravel()
        out = []
        for a in ay_g:
            sol = self._solve(x0, a, f0, self._rigid)
            x0 = np.array(sol["x"]).ravel()
            out.append((x0, -1000 * np.array(sol["lam_g"]).ravel(),
                        np.array(self._camber(x0)).ravel()))
        X = np.array([o[0] for o in out])
        lam = np.array([o[1] for o in out])
        cam = np.array([o[2] for o in out])
        keys = [(a, s) for a, s, _ in CORNERS]
        travel = {k: X[:, 5 + i] for i, k in enumerate(keys)}
        fz = {k: lam[:, i] for i, k in enumerate(keys)}
        fy = dict(zip(AXLES, (lam[:, 4], lam[:, 5])))
        return RampResult(ay_g, np.degrees(X[:, 2]), np.degrees(X[:, 3]), travel, fz, fy,
                          {k: cam[:, i] for i, k in enumerate(keys)},
                          {k: X[:, 9 + i] for i, k in enumerate(keys)})
