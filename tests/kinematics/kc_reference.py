"""Independent numpy/scipy reference of a compliant five-link corner on a K&C rig.

Written for issue 20, item 7, to check suspopt's compliance model against a *different*
formulation: suspopt minimises the bushings' energy under the rigid joints' constraints
(KKT); this module balances forces on the knuckle and solves the equilibrium with
``scipy.optimize.root``. Nothing here imports suspopt (the tests read the hardpoint
files with ``suspopt.geometry.io`` and check :func:`read_corner` against it; a written
corner's ``[bushings]`` tables are read by :func:`read_bushings`).

Conventions (DESIGN.md "Frames and units", "Metric definitions", "Bushings and K&C"):
ISO 8855 (x forward, y left, z up), mm, N, N·mm, angles in deg; ``side_sign`` +1 for a
left corner, -1 for a right one.

* spin axis ``a`` = unit(spindle - wheel_center), pointing inboard.
* camber = asin(a_z): a wheel whose top leans outboard by g has its inboard spin axis
  tilted up by g (left: a = (0, -cos g, sin g)), so positive = top outward, either side.
* toe = atan2(-a_x, -side_sign*a_y): a left wheel toed in by t heads (cos t, -sin t, 0)
  and has a = (-sin t, -cos t, 0), so positive = toe-in (the right corner by mirror).
* contact point CP = wc + r*down, down = unit(-(e_z - a_z a)) (the wheel-plane
  direction perpendicular to the spin axis, pointing down).

The corner: five rigid two-force links, ball-jointed at both ends, from the body points
``<link>_inner`` (toe link: ``tierod_inner``, the rack held) to the knuckle points
``<link>_outer``. A bushing at a link's inner end lets that end move by ``d`` from its body
point, with ``K d`` = the force the link exerts on the bushing, ``K = k_r (I - e e^T) +
k_a e e^T`` (axis e). With ``u`` the unit link direction from the (displaced) inner end
to the outer end and ``f`` the link's tension: a link in tension pulls its inner end
toward the outer end (force ``+f u`` on the bushing, so ``d = K^-1 f u``) and pulls the
knuckle toward the body (force ``-f u`` on the knuckle at the outer end).

The rig: body fixed, rack held, the knuckle-fixed point that is the CP at the design
pose keeps its height (a vertical reaction R there, unknown). Loads: a force at that CP
point, a pure moment about +z, a force at the wheel-centre point (all fixed in direction).

Unknowns: knuckle translation t (of the wheel centre) and rotation vector th (X -> wc0 +
t + Rot(th)(X - wc0)), the five tensions f, R, and the five bushing force vectors g
(``g = f u`` at equilibrium; carrying g rather than d keeps the system well conditioned
for any rate, and d = K^-1 g is explicit: 0 for a rigid joint). Equations: five link
lengths, ``g_i - f_i u_i = 0`` (15), knuckle force (3) and moment (3, about the current
wheel centre) balance, CP height. The central difference at +-1 kN (+-1 kN·m) carries a
cubic truncation: ~3e-5 of the braking and ~2e-3 of the aligning quantities with 2000/500
N/mm bushings (it falls as load^2: use +-100 N to compare a linear compliance to 1e-4).
"""

from __future__ import annotations

import math
import tomllib

import numpy as np
from scipy.optimize import root
from scipy.spatial.transform import Rotation

#: the five links: name -> (body-side inner joint, knuckle-side outer joint)
LINKS = {
    "upper_front": ("upper_front_inner", "upper_front_outer"),
    "upper_rear": ("upper_rear_inner", "upper_rear_outer"),
    "lower_front": ("lower_front_inner", "lower_front_outer"),
    "lower_rear": ("lower_rear_inner", "lower_rear_outer"),
    "tierod": ("tierod_inner", "tierod_outer"),
}
INNER = {ends[0]: name for name, ends in LINKS.items()}

#: scales of the solved system (a bushing's displacement at 1 kN is ~0.5 mm; lever arms
#: ~100 mm): unknowns in mm, kN, rad*100 mm; equations in mm, kN, kN*100 mm
_F = 1000.0
_LEN = 100.0

#: the quantities of :func:`rig_compliance` (DESIGN.md "Bushings and K&C")
QUANTITIES = ("lateral_toe_deg_per_kN", "lateral_camber_deg_per_kN",
              "lateral_compliance_mm_per_kN", "braking_toe_deg_per_kN",
              "braking_compliance_mm_per_kN", "traction_toe_deg_per_kN",
              "aligning_toe_deg_per_kN_m", "aligning_camber_deg_per_kN_m")


