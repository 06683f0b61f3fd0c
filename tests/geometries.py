"""Analytic test geometries (ISO 8855, left corner, ground at z = 0)."""

import numpy as np

from suspopt.geometry import HardpointSet, SuspensionInfo, VehicleInfo, WheelInfo


def double_wishbone(points, radius=300.0, **meta):
    return HardpointSet(SuspensionInfo(name="analytic", type="double_wishbone", **meta),
                        WheelInfo(loaded_radius_mm=radius),
                        {k: np.array(v, float) for k, v in points.items()},
                        vehicle=VehicleInfo(wheelbase_mm=2500.0, cg_height_mm=500.0))


def parallel_equal_arms():
    """Horizontal parallel equal-length (400 mm) wishbones, vertical kingpin; the tie rod
    is a copy of the arms so the knuckle only translates (a parallelogram)."""
    return double_wishbone({
        "lca_front": (200, 300, 150), "lca_rear": (-200, 300, 150), "lca_outer": (0, 700, 150),
        "uca_front": (200, 300, 450), "uca_rear": (-200, 300, 450), "uca_outer": (0, 700, 450),
        "tierod_inner": (-150, 300, 300), "tierod_outer": (-150, 700, 300),
        "wheel_center": (0, 750, 300), "spindle": (0, 650, 300),
        "spring_upper": (0, 500, 600), "spring_lower": (0, 500, 150)})


def planar_sla():
    """A planar short-long-arm linkage: every pivot axis parallel to x, knuckle points at
    x = 0, and a tie rod that copies the lower arm 150 mm behind it, so the motion stays
    in the front-view plane and the instant centre has a closed form."""
    lo_in, lo_out = (360.0, 140.0), (730.0, 120.0)
    up_in, up_out = (480.0, 470.0), (690.0, 450.0)
    return double_wishbone({
        "lca_front": (200, *lo_in), "lca_rear": (-200, *lo_in), "lca_outer": (0, *lo_out),
        "uca_front": (150, *up_in), "uca_rear": (-150, *up_in), "uca_outer": (0, *up_out),
        "tierod_inner": (-150, *lo_in), "tierod_outer": (-150, *lo_out),
        "wheel_center": (0, 770, 310), "spindle": (0, 670, 310),
        "spring_upper": (0, 560, 600), "spring_lower": (0, 600, 132)}, radius=310.0)


def side_view_planar(axle="front", brakes="outboard"):
    """Arms with lateral (y) pivot axes, so the knuckle moves in the side-view plane
    about the instant centre (x, z) = (-2000, 300) (front; mirrored in x for a rear
    axle). The tie rod copies the lower arm 80 mm further inboard."""
    sx = 1.0 if axle == "front" else -1.0
    pts = {"lca_front": (-400, 400, 180), "lca_rear": (-400, 760, 180), "lca_outer": (0, 720, 150),
           "uca_front": (-300, 400, 427.5), "uca_rear": (-300, 760, 427.5),
           "uca_outer": (0, 700, 450), "tierod_inner": (-400, 640, 180),
           "tierod_outer": (0, 640, 150), "wheel_center": (0, 780, 300),
           "spindle": (0, 680, 300), "spring_upper": (-100, 600, 600),
           "spring_lower": (-100, 600, 170)}
    pts = {k: (sx * x, y, z) for k, (x, y, z) in pts.items()}
    return HardpointSet(SuspensionInfo(name="side view", type="double_wishbone", axle=axle),
                        WheelInfo(loaded_radius_mm=300.0),
                        {k: np.array(v, float) for k, v in pts.items()},
                        vehicle=VehicleInfo(wheelbase_mm=2600.0, cg_height_mm=520.0,
                                            brake_front_fraction=0.7, drive_front_fraction=0.4,
                                            brakes=brakes))


def planar_macpherson():
    """A planar MacPherson strut: lower-arm axis along x, knuckle points at x = 0, a tie
    rod copying the lower arm 150 mm behind it. Its front-view instant centre is where
    the lower-arm line meets the perpendicular to the strut through the top mount."""
    lo_in, lo_out = (380.0, 160.0), (730.0, 140.0)
    pts = {"lca_front": (200, *lo_in), "lca_rear": (-200, *lo_in), "lca_outer": (0, *lo_out),
           "tierod_inner": (-150, *lo_in), "tierod_outer": (-150, *lo_out),
           "strut_top": (0, 620, 850), "strut_lower": (0, 650, 430),
           "spring_upper": (0, 625, 820), "spring_lower": (0, 655, 560),
           "wheel_center": (0, 770, 310), "spindle": (0, 670, 310)}
    return HardpointSet(SuspensionInfo(name="planar strut", type="macpherson"),
                        WheelInfo(loaded_radius_mm=310.0),
                        {k: np.array(v, float) for k, v in pts.items()})
