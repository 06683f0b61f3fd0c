"""Hardpoint names: the suspopt set per suspension type, and the Adams/Car-style aliases."""

# Points every corner needs, then the type-specific ones.
COMMON = ("lca_front", "lca_rear", "lca_outer", "tierod_inner", "tierod_outer",
          "wheel_center", "spindle")
REQUIRED = {
    "double_wishbone": COMMON + ("uca_front", "uca_rear", "uca_outer",
                                 "spring_upper", "spring_lower"),
    "macpherson": COMMON + ("strut_top", "strut_lower", "spring_upper", "spring_lower"),
}
OPTIONAL = {
    "double_wishbone": ("damper_upper", "damper_lower", "arb_link_lower", "arb_link_upper"),
    "macpherson": ("arb_link_lower", "arb_link_upper"),
}

# Points rigidly attached to the knuckle (upright), per type: they must lie within a
# plausible upright size of the wheel centre.
KNUCKLE = {
    "double_wishbone": ("lca_outer", "uca_outer", "tierod_outer", "spindle"),
    "macpherson": ("lca_outer", "tierod_outer", "spindle", "strut_lower", "spring_lower"),
}
UPRIGHT_REACH_MM = 500.0

# Pairs of points that define an axis or a link: they must not coincide.
DISTINCT_PAIRS = {
    "double_wishbone": (("lca_front", "lca_rear"), ("uca_front", "uca_rear"),
                        ("lca_front", "lca_outer"), ("lca_rear", "lca_outer"),
                        ("uca_front", "uca_outer"), ("uca_rear", "uca_outer"),
                        ("lca_outer", "uca_outer"), ("tierod_inner", "tierod_outer"),
                        ("wheel_center", "spindle"), ("spring_upper", "spring_lower"),
                        ("damper_upper", "damper_lower")),
    "macpherson": (("lca_front", "lca_rear"), ("lca_front", "lca_outer"),
                   ("lca_rear", "lca_outer"), ("lca_outer", "strut_top"),
                   ("strut_top", "strut_lower"), ("tierod_inner", "tierod_outer"),
                   ("wheel_center", "spindle"), ("spring_upper", "spring_lower")),
}
COINCIDENT_MM = 1e-3
MIN_SPAN_MM = 50.0        # a corner smaller than this was written in metres

# Adams/Car template names (without the hpl_/hpr_ side prefix) -> suspopt names.
# One Adams point may feed two suspopt points (the top mount is the strut pivot and,
# unless a separate upper seat is given, the spring's upper end).
ADAMS = {
    "lca_front": ("lca_front",),
    "lca_rear": ("lca_rear",),
    "lca_outer": ("lca_outer",),
    "uca_front": ("uca_front",),
    "uca_rear": ("uca_rear",),
    "uca_outer": ("uca_outer",),
    "tierod_inner": ("tierod_inner",),
    "tierod_outer": ("tierod_outer",),
    "wheel_center": ("wheel_center",),
    "spindle_align": ("spindle",),
    "top_mount": ("strut_top", "spring_upper"),
    "strut_lwr_mount": ("strut_lower",),
    "spring_lwr_seat": ("spring_lower",),
    "spring_upr_seat": ("spring_upper",),
    "lower_spring_seat": ("spring_lower",),
    "upper_spring_seat": ("spring_upper",),
    "damper_upper": ("damper_upper",),
    "damper_lower": ("damper_lower",),
    "spring_upper": ("spring_upper",),
    "spring_lower": ("spring_lower",),
    "droplink_to_arb": ("arb_link_upper",),
    "droplink_to_lca": ("arb_link_lower",),
}