# -- corner data ------------------------------------------------------------------------
def _frame_flip(data) -> np.ndarray:
    frame = data["suspension"].get("frame", "iso8855")
    return np.array([-1.0, -1.0, 1.0]) if frame == "adams" else np.ones(3)


def read_corner(path) -> tuple[dict[str, np.ndarray], float, float]:
    """(points in ISO 8855, loaded radius mm, side_sign) of a five-link hardpoint TOML,
    parsed here (``frame = "adams"``: x -> -x, y -> -y)."""
    with open(path, "rb") as fh:
        data = tomllib.load(fh)
    flip = _frame_flip(data)
    points = {k: np.asarray(v, float) * flip for k, v in data["hardpoints"].items()}
    side = 1.0 if data["suspension"].get("side", "left") == "left" else -1.0
    return points, float(data["wheel"]["loaded_radius_mm"]), side


def read_bushings(path) -> dict:
    """The ``[bushings.<joint>]`` tables of a hardpoint TOML (DESIGN.md) as the
    ``bushings`` argument: (radial, axial, axis in ISO 8855; None = DESIGN's default at
    a single-point joint, the z axis). The five-link's inner joints are single-point
    joints, where only the translational rates act: a non-zero conical or torsional
    rate is refused rather than ignored (this reference does not model it)."""
    with open(path, "rb") as fh:
        data = tomllib.load(fh)
    flip = _frame_flip(data)
    out = {}
    for joint, table in data.get("bushings", {}).items():
        for key in ("conical_N_m_per_deg", "torsional_N_m_per_deg"):
            if table.get(key, 0.0) != 0.0:
                raise ValueError(f"{path}: bushings.{joint}.{key}: not modelled at a "
                                 "single-point joint")
        axis = table.get("axis")
        out[joint] = (float(table["radial_N_per_mm"]), float(table["axial_N_per_mm"]),
                      None if axis is None else np.asarray(axis, float) * flip)
    return out


