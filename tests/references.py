"""Independent numpy references shared by test modules of different folders (a closure
check, a rotation, a strut's force balance): written here, never taken from suspopt."""

import math

import numpy as np

from conftest import knuckle_np


def closure_errors(hp, q, rack):
    """Link-length and strut-axis errors (mm), computed here in numpy from the pose."""
    P = hp.points
    K = lambda X: knuckle_np(hp, q, X)  # noqa: E731
    ti = P["tierod_inner"] + np.array([0, rack, 0])
    err = [np.linalg.norm(K(P["lca_outer"]) - P[a]) - np.linalg.norm(P["lca_outer"] - P[a])
           for a in ("lca_front", "lca_rear")]
    err.append(np.linalg.norm(K(P["tierod_outer"]) - ti)
               - np.linalg.norm(P["tierod_outer"] - P["tierod_inner"]))
    if hp.type == "double_wishbone":
        err += [np.linalg.norm(K(P["uca_outer"]) - P[a]) - np.linalg.norm(P["uca_outer"] - P[a])
                for a in ("uca_front", "uca_rear")]
    else:
        # distance of the top mount from the strut axis carried by the knuckle
        lower = K(P["strut_lower"])
        axis = K(P["strut_top"]) - lower
        d = P["strut_top"] - lower
        err.append(np.linalg.norm(np.cross(d, axis)) / np.linalg.norm(axis))
    return np.abs(err)


def rodrigues_np(axis, angle):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def camber_toe(a, side=1.0):
    """Camber and toe (deg) of the inboard unit spin axis a (DESIGN.md conventions)."""
    return math.degrees(math.asin(a[2])), math.degrees(math.atan2(-a[0], -side * a[1]))


def points_np(hp, s, q):
    """Current positions from the solver's points and a numpy contact point."""
    P = dict(hp.points)
    P.update(s.points(q))
    wc = P["wheel_center"]
    a = (P["spindle"] - wc) / np.linalg.norm(P["spindle"] - wc)
    down = -(np.array([0, 0, 1.0]) - a[2] * a)
    P["contact_point"] = wc + hp.wheel.loaded_radius_mm * down / np.linalg.norm(down)
    return P


def reference_balance(P, Fc, Fw, side):
    """Numpy, 8 unknowns: F_B (3), f_T, f_S, F_D (3); six equilibrium equations, the
    lower arm's zero moment about its pivot axis and the rod's zero axial force."""
    unit = lambda v: v / np.linalg.norm(v)  # noqa: E731
    a = unit(P["lca_rear"] - P["lca_front"])
    n_arm = np.cross(a, P["lca_outer"] - P["lca_front"])
    t = unit(P["tierod_inner"] - P["tierod_outer"])
    s = unit(P["spring_lower"] - P["spring_upper"])
    u = unit(P["strut_top"] - P["strut_lower"])
    A = np.zeros((8, 8))
    rhs = np.zeros(8)
    for j, (f, at) in enumerate([(np.eye(3)[k], P["lca_outer"]) for k in range(3)]
                                + [(t, P["tierod_outer"]), (s, P["spring_lower"])]
                                + [(np.eye(3)[k], P["strut_top"]) for k in range(3)]):
        A[:3, j] = f
        A[3:6, j] = np.cross(at, f) / 1000.0
    A[6, :3] = n_arm / np.linalg.norm(n_arm)
    A[7, 5:] = u
    rhs[:3] = -(Fc + Fw)
    rhs[3:6] = -(np.cross(P["contact_point"], Fc) + np.cross(P["wheel_center"], Fw)) / 1000.0
    x = np.linalg.solve(A, rhs)
    return {"ball_joint": x[:3], "tierod": x[3] * t, "spring": x[4] * s, "rod_top": x[5:],
            "spring_compression_N": x[4]}
