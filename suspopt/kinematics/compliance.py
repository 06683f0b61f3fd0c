"""The compliant corner and the virtual K&C rig (DESIGN.md, "Bushings and K&C").

A bushed body-side joint is no longer fixed to the body: its current position is its
body point plus a deflection d (3, mm; :meth:`~.templates.Corner.body`), so the corner's
unknowns are x = (q, d_1, ..., d_n), the knuckle pose and one deflection per bushing.
The type's own closure rows hold as before with the displaced joints; an arm whose pivot
is bushed keeps its pivot distance (the type's ``rigid_pairs``). Each bushing stores

    U_j = 1/2 d^T K_j d + 1/2 theta^T K_rot,j theta,
    K_j = k_radial (I - e e^T) + k_axial e e^T,  K_rot,j likewise (conical, torsional),

theta the rotation vector of the part it holds (:func:`~.primitives.rotation_vector`,
from the design position; none at a single-point joint). The rig holds the body, the
rack and the height of the contact point (a knuckle-fixed point where the station puts
the contact point); springs, dampers and bars take no part. In the vehicle
(``hold="spring"``, the member loads) the spring holds the corner instead: the last row
keeps the spring at its length in the reference pose, and carries the vertical load.

* :func:`compliance_function` -- the linear compliance at a station, the NLP's and the
  sweeps' form: at the rigid pose (no deflection) the equilibrium's linearisation is the
  KKT system [[H, A^T], [A, 0]] [dx; nu] = [Q; 0] with H the bushings' stiffness in x
  (Gauss-Newton: the preload of a wound-up bushing away from the design position is
  left out), A the constraint Jacobian and Q the generalised loads; exact derivatives
  with respect to hardpoints and rates follow through the solve.
* :class:`Rig` -- the verification: the full nonlinear equilibrium (the exact energy,
  the constraints' curvature, finite loads) by Newton on the KKT conditions, at each
  load; the compliance by central difference at +-1 kN (+-1 kN m).

Loads (left corner, ISO 8855; mirrored for a right corner so that the numbers are the
left corner's): lateral at the contact point toward the vehicle centre, braking at the
contact point rearward, traction at the wheel centre forward, aligning moment about +z.
Toe is positive toe-in, camber positive top outward, as in the metrics.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np

from ..geometry.bushings import RATES
from .metrics import DEG, contact_point, wheel_angles
from .primitives import EX, EY, EZ, link, rotation_vector, unit
from .templates import Corner

N_MM_PER_RAD = 1000.0 * DEG          # 1 N m/deg in N mm/rad
KN = 1000.0                          # N per kN (and N m per kN m)
KN_M = 1.0e6                         # N mm per kN m
#: the load components of the compliance matrix: forces (N) at the contact point and the
#: wheel centre, ISO 8855 body axes, and the moment about z (N mm)
LOADS = ("cp_x", "cp_y", "cp_z", "wc_x", "wc_y", "wc_z", "m_z")
#: what the last constraint row holds: the contact point's height (the K&C rig), or the
#: spring's length at the reference pose (the corner in the vehicle: its multiplier is the
#: spring's compression force, N, as a link row's is its tension)
HOLDS = ("contact_height", "spring")
#: the rig's tests and where each load acts
TESTS = {"lateral": "cp", "braking": "cp", "traction": "wc", "aligning": "moment"}
#: the rig's outputs: toe and camber (deg), the wheel centre's x, its displacement toward
#: the vehicle centre and its z (mm)
RESPONSES = ("toe", "camber", "wc_x", "wc_inboard", "wc_z")
#: quantity key -> (test, response, sign): the DESIGN.md K&C table
KC = {
    "lateral_toe_deg_per_kN": ("lateral", "toe", 1.0),
    "lateral_camber_deg_per_kN": ("lateral", "camber", 1.0),
    "lateral_compliance_mm_per_kN": ("lateral", "wc_inboard", 1.0),
    "braking_toe_deg_per_kN": ("braking", "toe", 1.0),
    "braking_compliance_mm_per_kN": ("braking", "wc_x", -1.0),   # rearward
    "traction_toe_deg_per_kN": ("traction", "toe", 1.0),
    "aligning_toe_deg_per_kN_m": ("aligning", "toe", 1.0),
    "aligning_camber_deg_per_kN_m": ("aligning", "camber", 1.0),
}
KC_UNITS = {k: ("deg/kN m" if k.endswith("kN_m") else
                "mm/kN" if "_mm_" in k else "deg/kN") for k in KC}


@dataclass(frozen=True)
class Joint:
    """A bushed joint of a corner model: its name and explicit axis (ISO 8855), or None
    for the type's default (the held arm's pivot line, else z)."""

    name: str
    axis: tuple[float, float, float] | None = None


def joints_of(hp) -> tuple[Joint, ...]:
    """The bushed joints of a hardpoint set, in the layout's order of body points."""
    return tuple(Joint(j, None if hp.bushings[j].axis is None else
                       tuple(float(c) for c in unit(ca.DM(hp.bushings[j].axis)).full().ravel()))
                 for j in hp.layout.body if j in hp.bushings)