def mirror(points: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The corner's mirror in the centre plane (y -> -y): the other side's corner."""
    return {k: np.asarray(v, float) * np.array([1.0, -1.0, 1.0]) for k, v in points.items()}


def spin_axis(points) -> np.ndarray:
    a = np.asarray(points["spindle"], float) - np.asarray(points["wheel_center"], float)
    return a / np.linalg.norm(a)


def contact_point(wc, a, r) -> np.ndarray:
    """Wheel centre + r along the wheel-plane direction perpendicular to a, downward."""
    down = -(np.array([0.0, 0.0, 1.0]) - a[2] * a)
    return np.asarray(wc, float) + r * down / np.linalg.norm(down)


def camber_toe_deg(a, side_sign) -> tuple[float, float]:
    return (math.degrees(math.asin(a[2])),
            math.degrees(math.atan2(-a[0], -side_sign * a[1])))


def bushing_compliance(k_r, k_a, axis, link_dir) -> np.ndarray:
    """K^-1 = (I - e e^T)/k_r + e e^T/k_a; ``axis`` a vector, None (the z axis, DESIGN's
    default at a single-point joint) or "link" (along the link at the design pose)."""
    if axis is None:
        e = np.array([0.0, 0.0, 1.0])
    elif isinstance(axis, str):
        if axis != "link":
            raise ValueError(f"bushing axis {axis!r}: a vector, None or 'link'")
        e = np.asarray(link_dir, float)
    else:
        e = np.asarray(axis, float)
    e = e / np.linalg.norm(e)
    P = np.outer(e, e)
    return (np.eye(3) - P) / k_r + P / k_a


def _cross(p, q):
    """p x q over the last axis (np.cross is slow on small arrays)."""
    p, q = np.asarray(p), np.asarray(q)
    return np.stack([p[..., 1] * q[..., 2] - p[..., 2] * q[..., 1],
                     p[..., 2] * q[..., 0] - p[..., 0] * q[..., 2],
                     p[..., 0] * q[..., 1] - p[..., 1] * q[..., 0]], axis=-1)


def _corner(points, bushings):
    P = {k: np.asarray(v, float) for k, v in points.items()}
    unknown = set(bushings) - set(INNER)
    if unknown:
        raise ValueError(f"bushings at {sorted(unknown)}: not a five-link inner joint "
                         f"(one of {sorted(INNER)})")
    inner = np.array([P[i] for i, _ in LINKS.values()])
    outer = np.array([P[o] for _, o in LINKS.values()])
    length = np.linalg.norm(outer - inner, axis=1)
    C = np.zeros((5, 3, 3))
    for k, (i, _) in enumerate(LINKS.values()):
        if i in bushings:
            k_r, k_a, axis = bushings[i]
            C[k] = bushing_compliance(k_r, k_a, axis, (outer[k] - inner[k]) / length[k])
    return P, inner, outer, length, C


# -- the nonlinear equilibrium -----------------------------------------------------------
def rig_equilibrium(points: dict[str, np.ndarray], loaded_radius_mm: float,
                    side_sign: float, bushings: dict, force_cp=(0.0, 0.0, 0.0),
                    moment_z: float = 0.0, force_wc=(0.0, 0.0, 0.0)) -> dict:
    """The knuckle's equilibrium on the K&C rig under the given loads (force balance).

    ``bushings``: inner joint name -> (radial N/mm, axial N/mm, axis); joints not named
    are rigid. Returns toe_deg, camber_deg, wc (3,), cp (the CP material point, 3,),
    rotvec (knuckle rotation, rad), link_forces (name -> tension N), R (vertical
    reaction at the CP, N), bushing_displacements (inner joint -> d, mm) and residual
    (max abs of the equations at the solution: mm, N, N·mm). Raises RuntimeError when
    no equilibrium is found (residual above 1e-7).
    """
    P, inner, outer0, length, C = _corner(points, bushings)
    wc0 = P["wheel_center"]
    a0 = spin_axis(P)
    cp0 = contact_point(wc0, a0, loaded_radius_mm)
    F_cp = np.asarray(force_cp, float)
    F_wc = np.asarray(force_wc, float)
    M = np.array([0.0, 0.0, float(moment_z)])
    ez = np.array([0.0, 0.0, 1.0])

    def unpack(z):
        t, th = z[0:3], z[3:6] / _LEN
        f, R = z[6:11] * _F, z[11] * _F
        g = z[12:27].reshape(5, 3) * _F
        return t, th, f, R, g

    def equations(z):
        """(natural-unit residuals, their scaled vector for the solver)"""
        t, th, f, R, g = unpack(z)
        rot = Rotation.from_rotvec(th).as_matrix()
        place = lambda X: wc0 + t + (X - wc0) @ rot.T  # noqa: E731
        outer, cp, wc = place(outer0), place(cp0), wc0 + t
        d = np.einsum("kij,kj->ki", C, g)
        span = outer - (inner + d)
        dist = np.linalg.norm(span, axis=1)
        u = span / dist[:, None]
        on_knuckle = -f[:, None] * u
        force = on_knuckle.sum(0) + F_cp + F_wc + R * ez
        moment = (_cross(outer - wc, on_knuckle).sum(0) + _cross(cp - wc, F_cp + R * ez)
                  + M)
        lengths = dist - length
        along = (g - f[:, None] * u).ravel()
        height = np.array([cp[2] - cp0[2]])
        natural = np.concatenate([lengths, along, force, moment, height])
        scaled = np.concatenate([lengths, along / _F, force / _F, moment / (_F * _LEN),
                                 height])
        return natural, scaled

    sol = root(lambda z: equations(z)[1], np.zeros(27), method="hybr",
               options={"xtol": 1e-14, "maxfev": 20000})
    # Newton polish on a central-difference Jacobian where hybr stopped on its step size
    # short of the round-off floor (~1e-10 N·mm in the moments)
    z = sol.x
    worst = np.max(np.abs(equations(z)[0]))
    for _ in range(3):
        if worst < 1e-9:
            break
        J = np.empty((27, 27))
        h = 1e-7
        for j in range(27):
            e = np.zeros(27)
            e[j] = h
            J[:, j] = (equations(z + e)[1] - equations(z - e)[1]) / (2 * h)
        step = z - np.linalg.lstsq(J, equations(z)[1], rcond=None)[0]
        if not np.max(np.abs(equations(step)[0])) < worst:
            break
        z, worst = step, np.max(np.abs(equations(step)[0]))
    natural, _ = equations(z)
    if not np.max(np.abs(natural)) < 1e-7:
        raise RuntimeError(f"rig equilibrium not found (residual {np.max(np.abs(natural)):.3g}"
                           f", {sol.message})")
    t, th, f, R, g = unpack(z)
    rot = Rotation.from_rotvec(th).as_matrix()
    a = rot @ a0
    camber, toe = camber_toe_deg(a, side_sign)
    d = np.einsum("kij,kj->ki", C, g)
    return {
        "toe_deg": toe, "camber_deg": camber, "wc": wc0 + t,
        "cp": wc0 + t + rot @ (cp0 - wc0), "rotvec": th,
        "link_forces": {name: float(fk) for name, fk in zip(LINKS, f)},
        "R": float(R),
        "bushing_displacements": {i: d[k] for k, (i, _) in enumerate(LINKS.values())
                                  if i in bushings},
        "residual": float(np.max(np.abs(natural))),
    }


def rig_loads(side_sign: float, load: float = 1000.0) -> dict[str, dict]:
    """The four rig tests' loads of magnitude ``load`` (N; the moment ``load``*1000 N·mm,
    i.e. ``load``/1000 kN·m), mirrored for a right corner so that its quantities equal
    the left corner's: lateral toward the centre at the CP (-side_sign*e_y), braking
    rearward at the CP (-e_x), traction forward at the wheel centre (+e_x), moment
    counter-clockwise seen from above for the left corner (side_sign * M about +z)."""
    s = float(side_sign)
    return {
        "lateral": {"force_cp": (0.0, -s * load, 0.0)},
        "braking": {"force_cp": (-load, 0.0, 0.0)},
        "traction": {"force_wc": (load, 0.0, 0.0)},
        "aligning": {"moment_z": s * load * 1000.0},
    }


def _scaled(loads: dict, k: float) -> dict:
    return {key: (np.asarray(v, float) * k if key != "moment_z" else v * k)
            for key, v in loads.items()}


def rig_compliance(points, loaded_radius_mm, side_sign, bushings, load=1000.0) -> dict:
    """DESIGN.md's compliance quantities by central difference of :func:`rig_equilibrium`
    at +-``load`` (N; moments +-``load``*1000 N·mm): per kN = difference / (2 load/1000),
    per kN·m likewise with the moment in kN·m. Also ``residual``: the worst equilibrium's."""
    s = float(side_sign)
    per = 2.0 * load / 1000.0
    out, worst = {}, 0.0
    for test, loads in rig_loads(s, load).items():
        plus = rig_equilibrium(points, loaded_radius_mm, s, bushings, **_scaled(loads, 1.0))
        minus = rig_equilibrium(points, loaded_radius_mm, s, bushings,
                                **_scaled(loads, -1.0))
        worst = max(worst, plus["residual"], minus["residual"])
        dtoe = (plus["toe_deg"] - minus["toe_deg"]) / per
        dcam = (plus["camber_deg"] - minus["camber_deg"]) / per
        dwc = (plus["wc"] - minus["wc"]) / per
        if test == "lateral":
            out["lateral_toe_deg_per_kN"] = dtoe
            out["lateral_camber_deg_per_kN"] = dcam
            out["lateral_compliance_mm_per_kN"] = float(-s * dwc[1])  # toward the centre
        elif test == "braking":
            out["braking_toe_deg_per_kN"] = dtoe
            out["braking_compliance_mm_per_kN"] = float(-dwc[0])     # rearward
        elif test == "traction":
            out["traction_toe_deg_per_kN"] = dtoe
        else:
            out["aligning_toe_deg_per_kN_m"] = dtoe
            out["aligning_camber_deg_per_kN_m"] = dcam
    out["residual"] = worst
    return out


# -- the hand-derivable case: one bushing, screw theory -----------------------------------
def one_spring_compliance(points, loaded_radius_mm, side_sign, joint="tierod_inner",
                          bushing=(2000.0, 500.0, None)) -> dict:
    """Closed-form compliance quantities of the corner with ONE bushed inner joint.

    Derivation. A knuckle twist xi = (w, v) moves a knuckle point p at v + w x p. A rigid
    link with unit direction u through its outer point A has the Plücker line
    (u, m = A x u) and a length rate u.(v + w x A) = u.v + m.w: the reciprocal product of
    line and twist. The held CP height is the vertical line (e_z, CP x e_z). With four
    rigid links and that line, the 5x6 matrix of lines (columns w, v) has a one-
    dimensional null space: the knuckle's only freedom, xi = null vector, amplitude s.

    Along xi the bushed link's geometric length would change at dL/ds = (its line).xi;
    the link being rigid, its inner end must move by delta = u.d = (dL/ds) s along the
    link. The link is a two-force member with ball ends, so the bushing carries f u and
    d = f K^-1 u, delta = f u^T K^-1 u: the rate along the link is k_u = 1/(u^T K^-1 u)
    (the other components of d only turn the link; k_u equals u^T K u only when the
    axis is along or across the link, and is smaller otherwise). The bushing's energy is
    U = k_u (dL/ds)^2 s^2 / 2 and the load's generalized force is its power on xi,
    Q = F_cp.(v + w x CP) + F_wc.(v + w x WC) + M_z w_z (the CP reaction and the rigid
    links do no work on xi). Equilibrium: s = Q / (k_u (dL/ds)^2), and an output o with
    rate do/ds on xi changes by (do/ds) Q / (k_u (dL/ds)^2): independent of the null
    vector's scale and sign. Rates: toe and camber from the spin axis' rate w x a,
    d toe = side*(a'_x a_y - a_x a'_y)/(a_x^2 + a_y^2), d camber = a'_z / sqrt(1 - a_z^2);
    the wheel centre's velocity v + w x WC.

    ``bushing`` = (radial N/mm, axial N/mm, axis) as in :func:`rig_equilibrium`.
    Returns the :data:`QUANTITIES`, plus ``twist`` (w, v, normalised) and ``k_u``.
    """
    if joint not in INNER:
        raise ValueError(f"{joint!r}: not a five-link inner joint ({sorted(INNER)})")
    s = float(side_sign)
    P, inner, outer, length, C = _corner(points, {joint: bushing})
    wc = P["wheel_center"]
    a = spin_axis(P)
    cp = contact_point(wc, a, loaded_radius_mm)
    ez = np.array([0.0, 0.0, 1.0])
    u = (outer - inner) / length[:, None]
    lines = np.hstack([np.cross(outer, u), u])             # rows (m, u): columns (w, v)
    k = list(INNER).index(joint)
    rigid = np.vstack([np.delete(lines, k, axis=0), np.concatenate([np.cross(cp, ez), ez])])
    _, sv, Vt = np.linalg.svd(rigid)
    if sv[-1] < 1e-9 * sv[0]:
        raise ValueError("the four rigid links and the CP line are singular")
    xi = Vt[-1]
    w, v = xi[:3], xi[3:]
    dL = lines[k] @ xi
    k_u = 1.0 / (u[k] @ C[k] @ u[k])
    stiff = k_u * dL ** 2                                  # N/mm per unit s^2

    vel = lambda p: v + np.cross(w, p)  # noqa: E731
    da = np.cross(w, a)
    dtoe = math.degrees(s * (da[0] * a[1] - a[0] * da[1]) / (a[0] ** 2 + a[1] ** 2))
    dcam = math.degrees(da[2] / math.sqrt(1.0 - a[2] ** 2))
    dwc = vel(wc)
    # generalized force per kN (per kN·m) of each rig test's unit load (rig_loads)
    Q = {"lateral": np.array([0.0, -s, 0.0]) @ vel(cp) * 1000.0,
         "braking": np.array([-1.0, 0.0, 0.0]) @ vel(cp) * 1000.0,
         "traction": np.array([1.0, 0.0, 0.0]) @ vel(wc) * 1000.0,
         "aligning": s * w[2] * 1e6}
    amp = {test: q / stiff for test, q in Q.items()}         # s per kN (kN·m)
    return {
        "lateral_toe_deg_per_kN": dtoe * amp["lateral"],
        "lateral_camber_deg_per_kN": dcam * amp["lateral"],
        "lateral_compliance_mm_per_kN": float(-s * dwc[1] * amp["lateral"]),
        "braking_toe_deg_per_kN": dtoe * amp["braking"],
        "braking_compliance_mm_per_kN": float(-dwc[0] * amp["braking"]),
        "traction_toe_deg_per_kN": dtoe * amp["traction"],
        "aligning_toe_deg_per_kN_m": dtoe * amp["aligning"],
        "aligning_camber_deg_per_kN_m": dcam * amp["aligning"],
        "twist": xi, "k_u": float(k_u),
    }