def rate_values(hp, joints: tuple[Joint, ...]) -> np.ndarray:
    """The rates vector (:data:`~suspopt.geometry.bushings.RATES` per joint)."""
    return np.array([v for j in joints for v in hp.bushings[j.name].rates()], float)


def test_loads(side_sign: float) -> np.ndarray:
    """Unit load of each test as a column over :data:`LOADS` (7 x 4) on the corner of
    ``side_sign``: toward the centre, rearward, forward at the wheel centre, about +z
    (the mirror image on a right corner, so that its numbers are the left corner's)."""
    s = side_sign
    T = np.zeros((len(LOADS), len(TESTS)))
    T[LOADS.index("cp_y"), 0] = -s
    T[LOADS.index("cp_x"), 1] = -1.0
    T[LOADS.index("wc_x"), 2] = 1.0
    T[LOADS.index("m_z"), 3] = s
    return T


def load_directions(side_sign: float) -> dict[str, np.ndarray]:
    """Unit load of each test (a force's direction, N, or the moment's (0, 0, M_z), N mm)
    on the corner of ``side_sign``."""
    T = test_loads(side_sign)
    return {t: (T[6:7, k] * np.array([0.0, 0.0, 1.0]) if where == "moment" else
                T[0:3, k] if where == "cp" else T[3:6, k])
            for k, (t, where) in enumerate(TESTS.items())}


def split_loads(load) -> tuple:
    """(f_cp, f_wc, m_z) of a load vector over :data:`LOADS`."""
    return load[0:3], load[3:6], load[6]


class CompliantCorner:
    """The symbolic compliant corner of a kinematic model with bushings at ``joints``:
    unknowns ``x``, constraints ``c(x)``, stored energy, and the points and angles the
    rig loads and reads, for the reference (station) pose ``q0``, parameters ``p`` and
    the joints' ``rates``."""

    def __init__(self, model, joints: tuple[Joint, ...], hold: str = "contact_height"):
        if hold not in HOLDS:
            raise ValueError(f"hold is one of {HOLDS}, not {hold!r}")
        o = model.options
        self.model, self.joints = model, joints
        self.q = ca.SX.sym("q", 6)
        self.d = {j.name: ca.SX.sym(f"d_{j.name}", 3) for j in joints}
        self.x = ca.vertcat(self.q, *self.d.values())
        self.q0 = ca.SX.sym("q0", 6)
        self.p = ca.SX.sym("p", len(model.layout))
        self.rates = ca.SX.sym("rates", len(RATES) * len(joints))
        P, V = model.layout.unpack(self.p)
        self.P, self.s = P, o.side_sign
        typ = o.type
        C = Corner(typ, P, self.q, 0.0, o.side_sign, o.spring_lower_body, 0.0, self.d)
        C0 = Corner(typ, P, self.q0, 0.0, o.side_sign, o.spring_lower_body)
        rows = list(typ.closure(C))
        for a, b in typ.rigid_pairs:
            if C.bushed(a) or C.bushed(b):
                rows.append(link(C.body(a), C.body(b), P[a], P[b]))
        # the contact point of the reference pose, as a point of the knuckle
        spin0 = C0.R @ unit(P["spindle"] - P["wheel_center"])
        cp_ref = contact_point(C0.knuckle(P["wheel_center"]), spin0, V["loaded_radius_mm"])
        self.cp_material = C0.c + C0.R.T @ (cp_ref - C0.c - C0.t)
        self.cp = C.knuckle(self.cp_material)
        if hold == "contact_height":
            rows.append(self.cp[2] - cp_ref[2])
        else:       # the vehicle: the spring at its reference length, compression +
            (a, b), (a0, b0) = C.spring_ends(), C0.spring_ends()
            rows.append(-link(a, b, a0, b0))
        self.c = ca.vertcat(*rows)
        self.wc = C.knuckle(P["wheel_center"])
        Rrel = C.R @ C0.R.T
        self.yaw = ca.atan2(Rrel[1, 0], Rrel[0, 0])     # rotation about z since q0
        camber, toe = wheel_angles(C.R @ unit(P["spindle"] - P["wheel_center"]), self.s)
        self.responses = ca.vertcat(toe * DEG, camber * DEG, self.wc[0],
                                    -self.s * self.wc[1], self.wc[2])
        # the bushings: translational and (on a held part) rotational parts
        self.translational, self.rotational = [], []
        for i, j in enumerate(joints):
            kr, ka, kc, kt = (self.rates[len(RATES) * i + k] for k in range(4))
            e = typ.bushing_axis(P, j.name) if j.axis is None else ca.DM(j.axis)
            E = e @ e.T
            K = kr * (ca.DM.eye(3) - E) + ka * E
            self.translational.append((self.d[j.name], K))
            R = typ.part_rotation(C, j.name)
            if R is not None:
                Kr = N_MM_PER_RAD * (kc * (ca.DM.eye(3) - E) + kt * E)
                self.rotational.append((rotation_vector(R), Kr))

    def energy(self):
        """The bushings' stored energy (N mm), exact."""
        U = 0
        for v, K in self.translational + self.rotational:
            U += 0.5 * ca.dot(v, K @ v)
        return U

    def work(self, f_cp, f_wc, m_z):
        """Work of dead loads: forces (N) at the contact point and the wheel centre, a
        moment (N mm) about z."""
        return ca.dot(f_cp, self.cp) + ca.dot(f_wc, self.wc) + m_z * self.yaw

    def at_reference(self, e):
        """``e`` at the reference pose with no deflection."""
        return ca.substitute(e, self.x, ca.vertcat(self.q0, ca.DM.zeros(self.x.numel() - 6)))


def _linear(cc: CompliantCorner):
    """Linear compliance (responses x loads, per N or per N mm) at the reference pose.

    The KKT system [[H, A^T], [A, 0]] [dx; nu] = [Q; 0] is solved in its mixed form: the
    deflections eliminated through the bushings' flexibility (H_dd^-1, the only inverse
    of a stiffness), leaving [[S, B^T], [B, -G]] [dq; nu] = [Q_q; 0] with G = A_d H_dd^-1
    A_d^T the constraints' flexibility. Every entry stays of the geometry's order from
    soft bushings to the rigid limit (G -> 0: the rigid kinematics), where the stiffness
    form's saddle point loses every digit. The loads act on the knuckle (Q_d = 0)."""
    x, q = cc.x, cc.q
    H = 0
    for v, K in cc.translational + cc.rotational:
        J = ca.jacobian(v, x)
        H += J.T @ K @ J
    H = cc.at_reference(H)
    A = cc.at_reference(ca.jacobian(cc.c, x))
    Hqq, Hqd, Hdd = H[:6, :6], H[:6, 6:], H[6:, 6:]
    Aq, Ad = A[:, :6], A[:, 6:]
    Q = cc.at_reference(ca.horzcat(ca.jacobian(cc.cp, q).T, ca.jacobian(cc.wc, q).T,
                                   ca.jacobian(cc.yaw, q).T))    # per LOADS, on q
    X = ca.solve(Hdd, ca.horzcat(Hqd.T, Ad.T))
    X1, X2 = X[:, :6], X[:, 6:]
    S = Hqq - Hqd @ X1
    B = Aq - Ad @ X1
    G = Ad @ X2
    m = A.shape[0]
    M = ca.vertcat(ca.horzcat(S, B.T), ca.horzcat(B, -G))
    sol = ca.solve(M, ca.vertcat(Q, ca.SX.zeros(m, Q.shape[1])))
    return cc.at_reference(ca.jacobian(cc.responses, q)) @ sol[:6, :]


@lru_cache(maxsize=64)
def load_compliance_function(model, joints: tuple[Joint, ...]) -> ca.Function:
    """``C(q0, p, rates)``: the linear compliance of the corner on the rig at pose q0,
    one row per :data:`RESPONSES` (deg, mm) and one column per :data:`LOADS` (per N of
    force, per N mm of moment)."""
    cc = CompliantCorner(model, joints)
    if joints:
        out = _linear(cc)
    else:                                  # every joint rigid: nothing gives
        out = ca.SX.zeros(len(RESPONSES), len(LOADS))
    return ca.Function("load_compliance", [cc.q0, cc.p, cc.rates], [out],
                       ["q0", "p", "rates"], ["C"], {"cse": True})


@lru_cache(maxsize=64)
def compliance_function(model, joints: tuple[Joint, ...]) -> ca.Function:
    """``C(q0, p, rates)``: the rig's tests, one row per :data:`RESPONSES` (deg, mm), one
    column per :data:`TESTS`, per N (N mm) of the test's unit load
    (:func:`load_directions`): what :func:`kc_values` reads."""
    F = load_compliance_function(model, joints)
    q0, p = ca.SX.sym("q0", 6), ca.SX.sym("p", F.size1_in(1))
    rates = ca.SX.sym("rates", F.size1_in(2))
    out = F(q0, p, rates) @ ca.DM(test_loads(model.options.side_sign))
    return ca.Function("compliance", [q0, p, rates], [out], ["q0", "p", "rates"], ["C"],
                       {"cse": True})


def kc_values(C) -> dict:
    """The DESIGN.md K&C quantities (per kN, per kN m) from the responses to the tests
    (RESPONSES x TESTS, per N or N mm of each test's unit load; numeric or symbolic)."""
    tests, resp = list(TESTS), list(RESPONSES)
    out = {}
    for key, (test, r, sign) in KC.items():
        scale = KN_M if test == "aligning" else KN
        out[key] = sign * scale * C[resp.index(r), tests.index(test)]
    return out
